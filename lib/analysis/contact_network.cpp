#include "analysis/contact_network.hpp"

#include <sstream>

#include "analysis/gouge_contacts.hpp"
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
  return contact_network(sim, groups, gouge_contacts(sim, group_mask(sim.state().particles, groups), ContactDetail::forces));
}

ContactNetwork contact_network(const Simulation& sim, const std::vector<std::string>& groups,
                               const std::vector<ContactSample>& contacts) {
  const State& s = sim.state();
  const Particles& p = s.particles;
  ContactNetwork net;
  net.groups = groups;
  net.step = s.step;
  net.time = s.time;
  double sum = 0.0;
  for (const ContactSample& c : contacts) {
    net.contacts.push_back({c.i, c.j, p.id[c.i], p.id[c.j], c.fn, c.ft.norm(), p.position[c.i], c.branch,
                            c.contact_point});
    sum += c.fn;
  }
  if (!net.contacts.empty()) net.mean_fn = sum / net.contacts.size();
  return net;
}

Simulation simulation_in_file_order(State state) {
  // The engine sorts a step-0 state into cell order; rows must stay those of the input.
  state.config.neighbor.sort = false;
  return Simulation(std::move(state));
}

ContactNetwork contact_network(const State& state, const std::vector<std::string>& groups) {
  return contact_network(simulation_in_file_order(state), groups);
}

}  // namespace gouge
