#include "engine/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/error.hpp"
#include "core/small_angle.hpp"
#include "core/storage_order.hpp"
#include "engine/contact_kernel.hpp"

namespace gouge {

namespace {

std::string id_text(const Particles& p, Index i) { return "particle id " + std::to_string(p.id[i]); }

// Runs pass(member, team) on the whole team when `members` > 1, else directly on the caller's
// thread (team of one). The pass takes its member number and team size from here and meets
// at the team's barrier only if team > 1.
template <class Pass>
void run_team(Team& team, int members, const Pass& pass) {
  if (members > 1)
    team.run(pass);
  else
    pass(0, 1);
}

// in_lanes(L{}) with the lane type of `path` where the law runs in lanes, else scalar().
template <class InLanes, class Scalar>
void by_path(SimdPath path, bool use_lanes, const InLanes& in_lanes, const Scalar& scalar) {
  if (!use_lanes) return scalar();
#ifdef __AVX512F__
  if (path == SimdPath::avx512) return in_lanes(lanes::Avx512{});
#endif
#ifdef __AVX2__
  if (path == SimdPath::avx2) return in_lanes(lanes::Avx2{});
#endif
  (void)path, (void)in_lanes;
  scalar();  // a path this build has no lanes for
}

// Rotates q by the spin w over dt: q <- exp(w dt / 2) q (w in the lab frame).
void rotate_orientation(Quat& q, const Vec3& w, double dt) {
  const double rate = w.norm();
  if (rate == 0.0) return;
  double s, c;
  sin_cos(0.5 * rate * dt, s, c);
  const Vec3 axis = (s / rate) * w;
  q = Quat(c, axis[0], axis[1], axis[2]) * q;
  q.normalize();
}

// rotate_orientation() for W spheres with spins (w0, w1, w2) and orientations q (x, y, z, w
// lanes), operation by operation in the order Eigen evaluates it (its SSE quaternion product,
// Geometry/arch/Geometry_SIMD.h, and normalize() as q / sqrt((x^2 + z^2) + (y^2 + w^2)), its
// packet sum), so that every lane gives rotate_orientation()'s bits (tests/test_contact_kernel.cpp
// compares them). q is turned in the lanes of `active` that spin; returns those lanes.
template <class L>
[[gnu::always_inline]] inline typename L::Mask turn_lanes(typename L::Real w0, typename L::Real w1,
                                                          typename L::Real w2, typename L::Real* q,
                                                          typename L::Mask active, double dt) {
  using R = typename L::Real;
  const auto k = [](double v) { return L::broadcast(v); };
  const R rate = L::sqrt((w0 * w0 + w1 * w1) + w2 * w2);
  const auto turning = lanes::both(active, rate != k(0.0));
  if (!L::any(turning)) return turning;
  const R a = k(0.5) * rate * k(dt);
  R sn, cs;
  lanes::sin_cos<L>(a, turning, sn, cs);
  const R f = sn / rate;
  const R ax = f * w0, ay = f * w1, az = f * w2, aw = cs;
  const R bx = q[0], by = q[1], bz = q[2], bw = q[3];
  R x = (aw * bx + ay * bz) - (az * by - ax * bw);
  R y = (aw * by + ay * bw) + (az * bx - ax * bz);
  R z = (aw * bz - ay * bx) + (az * bw + ax * by);
  R u = (aw * bw - ay * by) - (az * bz + ax * bx);
  const R norm2 = (x * x + z * z) + (y * y + u * u);
  const auto positive = norm2 > k(0.0);
  const R norm = L::sqrt(norm2);
  q[0] = L::select(turning, L::select(positive, x / norm, x), bx);
  q[1] = L::select(turning, L::select(positive, y / norm, y), by);
  q[2] = L::select(turning, L::select(positive, z / norm, z), bz);
  q[3] = L::select(turning, L::select(positive, u / norm, u), bw);
  return turning;
}

// turn_lanes() for the spheres rows[0..count), W at a time, gathered by row. The tail that
// does not fill a group goes through rotate_orientation() itself.
template <class L>
void rotate_orientations(Quat* orientation, const Vec3* spin, const Index* rows, std::size_t count, double dt) {
  using R = typename L::Real;
  constexpr int W = L::width;
  static_assert(sizeof(Quat) == 4 * sizeof(double), "the lanes gather Quat arrays as doubles");
  const double* w = reinterpret_cast<const double*>(spin);
  double* q = reinterpret_cast<double*>(orientation);
  const std::size_t groups = count / W;
  const auto turn = [&](std::size_t g) __attribute__((always_inline)) {
    const Index* ids = rows + g * W;
    const R w0 = L::gather(w, ids, 3, 0), w1 = L::gather(w, ids, 3, 1), w2 = L::gather(w, ids, 3, 2);
    R quat[4] = {L::gather(q, ids, 4, 0), L::gather(q, ids, 4, 1), L::gather(q, ids, 4, 2), L::gather(q, ids, 4, 3)};
    const unsigned m = L::bits(turn_lanes<L>(w0, w1, w2, quat, L::every(), dt));
    if (!m) return;
    alignas(64) double out[4][W];
    for (int c = 0; c < 4; ++c) L::store(out[c], quat[c]);
    for (int l = 0; l < W; ++l)
      if (m >> l & 1u)
        for (int c = 0; c < 4; ++c) q[4 * ids[l] + c] = out[c][l];
  };
  for (std::size_t g = 0; g < groups; ++g) turn(g);
  for (std::size_t r = groups * W; r < count; ++r) rotate_orientation(orientation[rows[r]], spin[rows[r]], dt);
}

// Geometry of a touching pair at centre offset d = x_j - x_i (minimum image) and distance
// |d| = dist, shared by the force pass and for_each_touching_load() so both see the same contact.
// arm_i, arm_j: distances from the centres to the contact point.
[[gnu::always_inline]] inline PairContact pair_contact(const Vec3& d, double dist, double ri, double rj,
                                                       const Vec3& vi, const Vec3& wi, const Vec3& vj,
                                                       const Vec3& wj, double inverse_mass_sum, double spring_dt) {
  PairContact c;
  ContactGeometry& g = c.g;
  const double rs = ri + rj;
  g.normal = d * (1.0 / dist);
  g.overlap = rs - dist;
  // Contact point in the middle of the overlap, so the arms add up to the distance.
  c.arm_i = ri - 0.5 * g.overlap;
  c.arm_j = rj - 0.5 * g.overlap;
  const Vec3 vrel = (vj - c.arm_j * wj.cross(g.normal)) - (vi + c.arm_i * wi.cross(g.normal));
  g.normal_velocity = vrel.dot(g.normal);
  g.step_normal_velocity = g.normal_velocity;
  g.tangential_velocity = vrel - g.normal_velocity * g.normal;
  g.radius_i = ri;
  g.radius_j = rj;
  g.effective_radius = ri * rj / rs;
  g.inverse_mass_sum = inverse_mass_sum;
  g.twist_angle = 0.5 * (wi + wj).dot(g.normal) * spring_dt;
  g.dt = spring_dt;
  return c;
}

}  // namespace

Simulation::Simulation(State state) : s_(std::move(state)) {
  law_ = make_contact_model(s_.config.contact);
  // The thread count stays local: the Simulation's own team runs its steps, and no
  // process-wide setting changes. Where OpenMP would grant fewer threads (inside a caller's
  // parallel region that allows no nested team, or under OMP_THREAD_LIMIT), the team has as many
  // as OpenMP would have given, so that a caller's limit holds.
  threads_ = static_cast<int>(s_.config.threads);
#ifdef _OPENMP
  if (omp_get_active_level() >= omp_get_max_active_levels()) threads_ = 1;
  threads_ = std::max(1, std::min(threads_, omp_get_thread_limit()));
#endif
  workers_ = OwnedTeam(threads_);
  team_ = TeamChooser(threads_);
  kernel_ = choose_simd_path(s_.config.kernel);
  validate_scene();
  Particles& p = s_.particles;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) s_.box.wrap_fully(p.position[i], p.image[i]);
  if (s_.step == 0 && s_.config.neighbor.sort) reorder(cell_order());
  inv_mass_.resize(n);
  for (std::size_t i = 0; i < n; ++i) inv_mass_[i] = p.is_kinematic(i) ? 0.0 : 1.0 / p.mass[i];

  damped_.assign(n, 0);
  if (s_.config.damping.viscous > 0.0) {
    const Particles::GroupList list = p.find_groups(s_.config.damping.groups);
    if (!list.unknown.empty())
      throw Error("damping.groups names group '" + list.unknown + "', which the scene does not have");
    const std::vector<int>& groups = list.groups;
    for (std::size_t i = 0; i < n; ++i)
      damped_[i] = !p.is_kinematic(i) &&
                   (groups.empty() || std::find(groups.begin(), groups.end(), p.group[i]) != groups.end());
  }
  s_.bonds.index_partners(n);
  s_.bonds.select_active(p);
  select_rotating();
  choose_time_step();
  prepare_kicks();
  if (std::visit([](const auto& law) { return law.damping.acts_on_release(); }, law_))
    step_velocity_.assign(n, Vec3::Zero());
  if (kernel_ != SimdPath::scalar) position_radius_.resize(n);
  // The stored contacts are looked up in every Verlet pair; the inner level then keeps them.
  build_neighbors(false);
  restore_history();
  if (inner_skin() < s_.config.neighbor.skin) {
    refresh_neighbors();
    refreshes_since_build_ = 0;  // not one of the list's own
  }
  if (!s_.forces_valid) refresh_forces();
  s_.forces_valid = true;
}

bool Simulation::sort_due() const {
  const NeighborSettings& n = s_.config.neighbor;
  return n.sort && n.sort_every > 0 && s_.step % n.sort_every == 0;
}

std::vector<Index> Simulation::cell_order() const {
  const Particles& p = s_.particles;
  const std::size_t n = p.size();
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, p.radius[i]);
  const double cell = 2.0 * rmax + s_.config.neighbor.skin;
  Vec3i dims;
  for (int a = 0; a < 3; ++a) dims[a] = std::max(1, cell_index(s_.box.edges[a] / cell, kMaxCellsPerAxis + 1));
  std::vector<std::int64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = cell_index(p.position[i][a] / s_.box.edges[a] * dims[a], dims[a]);
    key[i] = c[0] + dims[0] * (c[1] + static_cast<std::int64_t>(dims[1]) * c[2]);
  }
  std::vector<Index> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<Index>(i);
  std::sort(order.begin(), order.end(), [&](Index a, Index b) {
    return key[a] != key[b] ? key[a] < key[b] : p.id[a] < p.id[b];
  });
  return order;
}

namespace {
// A per-particle array in a new order; one the engine does not keep (empty) stays empty.
template <class T>
void reorder_kept(std::vector<T>& v, const std::vector<Index>& order) {
  if (!v.empty()) apply_order(v, order);
}
}  // namespace

// At step 0 this runs before the derived arrays exist; during a run it sits between the drift
// and the force pass, where step_velocity_ is live, and build_neighbors() must follow.
void Simulation::reorder(const std::vector<Index>& order) {
  const std::vector<Index> new_of_old = inverse_order(order);
  Particles& p = s_.particles;
  p.permute(order);
  s_.bonds.remap(new_of_old);
  if (!inv_mass_.empty()) s_.bonds.select_active(p);
  reorder_kept(inv_mass_, order);
  reorder_kept(damped_, order);
  // Permuted, not selected anew: select_rotating() reads the spins, which have moved on.
  reorder_kept(advance_spin_, order);
  reorder_kept(advance_orientation_, order);
  if (!advance_orientation_.empty()) list_orientation_rows();
  reorder_kept(velocity_kick_, order);
  reorder_kept(spin_kick_, order);
  reorder_kept(step_velocity_, order);
  if (!position_radius_.empty()) copy_position_radius(0, static_cast<Index>(p.size()));
  pairs_.renumber(new_of_old);
  wall_contacts_.renumber(new_of_old);
}

double contact_cutoff(const Particles& p, double skin) {
  double rmax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(p.flags[i] & kBondOnly)) rmax = std::max(rmax, p.radius[i]);
  return 2.0 * rmax + skin;
}

void Simulation::validate_scene() const {
  const Particles& p = s_.particles;
  const double cut = contact_cutoff(p, s_.config.neighbor.skin);
  static const char* axis = "xyz";
  for (int a = 0; a < 3; ++a)
    if (s_.box.periodic[a] && s_.box.edges[a] <= 2.0 * cut)
      throw Error(std::string("box edge ") + axis[a] + " = " + format_double(s_.box.edges[a]) +
                  " is periodic but not longer than twice the contact cutoff " + format_double(cut));
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!s_.box.contains(p.position[i]))
      throw Error(id_text(p, i) + " lies outside the box");
  for (std::size_t w = 0; w < s_.walls.size(); ++w)
    if (std::abs(s_.walls[w].normal.norm() - 1.0) > 1e-9)
      throw Error("wall '" + s_.walls[w].name + "' has a normal that is not a unit vector");
}

// A frictionless contact law exerts no torque (the tangential force is capped at mu fn = 0),
// so an unbonded sphere that does not spin now never will: skipping its spin and orientation
// update gives the same numbers as integrating them, for less work.
void Simulation::select_rotating() {
  const Particles& p = s_.particles;
  const ContactSettings& c = s_.config.contact;
  const bool contacts_torque = c.mu_static != 0.0 || c.mu_dynamic != 0.0 || !s_.config.skip_idle_rotations;
  const bool all_orientations = s_.config.orientations == "all";
  const std::size_t n = p.size();
  advance_spin_.assign(n, 0);
  advance_orientation_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Index k = static_cast<Index>(i);
    const bool spinning = p.angular_velocity[i].squaredNorm() > 0.0;
    advance_spin_[i] = p.rotates(k) && (contacts_torque || s_.bonds.has_bonds(k) || spinning);
    // Kinematic spheres turn with whatever spin their controller gives them.
    advance_orientation_[i] = !(p.flags[i] & kFixedOrientation) &&
                              (advance_spin_[i] || spinning || p.is_kinematic(k)) &&
                              (all_orientations || s_.bonds.has_bonds(k));
  }
  list_orientation_rows();
}

void Simulation::list_orientation_rows() {
  orientation_rows_.clear();
  for (std::size_t i = 0; i < advance_orientation_.size(); ++i)
    if (advance_orientation_[i]) orientation_rows_.push_back(static_cast<Index>(i));
}

namespace {
// The normal mode of a damped contact at dt_fraction 1: omega_n dt = 1.2 (0.12 at the default
// fraction), where an impact's restitution is within 0.5 % of e for e >= 0.3 with either
// damping scheme (tests/test_contact_damping.cpp, docs/accuracy.md).
constexpr double kDampedNormalStep = 1.2;
}  // namespace

void Simulation::choose_time_step() {
  const Particles& p = s_.particles;
  double m_min = std::numeric_limits<double>::infinity(), r_max = 0.0;
  bool rotating = false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.flags[i] & kBondOnly) continue;
    r_max = std::max(r_max, p.radius[i]);
    if (p.is_kinematic(i)) continue;
    m_min = std::min(m_min, p.mass[i]);
    rotating = rotating || p.rotates(i);
  }
  // Highest contact frequency: two of the lightest spheres on the stiffest contact. The
  // tangential mode also turns both spheres: 1/m_t = 2/m + 2 r^2/I = 7/m for solid spheres.
  double omega2 = 0.0, omega2_damped_normal = 0.0;
  if (std::isfinite(m_min) && r_max > 0.0) {
    const double max_overlap = s_.config.guard.max_overlap * r_max;
    std::visit(
        [&](const auto& law) {
          const double kn = law.normal.stiffness_bound(r_max, r_max, max_overlap);
          const double kt = law.tangential.stiffness.bound(r_max, r_max, max_overlap);
          omega2 = std::max(2.0 * kn, (rotating ? 7.0 : 2.0) * kt) / m_min;
          if (law.damping.beta > 0.0) omega2_damped_normal = 2.0 * kn / m_min;
        },
        law_);
  }
  for (std::size_t k = 0; k < s_.bonds.size(); ++k) {
    const Index a = s_.bonds.i[k], b = s_.bonds.j[k];
    const double inv = inv_mass_.empty() ? 0.0 : std::max(inv_mass_[a], inv_mass_[b]);
    const bool rot = p.rotates(a) || p.rotates(b);
    omega2 = std::max(omega2, std::max(2.0 * s_.bonds.kn[k], (rot ? 7.0 : 2.0) * s_.bonds.ks[k]) * inv);
  }
  // Velocity Verlet is stable for omega dt < 2.
  critical_dt_ = omega2 > 0.0 ? 2.0 / std::sqrt(omega2) : std::numeric_limits<double>::infinity();

  const TimeSettings& t = s_.config.time;
  if (t.dt > 0.0) {
    dt_ = t.dt;
  } else {
    if (!std::isfinite(critical_dt_))
      throw UsageError("time.dt must be given: nothing in the scene sets a critical time step");
    dt_ = t.dt_fraction * critical_dt_;
    // With contact damping the step also resolves the normal mode (kDampedNormalStep): the
    // default fraction 0.1 gives omega_n dt <= 0.12 by itself when the tangential mode sets the
    // critical step (kt near kn: 0.107); a frictionless or soft-shear scene takes a finer step.
    if (omega2_damped_normal > 0.0)
      dt_ = std::min(dt_, t.dt_fraction * kDampedNormalStep / std::sqrt(omega2_damped_normal));
  }
  if (dt_ > t.safety_fraction * critical_dt_ && !t.allow_unstable)
    throw UsageError("time step " + format_double(dt_) + " exceeds time.safety_fraction = " +
                     format_double(t.safety_fraction) + " of the critical step " +
                     format_double(critical_dt_) + "; set time.allow_unstable = true to run it anyway");
}

// The half-step factors of the kicks, dt/2 / m and dt/2 / I: the same numbers the kick would
// compute every step, computed once (dt is fixed for the life of the simulation).
void Simulation::prepare_kicks() {
  const Particles& p = s_.particles;
  const double half = 0.5 * dt_;
  velocity_kick_.assign(p.size(), 0.0);
  spin_kick_.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    velocity_kick_[i] = half * inv_mass_[i];
    if (advance_spin_[i]) spin_kick_[i] = half / p.inertia[i];
  }
}

PairList::TeamRun Simulation::list_team() {
  return [this](const std::function<void(int, int)>& pass) { run_team(*workers_, team_.size(), pass); };
}

double Simulation::inner_skin() const {
  const double fraction = s_.config.inner_skin;
  return fraction < 1.0 ? fraction * s_.config.neighbor.skin : std::numeric_limits<double>::infinity();
}

void Simulation::build_neighbors(bool inner_level) {
  const auto started = Clock::now();
  const Particles& p = s_.particles;
  // The inner level only where its refreshes come far enough apart to pay (a refresh costs
  // about a step, docs/performance.md), judged on the last Verlet list's life: the mean
  // spacing of its refreshes, or without an inner level its life times the fraction (the
  // displacements grow about linearly between collisions). The first list has the level.
  bool inner = inner_level;
  if (inner && verlet_built_at_ >= 0) {
    const auto life = static_cast<double>(s_.step - verlet_built_at_);
    const double spacing = pairs_.has_inner_level() ? life / static_cast<double>(refreshes_since_build_ + 1)
                                                    : life * s_.config.inner_skin;
    inner = spacing >= static_cast<double>(s_.config.inner_min_steps);
  }
  pairs_.build(
      p, s_.box, s_.config.neighbor.skin,
      [&](Index i, Index j) { return (p.is_kinematic(i) && p.is_kinematic(j)) || s_.bonds.bonded(i, j); },
      team_.size(), list_team(), inner ? inner_skin() : std::numeric_limits<double>::infinity());
  wall_contacts_.build(s_.walls, p, s_.config.neighbor.skin);
  wall_point_at_build_.clear();
  for (const auto& w : s_.walls) wall_point_at_build_.push_back(w.point);
  balance_row_blocks();
  verlet_built_at_ = s_.step;
  refreshes_since_build_ = 0;
  ++diag_.neighbor_builds;
  diag_.build_seconds += seconds_since(started);
}

void Simulation::refresh_neighbors() {
  const auto started = Clock::now();
  pairs_.refresh(s_.particles, s_.box, inner_skin(), team_.size(), list_team());
  balance_row_blocks();
  ++refreshes_since_build_;
  ++diag_.neighbor_refreshes;
  diag_.refresh_seconds += seconds_since(started);
}

// As many blocks as the team that runs the next step: the results do not depend on the block
// count, and one thread on one block skips the cross-block buffers altogether. Block t gets
// the share pair_split_.shares()[t] of the pairs (equal until the team has been timed; the
// shares outlast a hold on one thread, where the one block has all).
void Simulation::balance_row_blocks() {
  const Index n = static_cast<Index>(s_.particles.size());
  const double pairs = static_cast<double>(pairs_.pair_count());
  const int blocks = team_.size();
  pair_split_.fit(blocks);
  row_block_.assign(blocks + 1, n);
  row_block_[0] = 0;
  for (int t = 1; t < blocks; ++t) {
    const auto target = static_cast<Index>(pairs * pair_split_.share_before(t));
    const Index row = static_cast<Index>(std::lower_bound(pairs_.start.begin(), pairs_.start.end() - 1, target) -
                                         pairs_.start.begin());
    row_block_[t] = std::max(row_block_[t - 1], std::min(row, n));
  }
  list_cross_block_pairs();
  balance_drift_blocks();
}

// The drift's blocks: drift_split_.shares()[t] of the rows each, their boundaries on multiples
// of 8 so that the drift's lanes run full (each row drifts on its own: any split gives the
// same bits).
void Simulation::balance_drift_blocks() {
  const Index n = static_cast<Index>(s_.particles.size());
  const int blocks = team_.size();
  drift_split_.fit(blocks);
  drift_block_.assign(blocks + 1, n);
  drift_block_[0] = 0;
  for (int t = 1; t < blocks; ++t) {
    const Index row = static_cast<Index>(static_cast<double>(n) * drift_split_.share_before(t)) / 8 * 8;
    drift_block_[t] = std::clamp(row, drift_block_[t - 1], n);
  }
}

// The pairs whose partner lies in a later block, ascending: the members evaluate equal shares
// of them before the pair pass's barrier, whichever blocks they belong to (they cluster at the
// ends of a block: at its last rows and, across a periodic edge, its first).
void Simulation::list_cross_block_pairs() {
  cross_pairs_.clear();
  const int blocks = static_cast<int>(row_block_.size()) - 1;
  for (int blk = 0; blk + 1 < blocks; ++blk) {
    const Index b = row_block_[blk + 1];
    for (Index k = pairs_.first(row_block_[blk]); k < pairs_.first(b); ++k)
      if (pairs_.partner[k] >= b) cross_pairs_.push_back(k);
  }
  // By partner, then pair (cross_pairs_ ascends): a counting sort over the partners' rows, as
  // this runs at every new split (a stable sort of the pairs took 1 % of a 2-thread run).
  const Index* partner = pairs_.partner.data();
  incoming_.resize(cross_pairs_.size());
  incoming_at_.assign(s_.particles.size() + 1, 0);
  for (Index k : cross_pairs_) ++incoming_at_[partner[k] + 1];
  for (std::size_t i = 1; i < incoming_at_.size(); ++i) incoming_at_[i] += incoming_at_[i - 1];
  for (Index k : cross_pairs_) incoming_[incoming_at_[partner[k]]++] = k;
}

double Simulation::max_wall_travel() const {
  double travel = 0.0;
  for (std::size_t w = 0; w < s_.walls.size(); ++w)
    travel = std::max(travel, (s_.walls[w].point - wall_point_at_build_[w]).norm());
  return travel;
}

void Simulation::restore_history() {
  const Particles& p = s_.particles;
  std::map<std::pair<ParticleId, ParticleId>, std::size_t> by_ids;
  for (std::size_t c = 0; c < s_.contacts.size(); ++c) {
    const auto& r = s_.contacts[c];
    by_ids[{std::min(r.a, r.b), std::max(r.a, r.b)}] = c;
  }
  std::vector<char> used(s_.contacts.size(), 0);
  // Every touching pair is flagged, listed or not (an unlisted one starts with a fresh spring,
  // as the first force pass would give it): the walks outside the force pass trust the flags.
  for (Index i = 0; i < static_cast<Index>(p.size()); ++i) {
    for (Index k = pairs_.first(i); k < pairs_.last(i); ++k) {
      const Index j = pairs_.partner[k];
      const double rs = p.radius[i] + p.radius[j];
      // The list is new (this runs after the first build): every pair is fresh, not flagged.
      if (s_.box.min_image(p.position[j] - p.position[i]).squaredNorm() >= rs * rs) continue;
      pairs_.history.mark_touching(k);
      if (by_ids.empty()) continue;
      const ParticleId a = p.id[i], b = p.id[j];
      auto it = by_ids.find({std::min(a, b), std::max(a, b)});
      if (it == by_ids.end()) continue;
      const ContactRecord& r = s_.contacts[it->second];
      // A record stored with i and j swapped is seen from the other end.
      pairs_.history.set(k, r.a == a ? r.history : r.history.seen_from_other_end(), true);
      used[it->second] = 1;
    }
  }
  for (std::size_t c = 0; c < s_.contacts.size(); ++c)
    if (!used[c])
      throw Error("contact history names particles " + std::to_string(s_.contacts[c].a) + " and " +
                  std::to_string(s_.contacts[c].b) +
                  ", which do not touch (or are bonded, or both kinematic)");
  s_.contacts.clear();

  std::map<std::pair<int, ParticleId>, std::size_t> by_key;
  for (std::size_t c = 0; c < s_.wall_contacts.size(); ++c)
    by_key[{s_.wall_contacts[c].wall, s_.wall_contacts[c].particle}] = c;
  std::vector<char> wall_used(s_.wall_contacts.size(), 0);
  // A stored contact takes its history (stored contacts touch); as for the pairs, every other
  // wall contact that touches is flagged too, with a fresh spring.
  for (std::size_t k = 0; k < wall_contacts_.size(); ++k) {
    const Index i = wall_contacts_.particle[k];
    const auto it = by_key.find({wall_contacts_.wall[k], p.id[i]});
    if (it != by_key.end()) {
      wall_contacts_.history.set(k, s_.wall_contacts[it->second].history, true);
      wall_used[it->second] = 1;
    } else {
      const PlaneWall& w = s_.walls[wall_contacts_.wall[k]];
      if ((p.position[i] - w.point).dot(w.normal) < p.radius[i]) wall_contacts_.history.mark_touching(k);
    }
  }
  for (std::size_t c = 0; c < s_.wall_contacts.size(); ++c)
    if (!wall_used[c])
      throw Error("wall contact history names particle " + std::to_string(s_.wall_contacts[c].particle) +
                  ", which is not near wall " + std::to_string(s_.wall_contacts[c].wall));
  s_.wall_contacts.clear();
}

// Evaluates candidate pair k = (i, j) at the current positions: false if the spheres do not
// touch (a contact that just separated forgets its spring), else the force on i and the
// torques on i and j, and the overlap as a fraction of the smaller radius.
[[gnu::always_inline]] inline PairContact Simulation::row_contact(const RowParticle& row, Index j, const Vec3& d,
                                                                   double dist2, double spring_dt) const {
  const Particles& p = s_.particles;
  PairContact c = pair_contact(d, std::sqrt(dist2), row.r, p.radius[j], row.v, row.w, p.velocity[j],
                               p.angular_velocity[j], row.inv_m + inv_mass_[j], spring_dt);
  if (!step_velocity_.empty()) c.g.step_normal_velocity = (step_velocity_[j] - row.u).dot(c.g.normal);
  return c;
}

template <class Law>
Vec3 Simulation::release_force_on_i(const Law& law, const RowParticle& row, Index j, const Vec3& d, double dist2,
                                    double spring_dt) const {
  const ContactGeometry g = row_contact(row, j, d, dist2, spring_dt).g;
  return -law.release_force(g) * g.normal;
}

// Evaluates candidate pair k = (i, j) at the current positions: false if the spheres do not
// touch (a contact that just separated forgets its spring), else the force on i and the
// torques on i and j, and the overlap as a fraction of the smaller radius.
template <class Law>
[[gnu::always_inline]] inline bool Simulation::evaluate_pair(const Law& law, const RowParticle& row, Index k,
                                                              double spring_dt, PairContribution& out) {
  Particles& p = s_.particles;
  const Index j = pairs_.partner[k];
  const Vec3 d = s_.box.min_image(p.position[j] - row.x);
  const double ri = row.r, rj = p.radius[j], rs = ri + rj;
  const double dist2 = d.squaredNorm();
  if (dist2 >= rs * rs) {
    if (!pairs_.history.touching(k)) return false;
    pairs_.history.forget(k);
    if (step_velocity_.empty()) return false;
    // Just separated: the dashpot's share of this step (StepDashpot), central, no torque.
    out.force_on_i = release_force_on_i(law, row, j, d, dist2, spring_dt);
    out.torque_on_i = out.torque_on_j = Vec3::Zero();
    out.overlap_fraction = 0.0;
    released_[k] = 1;
    return true;
  }
  const PairContact c = row_contact(row, j, d, dist2, spring_dt);
  const ContactGeometry& g = c.g;
  const double ai = c.arm_i, aj = c.arm_j;
  const ContactForce cf = law.evaluate(g, pairs_.history[k]);
  const Vec3 arm_cross_f = g.normal.cross(cf.tangential_force);
  pairs_.history.mark_touching(k);
  out.force_on_i = cf.force_on_i;
  out.torque_on_i = ai * arm_cross_f;
  out.torque_on_j = aj * arm_cross_f;
  out.overlap_fraction = g.overlap / std::min(ri, rj);
  return true;
}

// The rows are split into blocks() contiguous blocks (balanced by pair count, fixed at the
// neighbour build). A pair whose partner lies in a later block is evaluated first into the
// pair buffers (by any member: they share these pairs out evenly); then each block starts its particles from those earlier-block contributions
// and scatters its own pairs in row order. Every particle thereby receives its contributions in
// the serial order (pairs where it is the partner by ascending row, then its own row), so the
// result is identical bit for bit whatever the thread count.
// The blocks are dealt round-robin over the team that runs the pass; neither their number nor
// their boundaries (balance_row_blocks, adapt_block_shares) change the result.
template <class Law, class BlockDone>
void Simulation::pair_pass(const Law& law, double spring_dt, int member, int team, LargestOverlap& largest,
                           const BlockDone& block_done) {
  Particles& p = s_.particles;
  const int blocks = static_cast<int>(row_block_.size()) - 1;
  {
    const auto track = [&](const PairContribution& c, Index k) { largest.offer(c.overlap_fraction, k); };
    PairContribution c;
    const bool alone = blocks == 1;  // one block: no pair has its partner in a later block
    const auto [from, to] = cross_share(member, team);
    for (std::size_t q = from; q < to; ++q) {
      const Index k = cross_pairs_[q];
      if (!evaluate_pair(law, row_particle(pairs_.row[k]), k, spring_dt, c)) continue;
      pairs_.force_on_i[k] = c.force_on_i;
      pairs_.torque_on_i[k] = c.torque_on_i;
      pairs_.torque_on_j[k] = c.torque_on_j;
      track(c, k);
    }
    if (team > 1) {
      workers_->meet();
    }
    for (int blk = member; blk < blocks; blk += team) {
      const Index a = row_block_[blk], b = row_block_[blk + 1];
      start_from_earlier_blocks(a, b, alone);
      for (Index i = a; i < b; ++i) {
        const RowParticle row = row_particle(i);
        for (Index k = pairs_.first(i); k < pairs_.last(i); ++k) {
          const Index j = pairs_.partner[k];
          if (j >= b) {  // evaluated above
            if (!buffered(k)) continue;
            p.force[i] += pairs_.force_on_i[k];
            p.torque[i] += pairs_.torque_on_i[k];
            continue;
          }
          if (!evaluate_pair(law, row, k, spring_dt, c)) continue;
          p.force[i] += c.force_on_i;
          p.torque[i] += c.torque_on_i;
          p.force[j] -= c.force_on_i;
          p.torque[j] += c.torque_on_j;
          track(c, k);
        }
      }
      block_done(a, b);
    }
  }
}

// The first additions of a block's rows [a, b): the pairs of earlier blocks where they are the
// partner, row by row and by ascending pair, from the buffers written before the barrier
// (alone: one block, there are none). Onto zero: the drift has zeroed the forces (drift_blocks);
// otherwise they are zeroed here.
void Simulation::start_from_earlier_blocks(Index a, Index b, bool alone) {
  Particles& p = s_.particles;
  if (!forces_zeroed_)
    for (Index i = a; i < b; ++i) p.force[i] = p.torque[i] = Vec3::Zero();
  if (alone) return;
  const Index* partner = pairs_.partner.data();
  const auto first = std::lower_bound(incoming_.begin(), incoming_.end(), a,
                                      [&](Index k, Index row) { return partner[k] < row; });
  for (auto q = first; q != incoming_.end() && partner[*q] < b; ++q) {
    const Index k = *q, i = partner[k];
    if (!buffered(k)) continue;
    p.force[i] -= pairs_.force_on_i[k];
    p.torque[i] += pairs_.torque_on_j[k];
  }
}

void Simulation::note_largest_overlap(double fraction, Index pair) {
  max_overlap_ = fraction;
  overlap_i_ = overlap_j_ = -1;
  if (pair >= 0) {
    overlap_j_ = pairs_.partner[pair];
    overlap_i_ = static_cast<Index>(std::upper_bound(pairs_.start.begin(), pairs_.start.end(), pair) -
                                    pairs_.start.begin() - 1);
  }
}

LaneSources Simulation::lane_sources(const ContactHistory* history) const {
  const Particles& p = s_.particles;
  return {reinterpret_cast<const double*>(p.velocity.data()), reinterpret_cast<const double*>(p.angular_velocity.data()),
          reinterpret_cast<const double*>(history),
          step_velocity_.empty() ? nullptr : reinterpret_cast<const double*>(step_velocity_.data()), inv_mass_.data()};
}

// pair_pass() with the law in lanes: the filter walks the candidates exactly as pair_pass does
// and collects the touching pairs (no branch on touching: each candidate is written to the
// next free slot, which advances only if it touches) into a chunk of W; a full chunk goes
// through the lanes at once, and its results are added in the chunk's order, which is the
// walk order. Every particle therefore receives the same additions in the same order as in
// pair_pass(), and the law gives the same bits in a lane as in the scalar code.
// How many pairs ahead the vector filter prefetches partners (about four rows of 3 to 7).
constexpr Index kPrefetchPairs = 24;

template <class L, class Law, class BlockDone>
void Simulation::pair_pass_lanes(const Law& law, const LaneLaw& lane_form, double spring_dt, int member, int team,
                                 LargestOverlap& largest, const BlockDone& block_done) {
  constexpr int W = L::width;
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "the lanes gather Vec3 arrays as doubles");
  Particles& p = s_.particles;
  // A damped law keeps the velocities at the step (lane_form.damped implies them).
  const bool releases = !step_velocity_.empty();
  const LaneSources src = lane_sources(pairs_.history.data());
  const int blocks = static_cast<int>(row_block_.size()) - 1;
  {
    // Local copies: the pass's stores (bytes among them) could otherwise alias them.
    const Box box = s_.box;
    const PositionRadius* xr = position_radius_.data();
    const Index* partner = pairs_.partner.data();
    std::uint8_t* touching = pairs_.history.touching_data();
    ContactHistory* history = pairs_.history.data();
    ContactChunk<W> chunk;
    LaneResults<W> r;
    // The chunk's lanes that offer_overlap() would look at, with the largest fraction before
    // the chunk: it only grows along the chunk, so a lane left out would be refused there too.
    // One vector test instead of a test per contact (2 % of a one-thread step).
    const auto may_be_largest = [&] {
      using R = typename L::Real;
      const R threshold = L::broadcast(largest.fraction) * L::load(r.min_radius) * L::broadcast(1.0 - 1e-12);
      return L::bits(L::load(r.overlap) >= threshold);
    };
    const auto track = [&](unsigned candidates, int c, Index k) {
      if (candidates >> c & 1u) largest.offer_overlap(r.overlap[c], r.min_radius[c], k);
    };
    std::uint8_t* released = releases ? released_.data() : nullptr;
#ifdef GOUGE_VECTOR_FILTER
    const FilterSources filter{reinterpret_cast<const double*>(xr), partner, pairs_.row.data(), touching, released,
                               {box.edges[0], box.edges[1], box.edges[2]},
                               {box.periodic[0], box.periodic[1], box.periodic[2]}};
#endif
    // Pair k = (i, j) into the next free slot, kept only if the spheres touch; a pair that has
    // just separated forgets its spring (as in evaluate_pair). With a dashpot such a pair
    // still has a force this step (rare, scalar): it is put in the pair buffers and true is
    // returned, so that the caller adds it in its place in the walk.
    const auto offer = [&](Index i, const Vec3& xi, double ri, Index k, Index j) {
      const PositionRadius& sj = xr[j];
      const Vec3 d = box.min_image(Vec3(sj.x, sj.y, sj.z) - xi);
      const double rs = ri + sj.r;
      const double dist2 = d.squaredNorm();
      const std::uint8_t touch = dist2 < rs * rs;
      const bool separates = touching[k] > touch;
      touching[k] = touch;
      const int c = chunk.count;
      chunk.i[c] = i, chunk.j[c] = j, chunk.pair[c] = k, chunk.buffered[c] = 0;
      chunk.dx[c] = d[0], chunk.dy[c] = d[1], chunk.dz[c] = d[2], chunk.dist2[c] = dist2;
      chunk.ri[c] = ri, chunk.rj[c] = sj.r;
      chunk.count = c + touch;
      if (!separates) return false;
      pairs_.history.forget(k);
      if (!releases) return false;
      pairs_.force_on_i[k] = release_force_on_i(law, row_particle(i), j, d, dist2, spring_dt);
      pairs_.torque_on_i[k] = pairs_.torque_on_j[k] = Vec3::Zero();
      released[k] = 1;
      return true;
    };
    // The partners' records a few rows ahead: the filter's loads are indirect, which
    // the hardware prefetcher cannot follow, and each candidate's test waits on its load.
    const auto prefetch_partner = [&](Index j) {
      __builtin_prefetch(&xr[j]);
      __builtin_prefetch(&p.velocity[j]);
      __builtin_prefetch(&p.angular_velocity[j]);
      if (releases) __builtin_prefetch(&step_velocity_[j]);
    };
    // A pair evaluated in the cross-block phase, kept (if it touches, or has just released)
    // for its place in the walk.
    const auto offer_buffered = [&](Index i, Index k, Index j) {
      const int c = chunk.count;
      chunk.i[c] = i, chunk.j[c] = j, chunk.pair[c] = k, chunk.buffered[c] = 1;
      chunk.dx[c] = 1.0, chunk.dy[c] = 0.0, chunk.dz[c] = 0.0, chunk.dist2[c] = 1.0;
      chunk.ri[c] = chunk.rj[c] = 1.0;
      chunk.count = c + (touching[k] | (releases && released[k]));
    };
    // A block's own pair that has just released: the chunk so far first, then its force
    // (torques of zero, added as evaluate_pair's are).
    const auto add_release = [&](Index i, Index k, Index j) {
      p.force[i] += pairs_.force_on_i[k];
      p.torque[i] += pairs_.torque_on_i[k];
      p.force[j] -= pairs_.force_on_i[k];
      p.torque[j] += pairs_.torque_on_j[k];
    };
    const auto keep_spring = [&](int c, Index k) {
      history[k].spring = Vec3(r.sx[c], r.sy[c], r.sz[c]);
      history[k].sliding = r.sliding[c] != 0.0;
    };
    // Cross-block pairs: results into the pair buffers.
    const auto buffer_results = [&] {
      const unsigned candidates = may_be_largest();
      for (int c = 0; c < chunk.count; ++c) {
        const Index k = chunk.pair[c];
        pairs_.force_on_i[k] = Vec3(r.fx[c], r.fy[c], r.fz[c]);
        pairs_.torque_on_i[k] = Vec3(r.tix[c], r.tiy[c], r.tiz[c]);
        pairs_.torque_on_j[k] = Vec3(r.tjx[c], r.tjy[c], r.tjz[c]);
        keep_spring(c, k);
        track(candidates, c, k);
      }
    };
    // A block's own pairs: results straight into both particles, buffered ones into i.
    // The row's force and torque are summed in registers while the chunk stays on one row (the
    // same additions in the same order: no partner of a row is the row itself), which spares a
    // store-to-load round trip per contact.
    const auto add_results = [&] {
      Index row = chunk.i[0];
      Vec3 force_i = p.force[row], torque_i = p.torque[row];
      const unsigned candidates = may_be_largest();
      for (int c = 0; c < chunk.count; ++c) {
        const Index k = chunk.pair[c], i = chunk.i[c];
        if (i != row) {
          p.force[row] = force_i, p.torque[row] = torque_i;
          row = i, force_i = p.force[i], torque_i = p.torque[i];
        }
        if (chunk.buffered[c]) {
          force_i += pairs_.force_on_i[k];
          torque_i += pairs_.torque_on_i[k];
          continue;
        }
        const Index j = chunk.j[c];
        const Vec3 f(r.fx[c], r.fy[c], r.fz[c]);
        force_i += f;
        torque_i += Vec3(r.tix[c], r.tiy[c], r.tiz[c]);
        p.force[j] -= f;
        p.torque[j] += Vec3(r.tjx[c], r.tjy[c], r.tjz[c]);
        keep_spring(c, k);
        track(candidates, c, k);
      }
      p.force[row] = force_i, p.torque[row] = torque_i;
    };
    const auto run_chunk = [&](const auto& use_results) {
      if (chunk.count == 0) return;
      chunk.pad();
      contact_lanes<L>(lane_form, chunk, src, spring_dt, r);
      use_results();
      chunk.count = 0;
    };
    // A chunk of W pairs or more (the vector filter appends up to W at once): the first W
    // through the lanes, the rest kept for the next.
    [[maybe_unused]] const auto run_full_chunk = [&] {
      const int filled = chunk.count;
      chunk.count = W;
      contact_lanes<L>(lane_form, chunk, src, spring_dt, r);
      add_results();
      chunk.count = filled;
      chunk.drop_front();
    };
    // One of a block's own candidates through the scalar filter (rows [a, b)).
    const auto offer_one = [&](Index i, Index k, Index b) {
      const Index j = partner[k];
      if (j >= b) {
        offer_buffered(i, k, j);
      } else if (offer(i, Vec3(xr[i].x, xr[i].y, xr[i].z), xr[i].r, k, j)) {
        run_chunk(add_results);
        add_release(i, k, j);
      }
      if (chunk.count == W) run_chunk(add_results);
    };

    const bool alone = blocks == 1;  // one block: no pair has its partner in a later block
    const auto [from, to] = cross_share(member, team);
    for (std::size_t q = from; q < to; ++q) {
      const Index k = cross_pairs_[q], i = pairs_.row[k];
      offer(i, Vec3(xr[i].x, xr[i].y, xr[i].z), xr[i].r, k, partner[k]);  // a release is already in the buffers
      if (chunk.count == W) run_chunk(buffer_results);
    }
    run_chunk(buffer_results);
    if (team > 1) {
      workers_->meet();
    }
    for (int blk = member; blk < blocks; blk += team) {
      const Index a = row_block_[blk], b = row_block_[blk + 1];
      start_from_earlier_blocks(a, b, alone);
      // The lanes exist only with AVX2, which has the vector filter.
#ifdef GOUGE_VECTOR_FILTER
      {
        // The block's candidates W at a time, in pair order; a group in which a contact has
        // just separated goes through the scalar filter pair by pair.
        const Index* row = pairs_.row.data();
        const Index end = pairs_.first(b);
        const Index prefetch_end = std::min<Index>(end, static_cast<Index>(pairs_.pair_count()));
        for (Index k0 = pairs_.first(a); k0 < end; k0 += W) {
          const int count = static_cast<int>(std::min<Index>(W, end - k0));
          for (Index k = k0 + kPrefetchPairs; k < std::min(k0 + kPrefetchPairs + W, prefetch_end); ++k)
            prefetch_partner(partner[k]);
          if (!filter_candidates(L{}, filter, k0, count, b, chunk))
            for (Index k = k0; k < k0 + count; ++k) offer_one(row[k], k, b);
          if (chunk.count >= W) run_full_chunk();
        }
      }
#endif
      run_chunk(add_results);
      block_done(a, b);
    }
  }
}

// wall_block() with the law in lanes: the touching contacts of the block's rows go through
// wall_lanes() W at a time, and their results are added in contact order, as wall_block()
// adds them (a contact that has just ended, whose dashpot share is scalar, first runs the
// contacts before it).
template <class L, class Law>
void Simulation::wall_block_lanes(const Law& law, const LaneLaw& lane_form, double spring_dt, Index a, Index b,
                                  LargestOverlap& largest) {
  constexpr int W = L::width;
  Particles& p = s_.particles;
  const LaneSources src = lane_sources(wall_contacts_.history.data());
  WallChunk<W> chunk;
  LaneResults<W> r;
  const auto run_chunk = [&] {
    if (chunk.count == 0) return;
    chunk.pad();
    wall_lanes<L>(lane_form, chunk, src, spring_dt, r);
    for (int c = 0; c < chunk.count; ++c) {
      const Index k = chunk.contact[c], i = chunk.i[c];
      const Vec3 f(r.fx[c], r.fy[c], r.fz[c]);
      p.force[i] += f;
      p.torque[i] += Vec3(r.tix[c], r.tiy[c], r.tiz[c]);
      wall_contacts_.force_on_particle[k] = f;
      wall_contacts_.normal_force[k] = r.normal_force[c];
      ContactHistory& h = wall_contacts_.history[k];
      h.spring = Vec3(r.sx[c], r.sy[c], r.sz[c]);
      h.sliding = r.sliding[c] != 0.0;
      largest.offer_overlap(r.overlap[c], r.min_radius[c], k);
    }
    chunk.count = 0;
  };
  for_each_wall_contact_of(a, b, [&](std::size_t k, Index i, const PlaneWall& w, double ri, double gap) {
    if (gap >= ri) {  // apart: as wall_block(), in its place in the order when it adds a force
      const bool releases = wall_contacts_.history.touching(k) && !step_velocity_.empty();
      if (releases) run_chunk();
      wall_contact_apart(law, spring_dt, k, gap, releases);
      return;
    }
    wall_contacts_.history.mark_touching(k);
    const int c = chunk.count++;
    chunk.contact[c] = static_cast<std::int32_t>(k), chunk.i[c] = i, chunk.radius[c] = ri, chunk.gap[c] = gap;
    chunk.nx[c] = w.normal[0], chunk.ny[c] = w.normal[1], chunk.nz[c] = w.normal[2];
    chunk.ux[c] = w.velocity[0], chunk.uy[c] = w.velocity[1], chunk.uz[c] = w.velocity[2];
    if (chunk.count == W) run_chunk();
  });
  run_chunk();
}

// The geometry of wall contact k, whose sphere's centre is `gap` from the plane: the contact
// point lies on the plane, the wall moves and does not turn.
ContactGeometry Simulation::wall_geometry(std::size_t k, double gap, double spring_dt) const {
  const Particles& p = s_.particles;
  const Index i = wall_contacts_.particle[k];
  const PlaneWall& w = s_.walls[wall_contacts_.wall[k]];
  const double ri = p.radius[i];
  ContactGeometry g;
  g.normal = -w.normal;
  g.overlap = ri - gap;
  const double arm = gap;
  const Vec3 vrel = w.velocity - (p.velocity[i] + arm * p.angular_velocity[i].cross(g.normal));
  g.normal_velocity = vrel.dot(g.normal);
  g.step_normal_velocity =
      step_velocity_.empty() ? g.normal_velocity : (w.velocity - step_velocity_[i]).dot(g.normal);
  g.tangential_velocity = vrel - g.normal_velocity * g.normal;
  g.radius_i = g.radius_j = ri;
  g.effective_radius = ri;
  g.inverse_mass_sum = inv_mass_[i];
  g.twist_angle = 0.0;
  g.dt = spring_dt;
  return g;
}

// Wall contact k with its sphere apart from the plane: it forgets its history; one that has
// just separated (`releases`) still applies the dashpot's share of this step (StepDashpot).
template <class Law>
void Simulation::wall_contact_apart(const Law& law, double spring_dt, std::size_t k, double gap, bool releases) {
  wall_contacts_.history.forget(k);
  wall_contacts_.normal_force[k] = 0.0;
  wall_contacts_.force_on_particle[k] = Vec3::Zero();
  if (!releases) return;
  const ContactGeometry g = wall_geometry(k, gap, spring_dt);
  wall_contacts_.force_on_particle[k] = -law.release_force(g) * g.normal;
  s_.particles.force[wall_contacts_.particle[k]] += wall_contacts_.force_on_particle[k];
}

template <class Visit>
void Simulation::for_each_wall_contact_of(Index a, Index b, const Visit& visit) {
  const Particles& p = s_.particles;
  for (std::size_t k = 0; k < wall_contacts_.size(); ++k) {
    const Index i = wall_contacts_.particle[k];
    if (i < a || i >= b) continue;
    const PlaneWall& w = s_.walls[wall_contacts_.wall[k]];
    visit(k, i, w, p.radius[i], (p.position[i] - w.point).dot(w.normal));
  }
}

template <class Law>
void Simulation::wall_block(const Law& law, double spring_dt, Index a, Index b, LargestOverlap& largest) {
  Particles& p = s_.particles;
  for_each_wall_contact_of(a, b, [&](std::size_t k, Index i, const PlaneWall&, double ri, double gap) {
    if (gap >= ri) {
      wall_contact_apart(law, spring_dt, k, gap, wall_contacts_.history.touching(k) && !step_velocity_.empty());
      return;
    }
    const ContactGeometry g = wall_geometry(k, gap, spring_dt);
    wall_contacts_.history.mark_touching(k);
    const ContactForce cf = law.evaluate(g, wall_contacts_.history[k]);
    p.force[i] += cf.force_on_i;
    p.torque[i] += gap * g.normal.cross(cf.tangential_force);  // the arm: the point lies on the plane
    wall_contacts_.force_on_particle[k] = cf.force_on_i;
    wall_contacts_.normal_force[k] = cf.normal_force;
    largest.offer_overlap(g.overlap, ri, static_cast<Index>(k));
  });
}

// One team run for every force: the members first compute their share of the bond
// loads and the cross-block pairs, meet at the pair pass's barrier, then each finishes its own
// blocks one at a time: own pairs, wall contacts, bond loads, finish(). Every particle's force
// is complete when its block is done (its contributions from earlier blocks came through the
// buffers before the barrier), so finish() needs no second barrier. The additions into each
// particle are those of a serial pass in the same order (pairs, walls, bonds), so the result
// does not depend on the team.
template <class Finish>
void Simulation::compute_forces(double spring_dt, const Finish& finish, Clock::time_point started) {
  Particles& p = s_.particles;
  // With one block the bonds add straight into the particles (lanes); with more, through the
  // buffers of BondTable::compute_loads, whatever the team.
  const bool buffered_bonds = row_block_.size() > 2;
  LargestOverlap pair_overlap, wall_overlap;
  std::vector<LargestOverlap> pairs_by_member(team_.size()), walls_by_member(team_.size());
  member_done_.resize(team_.size());
  // Pairs that separated in this pass but still carry a dashpot force (evaluate_pair). Read
  // only for pairs across a block edge: on one block the flags of earlier passes may stay.
  if (!step_velocity_.empty()) {
    if (row_block_.size() > 2)
      released_.assign(pairs_.partner.size(), 0);
    else
      released_.resize(pairs_.partner.size());
  }
  std::visit(
      [&](const auto& law) {
        LaneLaw lane_form;
        const bool use_lanes = kernel_ != SimdPath::scalar && lane_law(law, lane_form);
        const auto pass = [&](int member, int team) {
          // On the member's own stack until the end: the members' slots share a cache line.
          LargestOverlap pairs_seen, walls_seen;
          if (buffered_bonds) s_.bonds.compute_loads(p, s_.box, member, team, kernel_);
          const auto block_done = [&](Index a, Index b) {
            by_path(
                kernel_, use_lanes,
                [&](auto lane) { wall_block_lanes<decltype(lane)>(law, lane_form, spring_dt, a, b, walls_seen); },
                [&] { wall_block(law, spring_dt, a, b, walls_seen); });
            if (buffered_bonds)
              s_.bonds.add_loads(p, a, b);
            else
              s_.bonds.accumulate(p, s_.box, kernel_);
            finish(a, b);
          };
          by_path(
              kernel_, use_lanes,
              [&](auto lane) {
                pair_pass_lanes<decltype(lane)>(law, lane_form, spring_dt, member, team, pairs_seen, block_done);
              },
              [&] { pair_pass(law, spring_dt, member, team, pairs_seen, block_done); });
          pairs_by_member[member] = pairs_seen;
          walls_by_member[member] = walls_seen;
          if (team > 1) member_done_[member] = seconds_since(started);
        };
        run_team(*workers_, team_.size(), pass);
      },
      law_);
  forces_zeroed_ = false;
  // The order of the merges does not matter: ties go to the smaller index.
  for (std::size_t m = 0; m < pairs_by_member.size(); ++m) {
    pair_overlap.merge(pairs_by_member[m]);
    wall_overlap.merge(walls_by_member[m]);
  }
  // The walls' totals in contact order, as a serial pass adds them.
  for (auto& w : s_.walls) w.force = Vec3::Zero();
  // force_on_particle is zero where nothing acts, and holds the dashpot share of a contact
  // that just ended (wall_block), which is no longer touching.
  for (std::size_t k = 0; k < wall_contacts_.size(); ++k)
    s_.walls[wall_contacts_.wall[k]].force -= wall_contacts_.force_on_particle[k];
  note_largest_overlap(pair_overlap.fraction, pair_overlap.at);
  // A wall contact counts only where it exceeds every pair (the serial pass ran walls second).
  if (wall_overlap.at >= 0 && wall_overlap.fraction > max_overlap_) {
    max_overlap_ = wall_overlap.fraction;
    overlap_i_ = wall_contacts_.particle[wall_overlap.at];
    overlap_j_ = -1;
  }
}

inline void Simulation::add_body_forces(Index i, bool gravity) {
  Particles& p = s_.particles;
  if (p.is_kinematic(i)) return;
  if (gravity) p.force[i] += p.mass[i] * s_.config.gravity;
  if (damped_[i]) {
    const double nu = s_.config.damping.viscous;
    p.force[i] -= nu * p.mass[i] * p.velocity[i];
    p.torque[i] -= nu * p.inertia[i] * p.angular_velocity[i];
  }
}

void Simulation::refresh_forces() {
  if (!position_radius_.empty()) copy_position_radius(0, static_cast<Index>(s_.particles.size()));
  const bool gravity = s_.config.gravity.squaredNorm() > 0.0;
  const bool body_forces = gravity || s_.config.damping.viscous > 0.0;
  forces_zeroed_ = false;  // whatever an interrupted step left: no drift has run since
  compute_forces(0.0, [&](Index a, Index b) {
    if (body_forces)
      for (Index i = a; i < b; ++i) add_body_forces(i, gravity);
  });
  check_overlap();
}

void Simulation::for_each_touching_load(
    const std::function<void(const ContactView&, const ContactLoad&)>& visit) const {
  const Particles& p = s_.particles;
  std::visit(
      [&](const auto& law) {
        for_each_touching([&](const ContactView& v) {
          const Index i = v.i, j = v.j;
          const PairContact c =
              pair_contact(v.branch, v.branch.norm(), p.radius[i], p.radius[j], p.velocity[i],
                           p.angular_velocity[i], p.velocity[j], p.angular_velocity[j], inv_mass_[i] + inv_mass_[j], 0.0);
          ContactHistory spring = v.history;  // a copy: the stored spring stays as it is
          const ContactForce cf = law.evaluate(c.g, spring);
          ContactLoad load;
          load.normal = c.g.normal;
          load.contact_point = p.position[i] + c.arm_i * c.g.normal;
          load.normal_force = cf.normal_force;
          load.tangential_force = cf.tangential_force;
          visit(v, load);
        });
      },
      law_);
}

void Simulation::check_overlap() const {
  if (max_overlap_ <= s_.config.guard.max_overlap) return;
  const Particles& p = s_.particles;
  std::string who = id_text(p, overlap_i_);
  who += overlap_j_ >= 0 ? " and particle id " + std::to_string(p.id[overlap_j_]) : " and a wall";
  throw SimulationError("step " + std::to_string(s_.step) + ": overlap of " + who + " is " +
                        format_double(max_overlap_) + " of the smaller radius, above guard.max_overlap = " +
                        format_double(s_.config.guard.max_overlap));
}

#ifdef __AVX2__
// The drift of drift_blocks() for the rows [a, a + W * groups), W at a time, with its
// arithmetic (kicks, step velocity, drift, Box::wrap and the displacement since the build as
// selects); the rare row that crosses a periodic edge counts its image in scalar code.
template <class L>
void Simulation::drift_rows_lanes(Index a, Index groups, Index& escaped, double& moved2) {
  using R = typename L::Real;
  using Mask = typename L::Mask;
  constexpr int W = L::width;
  Particles& p = s_.particles;
  const Box& box = s_.box;
  const auto k = [](double v) { return L::broadcast(v); };
  const auto flat = [](std::vector<Vec3>& v) { return reinterpret_cast<double*>(v.data()); };
  const std::vector<Vec3>& reference = pairs_.reference_positions();
  const bool have_reference = reference.size() == p.size();
  const bool predict_velocity = !step_velocity_.empty();
  R farthest = k(moved2);
  for (Index g = 0; g < groups; ++g) {
    const Index i = a + W * g;
    const Mask moving = lanes::negate(L::bytes_have(&p.flags[i], kKinematic));
    const Mask spinning = lanes::both(moving, L::bytes_have(&advance_spin_[i], 1));
    const R kick = L::load(&velocity_kick_[i]), spin_kick = L::load(&spin_kick_[i]);
    R v[3], f[3], w[3], t[3], x[3];
    L::load_xyz(flat(p.velocity) + 3 * i, v);
    L::load_xyz(flat(p.force) + 3 * i, f);
    L::load_xyz(flat(p.angular_velocity) + 3 * i, w);
    L::load_xyz(flat(p.torque) + 3 * i, t);
    L::load_xyz(flat(p.position) + 3 * i, x);
    const R zero[3] = {k(0.0), k(0.0), k(0.0)};
    L::store_xyz(flat(p.force) + 3 * i, zero);
    L::store_xyz(flat(p.torque) + 3 * i, zero);
    Mask up[3] = {L::none(), L::none(), L::none()}, down[3] = {L::none(), L::none(), L::none()};  // up: crossed the upper edge
    Mask outside = L::none();
    for (int c = 0; c < 3; ++c) {
      v[c] = L::select(moving, v[c] + kick * f[c], v[c]);
      w[c] = L::select(spinning, w[c] + spin_kick * t[c], w[c]);
    }
    if (predict_velocity) {
      R u[3];
      for (int c = 0; c < 3; ++c) u[c] = v[c] + kick * f[c];
      L::store_xyz(flat(step_velocity_) + 3 * i, u);
    }
    for (int c = 0; c < 3; ++c) {
      x[c] = x[c] + k(dt_) * v[c];
      const R edge = k(box.edges[c]);
      if (box.periodic[c]) {
        up[c] = x[c] >= edge;
        down[c] = lanes::both(lanes::negate(up[c]), x[c] < k(0.0));
        x[c] = L::select(up[c], x[c] - edge, L::select(down[c], x[c] + edge, x[c]));
        const R largest = k(std::numeric_limits<double>::max());
        outside = lanes::either(outside, lanes::negate(lanes::both(x[c] <= largest, k(-std::numeric_limits<double>::max()) <= x[c])));
      } else {
        outside = lanes::either(outside, lanes::negate(lanes::both(x[c] >= k(0.0), x[c] <= edge)));
      }
    }
    L::store_xyz(flat(p.velocity) + 3 * i, v);
    L::store_xyz(flat(p.angular_velocity) + 3 * i, w);
    L::store_xyz(flat(p.position) + 3 * i, x);
    // The orientations turn with the new spins while they are in registers (rotate_orientations
    // would gather them again; a record's lanes that do not turn are stored back unchanged).
    if (const Mask turns = L::bytes_have(&advance_orientation_[i], 1); L::any(turns)) {
      double* q = reinterpret_cast<double*>(&p.orientation[i]);
      R quat[4];
      L::load_records4(q, quat);
      if (L::any(turn_lanes<L>(w[0], w[1], w[2], quat, turns, dt_))) L::store_records4(q, quat);
    }
    for (int c = 0; c < 3; ++c) {
      for (unsigned m = L::bits(up[c]); m; m &= m - 1) ++p.image[i + __builtin_ctz(m)][c];
      for (unsigned m = L::bits(down[c]); m; m &= m - 1) --p.image[i + __builtin_ctz(m)][c];
    }
    if (!position_radius_.empty()) {
      const R record[4] = {x[0], x[1], x[2], L::load(&p.radius[i])};
      L::store_records4(reinterpret_cast<double*>(&position_radius_[i]), record);
    }
    if (L::any(outside)) escaped = std::max(escaped, i + 31 - __builtin_clz(L::bits(outside)));
    if (have_reference) {
      R ref[3], d[3];
      L::load_xyz(reinterpret_cast<const double*>(reference.data()) + 3 * i, ref);
      for (int c = 0; c < 3; ++c) {
        d[c] = x[c] - ref[c];
        if (box.periodic[c]) d[c] = lanes::min_image<L>(d[c], box.edges[c]);
      }
      const R d2 = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
      farthest = L::select(farthest < d2, d2, farthest);  // std::max(farthest, d2)
    }
  }
  alignas(64) double lanes_of[W];
  L::store(lanes_of, farthest);
  for (double d2 : lanes_of) moved2 = std::max(moved2, d2);
}
#endif

void Simulation::drift_blocks(int member, int team, Index& escaped, double& moved2) {
  Particles& p = s_.particles;
  const double dt = dt_;
  const bool lane_rotations = kernel_ != SimdPath::scalar;
  const bool keep_records = !position_radius_.empty();
  const std::vector<Vec3>& reference = pairs_.reference_positions();
  const bool have_reference = reference.size() == p.size();
  const bool predict_velocity = !step_velocity_.empty();
  const int blocks = static_cast<int>(drift_block_.size()) - 1;
  for (int blk = member; blk < blocks; blk += team) {
    const Index a = drift_block_[blk], b = drift_block_[blk + 1];
    Index tail = a;  // the rows from here on take the scalar drift (and rotate_orientations)
#ifdef __AVX2__
    by_path(
        kernel_, keep_records,
        [&](auto lane) {
          constexpr Index W = decltype(lane)::width;
          drift_rows_lanes<decltype(lane)>(a, (b - a) / W, escaped, moved2);
          tail = a + (b - a) / W * W;
        },
        [] {});
#endif
    for (Index i = tail; i < b; ++i) {
      if (!p.is_kinematic(i)) {
        p.velocity[i] += velocity_kick_[i] * p.force[i];
        if (advance_spin_[i]) p.angular_velocity[i] += spin_kick_[i] * p.torque[i];
      }
      if (predict_velocity) step_velocity_[i] = p.velocity[i] + velocity_kick_[i] * p.force[i];
      p.force[i] = p.torque[i] = Vec3::Zero();
      p.position[i] += dt * p.velocity[i];
      if (!lane_rotations && advance_orientation_[i]) rotate_orientation(p.orientation[i], p.angular_velocity[i], dt);
      s_.box.wrap(p.position[i], p.image[i]);
      if (keep_records) copy_position_radius(i, i + 1);
      if (!s_.box.contains(p.position[i])) escaped = std::max(escaped, i);
      if (have_reference) moved2 = std::max(moved2, s_.box.min_image(p.position[i] - reference[i]).squaredNorm());
    }
    // Each orientation depends only on its own sphere's new spin, so the lanes may turn those
    // the drift's lanes did not after the loop, in groups of the block's rows (every lane gives
    // the scalar bits).
    const Index* rows = orientation_rows_.data();
    const std::size_t first = std::lower_bound(rows, rows + orientation_rows_.size(), tail) - rows;
    const std::size_t end = std::lower_bound(rows, rows + orientation_rows_.size(), b) - rows;
    by_path(
        kernel_, lane_rotations,
        [&](auto lane) {
          rotate_orientations<decltype(lane)>(p.orientation.data(), p.angular_velocity.data(), rows + first,
                                              end - first, dt);
        },
        [] {});
  }
}

void Simulation::step() {
  const auto started = Clock::now();
  Particles& p = s_.particles;
  const double dt = dt_;
  Index escaped = -1;
  double moved2 = 0.0;  // largest squared displacement since the last neighbour build
  const bool have_reference = pairs_.reference_positions().size() == p.size();
  if (static_cast<int>(row_block_.size()) - 1 != team_.size()) balance_row_blocks();
  member_done_.resize(team_.size());
  std::vector<Index> escaped_by_member(team_.size(), -1);
  std::vector<double> moved2_by_member(team_.size(), 0.0);
  run_team(*workers_, team_.size(), [&](int member, int team) {
    // Kept on the member's own stack while it drifts (drift_blocks updates them per particle):
    // the members' slots share a cache line, and writing them in the loop made each member's
    // half of the drift slower than the whole drift on one thread.
    Index my_escaped = -1;
    double my_moved2 = 0.0;
    drift_blocks(member, team, my_escaped, my_moved2);  // forces and torques zeroed
    escaped_by_member[member] = my_escaped;
    moved2_by_member[member] = my_moved2;
    if (team > 1) member_done_[member] = seconds_since(started);
  });
  forces_zeroed_ = true;
  const bool timed = team_.size() > 1;
  // How long each member waited at the end of the run just timed, and when that run ended.
  const auto waits = [&](double since) {
    const double last = *std::max_element(member_done_.begin(), member_done_.end());
    std::vector<double> waited(member_done_.size());
    for (std::size_t m = 0; m < waited.size(); ++m) waited[m] = last - member_done_[m];
    return std::pair(waited, last - since);
  };
  std::vector<double> drift_waited;
  double drift_seconds = 0.0;
  if (timed) std::tie(drift_waited, drift_seconds) = waits(0.0);
  for (std::size_t m = 0; m < escaped_by_member.size(); ++m) {
    escaped = std::max(escaped, escaped_by_member[m]);
    moved2 = std::max(moved2, moved2_by_member[m]);
  }
  ++s_.step;
  s_.time += dt;
  if (escaped >= 0) {
    const bool finite = p.position[escaped].allFinite();
    throw SimulationError("step " + std::to_string(s_.step) + ": " + id_text(p, escaped) +
                          (finite ? " left the box" : " has a non-finite position (NaN or Inf)"));
  }
  for (auto& w : s_.walls) w.point += dt * w.velocity;

  // Rebuild only when some particle may have closed the skin unseen (DESIGN: half the skin),
  // or after a sort. The sorts fall on steps fixed by the step number, not on rebuilds: a run
  // restarted from a checkpoint rebuilds at other steps, and the force sums follow the storage.
  const bool sorted = sort_due();
  if (sorted) {
    const auto sort_started = Clock::now();
    const std::vector<Index> order = cell_order();
    reorder(order);
    diag_.sort_seconds += seconds_since(sort_started);
    ++diag_.sorts;
    for (std::size_t k = 0; k < order.size(); ++k) diag_.rows_moved += order[k] != static_cast<Index>(k);
  }
  // moved2 is measured from the last refresh of the active list; verlet_drift() bounds the
  // displacement from the Verlet build up to that refresh (DESIGN: half the skin, either level).
  const double moved = std::sqrt(moved2);
  const bool rebuild = sorted || !have_reference ||
                       pairs_.verlet_drift() + moved + max_wall_travel() > 0.5 * s_.config.neighbor.skin;
  const bool refresh = !rebuild && pairs_.has_inner_level() && moved > 0.5 * pairs_.inner_skin();
  if (rebuild) build_neighbors();
  if (refresh) refresh_neighbors();

  // Body forces join the contact and bond forces here, in the loop of the second kick (the
  // same additions in the same order as a separate pass, one walk over the particles less).
  // The kick runs as soon as a block's forces are in, before the overlap guard can throw: a
  // state whose step threw is not to be written out.
  const bool gravity = s_.config.gravity.squaredNorm() > 0.0;
  const bool body_forces = gravity || s_.config.damping.viscous > 0.0;
  compute_forces(dt, [&](Index a, Index b) {
    for (Index i = a; i < b; ++i) {
      if (p.is_kinematic(i)) continue;
      if (body_forces) add_body_forces(i, gravity);
      p.velocity[i] += velocity_kick_[i] * p.force[i];
      if (advance_spin_[i]) p.angular_velocity[i] += spin_kick_[i] * p.torque[i];
    }
  }, started);
  const double seconds = seconds_since(started);
  if (timed) {
    const auto [force_waited, force_seconds] = waits(drift_seconds);
    ++diag_.team_steps;
    diag_.team_seconds += seconds * static_cast<double>(force_waited.size());
    for (std::size_t m = 0; m < force_waited.size(); ++m)
      diag_.team_wait_seconds += drift_waited[m] + force_waited[m];
    // Not after a rebuild: its serial part would count as the force pass's, and its new blocks
    // are balanced already. Each split follows the waits at the end of its own pass.
    if (!rebuild && !refresh) {
      if (drift_split_.note(drift_waited, drift_seconds)) balance_drift_blocks();
      if (pair_split_.note(force_waited, force_seconds)) balance_row_blocks();
    }
  }
  check_overlap();
  diag_.max_overlap_fraction = max_overlap_;
  team_.record(seconds);
}

void Simulation::run(std::int64_t steps) {
  for (std::int64_t k = 0; k < steps; ++k) step();
}

EnergyBudget Simulation::energy() const {
  const Particles& p = s_.particles;
  EnergyBudget e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_kinematic(i)) continue;
    e.kinetic_translational += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
    e.kinetic_rotational += 0.5 * p.inertia[i] * p.angular_velocity[i].squaredNorm();
    const Vec3 unwrapped = p.position[i] + p.image[i].cast<double>().cwiseProduct(s_.box.edges);
    e.gravitational -= p.mass[i] * s_.config.gravity.dot(unwrapped);
  }
  // Contact energy from the current overlaps and springs (kept out of the force loop). On a
  // team, each member computes the pairs' energies of a share of the rows, and the terms are
  // added here in pair order, as the serial walk adds them (the same bits).
  std::visit(
      [&](const auto& law) {
        const Box& box = s_.box;
        const Index n = static_cast<Index>(p.size());
        // Pair k = (i, j)'s energy into `term`; false if it does not touch.
        const auto pair_energy = [&](Index i, Index k, double& term) {
          if (!pairs_.history.touching(k)) return false;
          const Index j = pairs_.partner[k];
          const double dist = box.min_image(p.position[j] - p.position[i]).norm();
          ContactGeometry g{};
          g.overlap = p.radius[i] + p.radius[j] - dist;
          if (g.overlap <= 0.0) return false;
          g.radius_i = p.radius[i];
          g.radius_j = p.radius[j];
          g.effective_radius = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
          term = law.stored_energy(g, pairs_.history[k]);
          return true;
        };
        double term;
        if (team_.size() == 1) {
          for (Index i = 0; i < n; ++i)
            for (Index k = pairs_.first(i); k < pairs_.last(i); ++k)
              if (pair_energy(i, k, term)) e.contact_elastic += term;
        } else {
          std::vector<std::vector<double>> terms(team_.size());
          run_shares([&](int member, int team) {
            std::vector<double>& out = terms[member];
            const Index a = static_cast<Index>(std::int64_t{n} * member / team);
            const Index b = static_cast<Index>(std::int64_t{n} * (member + 1) / team);
            out.reserve(pairs_.first(b) - pairs_.first(a));
            double t;
            for (Index i = a; i < b; ++i)
              for (Index k = pairs_.first(i); k < pairs_.last(i); ++k)
                if (pair_energy(i, k, t)) out.push_back(t);
          });
          for (const auto& share : terms)
            for (double t : share) e.contact_elastic += t;
        }
        for (std::size_t k = 0; k < wall_contacts_.size(); ++k) {
          if (!wall_contacts_.history.touching(k)) continue;
          const Index i = wall_contacts_.particle[k];
          const PlaneWall& w = s_.walls[wall_contacts_.wall[k]];
          ContactGeometry g{};
          g.overlap = p.radius[i] - (p.position[i] - w.point).dot(w.normal);
          if (g.overlap <= 0.0) continue;
          g.radius_i = g.radius_j = g.effective_radius = p.radius[i];
          e.contact_elastic += law.stored_energy(g, wall_contacts_.history[k]);
        }
      },
      law_);
  e.bond_elastic = s_.bonds.energy(p, s_.box);
  return e;
}

std::int64_t Simulation::touching_count() const {
  // The flags that for_each_touching() walks, summed (a byte sum, no geometry).
  std::int64_t total = 0;
  for (std::uint8_t t : pairs_.history.touching_flags()) total += t;
  return total;
}

State Simulation::snapshot() const {
  State out = s_;
  const Particles& p = s_.particles;
  out.contacts.clear();
  for (Index i = 0; i < static_cast<Index>(p.size()); ++i)
    for (Index k = pairs_.first(i); k < pairs_.last(i); ++k)
      if (pairs_.history.touching(k)) out.contacts.push_back({p.id[i], p.id[pairs_.partner[k]], pairs_.history[k]});
  out.wall_contacts.clear();
  for (std::size_t k = 0; k < wall_contacts_.size(); ++k)
    if (wall_contacts_.history.touching(k))
      out.wall_contacts.push_back(
          {wall_contacts_.wall[k], p.id[wall_contacts_.particle[k]], wall_contacts_.history[k]});
  out.forces_valid = true;
  return out;
}

}  // namespace gouge
