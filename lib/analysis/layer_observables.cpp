#include "analysis/layer_observables.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/gouge_contacts.hpp"

namespace gouge {

LayerProbe::LayerProbe(const State& s, const GougeSceneSettings& scene)
    : scene_(scene), gouge_(group_members(s.particles, groups::kGouge)) {
  const Particles& p = s.particles;
  is_gouge_.assign(p.size(), 0);
  for (Index i : gouge_) {
    is_gouge_[i] = 1;
    const double r = p.radius[i];
    gouge_volume_ += 4.0 / 3.0 * M_PI * r * r * r;
    gouge_mass_ += p.mass[i];
    mean_diameter_ += 2.0 * r;
  }
  mean_diameter_ /= gouge_.size();
  particle_density_ = gouge_mass_ / gouge_volume_;
}

double LayerProbe::coordination(const Simulation& sim) const {
  long ends = 0;
  for (const ContactSample& c : gouge_contacts(sim, is_gouge_, ContactDetail::topology))
    ends += is_gouge_[c.i] + is_gouge_[c.j];
  return static_cast<double>(ends) / gouge_.size();
}

double LayerProbe::core_packing_fraction(const State& s, const LayerGeometry& g) const {
  const double margin = 2.0 * scene_.radius_max;
  const double lo = g.substrate_face_y + scene_.block_radius + margin;
  const double hi = g.driver_face_y - scene_.block_radius - margin;
  if (hi <= lo) return 0.0;
  double solid = 0.0;
  for (Index i : gouge_) {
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
  out.mu = out.normal_stress != 0.0 ? out.shear_stress / out.normal_stress : 0.0;
  const LayerGeometry geometry = measure_layer(s, scene_);
  out.thickness = geometry.thickness;
  const double area = s.box.edges[0] * s.box.edges[2];
  out.packing_fraction = gouge_volume_ / (area * out.thickness);
  out.core_packing_fraction = core_packing_fraction(s, geometry);
  double ke = 0.0;
  for (Index i : gouge_) ke += 0.5 * s.particles.mass[i] * s.particles.velocity[i].squaredNorm();
  out.gouge_ke = ke;
  out.coordination = coordination(sim);
  // Inertia number I = (V / h) d sqrt(rho_s / sigma_n) (GDR MiDi, Eur. Phys. J. E 14 (2004) 341).
  const double sigma = std::abs(out.normal_stress) > 0 ? std::abs(out.normal_stress) : 1.0;
  out.inertia_number = shear_velocity / out.thickness * mean_diameter_ * std::sqrt(particle_density_ / sigma);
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
