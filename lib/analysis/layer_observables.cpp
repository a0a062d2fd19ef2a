#include "analysis/layer_observables.hpp"

#include <algorithm>
#include <cmath>

#include <limits>

#include "analysis/gouge_contacts.hpp"
#include "config/units.hpp"

namespace gouge {

void LayerLoadSettings::register_keys(ConfigSchema& s) {
  s.add("layer.load_lost_fraction", &lost_fraction,
        "a series sample whose normal stress is below this fraction of servo.normal_stress (or not positive) has "
        "lost its load: flagged (load_lost), mu undefined (NaN), no slip events built from it",
        Range::unit(), false);
  s.add("layer.quasi_static_inertia", &quasi_static_inertia,
        "warn when the inertia number exceeds this (quasi-static below about 1e-3, GDR MiDi 2004)", Range::positive(),
        false);
}

const std::vector<LayerSample::Column>& LayerSample::columns() {
  using namespace units::symbol;
  static const std::vector<Column> list = {
      {{"displacement", kLength, "travel of the driven row in X since the drive began"},
       [](const LayerSample& s) { return s.displacement; }},
      {{"shear_stress", kStress, "tau: X force of the block interior on the driven row / area"},
       [](const LayerSample& s) { return s.shear_stress; }},
      {{"normal_stress", kStress, "sigma_n: Y force of the block interior on the driven row / area"},
       [](const LayerSample& s) { return s.normal_stress; }},
      {{"mu", "", "tau / sigma_n; NaN where load_lost"}, [](const LayerSample& s) { return s.mu; }},
      {{"thickness", kLength, "distance between the faces of the two blocks"},
       [](const LayerSample& s) { return s.thickness; }},
      {{"packing_fraction", "", "gouge sphere volume / (area x thickness)"},
       [](const LayerSample& s) { return s.packing_fraction; }},
      {{"core_packing_fraction", "", "solid fraction of the gouge one largest diameter away from both faces"},
       [](const LayerSample& s) { return s.core_packing_fraction; }},
      {{"gouge_kinetic_energy", kEnergy, "sum of m v^2 / 2 over the gouge spheres (translation)"},
       [](const LayerSample& s) { return s.gouge_ke; }},
      {{"coordination_number", "", "contact ends per gouge sphere"}, [](const LayerSample& s) { return s.coordination; }},
      {{"inertia_number", "", "I = (V / h) d sqrt(rho_s / sigma_n) (GDR MiDi 2004); NaN where load_lost"},
       [](const LayerSample& s) { return s.inertia_number; }},
      {{"total_energy", kEnergy, "kinetic plus elastic (contacts, bonds) energy of all moving spheres"},
       [](const LayerSample& s) { return s.total_energy; }},
      {{"load_lost", "", "1 where sigma_n is below layer.load_lost_fraction of the servo target (or <= 0), else 0"},
       [](const LayerSample& s) { return s.load_lost ? 1.0 : 0.0; }},
  };
  return list;
}

std::vector<SeriesColumn> LayerSample::declared_columns() {
  std::vector<SeriesColumn> out;
  for (const auto& c : columns()) out.push_back(c.declared);
  return out;
}

std::vector<double> LayerSample::values() const {
  std::vector<double> out;
  for (const auto& c : columns()) out.push_back(c.value(*this));
  return out;
}

LayerProbe::LayerProbe(const State& s, const GougeSceneSettings& scene, const LayerLoadSettings& load)
    : scene_(scene), load_(load), gouge_(group_rows(s.particles, groups::kGouge)) {}

GougeTotals LayerProbe::totals(const State& s) const {
  const Particles& p = s.particles;
  const std::vector<Index>& rows = gouge_.rows(p);
  GougeTotals t;
  for (Index i : rows) {
    const double r = p.radius[i];
    t.volume += 4.0 / 3.0 * M_PI * r * r * r;
    t.mass += p.mass[i];
    t.mean_diameter += 2.0 * r;
  }
  t.mean_diameter /= rows.size();
  return t;
}

double LayerProbe::coordination(const Simulation& sim) const {
  // By group, at the current rows (the engine may have re-sorted them since the last sample).
  const std::vector<std::uint8_t> is_gouge = group_mask(sim.state().particles, {groups::kGouge});
  long ends = 0;
  for (const ContactSample& c : gouge_contacts(sim, is_gouge, ContactDetail::topology))
    ends += is_gouge[c.i] + is_gouge[c.j];
  return static_cast<double>(ends) / gouge_.size();
}

double LayerProbe::core_packing_fraction(const State& s, const LayerGeometry& g) const {
  const double margin = 2.0 * scene_.radius_max;
  const double lo = g.substrate_face_y + scene_.block_radius + margin;
  const double hi = g.driver_face_y - scene_.block_radius - margin;
  if (hi <= lo) return 0.0;
  double solid = 0.0;
  for (Index i : gouge_.rows(s.particles)) {
    const double r = s.particles.radius[i], y = s.particles.position[i][1];
    // Volume of the sphere between the planes: integral of pi (r^2 - (z - y)^2) dz.
    const double a = std::max(lo, y - r) - y, b = std::min(hi, y + r) - y;
    if (b > a) solid += M_PI * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0);
  }
  return solid / (s.box.edges[0] * s.box.edges[2] * (hi - lo));
}

LayerSample LayerProbe::sample(const Simulation& sim, const ShearDrive& drive, double shear_velocity) const {
  const State& s = sim.state();
  LayerSample out{};
  out.displacement = drive.displacement();
  out.shear_stress = drive.shear_stress();
  out.normal_stress = drive.normal_stress();
  const double target = drive.target_normal_stress();
  out.load_lost = !(out.normal_stress > 0.0) || (target > 0.0 && out.normal_stress < load_.lost_fraction * target);
  const double undefined = std::numeric_limits<double>::quiet_NaN();
  out.mu = out.load_lost ? undefined : out.shear_stress / out.normal_stress;
  const LayerGeometry geometry = measure_layer(s, scene_);
  out.thickness = geometry.thickness;
  const double area = s.box.edges[0] * s.box.edges[2];
  const GougeTotals gouge = totals(s);
  out.packing_fraction = gouge.volume / (area * out.thickness);
  out.core_packing_fraction = core_packing_fraction(s, geometry);
  double ke = 0.0;
  for (Index i : gouge_.rows(s.particles)) ke += 0.5 * s.particles.mass[i] * s.particles.velocity[i].squaredNorm();
  out.gouge_ke = ke;
  out.coordination = coordination(sim);
  // Inertia number I = (V / h) d sqrt(rho_s / sigma_n) (GDR MiDi, Eur. Phys. J. E 14 (2004) 341);
  // undefined without a load.
  out.inertia_number = out.load_lost ? undefined
                                     : shear_velocity / out.thickness * gouge.mean_diameter *
                                           std::sqrt(gouge.particle_density() / out.normal_stress);
  // Kinetic plus elastic (contacts, bonds) energy of all moving particles: it can only grow by
  // the work of the drive, so a numerical instability shows up here first.
  out.total_energy = sim.energy().total();
  return out;
}

}  // namespace gouge

namespace gouge {

OverlapStats overlap_stats(const Simulation& sim) {
  const Particles& p = sim.state().particles;
  OverlapStats out;
  for (const ContactSample& c :
       gouge_contacts(sim, std::vector<std::uint8_t>(p.size(), 1), ContactDetail::topology)) {
    const double frac = c.overlap / std::min(p.radius[c.i], p.radius[c.j]);
    ++out.contacts;
    out.mean_fraction += frac;
    out.max_fraction = std::max(out.max_fraction, frac);
  }
  if (out.contacts) out.mean_fraction /= out.contacts;
  return out;
}

}  // namespace gouge
