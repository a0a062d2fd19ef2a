#include "io/network_file.hpp"

#include "config/units.hpp"
#include "io/checkpoint.hpp"
#include "io/temporary_file.hpp"
#include "io/xdmf.hpp"

namespace gouge {

void write_contact_network(const std::string& path, const ContactNetwork& net, const Provenance& provenance) {
  PendingOutputs out;  // the network and its sidecar appear together
  add_contact_network(out, path, net, provenance);
  out.publish();
}

void add_contact_network(PendingOutputs& out, const std::string& path, const ContactNetwork& net,
                         const Provenance& provenance) {
  const hsize_t c = net.contacts.size();
  std::vector<double> points(6 * c), branch(3 * c), contact_point(3 * c), fn(c), ft(c);
  std::vector<std::int64_t> segments(2 * c), rows(2 * c), ids(2 * c);
  std::vector<std::int8_t> strong(c);
  for (std::size_t k = 0; k < c; ++k) {
    const NetworkContact& e = net.contacts[k];
    // Each segment has its own two points, the second at x_i + branch: a contact across a
    // periodic boundary pokes out of the box instead of spanning it.
    const Vec3 end = e.x_i + e.branch;
    for (int a = 0; a < 3; ++a) {
      points[6 * k + a] = e.x_i[a];
      points[6 * k + 3 + a] = end[a];
      branch[3 * k + a] = e.branch[a];
      contact_point[3 * k + a] = e.contact_point[a];
    }
    segments[2 * k] = static_cast<std::int64_t>(2 * k);
    segments[2 * k + 1] = static_cast<std::int64_t>(2 * k + 1);
    rows[2 * k] = e.i;
    rows[2 * k + 1] = e.j;
    ids[2 * k] = e.id_i;
    ids[2 * k + 1] = e.id_j;
    fn[k] = e.fn;
    ft[k] = e.ft;
    strong[k] = net.strong(k) ? 1 : 0;
  }
  std::string groups;
  for (const auto& g : net.groups) groups += (groups.empty() ? "" : ",") + g;

  const std::string g = "/contact_network";
  out.add(path, h5_image(path, [&](const h5::File& f) {
    write_h5md_header(f, provenance);

    h5::write(f, g + "/points", points, {{2 * c, 3}});
    h5::write(f, g + "/segments", segments, {{c, 2}});
    h5::write(f, g + "/particle_index", rows, {{c, 2}});
    h5::write(f, g + "/ids", ids, {{c, 2}});
    h5::write(f, g + "/fn", fn, {{c}});
    h5::write(f, g + "/ft", ft, {{c}});
    h5::write(f, g + "/strong", strong, {{c}});
    h5::write(f, g + "/branch", branch, {{c, 3}});
    h5::write(f, g + "/contact_point", contact_point, {{c, 3}});
    using namespace units::symbol;
    const std::pair<const char*, const char*> dataset_units[] = {
        {"/points", kLength}, {"/fn", kForce}, {"/ft", kForce}, {"/branch", kLength}, {"/contact_point", kLength}};
    for (const auto& [name, unit] : dataset_units) h5::set_unit(f, g + name, unit);
    h5::set_attr(f, g, "step", std::int64_t{net.step});
    h5::set_attr(f, g, "time", net.time);
    h5::set_attr(f, g, "groups", groups);
    h5::set_attr(f, g, "mean_fn", net.mean_fn);
    h5::set_attr(f, g, "strong_fraction", net.strong_fraction());
    provenance.write(f);
  }));
  out.add(xdmf_path_for(path), network_xdmf_text(path, c, net.time));
}

}  // namespace gouge
