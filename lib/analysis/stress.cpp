#include "analysis/stress.hpp"

#include "analysis/gouge_contacts.hpp"

namespace gouge {

Mat3 contact_moment(const Simulation& sim, const std::vector<std::uint8_t>& is_member) {
  const Particles& p = sim.state().particles;
  Mat3 m = Mat3::Zero();
  for (const ContactSample& c : gouge_contacts(sim, is_member, ContactDetail::forces)) {
    const Vec3 n = c.branch.normalized();
    const Vec3 f = c.force_on_i();
    // Contact point in the middle of the overlap, as in the force law.
    if (is_member[c.i]) m += ((p.radius[c.i] - 0.5 * c.overlap) * n) * f.transpose();
    if (is_member[c.j]) m += ((p.radius[c.j] - 0.5 * c.overlap) * n) * f.transpose();  // (-a_j n)(-f)
  }
  return m;
}

}  // namespace gouge
