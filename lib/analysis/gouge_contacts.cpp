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
  if (member.size() != sim.state().particles.size())
    throw Error("gouge_contacts: membership mask does not match the particles");
  std::vector<ContactSample> out;
  const auto sample = [&](const ContactView& v) {
    ContactSample c;
    c.i = v.i;
    c.j = v.j;
    c.branch = v.branch;
    c.overlap = v.overlap;
    c.sliding = v.history.sliding != 0;
    return c;
  };
  // The engine's walk tests the geometry (|d| < r_i + r_j), not the touching flags of the
  // last force pass, which a state read with stored forces never ran.
  if (detail == ContactDetail::topology) {
    sim.for_each_touching([&](const ContactView& v) {
      if (member[v.i] || member[v.j]) out.push_back(sample(v));
    });
    return out;
  }
  sim.for_each_touching_load([&](const ContactView& v, const ContactLoad& load) {
    if (!member[v.i] && !member[v.j]) return;
    ContactSample c = sample(v);
    c.contact_point = load.contact_point;
    c.fn = load.normal_force;
    c.ft = load.tangential_force;
    out.push_back(c);
  });
  return out;
}

}  // namespace gouge
