#include "analysis/stress.hpp"

namespace gouge {

Mat3 contact_moment(const Simulation& sim, const std::vector<std::uint8_t>& is_member) {
  const Particles& p = sim.state().particles;
  const PairList& pl = sim.pairs();
  Mat3 m = Mat3::Zero();
  for (Index i = 0; i < static_cast<Index>(p.size()); ++i)
    for (Index k = pl.first(i); k < pl.last(i); ++k) {
      if (!pl.touching[k]) continue;
      const Index j = pl.partner[k];
      if (!is_member[i] && !is_member[j]) continue;
      const Vec3 d = sim.state().box.min_image(p.position[j] - p.position[i]);
      const double dist = d.norm();
      const Vec3 n = d / dist;
      const double overlap = p.radius[i] + p.radius[j] - dist;
      const Vec3& f = pl.force_on_i[k];
      // Contact point in the middle of the overlap, as in the force law.
      if (is_member[i]) m += ((p.radius[i] - 0.5 * overlap) * n) * f.transpose();
      if (is_member[j]) m += ((p.radius[j] - 0.5 * overlap) * n) * f.transpose();  // (-a_j n)(-f)
    }
  return m;
}

}  // namespace gouge
