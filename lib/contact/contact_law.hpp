// A contact law is a normal part, a damping part and a tangential part; the configured law is
// one alternative of ContactModel, dispatched once per force pass rather than per contact.
#pragma once
#include <algorithm>
#include <string>
#include <type_traits>
#include <variant>

#include "contact/damping.hpp"
#include "contact/normal.hpp"
#include "contact/tangential.hpp"

namespace gouge {

template <class Normal, class Damping, class Tangential>
struct ContactLaw {
  Normal normal;
  Damping damping;
  Tangential tangential;
  // What the parts declare, composed (contact/history.hpp). Only the tangential part has
  // per-contact state in the laws shipped so far, so the stateless parts' evaluate() takes none;
  // a stateful normal or damping part would take its own History& as TangentialSpring does.
  static_assert(std::is_same_v<typename Normal::History, NoHistory> &&
                    std::is_same_v<typename Damping::History, NoHistory>,
                "evaluate() passes a history to the tangential part only");
  using History =
      compose_history_t<typename Normal::History, typename Damping::History, typename Tangential::History>;

  [[gnu::always_inline]] ContactForce evaluate(const ContactGeometry& g, History& h) const {
    const NormalResponse nr = normal.evaluate(g);
    const double fn = nr.force + damping.force(g, nr);
    const auto tr = tangential.evaluate(g, nr, std::max(fn, 0.0), h);
    return {tr.force_on_i - fn * g.normal, fn, tr.force_on_i};
  }

  // The normal force (positive: repulsive) on a pair in the first step after its contact
  // ended (g.overlap <= 0): only a dashpot's share of the step (RestitutionDamping).
  double release_force(const ContactGeometry& g) const {
    ContactGeometry last = g;
    last.overlap = g.overlap + g.normal_velocity * g.dt;  // on the straight line of the drift
    if (last.overlap <= 0.0) return 0.0;
    return damping.release_force(g, normal.evaluate(last));
  }
  // Elastic energy held by a contact in this geometry with this history (normal spring plus
  // tangential spring, 1/2 kt |s|^2, which equals 1/2 |F_t|^2 / kt after the Coulomb cap).
  // Computed on demand (energy budgets), never in the force pass.
  double stored_energy(const ContactGeometry& g, const History& h) const {
    return normal.energy(g) + 0.5 * tangential.stiffness(g, normal.evaluate(g)) * h.spring.squaredNorm();
  }

  // Largest stiffness (normal or tangential) a pair of these radii can present, for the
  // critical time step; max_overlap bounds the overlap where stiffness grows with it.
  double stiffness_bound(double r_i, double r_j, double max_overlap) const {
    return std::max(normal.stiffness_bound(r_i, r_j, max_overlap),
                    tangential.stiffness.bound(r_i, r_j, max_overlap));
  }
};

using LinearLaw = ContactLaw<LinearNormal, RestitutionDamping, TangentialSpring<LinearShear>>;
using HertzMindlinLaw =
    ContactLaw<HertzNormal, RestitutionDamping, TangentialSpring<MindlinShear>>;
using ContactModel = std::variant<LinearLaw, HertzMindlinLaw>;

// The history every law of ContactModel declares: the engine holds the law in a variant, so
// the pair list, the wall contacts, the state record and the checkpoint hold this one type. A
// law with another history cannot join the variant without templating them on it.
template <class Model>
struct CommonHistory;
template <class First, class... Rest>
struct CommonHistory<std::variant<First, Rest...>> {
  using type = typename First::History;
  static_assert((std::is_same_v<type, typename Rest::History> && ...),
                "every law of the variant declares the same history");
};
using ContactHistory = typename CommonHistory<ContactModel>::type;

struct ContactSettings;  // config/sim_config.hpp
ContactModel make_contact_model(const ContactSettings& s);

}  // namespace gouge
