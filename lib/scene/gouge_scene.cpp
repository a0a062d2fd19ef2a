#include "scene/gouge_scene.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "core/error.hpp"

namespace gouge {

void GougeSceneSettings::register_keys(ConfigSchema& s) {
  s.add("scene.lx", &lx, "box length in X (periodic), rounded to whole lattice cells", Range::positive());
  s.add("scene.lz", &lz, "box length in Z (periodic), rounded to whole lattice cells", Range::positive());
  s.add("scene.gouge_particles", &gouge_particles, "number of gouge spheres", Range{1, 1e8});
  s.add("scene.radius_min", &radius_min, "smallest gouge radius", Range::positive());
  s.add("scene.radius_max", &radius_max, "largest gouge radius (uniform in between)", Range::positive());
  s.add("scene.density", &density, "particle density (mass-scaled)", Range::positive());
  s.add("scene.block_layers", &block_layers, "lattice layers per block (>= 2)", Range{2, 100});
  s.add("scene.block_radius", &block_radius, "radius of block lattice spheres", Range::positive());
  s.add("scene.bump_fraction", &bump_fraction, "fraction of face hollows with a roughness sphere", Range::unit());
  s.add("scene.bond_kn", &bond_kn, "bond normal stiffness", Range::positive());
  s.add("scene.bond_ks", &bond_ks, "bond shear stiffness", Range::non_negative());
  s.add("scene.insertion_spacing", &insertion_spacing,
        "spacing of the loose initial gouge lattice, in max diameters", Range{1.0, 3.0});
}

namespace {

// Uniform double in [0, 1) from 53 random bits; portable across standard libraries.
double uniform01(std::mt19937_64& rng) { return (rng() >> 11) * 0x1.0p-53; }

struct BlockBuilder {
  State& st;
  const GougeSceneSettings& s;
  std::mt19937_64& rng;
  int nx, nz;
  double spacing;
  ParticleId next_id = 0;

  double block_mass() const { return sphere_mass(s.density, s.block_radius); }

  // One lattice block; outward = -1 builds downward from face_y (substrate), +1 upward (driver).
  // Returns the y of the face row and the extent the bumps reach toward the gouge.
  double build(double face_y, int toward_gouge, int block_group, int outer_group) {
    Particles& p = st.particles;
    const int layers = static_cast<int>(s.block_layers);
    std::vector<std::vector<Index>> rows(layers, std::vector<Index>(nx * nz));
    for (int k = 0; k < layers; ++k) {  // k = 0 is the face row, k = layers-1 the outer row
      const double y = face_y - toward_gouge * k * spacing;
      const bool outer = k == layers - 1;
      for (int iz = 0; iz < nz; ++iz)
        for (int ix = 0; ix < nx; ++ix) {
          const Vec3 x((ix + 0.5) * spacing, y, (iz + 0.5) * spacing);
          std::uint8_t flags = kFixedOrientation;
          if (k > 0) flags |= kBondOnly;
          if (outer) flags |= kKinematic;
          rows[k][ix + nx * iz] = p.add(next_id++, outer ? outer_group : block_group, s.block_radius,
                                        block_mass(), x, flags);
        }
    }
    auto lattice = [&](int k, int ix, int iz) { return rows[k][((ix + nx) % nx) + nx * ((iz + nz) % nz)]; };
    auto bond = [&](Index a, Index b) {
      st.bonds.add(a, b, st.box.min_image(p.position[b] - p.position[a]), s.bond_kn, s.bond_ks);
    };
    for (int k = 0; k < layers; ++k)
      for (int iz = 0; iz < nz; ++iz)
        for (int ix = 0; ix < nx; ++ix) {
          const Index a = lattice(k, ix, iz);
          if (nx > 1) bond(a, lattice(k, ix + 1, iz));
          if (nz > 1) bond(a, lattice(k, ix, iz + 1));
          if (k + 1 < layers && !(p.is_kinematic(a) && p.is_kinematic(lattice(k + 1, ix, iz))))
            bond(a, lattice(k + 1, ix, iz));
        }
    // Roughness: spheres resting in the face hollows, touching their four lattice neighbours.
    // A bump larger than the lattice spheres can reach into the next hollow's bump: it is left
    // out there (its draws are still made, so scenes without such overlaps are unchanged).
    double reach = face_y + toward_gouge * s.block_radius;
    const double half = 0.5 * spacing;
    const auto height = [&](double r) {
      return std::sqrt((s.block_radius + r) * (s.block_radius + r) - 2.0 * half * half);
    };
    std::vector<double> bump(static_cast<std::size_t>(nx) * nz, 0.0);  // radius per hollow, 0: none
    const auto overlaps_neighbour = [&](int ix, int iz, double r) {
      for (int dz = -1; dz <= 1; ++dz)
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = (ix + dx + nx) % nx, jz = (iz + dz + nz) % nz;
          const double other = bump[jx + static_cast<std::size_t>(nx) * jz];
          if ((dx == 0 && dz == 0) || other == 0.0) continue;
          const double dy = height(r) - height(other);
          const double dist2 = (dx * dx + dz * dz) * spacing * spacing + dy * dy;
          if (dist2 < (r + other) * (r + other)) return true;
        }
      return false;
    };
    for (int iz = 0; iz < nz; ++iz)
      for (int ix = 0; ix < nx; ++ix) {
        if (uniform01(rng) >= s.bump_fraction) continue;
        const double r = s.radius_min + (s.radius_max - s.radius_min) * uniform01(rng);
        if (overlaps_neighbour(ix, iz, r)) continue;
        bump[ix + static_cast<std::size_t>(nx) * iz] = r;
        const double h = height(r);
        const Vec3 x((ix + 1.0) * spacing, face_y + toward_gouge * h, (iz + 1.0) * spacing);
        Vec3 wrapped = x;
        Vec3i image = Vec3i::Zero();
        st.box.wrap(wrapped, image);
        const Index b = p.add(next_id++, block_group, r, sphere_mass(s.density, r), wrapped, kFixedOrientation);
        for (int dz = 0; dz <= 1; ++dz)
          for (int dx = 0; dx <= 1; ++dx) bond(lattice(0, ix + dx, iz + dz), b);
        reach = toward_gouge > 0 ? std::max(reach, x[1] + r) : std::min(reach, x[1] - r);
      }
    return reach;
  }
};

// The machine's physical memory in bytes (0 if unknown).
double physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

// Refuses, before anything is allocated, a scene that cannot fit in this machine's memory:
// the spheres are counted in floating point (lattice cells of huge boxes overflow an int),
// at the least the engine needs per sphere (about 600 bytes measured while packing the paper
// preset; more once contacts form), so a scene refused here could never have run.
void check_scene_size(const GougeSceneSettings& s, double nx, double nz) {
  constexpr double kBytesPerSphere = 600.0;
  const double blocks = 2.0 * s.block_layers * nx * nz, bumps = 2.0 * s.bump_fraction * nx * nz;
  const double spheres = blocks + bumps + static_cast<double>(s.gouge_particles);
  const double memory = physical_memory();
  const bool too_many = spheres > 2e9;  // beyond 32-bit particle rows
  if (!too_many && (memory == 0.0 || spheres * kBytesPerSphere <= memory)) return;
  const auto rough = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", v);
    return std::string(text);
  };
  throw UsageError("scene.lx = " + format_double(s.lx) + ", scene.lz = " + format_double(s.lz) + ", scene.block_radius = " +
                   format_double(s.block_radius) + " and scene.gouge_particles = " +
                   std::to_string(s.gouge_particles) + " make about " + rough(spheres) + " spheres (block lattices " +
                   rough(blocks) + "), which need at least " + rough(spheres * kBytesPerSphere / 1e9) +
                   " GB; this machine has " + rough(memory / 1e9) + " GB" +
                   (too_many ? " and a scene holds at most 2e9 spheres" : ""));
}

}  // namespace

BuiltScene build_gouge_scene(const GougeSceneSettings& s, std::uint64_t seed) {
  if (s.radius_min > s.radius_max) throw UsageError("scene.radius_min exceeds scene.radius_max");
  const double spacing = 2.0 * s.block_radius;
  if (2.0 * s.radius_min < spacing * (std::sqrt(2.0) - 1.0))
    throw UsageError("gouge spheres smaller than the block hollows would fall through the blocks");
  const double cells_x = std::max(1.0, std::round(s.lx / spacing)), cells_z = std::max(1.0, std::round(s.lz / spacing));
  check_scene_size(s, cells_x, cells_z);
  std::mt19937_64 rng(seed);
  BuiltScene out;
  State& st = out.state;
  const int nx = static_cast<int>(cells_x), nz = static_cast<int>(cells_z);
  st.box.periodic = {true, false, true};
  st.box.edges = Vec3(nx * spacing, 1.0, nz * spacing);  // height fixed below

  Particles& p = st.particles;
  const int g_base = p.group_index(groups::kSubstrateBase), g_sub = p.group_index(groups::kSubstrate);
  const int g_gouge = p.group_index(groups::kGouge);
  const int g_drv = p.group_index(groups::kDriver), g_top = p.group_index(groups::kDriverTop);

  BlockBuilder blocks{st, s, rng, nx, nz, spacing};
  const double substrate_face = s.block_radius + (s.block_layers - 1) * spacing + 0.5;  // 0.5 margin below
  const double substrate_reach = blocks.build(substrate_face, +1, g_sub, g_base);

  // Loose gouge: a jittered lattice of cells a little wider than the largest diameter.
  const double cell = s.insertion_spacing * 2.0 * s.radius_max;
  const int gx = std::max(1, static_cast<int>(st.box.edges[0] / cell));
  const int gz = std::max(1, static_cast<int>(st.box.edges[2] / cell));
  const double cx = st.box.edges[0] / gx, cz = st.box.edges[2] / gz;
  const long per_layer = static_cast<long>(gx) * gz;
  const long layers = (s.gouge_particles + per_layer - 1) / per_layer;
  const double gouge_bottom = substrate_reach + 0.05;
  for (long k = 0; k < s.gouge_particles; ++k) {
    const long layer = k / per_layer, in_layer = k % per_layer;
    const int ix = static_cast<int>(in_layer % gx), iz = static_cast<int>(in_layer / gx);
    const double r = s.radius_min + (s.radius_max - s.radius_min) * uniform01(rng);
    const double slack_x = 0.5 * cx - r, slack_z = 0.5 * cz - r, slack_y = 0.5 * cell - r;
    const Vec3 x((ix + 0.5) * cx + slack_x * (2.0 * uniform01(rng) - 1.0),
                 gouge_bottom + (layer + 0.5) * cell + slack_y * (2.0 * uniform01(rng) - 1.0),
                 (iz + 0.5) * cz + slack_z * (2.0 * uniform01(rng) - 1.0));
    const Index i = p.add(blocks.next_id++, g_gouge, r, sphere_mass(s.density, r), x, 0);
    (void)i;
  }
  const double gouge_top = gouge_bottom + layers * cell;
  // Driver face row placed so its bumps (reaching at most block_radius + h_max below the face) clear the gouge.
  const double hmax = std::sqrt((s.block_radius + s.radius_max) * (s.block_radius + s.radius_max) -
                                0.5 * spacing * spacing);
  const double driver_face = gouge_top + 0.05 + hmax + s.radius_max;
  blocks.build(driver_face, -1, g_drv, g_top);
  const double top = driver_face + (s.block_layers - 1) * spacing + s.block_radius;
  st.box.edges[1] = top + 0.5;
  out.initial_gap = driver_face - substrate_face;
  return out;
}

LayerGeometry measure_layer(const State& s, const GougeSceneSettings& settings) {
  const Particles& p = s.particles;
  const int g_base = p.find_group(groups::kSubstrateBase), g_top = p.find_group(groups::kDriverTop);
  if (g_base < 0 || g_top < 0) throw Error("the scene has no substrate_base/driver_top groups (not a gouge scene)");
  double base = 0, top = 0;
  long nbase = 0, ntop = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.group[i] == g_base) base += p.position[i][1], ++nbase;
    if (p.group[i] == g_top) top += p.position[i][1], ++ntop;
  }
  // The outer rows are kinematic, so their heights are exact; the blocks between them are
  // stiff, and their (small) elastic shortening is counted as gouge compaction.
  const double block_extent = (settings.block_layers - 1) * 2.0 * settings.block_radius;
  LayerGeometry g;
  g.substrate_face_y = base / nbase + block_extent;
  g.driver_face_y = top / ntop - block_extent;
  g.thickness = g.driver_face_y - g.substrate_face_y - 2.0 * settings.block_radius;
  return g;
}

LayerGeometry measure_faces(const State& s, const GougeSceneSettings& settings) {
  const Particles& p = s.particles;
  const int g_sub = p.find_group(groups::kSubstrate), g_drv = p.find_group(groups::kDriver);
  double sub = 0, drv = 0;
  long nsub = 0, ndrv = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Face-row lattice spheres: in contact search, exactly the lattice radius (bumps are drawn
    // from the gouge distribution, never exactly it).
    if ((p.flags[i] & kBondOnly) || p.radius[i] != settings.block_radius) continue;
    if (p.group[i] == g_sub) sub += p.position[i][1], ++nsub;
    if (p.group[i] == g_drv) drv += p.position[i][1], ++ndrv;
  }
  if (!nsub || !ndrv) throw Error("cannot find the block face rows");
  LayerGeometry g;
  g.substrate_face_y = sub / nsub;
  g.driver_face_y = drv / ndrv;
  g.thickness = g.driver_face_y - g.substrate_face_y - 2.0 * settings.block_radius;
  return g;
}

}  // namespace gouge
