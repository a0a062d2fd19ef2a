// Helpers shared by the physics and neighbour-list tests and by bench/accuracy: small scenes
// built directly in C++, packings and brute-force contact search (the line fit is
// lib/analysis/line_fit.hpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "analysis/line_fit.hpp"
#include "engine/simulation.hpp"
#include "engine/state.hpp"
#include "scene/gouge_scene.hpp"

namespace gouge::test {

// Linear law with absolute stiffness (no radius scaling), no damping, no friction.
inline SimConfig linear_config(double kn, double kt = 0.0, double mu = 0.0, double restitution = 1.0) {
  SimConfig c;
  c.contact.model = "linear";
  c.contact.kn = kn;
  c.contact.kt = kt;
  c.contact.scale_by_radius = false;
  c.contact.mu_static = mu;
  c.contact.mu_dynamic = mu;
  c.contact.restitution = restitution;
  return c;
}

// A large non-periodic box with the given edges.
inline Box open_box(const Vec3& edges) {
  Box b;
  b.edges = edges;
  b.periodic = {false, false, false};
  return b;
}

inline Box periodic_box(const Vec3& edges) {
  Box b;
  b.edges = edges;
  b.periodic = {true, true, true};
  return b;
}

// Adds a solid sphere of density 1 (mass 4/3 pi r^3, inertia 2/5 m r^2); returns its index.
inline Index add_sphere(State& s, ParticleId id, double r, const Vec3& x, const Vec3& v = Vec3::Zero(),
                        double density = 1.0) {
  if (s.particles.group_names.empty()) s.particles.group_index("all");
  const Index i = s.particles.add(id, 0, r, sphere_mass(density, r), x);
  s.particles.velocity[i] = v;
  return i;
}

struct SphereSpec {
  ParticleId id;
  double radius;
  Vec3 position, velocity, spin;
  double mass = 0.0;  // 0: solid sphere of density 1
};

// Polydisperse spheres on an FCC lattice of n x n x n cubic cells with nearest-neighbour
// distance a (cubic cell edge a sqrt 2), radii uniform in [rmin, rmax], random velocities of
// rms speed ~vscale (zero total momentum) and random spins of scale wscale. Deterministic in seed.
inline std::vector<SphereSpec> fcc_specs(const Vec3i& cells, double a, double rmin, double rmax,
                                         double vscale, double wscale, unsigned seed,
                                         const Vec3& origin = Vec3::Zero()) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ur(rmin, rmax);
  std::normal_distribution<double> nv(0.0, 1.0);
  const double c = a * std::sqrt(2.0);
  const Vec3 basis[4] = {Vec3(0.25, 0.25, 0.25), Vec3(0.75, 0.75, 0.25), Vec3(0.75, 0.25, 0.75),
                         Vec3(0.25, 0.75, 0.75)};
  std::vector<SphereSpec> out;
  ParticleId id = 1;
  for (int ix = 0; ix < cells.x(); ++ix)
    for (int iy = 0; iy < cells.y(); ++iy)
      for (int iz = 0; iz < cells.z(); ++iz)
        for (const Vec3& b : basis) {
          SphereSpec sp;
          sp.id = id++;
          sp.radius = ur(rng);
          sp.position = origin + c * (Vec3(ix, iy, iz) + b);
          sp.velocity = vscale * Vec3(nv(rng), nv(rng), nv(rng));
          sp.spin = wscale * Vec3(nv(rng), nv(rng), nv(rng));
          out.push_back(sp);
        }
  // Remove the mean velocity (momentum weighted, density 1 so mass ~ r^3).
  Vec3 p = Vec3::Zero();
  double m = 0.0;
  for (const auto& sp : out) {
    const double mi = sphere_mass(1.0, sp.radius);
    p += mi * sp.velocity;
    m += mi;
  }
  for (auto& sp : out) sp.velocity -= p / m;
  return out;
}

inline std::vector<SphereSpec> fcc_specs(int n, double a, double rmin, double rmax, double vscale,
                                         double wscale, unsigned seed, const Vec3& origin = Vec3::Zero()) {
  return fcc_specs(Vec3i(n, n, n), a, rmin, rmax, vscale, wscale, seed, origin);
}

inline void add_specs(State& s, const std::vector<SphereSpec>& specs, const std::vector<std::size_t>& order) {
  for (std::size_t k : order) {
    const SphereSpec& sp = specs[k];
    if (s.particles.group_names.empty()) s.particles.group_index("all");
    const double m = sp.mass > 0.0 ? sp.mass : sphere_mass(1.0, sp.radius);
    const Index i = s.particles.add(sp.id, 0, sp.radius, m, sp.position);
    s.particles.velocity[i] = sp.velocity;
    s.particles.angular_velocity[i] = sp.spin;
  }
}

inline std::vector<std::size_t> identity_order(std::size_t n) {
  std::vector<std::size_t> o(n);
  for (std::size_t k = 0; k < n; ++k) o[k] = k;
  return o;
}

// Minimum image computed independently of Box::min_image (nearest-integer shift).
inline Vec3 brute_min_image(const Box& box, Vec3 d) {
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a]) d[a] -= box.edges[a] * std::nearbyint(d[a] / box.edges[a]);
  return d;
}

// All touching pairs (by id, smaller first) by an O(N^2) search.
inline std::set<std::pair<ParticleId, ParticleId>> brute_touching(const Particles& p, const Box& box) {
  std::set<std::pair<ParticleId, ParticleId>> out;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 d = brute_min_image(box, p.position[j] - p.position[i]);
      const double rs = p.radius[i] + p.radius[j];
      if (d.squaredNorm() < rs * rs) out.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return out;
}

// Touching pairs as the engine's contact walk sees them.
inline std::multiset<std::pair<ParticleId, ParticleId>> engine_touching(const Simulation& sim) {
  std::multiset<std::pair<ParticleId, ParticleId>> out;
  const Particles& p = sim.state().particles;
  sim.for_each_touching([&](const ContactView& c) {
    const ParticleId a = p.id[c.i], b = p.id[c.j];
    out.insert({std::min(a, b), std::max(a, b)});
  });
  return out;
}

// Dense periodic packing (energy test, bench/accuracy): 4 n^3 spheres, radii uniform in
// 0.35..0.5, start on an FCC lattice with nearest-neighbour distance 0.88 (solid fraction ~0.69,
// above random close packing for this polydispersity) where ~40 % of the lattice neighbours
// overlap by up to 0.12. A damped relaxation (e = 0.3 plus viscous damping, 5000 steps) turns
// that into a jammed packing with ~950 contacts for 256 spheres (mean coordination ~7.4:
// nearly every sphere touches). Damping is then switched off (e = 1, nu = 0) and random
// velocities with zero total momentum are given. kt = mu = 0 (the default) is frictionless;
// with friction the relaxation already runs with it, so the springs start loaded.
inline State jammed_packing(int n, double vscale, unsigned seed, double kt = 0.0, double mu = 0.0) {
  const double a = 0.88;
  const double L = n * a * std::sqrt(2.0);
  State s;
  s.box = periodic_box(Vec3(L, L, L));
  s.config = linear_config(1e5, kt, mu, 0.3);
  s.config.guard.max_overlap = 0.4;  // the initial lattice overlaps reach 0.35 of the smaller radius
  s.config.damping.viscous = 20.0;
  const auto specs = fcc_specs(n, a, 0.35, 0.5, 0.0, 0.0, seed);
  add_specs(s, specs, identity_order(specs.size()));
  Simulation relax(std::move(s));
  relax.run(5000);
  State out = relax.snapshot();
  out.config.contact.restitution = 1.0;
  out.config.damping.viscous = 0.0;
  out.forces_valid = false;
  std::mt19937_64 rng(seed + 1);
  std::normal_distribution<double> nv(0.0, 1.0);
  Vec3 p = Vec3::Zero();
  double m = 0.0;
  for (std::size_t i = 0; i < out.particles.size(); ++i) {
    out.particles.velocity[i] = vscale * Vec3(nv(rng), nv(rng), nv(rng));
    out.particles.angular_velocity[i] = Vec3::Zero();
    p += out.particles.mass[i] * out.particles.velocity[i];
    m += out.particles.mass[i];
  }
  for (auto& v : out.particles.velocity) v -= p / m;
  return out;
}

// A gouge scene with a known elastic answer (test_modulus_probe.cpp, test_layer_probe.cpp): a
// simple cubic lattice of equal spheres of radius r at spacing a = 2 r - delta (each contact
// pre-loaded by kn delta), `cells` x `cells` in the periodic X-Z plane and layers along Y:
// substrate_base (kinematic), substrate (face row), `gouge_layers` of gouge, driver (face row),
// driver_top (kinematic). Every sphere keeps its orientation; linear law with absolute
// stiffnesses kn, kt, friction 0.5, restitution 0.3 and a little background damping.
inline State cubic_gouge_layer(int gouge_layers, int cells, double r, double delta, double kn, double kt) {
  State s;
  s.config = linear_config(kn, kt, 0.5, 0.3);
  s.config.damping.viscous = 5.0;
  const double a = 2 * r - delta;
  const int layers = gouge_layers + 4;
  s.box.edges = Vec3(cells * a, layers * a + 2.0, cells * a);
  s.box.periodic = {true, false, true};
  Particles& p = s.particles;
  const int g_base = p.group_index(groups::kSubstrateBase), g_sub = p.group_index(groups::kSubstrate);
  const int g_gouge = p.group_index(groups::kGouge), g_drv = p.group_index(groups::kDriver);
  const int g_top = p.group_index(groups::kDriverTop);
  ParticleId id = 0;
  for (int ly = 0; ly < layers; ++ly) {
    const int g = ly == 0 ? g_base : ly == 1 ? g_sub : ly == layers - 2 ? g_drv : ly == layers - 1 ? g_top : g_gouge;
    std::uint8_t flags = kFixedOrientation;
    if (ly == 0 || ly == layers - 1) flags |= kKinematic;
    for (int ix = 0; ix < cells; ++ix)
      for (int iz = 0; iz < cells; ++iz)
        p.add(id++, g, r, sphere_mass(1.0, r), Vec3((ix + 0.5) * a, 1.0 + ly * a, (iz + 0.5) * a), flags);
  }
  return s;
}

// Scene settings that describe cubic_gouge_layer to the layer measurements: the face rows
// are found by their radius, the blocks are two rows thick.
inline GougeSceneSettings cubic_gouge_scene(double r) {
  GougeSceneSettings g;
  g.block_radius = r;
  g.block_layers = 2;
  return g;
}

}  // namespace gouge::test
