// analyze-contacts: per-frame contact statistics of the gouge (lib/analysis/contact_statistics.hpp)
// and the contact network (force chains) of a checkpoint for ParaView.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include "analysis/contact_network.hpp"
#include "analysis/contact_statistics.hpp"
#include "cli/frontend.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "io/checkpoint.hpp"
#include "io/network_file.hpp"
#include "io/xdmf.hpp"
#include "io/temporary_file.hpp"
#include "cli/signals.hpp"

using namespace gouge;

namespace {

struct Frame {
  std::string path;
  std::int64_t step;
  double time;
  ContactStatistics stats;
};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// One column of the table, declared once for the CSV and the HDF5 file.
struct Column {
  const char* name;
  const char* unit;
  double (*get)(const Frame&);
};
const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"step", "1", [](const Frame& f) { return static_cast<double>(f.step); }},
      {"time", units::kTimeName, [](const Frame& f) { return f.time; }},
      {"particles", "1", [](const Frame& f) { return static_cast<double>(f.stats.particles); }},
      {"contacts", "1", [](const Frame& f) { return static_cast<double>(f.stats.contacts); }},
      {"coordination", "1", [](const Frame& f) { return f.stats.coordination; }},
      {"coordination_no_rattlers", "1", [](const Frame& f) { return f.stats.coordination_no_rattlers; }},
      {"rattlers", "1", [](const Frame& f) { return static_cast<double>(f.stats.rattlers); }},
      {"weak", "1", [](const Frame& f) { return static_cast<double>(f.stats.weak); }},
      {"strong", "1", [](const Frame& f) { return static_cast<double>(f.stats.strong); }},
      {"mean_fn", units::kForceName, [](const Frame& f) { return f.stats.mean_fn; }},
      {"sliding_fraction", "1", [](const Frame& f) { return f.stats.sliding_fraction; }},
      {"tail_rate", "1", [](const Frame& f) { return f.stats.tail_rate; }},
      {"tail_contacts", "1", [](const Frame& f) { return static_cast<double>(f.stats.tail_contacts); }},
      {"histogram_overflow", "1", [](const Frame& f) { return static_cast<double>(f.stats.histogram_overflow); }},
  };
  return c;
}

std::string bin_name(double lo, double hi) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "p_%.3g_%.3g", lo, hi);
  return buf;
}

std::string csv_text(const std::vector<Frame>& frames, const ContactStatisticsSettings& cs, const std::string& groups,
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
  for (const Frame& f : frames) {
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

std::string h5_table(const std::string& path, const std::vector<Frame>& frames, const ContactStatisticsSettings& cs,
                     const std::string& groups, const Provenance& prov) {
  const hsize_t n = frames.size(), bins = cs.histogram_bins;
  const std::string g = "/contact_statistics";
  return h5_image(path, [&](const h5::File& f) {
    write_h5md_header(f, prov);
    for (const Column& c : columns()) {
      std::vector<double> v;
      for (const Frame& fr : frames) v.push_back(c.get(fr));
      h5::write(f, g + "/" + c.name, v, {{n}});
      h5::set_attr(f, g + "/" + c.name, "unit", std::string(c.unit));
    }
    std::vector<double> hist, edges;
    for (const Frame& fr : frames) hist.insert(hist.end(), fr.stats.histogram.begin(), fr.stats.histogram.end());
    for (hsize_t b = 0; b <= bins; ++b) edges.push_back(b * cs.histogram_max / bins);
    h5::write(f, g + "/fn_histogram", hist, {{n, bins}});
    h5::set_attr(f, g + "/fn_histogram", "unit", std::string("1"));
    h5::write(f, g + "/fn_bin_edges", edges, {{bins + 1}});
    h5::set_attr(f, g + "/fn_bin_edges", "unit", std::string("1 (fn / mean fn)"));
    std::vector<std::string> files;
    for (const Frame& fr : frames) files.push_back(fr.path);
    h5::set_attr(f, g, "files", files);
    h5::set_attr(f, g, "groups", groups);
    h5::set_attr(f, g, "rattler_below", std::int64_t{cs.rattler_below});
    h5::set_attr(f, g, "tail_from", cs.tail_from);
    prov.write(f);
  });
}

}  // namespace

int main(int argc, char** argv) {
  Frontend fe("analyze-contacts",
              "Reads checkpoints (--in FRAME.h5 ..., one or more) and computes, per frame, statistics of the\n"
              "contacts of the spheres in --groups (default: the gouge). A contact is a pair of spheres that\n"
              "overlap at the frame's positions with at least one in the groups (a gouge-block contact\n"
              "counts with its gouge end); forces come from the contact law stored in the file.\n"
              "Per frame: step, time; coordination number (gouge ends / gouge spheres) with and without\n"
              "rattlers (a rattler is a gouge sphere with fewer than 2 contacts; removed repeatedly, since\n"
              "removing one can leave a neighbour with fewer than 2; block spheres never are); contacts;\n"
              "weak (fn < mean fn) and strong (fn >= mean fn) contacts; mean normal force; fraction of\n"
              "sliding contacts; the histogram of fn / mean fn (probability density per bin) and the rate\n"
              "beta of its exponential tail P(f) ~ exp(-beta f) above stats.tail_from. --out TABLE.csv\n"
              "(a row per frame, units and provenance in a '#' header) or TABLE.h5 (a dataset per column);\n"
              "without --out, one line per frame on stdout.\n"
              "With one frame, --network OUT.h5 writes its contact network (segment ends, fn, ft, strong\n"
              "flag, branch vectors, contact points; docs/checkpoint-format.md) and OUT.xdmf, which\n"
              "ParaView opens as lines. Inputs are never changed.");
  SimConfig config;
  ContactStatisticsSettings cs;
  std::vector<std::string> inputs;
  std::string network, out, groups = "gouge";
  long bins = cs.histogram_bins;
  auto& s = fe.schema();
  config.register_keys(s);
  s.add_inputs("in", &inputs, "input checkpoints (HDF5), one or more: --in A.h5 B.h5 ...", xdmf_sidecar_of);
  s.add_output("out", &out, "statistics table per frame: .csv or .h5");
  s.add_output("network", &network, "contact network output of a single frame (HDF5, with an .xdmf sidecar)",
               xdmf_sidecar_of);
  s.add("groups", &groups, "comma-separated groups; a contact is listed if either sphere is in one (empty: all)", {},
        false);
  s.add("stats.histogram_bins", &bins, "bins of the fn / mean fn histogram", Range{1, 1000}, false);
  s.add("stats.histogram_max", &cs.histogram_max, "upper end of the histogram (in fn / mean fn)", Range::positive(),
        false);
  s.add("stats.tail_from", &cs.tail_from, "fn / mean fn from which the exponential tail is fitted",
        Range::non_negative(), false);
  return fe.main(argc, argv, [&](Invocation& inv) {
    if (inputs.empty()) throw UsageError("--in is required");
    if (!network.empty() && inputs.size() > 1) throw UsageError("--network takes a single --in frame");
    if (!out.empty() && !ends_with(out, ".csv") && !ends_with(out, ".h5"))
      throw UsageError("--out " + out + ": the table is written as .csv or .h5");
    cs.histogram_bins = static_cast<int>(bins);
    Provenance prov = inv.provenance();
    std::vector<Frame> frames;
    std::optional<ContactNetwork> net;  // written with the table, at the end: together or not at all
    for (const std::string& path : inputs) {
      if (stop_requested()) throw Interrupted(stop_signal());
      LoadedCheckpoint loaded = read_checkpoint(path);
      inv.apply_base_known(loaded.parameters, path);  // scene, drive, servo and slip keys do not concern it
      if (inv.stop_after_print_config()) return;
      loaded.state.config = config;
      try {
        const Simulation sim = simulation_in_file_order(std::move(loaded.state));
        const std::vector<std::uint8_t> member = group_mask(sim.state().particles, split_groups(groups));
        const std::vector<ContactSample> contacts = gouge_contacts(sim, member, ContactDetail::forces);
        frames.push_back({path, sim.state().step, sim.state().time, contact_statistics(contacts, member, cs)});
        const ContactStatistics& st = frames.back().stats;
        if (out.empty() || !inv.quiet())
          std::printf("%s: t = %g, contacts %ld, CN %.4f (%.4f without %ld rattlers), weak %ld, strong %ld, mean fn "
                      "%.6g, sliding %.4f\n",
                      path.c_str(), sim.state().time, st.contacts, st.coordination, st.coordination_no_rattlers,
                      st.rattlers, st.weak, st.strong, st.mean_fn, st.sliding_fraction);
        if (!network.empty()) net = contact_network(sim, split_groups(groups), contacts);
      } catch (const UsageError&) {
        throw;
      } catch (const Error& e) {
        throw Error(path + ": " + e.what());  // the state in the file is at fault: name it
      }
      prov.add_parent(path);
    }
    if (stop_requested()) throw Interrupted(stop_signal());
    // Written outside the frames' try: a full disk is not the input's fault.
    PendingOutputs written;
    if (net) add_contact_network(written, network, *net, prov);
    if (!out.empty())
      written.add(out, ends_with(out, ".csv") ? csv_text(frames, cs, groups, prov) : h5_table(out, frames, cs, groups, prov));
    written.publish();
    if (net && !inv.quiet()) std::printf("wrote %s and %s\n", network.c_str(), xdmf_path_for(network).c_str());
    if (!out.empty() && !inv.quiet()) std::printf("wrote %s (%zu frames)\n", out.c_str(), frames.size());
  });
}
