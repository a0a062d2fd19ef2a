// probe-modulus: elastic moduli of the gouge layer in a checkpoint (lib/protocol/modulus_probe.hpp).
#include <cstdio>

#include "cli/frontend.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/table.hpp"
#include "protocol/modulus_probe.hpp"
#include "scene/gouge_scene.hpp"

using namespace gouge;

int main(int argc, char** argv) {
  Frontend fe("probe-modulus",
              "Reads a gouge checkpoint (--in; never changed) and measures the elastic moduli of its layer by\n"
              "the paper's protocol: stop shearing (drive velocity 0, servo off, the driver's top row held),\n"
              "relax probe.relax_steps steps and report the relative change of the mean normal and friction\n"
              "contact forces of the gouge; then, each from the relaxed state: a uniaxial compressive step\n"
              "(bulk modulus K = dp / e_v, P-wave modulus, layer density rho, sound speed sqrt(K / rho)); a\n"
              "load-unload shear cycle of the top row in X to strain probe.shear_amplitude\n"
              "(top-row displacement / gouge thickness), G = slope of the gouge's shear stress (contact\n"
              "virial) against the shear strain at the block faces on the initial unloading part; the same\n"
              "at probe.check_amplitude (linearity check); and a no-strain control (drift).\n"
              "Prints one summary line. --out RESULT.h5: every quantity as a root attribute in model units\n"
              "(bulk_modulus, shear_modulus, density, sound_speed, ...; units in /units), the curves under\n"
              "/probe (docs/checkpoint-format.md). --csv FILE: the quantities with units and provenance.\n"
              "Exit 1 with one line when the result is unphysical (a modulus not positive, the layer not\n"
              "relaxed or not linear beyond probe.relax_limit / probe.linearity_limit); above the\n"
              "tolerances it warns on stderr and in the outputs.");
  SimConfig config;
  GougeSceneSettings scene;
  ModulusProbeSettings probe;
  std::string in, out, csv;
  auto& s = fe.schema();
  config.register_keys(s);
  scene.register_keys(s);
  s.carry("scene", "pack");  // the probe measures the scene in --in, as pack built it
  probe.register_keys(s);
  s.add_input("in", &in, "input checkpoint (HDF5)", xdmf_sidecar_of);
  s.add_output("out", &out, "result file (HDF5; root attributes in model units)");
  s.add_output("csv", &csv, "result as CSV (quantity, value, unit, SI value, SI unit)");
  return fe.main(argc, argv, [&](Invocation& inv) {
    if (in.empty()) throw UsageError("--in is required");
    // The format goes with the option, so a wrong ending would name a file of the other format.
    if (!out.empty()) check_path_ending(out, "--out", {".h5"}, "the result file (HDF5)");
    if (!csv.empty()) check_path_ending(csv, "--csv", {".csv"}, "the result table (CSV)");
    LoadedCheckpoint loaded = read_checkpoint(in);
    inv.apply_base_known(loaded.parameters, in);  // drive, servo and slip keys do not concern the probe
    if (inv.stop_after_print_config()) return;
    loaded.state.config = config;
    const Simulation sim(std::move(loaded.state));
    const ModulusProbeResult r = [&] {
      try {
        return run_modulus_probe(sim, scene, probe, !inv.quiet());
      } catch (const UsageError&) {
        throw;
      } catch (const Interrupted&) {
        throw;  // the user's signal, not the state's fault
      } catch (const RefusedResult& e) {
        throw RefusedResult(in + ": " + e.what());  // the result belongs to this state: name it
      } catch (const Error& e) {
        throw Error(in + ": " + e.what());
      }
    }();
    for (const std::string& w : r.warnings) std::fprintf(stderr, "probe-modulus: warning: %s: %s\n", in.c_str(), w.c_str());
    Provenance prov = inv.provenance();
    prov.add_parent(in);
    write_modulus_outputs(out, csv, r, probe, prov);
    using namespace units;
    std::printf(
        "%s: K %.4g (%.3g GPa), G %.4g (%.3g GPa), rho %.4g (%.4g kg/m^3), c %.4g L0/t0 (%.3g m/s); relaxation fn "
        "%+.2g %%, ft %+.2g %%; G(%.2g)/G(%.2g) - 1 = %+.2g %%; %ld steps, %.1f s%s\n",
        in.c_str(), r.bulk_modulus, to_gigapascal(r.bulk_modulus), r.shear_modulus(),
        to_gigapascal(r.shear_modulus()), r.density, to_kg_per_m3(r.density), r.sound_speed,
        to_m_per_s(r.sound_speed), 100 * r.relax_fn_change, 100 * r.relax_ft_change, probe.check_amplitude,
        probe.shear_amplitude, 100 * r.linearity_difference, r.steps, r.wall_seconds,
        r.warnings.empty() ? "" : " (warnings on stderr)");
  });
}
