// analyze-contacts: per-frame contact statistics of the gouge (lib/analysis/contact_statistics.hpp)
// and the contact network (force chains) of a checkpoint for ParaView.
#include <cstdio>
#include <optional>

#include "analysis/contact_network.hpp"
#include "analysis/contact_statistics.hpp"
#include "cli/frontend.hpp"
#include "cli/signals.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/contact_table.hpp"
#include "io/network_file.hpp"
#include "io/table.hpp"
#include "io/temporary_file.hpp"
#include "io/xdmf.hpp"

using namespace gouge;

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
    if (!out.empty()) check_table_path(out, "--out");
    cs.histogram_bins = static_cast<int>(bins);
    Provenance prov = inv.provenance();
    std::vector<ContactFrame> frames;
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
      written.add(out, contact_table_bytes(out, frames, cs, groups, prov));
    written.publish();
    if (net && !inv.quiet()) std::printf("wrote %s and %s\n", network.c_str(), xdmf_path_for(network).c_str());
    if (!out.empty() && !inv.quiet()) std::printf("wrote %s (%zu frames)\n", out.c_str(), frames.size());
  });
}
