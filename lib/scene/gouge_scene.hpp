// Builds the three-layer fault of the paper: a bonded substrate block, a gouge of loose
// spheres and a bonded driving block, periodic in X and Z, Y normal to the layer.
#pragma once
#include <cstdint>
#include <string>

#include "config/schema.hpp"
#include "engine/state.hpp"

namespace gouge {

// Group names the builder creates; drives, analysis and vibration address them by name.
namespace groups {
inline constexpr const char* kSubstrateBase = "substrate_base";  // kinematic bottom row (vibrated)
inline constexpr const char* kSubstrate = "substrate";
inline constexpr const char* kGouge = "gouge";
inline constexpr const char* kDriver = "driver";
inline constexpr const char* kDriverTop = "driver_top";  // kinematic top row (driven, servo)
}  // namespace groups

struct GougeSceneSettings {
  double lx = 10.0, lz = 10.0;    // periodic lengths, rounded to whole lattice cells
  long gouge_particles = 944;
  double radius_min = 0.35, radius_max = 0.5;  // uniform distribution of gouge radii
  double density = 0.98;          // mass-scaled particle density (DESIGN section 2)
  long block_layers = 3;          // lattice layers per block: outer (kinematic), interior, face
  double block_radius = 0.5;      // lattice spheres, spacing 2 * block_radius (touching)
  double bump_fraction = 0.5;     // fraction of face hollows holding a roughness sphere
  double bond_kn = 2e7, bond_ks = 2e7;  // absolute bond stiffnesses
  double insertion_spacing = 1.02;  // loose initial gouge lattice spacing (x max diameter)

  void register_keys(ConfigSchema& schema);
};

struct BuiltScene {
  State state;
  double initial_gap;  // distance between the two face lattice planes after building
};

// Deterministic for a given seed. Block interiors are bond-only; block rows orient fixed.
BuiltScene build_gouge_scene(const GougeSceneSettings& s, std::uint64_t seed);

// Layer geometry from the current state: the face planes of the two blocks.
struct LayerGeometry {
  double substrate_face_y, driver_face_y;  // nominal y of each block's face lattice row
  double thickness;  // gap between the face rows' sphere surfaces (bumps poke into it)
};
LayerGeometry measure_layer(const State& s, const GougeSceneSettings& settings);
// The same from the dynamic face rows themselves (excludes the blocks' elastic shortening);
// for strain probes.
LayerGeometry measure_faces(const State& s, const GougeSceneSettings& settings);

}  // namespace gouge
