#include "protocol/modulus_probe.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "analysis/gouge_contacts.hpp"
#include "analysis/line_fit.hpp"
#include "analysis/stress.hpp"
#include "cli/progress.hpp"
#include "cli/signals.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "io/checkpoint.hpp"
#include "io/temporary_file.hpp"
#include "drive/row_motion.hpp"

namespace gouge {

void ModulusProbeSettings::register_keys(ConfigSchema& s) {
  // 1000 steps: the averages take the last fifth every 10 steps, so 20 samples at least.
  s.add("probe.relax_steps", &relax_steps,
        "relaxation steps after stopping and after the K step (averages: last fifth, every 10 steps)",
        Range{1000, 1e9}, false);
  s.add("probe.strain", &strain, "uniaxial compressive strain of the bulk-modulus step", Range{0.0, 0.1, true},
        false);
  s.add("probe.ramp_time", &ramp_time, "duration of the bulk-modulus strain ramp (t0; at least 10 steps)",
        Range::positive(), false);
  s.add("probe.shear_amplitude", &shear_amplitude,
        "applied shear strain amplitude gamma_max (top-row displacement / gouge thickness)", Range{0.0, 1e-3, true},
        false);
  s.add("probe.check_amplitude", &check_amplitude,
        "second shear amplitude for the linearity check (0: no check)", Range{0.0, 1e-3}, false);
  s.add("probe.cycle_time", &cycle_time, "duration of the load-unload shear cycle (t0; at least 200 steps)",
        Range::positive(), false);
  s.add("probe.unloading_fraction", &unloading_fraction,
        "part of the unloading swing (from gamma_max toward 0) fitted for G", Range{0.0, 1.0, true}, false);
  s.add("probe.relax_tolerance", &relax_tolerance,
        "warn when mean fn or mean |ft| change by more than this fraction over the relaxation", Range::positive(),
        false);
  s.add("probe.relax_limit", &relax_limit, "fail when they change by more than this fraction", Range::positive(),
        false);
  s.add("probe.linearity_tolerance", &linearity_tolerance,
        "warn when G at the check amplitude differs from G by more than this fraction", Range::positive(), false);
  s.add("probe.linearity_limit", &linearity_limit, "fail when it differs by more than this fraction",
        Range::positive(), false);
  s.add("probe.drift_tolerance", &drift_tolerance,
        "warn when the no-strain control drifts by more than this fraction of G gamma_max", Range::positive(), false);
}

void ModulusProbeSettings::check(double dt) const {
  auto steps = [dt](double t) { return t / dt; };
  char msg[256];
  if (steps(ramp_time) < 10) {
    std::snprintf(msg, sizeof msg,
                  "probe.ramp_time %g is %.3g steps of dt = %.3g; the strain step needs at least 10 steps", ramp_time,
                  steps(ramp_time), dt);
    throw UsageError(msg);
  }
  if (steps(cycle_time) < 200) {
    std::snprintf(msg, sizeof msg,
                  "probe.cycle_time %g is %.3g steps of dt = %.3g; the shear cycle needs at least 200 steps",
                  cycle_time, steps(cycle_time), dt);
    throw UsageError(msg);
  }
  if (steps(cycle_time) > 1e8) throw UsageError("probe.cycle_time is more than 1e8 steps");
  if (steps(ramp_time) > 1e8) throw UsageError("probe.ramp_time is more than 1e8 steps");
  if (check_amplitude >= shear_amplitude)
    throw UsageError("probe.check_amplitude must be below probe.shear_amplitude (or 0)");
  if (relax_limit < relax_tolerance || linearity_limit < linearity_tolerance)
    throw UsageError("a probe limit is below its tolerance");
}

namespace {

// The layer's measuring instruments, fixed at the start of the probe. The probe's steps may
// re-sort the storage (neighbor.sort_every): the gouge is found by group and the face rows by
// id at each use.
struct Instruments {
  double gouge_mass = 0.0;
  TrackedRows substrate_face, driver_face;  // face-row lattice spheres of each block
  GougeSceneSettings scene;

  std::vector<std::uint8_t> gouge(const Simulation& sim) const { return group_mask(sim.state().particles, {groups::kGouge}); }
  double area(const Simulation& sim) const { return sim.state().box.edges[0] * sim.state().box.edges[2]; }
  double thickness(const Simulation& sim) const { return measure_faces(sim.state(), scene).thickness; }
  Mat3 stress(const Simulation& sim, double h) const { return contact_moment(sim, gouge(sim)) / (area(sim) * h); }

  ContactForceMeans force_means(const Simulation& sim) const {
    ContactForceMeans m;
    for (const ContactSample& c : gouge_contacts(sim, gouge(sim), ContactDetail::forces)) {
      m.fn += c.fn;
      m.ft += c.ft.norm();
      ++m.contacts;
    }
    if (m.contacts) {
      m.fn /= m.contacts;
      m.ft /= m.contacts;
    }
    return m;
  }
};

Instruments instruments(const State& s, const GougeSceneSettings& scene) {
  Instruments in;
  in.scene = scene;
  const Particles& p = s.particles;
  for (Index i : group_members(p, groups::kGouge)) in.gouge_mass += p.mass[i];
  // The same rows measure_faces() averages: in contact search, exactly the lattice radius.
  const int g_sub = p.find_group(groups::kSubstrate), g_drv = p.find_group(groups::kDriver);
  std::vector<Index> substrate_face, driver_face;
  for (Index i = 0; i < static_cast<Index>(p.size()); ++i) {
    if ((p.flags[i] & kBondOnly) || p.radius[i] != scene.block_radius) continue;
    if (p.group[i] == g_sub) substrate_face.push_back(i);
    if (p.group[i] == g_drv) driver_face.push_back(i);
  }
  if (substrate_face.empty() || driver_face.empty()) throw Error("cannot find the block face rows");
  in.substrate_face = TrackedRows(p, substrate_face);
  in.driver_face = TrackedRows(p, driver_face);
  return in;
}

// The positions of a row's spheres, in the order of its ids.
std::vector<Vec3> positions_by_id(const State& s, const TrackedRows& row) {
  const std::vector<Index>& rows = row.rows(s.particles);
  std::vector<Vec3> out(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) out[row.slots()[k]] = s.particles.position[rows[k]];
  return out;
}

// Mean X displacement of a row since `start` (positions_by_id; minimum image: the rows cross X
// periodically).
double mean_dx(const State& s, const TrackedRows& row, const std::vector<Vec3>& start) {
  const std::vector<Index>& rows = row.rows(s.particles);
  double sum = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k)
    sum += s.box.min_image(s.particles.position[rows[k]] - start[row.slots()[k]])[0];
  return sum / rows.size();
}

struct Stepper {
  Progress& progress;
  std::int64_t first;
  long done = 0;
  void operator()(Simulation& sim, RowMotion& row) {
    // SIGINT/SIGTERM end the probe (exit 128 + signal, nothing written), not a shorter one.
    if (stop_requested()) throw Interrupted(stop_signal());
    row.before_step(sim);
    sim.step();
    ++done;
    progress.update(first + done, sim.state().time);
  }
};

// Runs n steps; averages the gouge stress and thickness over the last fifth of them.
LayerAverages run_and_average(Simulation& sim, RowMotion& row, long n, const Instruments& in, Stepper& step,
                              const std::function<void(long)>& each = {}) {
  LayerAverages avg;
  const long from = n - n / 5;
  for (long k = 0; k < n; ++k) {
    step(sim, row);
    if (each) each(k + 1);
    if (k < from || (n - k) % 10) continue;
    const double h = in.thickness(sim);
    const Mat3 stress = in.stress(sim, h);
    avg.pressure += pressure(stress);
    avg.sigma_yy += -stress(1, 1);
    avg.thickness += h;
    ++avg.samples;
  }
  if (avg.samples == 0) throw Error("probe: no samples in the averaging window");  // refused by check()
  avg.pressure /= avg.samples;
  avg.sigma_yy /= avg.samples;
  avg.thickness /= avg.samples;
  return avg;
}

// One shear cycle of the top row in X from the relaxed state, amplitude gamma
// (applied strain); gamma = 0 is the no-strain control.
ProbeCurve shear_cycle(Simulation sim, double gamma, const ModulusProbeSettings& s, const Instruments& in,
                       Stepper& step) {
  const State& st = sim.state();
  const double dt = sim.dt();
  const double h = in.thickness(sim), area = in.area(sim);
  const long n = std::lround(s.cycle_time / dt);
  const double period = n * dt, u0 = gamma * h;
  // One load-unload cycle 0 -> u0 -> 0 that starts and ends at rest: a velocity jump at the
  // start (as sin(2 pi t / T) has) rings the layer at its own frequency, an acceleration jump
  // rings it (2 pi / T) / omega times less. Velocity over each step from the displacement at
  // its two ends, so the row is exactly at u(t) after every step and back at 0 at the end.
  auto u = [=](double t) { return 0.5 * u0 * (1.0 - std::cos(2.0 * M_PI * t / period)); };
  const double t0 = st.time;
  RowMotion row(st, groups::kDriverTop, [=](double elapsed) {
    const double k = std::round(elapsed / dt);  // elapsed is a whole number of steps
    return Vec3((u((k + 1) * dt) - u(k * dt)) / dt, 0.0, 0.0);
  });
  const std::vector<Vec3> sub0 = positions_by_id(st, in.substrate_face), drv0 = positions_by_id(st, in.driver_face);
  ProbeCurve c;
  auto record = [&] {
    const Mat3 sigma = in.stress(sim, h);
    c.time.push_back(st.time - t0);
    c.applied_strain.push_back(row.displacement()[0] / h);
    c.strain.push_back((mean_dx(st, in.driver_face, drv0) - mean_dx(st, in.substrate_face, sub0)) / h);
    // sigma_yx (arm along y, force along x): the traction in X on planes parallel to the
    // layer, what the driving row feels. In a packing in rotational equilibrium the virial is
    // symmetric and this equals sigma_xy; where orientations are held it is not, and only
    // sigma_yx is the shear stress the layer transmits.
    c.shear_stress.push_back(sigma(1, 0));
    c.boundary_shear_stress.push_back(-row.total_force(st)[0] / area);
  };
  record();
  for (long k = 0; k < n; ++k) {
    step(sim, row);
    record();
  }
  return c;
}

ShearCycleResult fit_cycle(ProbeCurve curve, double gamma, const ModulusProbeSettings& s) {
  ShearCycleResult r;
  r.amplitude = gamma;
  const UnloadingFit f = fit_initial_unloading(curve.strain, curve.shear_stress, s.unloading_fraction);
  r.shear_modulus = f.line.slope;
  r.shear_modulus_stderr = f.line.slope_stderr;
  r.fit_points = f.line.points;
  r.peak_strain = f.peak_strain;
  r.applied_shear_modulus =
      fit_initial_unloading(curve.applied_strain, curve.shear_stress, s.unloading_fraction).line.slope;
  r.curve = std::move(curve);
  return r;
}

double relative_change(double from, double to) { return from != 0.0 ? (to - from) / std::abs(from) : 0.0; }

}  // namespace

ModulusProbeResult run_modulus_probe(const Simulation& original, const GougeSceneSettings& scene,
                                     const ModulusProbeSettings& s, bool show_progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  s.check(original.dt());
  Simulation sim = original;
  const Instruments in = instruments(sim.state(), scene);
  const double dt = sim.dt();
  const long ramp_steps = std::lround(s.ramp_time / dt), cycle_steps = std::lround(s.cycle_time / dt);
  const long total = 2 * s.relax_steps + ramp_steps + cycle_steps * (s.check_amplitude > 0 ? 3 : 2);
  Progress progress(show_progress, 0, total);
  Stepper step{progress, 0};
  ModulusProbeResult r;

  // Stop: every prescribed motion ends (a checkpoint keeps the last velocity of its kinematic
  // rows: the drive's, or a vibration's chord velocity in a perturbed run's frame), the top
  // row is held at rest (drive velocity 0, servo off), then the layer relaxes.
  for (std::size_t i = 0; i < sim.state().particles.size(); ++i)
    if (sim.state().particles.is_kinematic(static_cast<Index>(i))) sim.state().particles.velocity[i].setZero();
  RowMotion hold(sim.state(), groups::kDriverTop, [](double) { return Vec3::Zero(); });
  r.relax_start = in.force_means(sim);
  const long record_every = std::max<long>(1, s.relax_steps / 50);
  r.relax_time.push_back(0.0);
  r.relax_fn.push_back(r.relax_start.fn);
  r.relax_ft.push_back(r.relax_start.ft);
  const double t_stop = sim.state().time;
  r.before = run_and_average(sim, hold, s.relax_steps, in, step, [&](long k) {
    if (k % record_every && k != s.relax_steps) return;
    const ContactForceMeans m = in.force_means(sim);
    r.relax_time.push_back(sim.state().time - t_stop);
    r.relax_fn.push_back(m.fn);
    r.relax_ft.push_back(m.ft);
    if (k == s.relax_steps) r.relax_end = m;
  });
  r.relax_fn_change = relative_change(r.relax_start.fn, r.relax_end.fn);
  r.relax_ft_change = relative_change(r.relax_start.ft, r.relax_end.ft);
  const double area = in.area(sim);
  r.density = in.gouge_mass / (area * r.before.thickness);

  // Bulk modulus: a compressive step of the top row at constant speed, then relaxation.
  {
    Simulation k_sim = sim;
    const double speed = s.strain * r.before.thickness / (ramp_steps * dt);
    RowMotion row(k_sim.state(), groups::kDriverTop, [speed](double) { return Vec3(0.0, -speed, 0.0); });
    for (long k = 0; k < ramp_steps; ++k) step(k_sim, row);
    row.set_profile([](double) { return Vec3::Zero(); }, k_sim.state().time);
    r.after = run_and_average(k_sim, row, s.relax_steps, in, step);
    r.strain = (r.before.thickness - r.after.thickness) / r.before.thickness;
    r.bulk_modulus = (r.after.pressure - r.before.pressure) / r.strain;
    r.p_wave_modulus = (r.after.sigma_yy - r.before.sigma_yy) / r.strain;
    r.sound_speed = r.bulk_modulus > 0 ? std::sqrt(r.bulk_modulus / r.density) : 0.0;
  }

  // Shear modulus, its linearity check and the no-strain control, each from the relaxed state.
  r.cycle = fit_cycle(shear_cycle(sim, s.shear_amplitude, s, in, step), s.shear_amplitude, s);
  if (s.check_amplitude > 0) {
    r.check_cycle = fit_cycle(shear_cycle(sim, s.check_amplitude, s, in, step), s.check_amplitude, s);
    r.linearity_difference = r.check_cycle.shear_modulus / r.cycle.shear_modulus - 1.0;
  }
  r.control = shear_cycle(sim, 0.0, s, in, step);
  for (double v : r.control.shear_stress)
    r.control_drift = std::max(r.control_drift, std::abs(v - r.control.shear_stress.front()));
  const double swing = std::abs(r.cycle.shear_modulus * s.shear_amplitude);
  r.control_drift_fraction = swing > 0 ? r.control_drift / swing : 0.0;
  progress.finish();
  r.steps = step.done;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  judge_probe_result(r, s);
  return r;
}

void judge_probe_result(ModulusProbeResult& r, const ModulusProbeSettings& s) {
  char msg[320];
  const char* hint = "; the layer was not relaxed or not linear (try more probe.relax_steps or a smaller strain)";
  auto positive = [&](double v, const char* what, const char* why) {
    if (std::isfinite(v) && v > 0) return;
    std::snprintf(msg, sizeof msg, "unphysical probe result: %s = %.4g (must be positive and finite)%s", what, v, why);
    throw RefusedResult(msg);
  };
  positive(r.strain, "measured volumetric strain", "; the compressive step did not compress the layer");
  positive(r.bulk_modulus, "bulk modulus K", hint);
  positive(r.p_wave_modulus, "P-wave modulus M", hint);
  positive(r.density, "layer density", "");
  positive(r.cycle.shear_modulus, "shear modulus G", hint);
  if (r.check_cycle.amplitude > 0) positive(r.check_cycle.shear_modulus, "shear modulus G at the check amplitude", hint);
  const double relax = std::max(std::abs(r.relax_fn_change), std::abs(r.relax_ft_change));
  if (relax > s.relax_limit) {
    std::snprintf(msg, sizeof msg,
                  "not relaxed: mean contact forces changed by %.3g %% (fn) and %.3g %% (ft) over %ld relaxation "
                  "steps, above probe.relax_limit %.3g %%",
                  100 * r.relax_fn_change, 100 * r.relax_ft_change, s.relax_steps, 100 * s.relax_limit);
    throw RefusedResult(msg);
  }
  if (std::abs(r.linearity_difference) > s.linearity_limit) {
    std::snprintf(msg, sizeof msg,
                  "not linear: G at strain amplitude %.3g differs from G at %.3g by %.3g %%, above "
                  "probe.linearity_limit %.3g %%",
                  r.check_cycle.amplitude, r.cycle.amplitude, 100 * r.linearity_difference, 100 * s.linearity_limit);
    throw RefusedResult(msg);
  }
  if (relax > s.relax_tolerance) {
    std::snprintf(msg, sizeof msg,
                  "mean contact forces changed by %.3g %% (fn) and %.3g %% (ft) over the relaxation (tolerance %.3g %%)",
                  100 * r.relax_fn_change, 100 * r.relax_ft_change, 100 * s.relax_tolerance);
    r.warnings.push_back(msg);
  }
  if (std::abs(r.linearity_difference) > s.linearity_tolerance) {
    std::snprintf(msg, sizeof msg, "G at amplitude %.3g differs from G at %.3g by %.3g %% (tolerance %.3g %%)",
                  r.check_cycle.amplitude, r.cycle.amplitude, 100 * r.linearity_difference,
                  100 * s.linearity_tolerance);
    r.warnings.push_back(msg);
  }
  if (r.control_drift_fraction > s.drift_tolerance) {
    std::snprintf(msg, sizeof msg,
                  "the no-strain control drifts by %.3g %% of the cycle's stress change G gamma_max (tolerance %.3g %%)",
                  100 * r.control_drift_fraction, 100 * s.drift_tolerance);
    r.warnings.push_back(msg);
  }
}

std::vector<ProbeQuantity> probe_quantities(const ModulusProbeResult& r, const ModulusProbeSettings& s) {
  using namespace units;
  const std::string stress = kStressName, one = "1";
  const double gpa = kStress * 1e-9;
  std::vector<ProbeQuantity> q = {
      {"bulk_modulus", r.bulk_modulus, stress, gpa, "GPa"},
      {"shear_modulus", r.cycle.shear_modulus, stress, gpa, "GPa"},
      {"density", r.density, kDensityName, kDensity, "kg/m^3"},
      {"sound_speed", r.sound_speed, kVelocityName, kVelocity, "m/s"},
      {"p_wave_modulus", r.p_wave_modulus, stress, gpa, "GPa"},
      {"shear_modulus_stderr", r.cycle.shear_modulus_stderr, stress, gpa, "GPa"},
      {"shear_modulus_applied_strain", r.cycle.applied_shear_modulus, stress, gpa, "GPa"},
      {"shear_modulus_check", r.check_cycle.shear_modulus, stress, gpa, "GPa"},
      {"linearity_difference", r.linearity_difference, one, 1, one},
      {"shear_amplitude", s.shear_amplitude, one, 1, one},
      {"check_amplitude", s.check_amplitude, one, 1, one},
      {"peak_face_strain", r.cycle.peak_strain, one, 1, one},
      {"fit_points", static_cast<double>(r.cycle.fit_points), one, 1, one},
      {"volumetric_strain", r.strain, one, 1, one},
      {"thickness", r.before.thickness, kLengthName, kLength, "m"},
      {"mean_stress", r.before.pressure, stress, kStress, "Pa"},
      {"relax_fn_change", r.relax_fn_change, one, 1, one},
      {"relax_ft_change", r.relax_ft_change, one, 1, one},
      {"relax_mean_fn", r.relax_end.fn, kForceName, kForce, "N"},
      {"relax_mean_ft", r.relax_end.ft, kForceName, kForce, "N"},
      {"control_drift", r.control_drift, stress, kStress, "Pa"},
      {"control_drift_fraction", r.control_drift_fraction, one, 1, one},
      {"relax_steps", static_cast<double>(s.relax_steps), one, 1, one},
      {"cycle_time", s.cycle_time, kTimeName, kTime, "s"},
      {"probe_steps", static_cast<double>(r.steps), one, 1, one},
      {"wall_time", r.wall_seconds, "s", 1, "s"},
  };
  return q;
}

namespace {

void write_curve(const h5::File& f, const std::string& g, const ProbeCurve& c) {
  const hsize_t n = c.time.size();
  auto put = [&](const std::string& name, const std::vector<double>& v, const std::string& unit) {
    h5::write(f, g + "/" + name, v, {{n}});
    h5::set_attr(f, g + "/" + name, "unit", unit);
  };
  put("time", c.time, units::kTimeName);
  put("applied_strain", c.applied_strain, "1");
  put("strain", c.strain, "1");
  put("shear_stress", c.shear_stress, units::kStressName);
  put("boundary_shear_stress", c.boundary_shear_stress, units::kStressName);
}

// The layout of RESULT.h5 (docs/checkpoint-format.md, "Modulus probe file").
void write_result_file(const h5::File& f, const ModulusProbeResult& r, const ModulusProbeSettings& s,
                       const Provenance& provenance) {
  write_h5md_header(f, provenance);
  h5::create_group(f, "/units");
  for (const ProbeQuantity& q : probe_quantities(r, s)) {
    h5::set_attr(f, "/", q.name, q.value);
    h5::set_attr(f, "/units", q.name, q.unit);
  }
  std::string warnings;  // one text, "" when there are none (an empty string array is awkward in HDF5)
  for (const std::string& w : r.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
  h5::set_attr(f, "/", "warnings", warnings);
  write_curve(f, "/probe/cycle", r.cycle.curve);
  if (r.check_cycle.amplitude > 0) write_curve(f, "/probe/check_cycle", r.check_cycle.curve);
  write_curve(f, "/probe/control", r.control);
  const hsize_t n = r.relax_time.size();
  h5::write(f, "/probe/relaxation/time", r.relax_time, {{n}});
  h5::set_attr(f, "/probe/relaxation/time", "unit", std::string(units::kTimeName));
  h5::write(f, "/probe/relaxation/mean_fn", r.relax_fn, {{n}});
  h5::set_attr(f, "/probe/relaxation/mean_fn", "unit", std::string(units::kForceName));
  h5::write(f, "/probe/relaxation/mean_ft", r.relax_ft, {{n}});
  h5::set_attr(f, "/probe/relaxation/mean_ft", "unit", std::string(units::kForceName));
  provenance.write(f);
}

}  // namespace

void write_modulus_result(const std::string& path, const ModulusProbeResult& r, const ModulusProbeSettings& s,
                          const Provenance& provenance) {
  write_modulus_outputs(path, "", r, s, provenance);
}

void write_modulus_outputs(const std::string& h5_path, const std::string& csv_path, const ModulusProbeResult& r,
                           const ModulusProbeSettings& s, const Provenance& provenance) {
  PendingOutputs out;
  if (!csv_path.empty()) {
    std::ostringstream text;
    write_modulus_csv(text, r, s, provenance);
    out.add(csv_path, text.str());
  }
  if (!h5_path.empty())
    out.add(h5_path, h5_image(h5_path, [&](const h5::File& f) { write_result_file(f, r, s, provenance); }));
  out.publish();
}

ModulusSummary read_modulus_result(const std::string& path) {
  const h5::File f = h5::File::open_read(path);
  ModulusSummary m;
  m.bulk_modulus = h5::attr_double(f, "/", "bulk_modulus");
  m.shear_modulus = h5::attr_double(f, "/", "shear_modulus");
  m.density = h5::attr_double(f, "/", "density");
  m.sound_speed = h5::attr_double(f, "/", "sound_speed");
  return m;
}

void write_modulus_csv(std::ostream& out, const ModulusProbeResult& r, const ModulusProbeSettings& s,
                       const Provenance& provenance) {
  std::istringstream prov(provenance.text());
  out << "# probe-modulus result; " << units::kSystemName << " (lib/core/units.hpp)\n";
  for (std::string line; std::getline(prov, line);) out << "# " << line << "\n";
  for (const std::string& w : r.warnings) out << "# warning: " << w << "\n";
  out << "quantity,value,unit,value_si,unit_si\n";
  char buf[64];
  for (const ProbeQuantity& q : probe_quantities(r, s)) {
    std::snprintf(buf, sizeof buf, "%.10g", q.value);
    out << q.name << "," << buf << ",\"" << q.unit << "\",";
    std::snprintf(buf, sizeof buf, "%.10g", q.value * q.si_factor);
    out << buf << "," << q.si_unit << "\n";
  }
}

}  // namespace gouge
