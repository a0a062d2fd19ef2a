#include "config/sim_config.hpp"

#include "contact/contact_law.hpp"
#include "core/error.hpp"

namespace gouge {

namespace {
// Plausibility bounds, far outside any physical scene in any sensible unit system, that keep
// values such as kn = 1e300 or dt_fraction = 1e-300 (a step count beyond 2^63) from
// reaching the engine.
constexpr Range kStiffnessRange{0.0, 1e20, true};
}  // namespace

void SimConfig::register_keys(ConfigSchema& s) {
  s.add("contact.model", &contact.model, "contact law", {"linear", "hertz"});
  s.add("contact.kn", &contact.kn,
        "linear law normal stiffness; a modulus E (k = E (ri+rj)/4) if scale_by_radius",
        kStiffnessRange);
  s.add("contact.kt", &contact.kt, "linear law tangential stiffness, scaled like kn",
        Range{0.0, kStiffnessRange.max});
  s.add("contact.scale_by_radius", &contact.scale_by_radius,
        "linear law: kn and kt are moduli scaled by the mean radius (ESyS-Particle convention)");
  s.add("contact.youngs_modulus", &contact.youngs_modulus, "hertz law: Young's modulus",
        kStiffnessRange);
  s.add("contact.poisson_ratio", &contact.poisson_ratio, "hertz law: Poisson ratio",
        Range{-1.0, 0.5, true});
  s.add("contact.mu_static", &contact.mu_static, "static friction coefficient", Range::non_negative());
  s.add("contact.mu_dynamic", &contact.mu_dynamic, "dynamic friction coefficient",
        Range::non_negative());
  s.add("contact.restitution", &contact.restitution,
        "normal coefficient of restitution (1 = no contact damping)", Range{0.0, 1.0, true});
  s.add("contact.damping_scheme", &contact.damping_scheme,
        "how a step applies the normal dashpot: velocity (c times the normal velocity predicted at the step, with the "
        "shares of a contact's first and last windows; restitution second order in dt, within 0.25 % at the default "
        "step) or overlap (its impulse from the overlap change across the step: as accurate for binary impacts, but "
        "enduring contacts in a packing are softened by about beta omega_n dt)",
        {"velocity", "overlap"});
  s.add("contact.tangential_damping", &contact.tangential_damping,
        "damping ratio zeta_t of a dashpot beside the tangential spring, c_t = 2 zeta_t sqrt(k_t m*) (0 = none; "
        "the Coulomb cap bounds spring plus dashpot)",
        Range{0.0, 1.0});
  s.add("time.dt", &time.dt, "time step; 0 = dt_fraction of the critical step",
        Range::non_negative());
  s.add("time.dt_fraction", &time.dt_fraction, "time step as a fraction of the critical step",
        Range{1e-6, 10.0});
  s.add("time.safety_fraction", &time.safety_fraction,
        "largest accepted dt as a fraction of the critical step", Range{1e-6, 10.0});
  s.add("time.allow_unstable", &time.allow_unstable,
        "accept a dt above the safety fraction (for stress tests)");
  s.add("neighbor.skin", &neighbor.skin, "Verlet list skin distance", Range::positive());
  s.add("neighbor.sort", &neighbor.sort, "reorder particles in cell order when a run starts at step 0");
  s.add("neighbor.sort_every", &neighbor.sort_every,
        "with neighbor.sort, reorder them again (and rebuild the list) at every step that is a multiple of this; "
        "0 = at step 0 only. The order of the force sums follows the storage, so results change at round-off",
        Range{0, 1e12});
  s.add("damping.viscous", &damping.viscous, "background viscous damping rate nu (1/t0)",
        Range::non_negative());
  s.add("damping.groups", &damping.groups,
        "comma-separated groups damped; empty = every moving particle");
  s.add("body.gravity", &gravity, "body acceleration 'gx,gy,gz'");
  s.add("guard.max_overlap", &guard.max_overlap,
        "stop when an overlap exceeds this fraction of the smaller radius", Range{0.0, 1.0, true});
  s.add_rule({"contact.mu_static", "contact.mu_dynamic"}, [this] {
    if (contact.mu_dynamic > contact.mu_static)
      throw UsageError("contact.mu_dynamic = " + format_double(contact.mu_dynamic) +
                       " must not exceed contact.mu_static = " + format_double(contact.mu_static));
  });
  s.add("run.threads", &threads, "threads of the engine's team (row blocks; a step runs on one when the load makes the team slower)", Range{1, 256}, false);
  s.add("run.kernel", &kernel, "contact kernel (same results on every path)", {"auto", "avx512", "avx2", "scalar"},
        false);
  s.add("run.skip_idle_rotations", &skip_idle_rotations,
        "do not advance spin and orientation of spheres nothing can turn (frictionless, unbonded, not spinning)",
        false);
  s.add("run.inner_skin", &inner_skin,
        "fraction of neighbor.skin: the force pass tests the Verlet pairs closer than this every step, the others only "
        "when that list is refreshed, after a sphere may have moved half of it (1 = every pair every step; same results)",
        Range{0.0, 1.0, true}, false);
  s.add("run.inner_min_steps", &inner_min_steps,
        "build a Verlet list with the inner level of run.inner_skin only if the last list's refreshes came at least "
        "this many steps apart on average (a refresh costs about a step; 0 = always; same results)",
        Range{0, 1e9}, false);
  s.add("run.orientations", &orientations,
        "whose orientation is integrated: all, or bonded (only spheres with bonds; the others keep theirs, which "
        "nothing in the physics reads)",
        {"all", "bonded"}, false);
}

ContactModel make_contact_model(const ContactSettings& c) {
  if (c.mu_dynamic > c.mu_static)
    throw UsageError("contact.mu_dynamic = " + format_double(c.mu_dynamic) +
                     " must not exceed contact.mu_static = " + format_double(c.mu_static));
  const double beta = RestitutionDamping::beta_from_restitution(c.restitution);
  const bool by_overlap = c.damping_scheme == "overlap";
  if (c.model == "linear") {
    LinearLaw law;
    law.normal = {c.kn, c.scale_by_radius};
    law.damping = {beta, 2.0, by_overlap};
    law.tangential.stiffness = {c.kt, c.scale_by_radius};
    law.tangential.mu_static = c.mu_static;
    law.tangential.mu_dynamic = c.mu_dynamic;
    law.tangential.damping_ratio = c.tangential_damping;
    return law;
  }
  const double nu = c.poisson_ratio;
  const double shear_modulus = c.youngs_modulus / (2.0 * (1.0 + nu));
  HertzMindlinLaw law;
  law.normal.effective_modulus = c.youngs_modulus / (2.0 * (1.0 - nu * nu));
  law.damping = {beta, 2.0 * std::sqrt(5.0 / 6.0), by_overlap};
  law.tangential.stiffness.effective_shear_modulus = shear_modulus / (2.0 * (2.0 - nu));
  law.tangential.mu_static = c.mu_static;
  law.tangential.mu_dynamic = c.mu_dynamic;
  law.tangential.damping_ratio = c.tangential_damping;
  return law;
}

}  // namespace gouge
