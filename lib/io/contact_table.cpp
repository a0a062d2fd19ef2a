#include "io/contact_table.hpp"

#include <cstdio>
#include <sstream>

#include "core/units.hpp"
#include "io/checkpoint.hpp"

namespace gouge {

namespace {

// One column of the table, declared once for the CSV and the HDF5 file.
struct Column {
  const char* name;
  const char* unit;
  double (*get)(const ContactFrame&);
};
const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"step", "1", [](const ContactFrame& f) { return static_cast<double>(f.step); }},
      {"time", units::kTimeName, [](const ContactFrame& f) { return f.time; }},
      {"particles", "1", [](const ContactFrame& f) { return static_cast<double>(f.stats.particles); }},
      {"contacts", "1", [](const ContactFrame& f) { return static_cast<double>(f.stats.contacts); }},
      {"coordination", "1", [](const ContactFrame& f) { return f.stats.coordination; }},
      {"coordination_no_rattlers", "1", [](const ContactFrame& f) { return f.stats.coordination_no_rattlers; }},
      {"rattlers", "1", [](const ContactFrame& f) { return static_cast<double>(f.stats.rattlers); }},
      {"weak", "1", [](const ContactFrame& f) { return static_cast<double>(f.stats.weak); }},
      {"strong", "1", [](const ContactFrame& f) { return static_cast<double>(f.stats.strong); }},
      {"mean_fn", units::kForceName, [](const ContactFrame& f) { return f.stats.mean_fn; }},
      {"sliding_fraction", "1", [](const ContactFrame& f) { return f.stats.sliding_fraction; }},
      {"tail_rate", "1", [](const ContactFrame& f) { return f.stats.tail_rate; }},
      {"tail_contacts", "1", [](const ContactFrame& f) { return static_cast<double>(f.stats.tail_contacts); }},
      {"histogram_overflow", "1", [](const ContactFrame& f) { return static_cast<double>(f.stats.histogram_overflow); }},
  };
  return c;
}

std::string bin_name(double lo, double hi) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "p_%.3g_%.3g", lo, hi);
  return buf;
}

std::string csv_text(const std::vector<ContactFrame>& frames, const ContactStatisticsSettings& cs, const std::string& groups,
                     const Provenance& prov) {
  std::ostringstream out;
  out << "# analyze-contacts: contact statistics per frame of the spheres in groups '" << groups << "'\n";
  out << "# a contact: two spheres overlapping at the frame's positions, at least one in the groups;\n";
  out << "# coordination = selected ends / selected spheres; rattlers: selected spheres with fewer than "
      << cs.rattler_below << " contacts, removed repeatedly;\n";
  out << "# weak: fn < mean fn, strong: fn >= mean fn; p_a_b: probability density of fn / mean fn in [a, b);\n";
  out << "# tail_rate: beta of P(f) ~ exp(-beta f) for f = fn / mean fn >= " << cs.tail_from
      << " (maximum likelihood, 0 with fewer than 10 contacts there)\n";
  out << "# units: file [path];";
  for (const Column& c : columns()) out << " " << c.name << " [" << c.unit << "];";
  out << " p_* [1]; " << units::kSystemName << "\n";
  std::istringstream text(prov.text());
  for (std::string line; std::getline(text, line);) out << "# " << line << "\n";
  out << "file";
  for (const Column& c : columns()) out << "," << c.name;
  const double w = cs.histogram_max / cs.histogram_bins;
  for (int b = 0; b < cs.histogram_bins; ++b) out << "," << bin_name(b * w, (b + 1) * w);
  out << "\n";
  char buf[40];
  for (const ContactFrame& f : frames) {
    out << f.path;
    for (const Column& c : columns()) {
      std::snprintf(buf, sizeof buf, "%.10g", c.get(f));
      out << "," << buf;
    }
    for (double h : f.stats.histogram) {
      std::snprintf(buf, sizeof buf, "%.6g", h);
      out << "," << buf;
    }
    out << "\n";
  }
  return out.str();
}

std::string h5_table(const std::string& path, const std::vector<ContactFrame>& frames, const ContactStatisticsSettings& cs,
                     const std::string& groups, const Provenance& prov) {
  const hsize_t n = frames.size(), bins = cs.histogram_bins;
  const std::string g = "/contact_statistics";
  return h5_image(path, [&](const h5::File& f) {
    write_h5md_header(f, prov);
    for (const Column& c : columns()) {
      std::vector<double> v;
      for (const ContactFrame& fr : frames) v.push_back(c.get(fr));
      h5::write(f, g + "/" + c.name, v, {{n}});
      h5::set_attr(f, g + "/" + c.name, "unit", std::string(c.unit));
    }
    std::vector<double> hist, edges;
    for (const ContactFrame& fr : frames) hist.insert(hist.end(), fr.stats.histogram.begin(), fr.stats.histogram.end());
    for (hsize_t b = 0; b <= bins; ++b) edges.push_back(b * cs.histogram_max / bins);
    h5::write(f, g + "/fn_histogram", hist, {{n, bins}});
    h5::set_attr(f, g + "/fn_histogram", "unit", std::string("1"));
    h5::write(f, g + "/fn_bin_edges", edges, {{bins + 1}});
    h5::set_attr(f, g + "/fn_bin_edges", "unit", std::string("1 (fn / mean fn)"));
    std::vector<std::string> files;
    for (const ContactFrame& fr : frames) files.push_back(fr.path);
    h5::set_attr(f, g, "files", files);
    h5::set_attr(f, g, "groups", groups);
    h5::set_attr(f, g, "rattler_below", std::int64_t{cs.rattler_below});
    h5::set_attr(f, g, "tail_from", cs.tail_from);
    prov.write(f);
  });
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::string contact_table_bytes(const std::string& path, const std::vector<ContactFrame>& frames,
                                const ContactStatisticsSettings& cs, const std::string& groups,
                                const Provenance& provenance) {
  return ends_with(path, ".csv") ? csv_text(frames, cs, groups, provenance)
                                 : h5_table(path, frames, cs, groups, provenance);
}

}  // namespace gouge
