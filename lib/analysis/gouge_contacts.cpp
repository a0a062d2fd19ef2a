#include "analysis/gouge_contacts.hpp"

#include "core/error.hpp"

namespace gouge {

std::vector<std::uint8_t> group_mask(const Particles& p, const std::vector<std::string>& groups) {
  std::vector<std::uint8_t> member(p.size(), groups.empty() ? 1 : 0);
  for (const auto& name : groups) {
    const int g = p.find_group(name);
    if (g < 0) {
      std::string known;
      for (const auto& n : p.group_names) known += (known.empty() ? "" : ", ") + n;
      throw Error("no group '" + name + "' (the state has: " + known + ")");
    }
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p.group[k] == g) member[k] = 1;
  }
  return member;
}

std::vector<ContactSample> gouge_contacts(const Simulation& sim, const std::vector<std::uint8_t>& member,
                                          ContactDetail detail) {
  const State& s = sim.state();
  const Particles& p = s.particles;
  const PairList& pl = sim.pairs();
  if (member.size() != p.size()) throw Error("gouge_contacts: membership mask does not match the particles");
  std::vector<ContactSample> out;
  // The geometric test rather than the pair list's touching flags: the flags are those of the
  // last force pass, which a state that was read with stored forces never ran; the test is
  // the one the force pass (and touching_pair_forces) applies, so both details agree.
  for (Index i = 0; i < static_cast<Index>(p.size()); ++i)
    for (Index k = pl.first(i); k < pl.last(i); ++k) {
      const Index j = pl.partner[k];
      if (!member[i] && !member[j]) continue;
      const Vec3 d = s.box.min_image(p.position[j] - p.position[i]);
      const double rs = p.radius[i] + p.radius[j];
      if (d.squaredNorm() >= rs * rs) continue;
      ContactSample c;
      c.i = i;
      c.j = j;
      c.branch = d;
      c.overlap = rs - d.norm();
      c.sliding = pl.history[k].sliding != 0;
      out.push_back(c);
    }
  if (detail == ContactDetail::topology) return out;

  // touching_pair_forces() walks the same list in the same order with the same test, so its
  // entries for the selected pairs line up with `out` one to one.
  std::size_t n = 0;
  for (const PairForce& f : sim.touching_pair_forces()) {
    if (!member[f.i] && !member[f.j]) continue;
    if (n >= out.size() || out[n].i != f.i || out[n].j != f.j)
      throw Error("gouge_contacts: the engine's contact forces do not match its pair list");
    ContactSample& c = out[n++];
    c.contact_point = f.contact_point;
    c.fn = f.normal_force;
    c.ft = f.tangential_force;
  }
  if (n != out.size()) throw Error("gouge_contacts: the engine's contact forces do not match its pair list");
  return out;
}

}  // namespace gouge
