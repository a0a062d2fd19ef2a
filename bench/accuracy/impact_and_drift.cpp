// impact_and_drift: how the engine's error against closed forms falls as the time step shrinks,
// for the work-precision plot of `make bench-accuracy` (docs/accuracy.md). For each
// time.dt_fraction it runs
//  (a) head-on two-sphere impacts, linear spring-dashpot at several e and elastic Hertz:
//      restitution, contact duration and (Hertz) peak overlap against their closed forms;
//  (b) undamped jammed periodic packings, frictionless and frictional: energy drift over a
//      fixed simulated time;
// and writes one CSV for each, headed by "# " lines naming the tool, version and parameters.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/provenance.hpp"
#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
// Process CPU time: on a machine shared with other jobs it is steadier than the wall time of a
// single-threaded run, so both are reported.
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

// ---------------------------------------------------------------------------------------
// (a) Two-sphere impacts.

// Two equal spheres of the mean gouge radius and the gouge density. The linear cases use the
// quick preset's law (k = E (r_i + r_j) / 4 with E = 6e7, kt = kn, mu = 0.5): with kt = kn the
// engine's critical step is set by the tangential mode (omega^2 = 7 k / m, docs/physics.md) as
// in the preset, so a dt_fraction means what it means there. The head-on impact itself is the
// normal mode omega_0^2 = k / m* = 2 k / m, so omega_0 dt = 2 sqrt(2/7) dt_fraction.
constexpr double kRadius = 0.425, kDensity = 0.98, kSpeed = 1.0;  // kSpeed: approach speed

struct ImpactCase {
  std::string law;
  double e;
  SimConfig config;
  double tc, peak;  // closed-form duration and peak overlap (peak 0: not compared)
};

// scheme: contact.damping_scheme ("velocity", the default dashpot force at the step with its
// touch and release shares, or "overlap", the dashpot impulse of each step from the overlaps);
// the law column names the second "linear_overlap".
ImpactCase linear_case(double e, const std::string& scheme = "velocity") {
  SimConfig c;
  c.contact.damping_scheme = scheme;
  c.contact.model = "linear";
  c.contact.kn = c.contact.kt = 6e7;
  c.contact.scale_by_radius = true;
  c.contact.mu_static = c.contact.mu_dynamic = 0.5;
  c.contact.restitution = e;
  // Spring-dashpot m* d'' + c d' + k d = 0 with c = 2 beta sqrt(k m*),
  // beta = -ln e / sqrt(pi^2 + ln^2 e) (docs/physics.md; Schwager & Poeschel, Granular Matter
  // 9 (2007) 465): t_c = pi / sqrt(k/m* - (c/2m*)^2) = pi / (omega_0 sqrt(1 - beta^2)), and the
  // restitution is exactly e.
  const double k = 6e7 * (2 * kRadius) / 4.0, mstar = sphere_mass(kDensity, kRadius) / 2.0;
  const double beta = e < 1.0 ? -std::log(e) / std::sqrt(M_PI * M_PI + std::log(e) * std::log(e)) : 0.0;
  const double tc = M_PI / (std::sqrt(k / mstar) * std::sqrt(1.0 - beta * beta));
  return {scheme == "velocity" ? "linear" : "linear_" + scheme, e, c, tc, 0.0};
}

ImpactCase hertz_case() {
  const double E = 1e8, nu = 0.25;
  SimConfig c;
  c.contact.model = "hertz";
  c.contact.youngs_modulus = E;
  c.contact.poisson_ratio = nu;
  c.contact.mu_static = c.contact.mu_dynamic = 0.5;
  c.contact.restitution = 1.0;
  // Elastic Hertz, F = 4/3 E* sqrt(R*) d^(3/2), E* = E / (2 (1 - nu^2)) (Johnson 1985, eq.
  // 4.22): d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) and t_c = (4/5) B(2/5, 1/2) d_max / v
  // (Timoshenko & Goodier 1970, sec. 141; B the Beta function).
  const double Estar = E / (2.0 * (1.0 - nu * nu)), Rstar = kRadius / 2.0;
  const double mstar = sphere_mass(kDensity, kRadius) / 2.0;
  const double dmax = std::pow(15.0 * mstar * kSpeed * kSpeed / (16.0 * Estar * std::sqrt(Rstar)), 0.4);
  const double beta_fn = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return {"hertz", 1.0, c, 0.8 * beta_fn * dmax / kSpeed, dmax};
}

State pair_scene(const SimConfig& config, double gap) {
  State s;
  s.box = open_box(Vec3(20, 20, 20));
  s.config = config;
  add_sphere(s, 1, kRadius, Vec3(9, 10, 10), Vec3(0.5 * kSpeed, 0, 0), kDensity);
  add_sphere(s, 2, kRadius, Vec3(9 + 2 * kRadius + gap, 10, 10), Vec3(-0.5 * kSpeed, 0, 0), kDensity);
  return s;
}

struct ImpactOutcome {
  double restitution, duration, peak;
  double seconds, cpu;  // stepping only
};

// The spheres start (1 + phase) v dt apart, so the touch falls at that phase within a step:
// the errors depend on it (most for the velocity dashpot, whose force jumps at touch and
// separation; docs/physics.md), so a single phase would make a noisy curve. Touch and
// separation times are interpolated linearly between the bracketing steps (exact before the
// touch, where the motion is free; O(dt^2) at separation).
ImpactOutcome impact(const SimConfig& config, double dt, double phase) {
  Simulation sim(pair_scene(config, (1.0 + phase) * kSpeed * dt));
  const auto& p = sim.state().particles;
  const Index a = p.id[0] == 1 ? 0 : 1, b = 1 - a;  // the constructor may reorder storage
  auto gap = [&] { return (p.position[b] - p.position[a]).norm() - 2 * kRadius; };
  double t_touch = -1, t_sep = -1, peak = 0, g_prev = gap(), t_prev = sim.state().time;
  const auto start = Clock::now();
  const double cpu0 = cpu_seconds();
  for (int k = 0; k < 10000000 && t_sep < 0; ++k) {
    sim.step();
    const double g = gap(), t = sim.state().time;
    peak = std::max(peak, -g);
    if (g_prev >= 0 && g < 0 && t_touch < 0) t_touch = t_prev + (t - t_prev) * g_prev / (g_prev - g);
    if (g_prev < 0 && g >= 0 && t_touch >= 0) t_sep = t_prev + (t - t_prev) * g_prev / (g_prev - g);
    g_prev = g;
    t_prev = t;
  }
  // The first step apart still carries the dashpot's share of that step (StepDashpot in
  // lib/contact/damping.hpp), half of it in the kick of the next step.
  if (t_sep >= 0) sim.step();
  const double seconds = seconds_since(start), cpu = cpu_seconds() - cpu0;
  if (t_sep < 0) throw std::runtime_error("impact: the spheres never separated");
  return {(p.velocity[b] - p.velocity[a]).x() / kSpeed, t_sep - t_touch, peak, seconds, cpu};
}

struct ErrorStats {
  double mean = 0, rms = 0, max = 0;
  void add(double x, int n) {
    mean += x / n;
    rms += x * x / n;
    max = std::max(max, std::abs(x));
  }
  void finish() { rms = std::sqrt(rms); }
};

void run_impacts(const std::vector<double>& fractions, int phases, int repeats, std::ostream& csv) {
  std::vector<ImpactCase> cases;
  for (double e : {0.3, 0.5, 0.7, 0.9, 1.0}) cases.push_back(linear_case(e));
  for (double e : {0.3, 0.5, 0.7, 0.9}) cases.push_back(linear_case(e, "overlap"));
  cases.push_back(hertz_case());
  csv << "law,e,dt_fraction,dt,steps_per_contact,phases,tc_theory,e_mean,e_err_mean,e_err_rms,e_err_max,"
         "tc_err_mean,tc_err_rms,tc_err_max,peak_err_rms,wall_s_per_impact,cpu_s_per_impact\n";
  for (const ImpactCase& c : cases)
    for (double f : fractions) {
      SimConfig config = c.config;
      config.time.dt_fraction = f;
      const double dt = Simulation(pair_scene(config, 1.0)).dt();
      ErrorStats e_err, tc_err, peak_err;
      double e_mean = 0;
      std::vector<double> wall, cpu;
      for (int r = 0; r < repeats; ++r) {
        double seconds = 0, cpu_sum = 0;
        for (int k = 0; k < phases; ++k) {
          const ImpactOutcome o = impact(config, dt, (k + 0.5) / phases);
          seconds += o.seconds;
          cpu_sum += o.cpu;
          if (r > 0) continue;  // deterministic: the repeats only time it again
          e_mean += o.restitution / phases;
          e_err.add((o.restitution - c.e) / c.e, phases);
          tc_err.add((o.duration - c.tc) / c.tc, phases);
          if (c.peak > 0) peak_err.add((o.peak - c.peak) / c.peak, phases);
        }
        wall.push_back(seconds / phases);
        cpu.push_back(cpu_sum / phases);
      }
      e_err.finish();
      tc_err.finish();
      peak_err.finish();
      char line[512];
      std::snprintf(line, sizeof line, "%s,%g,%.6g,%.6g,%.4g,%d,%.6g,%.8g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g\n",
                    c.law.c_str(), c.e, f, dt, c.tc / dt, phases, c.tc, e_mean, e_err.mean, e_err.rms, e_err.max,
                    tc_err.mean, tc_err.rms, tc_err.max, c.peak > 0 ? peak_err.rms : std::nan(""), median(wall),
                    median(cpu));
      csv << line << std::flush;
      std::printf("impact %-15s e=%.1f dt_fraction=%-7g %5.1f steps/contact: e err rms %.3g max %.3g, t_c err rms %.3g\n",
                  c.law.c_str(), c.e, f, c.tc / dt, e_err.rms, e_err.max, tc_err.rms);
    }
}

// ---------------------------------------------------------------------------------------
// (b) Energy drift of undamped jammed packings (tests/scene_builders.hpp: 256 spheres,
// linear law k = 1e5, mean coordination ~7, thermal speed 0.1).

struct DriftOutcome {
  std::int64_t steps;
  double dt, e0, mean_ke, mean_touching, sliding_fraction;
  double drift;        // least-squares slope of E(t) times the run length
  double fluctuation;  // rms of E about that line
  double seconds, cpu;
};

DriftOutcome drift_run(const State& scene, double f, double duration, int samples) {
  State s = scene;
  s.config.time.dt_fraction = f;
  Simulation sim(std::move(s));
  DriftOutcome out{};
  out.dt = sim.dt();
  out.steps = std::llround(duration / sim.dt());
  const std::int64_t every = std::max<std::int64_t>(1, out.steps / samples);
  std::vector<double> t, e;
  double touching = 0, sliding = 0;
  const auto start = Clock::now();
  const double cpu0 = cpu_seconds();
  for (std::int64_t k = 0; k <= out.steps; ++k) {
    if (k % every == 0) {
      const EnergyBudget b = sim.energy();
      t.push_back(sim.state().time);
      e.push_back(b.total());
      out.mean_ke += b.kinetic_translational + b.kinetic_rotational;
      sim.for_each_touching([&](const ContactView& c) {
        touching += 1;
        sliding += c.history.sliding;
      });
    }
    if (k < out.steps) sim.step();
  }
  out.seconds = seconds_since(start);
  out.cpu = cpu_seconds() - cpu0;
  const LineFit fit = fit_line(t, e);
  out.e0 = e.front();
  out.mean_ke /= t.size();
  out.mean_touching = touching / t.size();
  out.sliding_fraction = touching > 0 ? sliding / touching : 0.0;
  out.drift = fit.slope * (t.back() - t.front());
  out.fluctuation = fit.rms_residual;
  return out;
}

void run_packings(const std::vector<double>& fractions, double critical_steps, int repeats, std::ostream& csv) {
  struct Packing {
    std::string name;
    State scene;
  };
  // The same seed as the energy test; kt = kn for the frictional one, as in the presets.
  std::vector<Packing> packings = {{"frictionless", jammed_packing(4, 0.1, 7)},
                                   {"frictional_mu0.5", jammed_packing(4, 0.1, 7, 1e5, 0.5)}};
  // One simulated time for both: critical_steps critical steps of the frictionless packing.
  const double duration = critical_steps * Simulation(packings[0].scene).critical_dt();
  csv << "packing,role,dt_fraction,dt,steps,sim_time,particles,mean_touching,sliding_fraction,E0,mean_KE,"
         "drift_rel_E,drift_rel_KE,fluct_rel_E,wall_s,cpu_s,wall_runs\n";
  auto row = [&](const Packing& pk, const std::string& role, double f, int runs) {
    DriftOutcome o = drift_run(pk.scene, f, duration, 1000);
    std::vector<double> wall = {o.seconds}, cpu = {o.cpu};
    for (int r = 1; r < runs; ++r) {
      const DriftOutcome again = drift_run(pk.scene, f, duration, 1000);
      wall.push_back(again.seconds);
      cpu.push_back(again.cpu);
    }
    std::ostringstream list;
    for (double w : wall) list << (list.tellp() > 0 ? " " : "") << w;
    char line[512];
    std::snprintf(line, sizeof line, "%s,%s,%.16g,%.6g,%lld,%.6g,%zu,%.1f,%.4g,%.8g,%.6g,%.4g,%.4g,%.4g,%.4g,%.4g,%s\n",
                  pk.name.c_str(), role.c_str(), f, o.dt, static_cast<long long>(o.steps), duration,
                  pk.scene.particles.size(), o.mean_touching, o.sliding_fraction, o.e0, o.mean_ke, o.drift / o.e0,
                  o.drift / o.mean_ke, o.fluctuation / o.e0, median(wall), median(cpu), list.str().c_str());
    csv << line << std::flush;
    std::printf("packing %-16s %-5s dt_fraction=%-7g %7lld steps: drift %.3g of E, %.3g of KE; %.2f s\n",
                pk.name.c_str(), role.c_str(), f, static_cast<long long>(o.steps), o.drift / o.e0,
                o.drift / o.mean_ke, median(wall));
  };
  for (const Packing& pk : packings) {
    for (double f : fractions) row(pk, "sweep", f, repeats);
    // The packings are chaotic (contacts open and close): a dt changed by 1e-12 gives the spread
    // of a drift that no smaller step can reduce.
    row(pk, "twin", fractions.front() * (1.0 + 1e-12), 1);
  }
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> out;
  std::stringstream in(s);
  for (std::string w; std::getline(in, w, ',');) out.push_back(std::stod(w));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string fractions_arg = "0.2,0.1,0.05,0.025,0.0125", impact_csv, packing_csv;
  int phases = 16, repeats = 3;
  double critical_steps = 3000;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    const bool has_value = k + 1 < argc;
    if (a == "--fractions" && has_value) fractions_arg = argv[++k];
    else if (a == "--phases" && has_value) phases = std::atoi(argv[++k]);
    else if (a == "--repeats" && has_value) repeats = std::atoi(argv[++k]);
    else if (a == "--packing-critical-steps" && has_value) critical_steps = std::atof(argv[++k]);
    else if (a == "--impact-csv" && has_value) impact_csv = argv[++k];
    else if (a == "--packing-csv" && has_value) packing_csv = argv[++k];
    else {
      std::cerr << "usage: impact_and_drift --impact-csv FILE --packing-csv FILE [--fractions 0.2,0.1,...]\n"
                   "       [--phases 16] [--repeats 3] [--packing-critical-steps 3000]\n";
      return 2;
    }
  }
  if (impact_csv.empty() || packing_csv.empty() || phases < 1 || repeats < 1) {
    std::cerr << "impact_and_drift: give --impact-csv and --packing-csv (phases, repeats >= 1)\n";
    return 2;
  }
  const std::vector<double> fractions = parse_list(fractions_arg);
  // The "# " lines carry no commas, so a CSV reader that skips them sees one plain table.
  std::string fraction_words = fractions_arg;
  std::replace(fraction_words.begin(), fraction_words.end(), ',', ' ');
  std::ostringstream head;
  head << "# tool: bench/accuracy/impact_and_drift; libgouge built at " << version_string() << "\n"
       << "# host: nproc=" << std::thread::hardware_concurrency() << " cpu=\"" << cpu_model() << "\"; 1 thread\n"
       << "# dt_fractions: " << fraction_words << " (of the engine's critical step of each scene)\n";
  try {
    std::ofstream ic(impact_csv);
    ic << head.str() << "# two equal spheres r=" << kRadius << " density=" << kDensity
       << " head-on at approach speed " << kSpeed
       << "; linear: E=6e7 (k=E(ri+rj)/4) kt=kn mu=0.5; hertz: E=1e8 nu=0.25 elastic; " << phases
       << " touch phases per dt; errors relative to the closed form (signed mean / rms / max |.|); time per impact:"
       << " median of " << repeats << " repeats; stepping only; law linear_overlap: contact.damping_scheme overlap\n"
       << "# units: dt tc_theory [t0]; wall_s_per_impact cpu_s_per_impact [s]; e e_mean steps_per_contact and the"
       << " relative errors (*_err_*) dimensionless\n";
    run_impacts(fractions, phases, repeats, ic);
    std::ofstream pc(packing_csv);
    pc << head.str() << "# jammed periodic packing (tests/scene_builders.hpp jammed_packing(4 0.1 7)): 256 spheres;"
       << " linear k=1e5; undamped (e=1 nu=0); frictionless and kt=kn mu=0.5; run for " << critical_steps
       << " critical steps of the frictionless packing; drift = least-squares slope of E(t) x run time;"
       << " time: median of " << repeats << " runs (with 1000 energy samples); role twin: dt_fraction x (1 + 1e-12)\n"
       << "# units: dt sim_time [t0]; E0 mean_KE [M0 L0^2/t0^2]; wall_s cpu_s [s]; drifts and fluctuations relative"
       << " (dimensionless)\n";
    run_packings(fractions, critical_steps, repeats, pc);
  } catch (const std::exception& e) {
    std::cerr << "impact_and_drift: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
