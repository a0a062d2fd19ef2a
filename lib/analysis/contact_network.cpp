#include "analysis/contact_network.hpp"

#include <sstream>

#include "core/error.hpp"

namespace gouge {

std::size_t ContactNetwork::strong_count() const {
  std::size_t n = 0;
  for (std::size_t k = 0; k < contacts.size(); ++k) n += strong(k);
  return n;
}

double ContactNetwork::strong_fraction() const {
  return contacts.empty() ? 0.0 : static_cast<double>(strong_count()) / contacts.size();
}

std::vector<std::string> split_groups(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');)
    if (!name.empty()) out.push_back(name);
  return out;
}

ContactNetwork contact_network(const Simulation& sim, const std::vector<std::string>& groups) {
  const State& s = sim.state();
  const Particles& p = s.particles;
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

  ContactNetwork net;
  net.groups = groups;
  net.step = s.step;
  net.time = s.time;
  double sum = 0.0;
  for (const PairForce& f : sim.touching_pair_forces()) {
    if (!member[f.i] && !member[f.j]) continue;
    net.contacts.push_back({f.i, f.j, p.id[f.i], p.id[f.j], f.normal_force, f.tangential_force.norm(),
                            p.position[f.i], f.branch, f.contact_point});
    sum += f.normal_force;
  }
  if (!net.contacts.empty()) net.mean_fn = sum / net.contacts.size();
  return net;
}

ContactNetwork contact_network(const State& state, const std::vector<std::string>& groups) {
  State copy = state;
  // The engine sorts a step-0 state into cell order; rows must stay those of the input.
  copy.config.neighbor.sort = false;
  const Simulation sim(std::move(copy));
  return contact_network(sim, groups);
}

}  // namespace gouge
