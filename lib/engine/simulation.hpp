// Advances a State in time: neighbour search, contact, wall, bond and body forces, and
// velocity-Verlet integration of translation and rotation, with run-time guards.
#pragma once
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include "contact/contact_law.hpp"
#include "core/lanes.hpp"
#include "engine/state.hpp"
#include "engine/team.hpp"
#include "engine/team_chooser.hpp"
#include "engine/team_split.hpp"
#include "neighbor/pair_list.hpp"
#include "walls/walls.hpp"

namespace gouge {

struct LaneLaw;  // engine/contact_kernel.hpp
struct LaneSources;

// The contact cutoff of a scene: twice the largest radius of the spheres that have contacts
// (bond-only block interiors excluded) plus the Verlet skin. A periodic edge must exceed twice it.
double contact_cutoff(const Particles& p, double skin);

struct EnergyBudget {
  double kinetic_translational = 0, kinetic_rotational = 0;
  double contact_elastic = 0, bond_elastic = 0, gravitational = 0;
  double total() const {
    return kinetic_translational + kinetic_rotational + contact_elastic + bond_elastic + gravitational;
  }
};

// A touching pair at the current positions (|x_j - x_i| < r_i + r_j, the force pass's own
// test): what code outside the engine may know about a contact. The pair list behind it is
// private to the engine, so its layout can change without touching analysis or tests.
struct ContactView {
  Index i, j;                 // storage rows; the walk visits rows ascending, partners ascending
  Vec3 branch;                // x_j - x_i, minimum image
  double overlap;             // r_i + r_j - |branch| (> 0)
  ContactHistory history;     // the law's history (spring, sliding flag) as the last force pass left it
};

// A sphere touching a plane wall at the current positions (its centre nearer to the plane than
// its radius, the wall pass's own test).
struct WallContactView {
  int wall;                   // index into State::walls
  Index particle;             // storage row
  double overlap;             // r - distance of the centre from the plane (> 0)
  ContactHistory history;     // the law's history as the last force pass left it
};

// The contact law evaluated at the current state on a copy of the spring, with no time
// advance (spring_dt = 0): a contact's load for analysis, without side effects.
struct ContactLoad {
  Vec3 normal;              // branch * (1 / |branch|), as the force pass computes it
  Vec3 contact_point;       // x_i + (r_i - overlap / 2) normal, where the force pass applies it
  double normal_force;      // elastic plus damping; positive is repulsive
  Vec3 tangential_force;    // friction force on i (on j: its negative)
};

struct StepDiagnostics {
  double max_overlap_fraction = 0.0;  // largest overlap / smaller radius of the last step
  std::int64_t neighbor_builds = 0;
  std::int64_t neighbor_refreshes = 0;  // of the active list from the Verlet list (run.inner_skin)
  double build_seconds = 0.0, refresh_seconds = 0.0;  // their wall time
  // The storage sorts during steps (every neighbor.sort_every; not the one at step 0), the
  // particles they put in other rows (summed) and their wall time (the list builds they force apart).
  std::int64_t sorts = 0, rows_moved = 0;
  double sort_seconds = 0.0;
  // Steps run on more than one thread, their wall time times the team size, and what the
  // members of those steps waited at the ends of the drift and of the force pass for the last.
  std::int64_t team_steps = 0;
  double team_seconds = 0.0, team_wait_seconds = 0.0;
};

class Simulation {
 public:
  explicit Simulation(State state);

  // One velocity-Verlet step. Throws SimulationError (naming step and particle) when a guard
  // trips; the state is then not to be written out.
  void step();
  void run(std::int64_t steps);

  const State& state() const { return s_; }
  // Mutable access for drives and controllers that set kinematic velocities or walls.
  State& state() { return s_; }
  // A copy of the state with the current contact history, ready to be written.
  State snapshot() const;

  double dt() const { return dt_; }
  double critical_dt() const { return critical_dt_; }
  EnergyBudget energy() const;
  // Calls visit(const ContactView&) for every touching pair: the one walk over particle
  // contacts for everything outside the engine. Touching as the last force pass found it:
  // positions written through state() count from the next step or refresh_forces().
  template <class Visit>
  void for_each_touching(Visit&& visit) const {
    for_each_touching_in(0, static_cast<Index>(s_.particles.size()), visit);
  }
  // How many pairs touch (the walk's count).
  std::int64_t touching_count() const;
  // The same walk with each contact's load: visit(const ContactView&, const ContactLoad&).
  void for_each_touching_load(const std::function<void(const ContactView&, const ContactLoad&)>& visit) const;
  std::size_t candidate_pair_count() const { return pairs_.pair_count(); }
  // Calls visit(const WallContactView&) for every sphere touching a wall.
  template <class Visit>
  void for_each_wall_touching(Visit&& visit) const;
  const StepDiagnostics& diagnostics() const { return diag_; }

  // Recomputes forces at the current positions without advancing the tangential springs.
  void refresh_forces();

 private:
  // The walk of for_each_touching() over the rows [a, b).
  template <class Visit>
  void for_each_touching_in(Index a, Index b, Visit&& visit) const;
  // Runs pass(member, team) for work between steps that does not meet: on the team that runs
  // the steps (one thread while the chooser holds one), see Team::run_shares.
  template <class Pass>
  void run_shares(const Pass& pass) const {
    if (team_.size() > 1)
      workers_->run_shares(pass);
    else
      pass(0, 1);
  }
  void validate_scene() const;
  // Storage in cell order, so that neighbours sit close in memory: at step 0, and at every step
  // that is a multiple of neighbor.sort_every (sort_due).
  bool sort_due() const;
  // The rows in cell order, ties by id: a function of the positions and ids alone, not of the
  // order they are stored in, so a run and its restart from a checkpoint sort alike.
  std::vector<Index> cell_order() const;
  // Puts the particles in `order` (new row k holds old row order[k]), and with them every
  // per-particle array of the engine, the bonds and the contact history.
  void reorder(const std::vector<Index>& order);
  void choose_time_step();
  void select_rotating();
  void list_orientation_rows();
  // inner_level false: every Verlet pair active (at load, so that stored contacts are found).
  void build_neighbors(bool inner_level = true);
  void refresh_neighbors();  // the active list again, with inner_skin()
  double inner_skin() const;  // the active list's skin (infinite: one level)
  PairList::TeamRun list_team();  // the list's passes on the team of the next step
  void restore_history();
  void prepare_kicks();
  // Contact, wall and bond forces in one team pass over the row blocks; then finish(a, b) on
  // each block's rows [a, b), once all of their forces are in (the second kick in step(), body
  // forces in refresh_forces()).
  // `started`: when the step began (for the members' times, pair_split_).
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
  template <class Finish>
  void compute_forces(double spring_dt, const Finish& finish, Clock::time_point started = Clock::now());
  // The first half of a step on the rows of the drift block this team member runs: kick, drift,
  // wrap and orientations. Returns the largest escaped row (or -1) and squared displacement.
  void drift_blocks(int member, int team, Index& escaped, double& moved2);
  template <class L>
  void drift_rows_lanes(Index a, Index groups, Index& escaped, double& moved2);
  void add_body_forces(Index i, bool gravity);
  struct PairContribution {
    Vec3 force_on_i, torque_on_i, torque_on_j;
    double overlap_fraction;
  };
  // The row particle's data, loaded once per row: the compiler cannot keep it in registers
  // across the pair loop's stores by itself (they might alias).
  struct RowParticle {
    Vec3 x, v, w, u;  // u: step_velocity_ (v where that is not kept)
    double r, inv_m;
  };
  RowParticle row_particle(Index i) const {
    const Particles& p = s_.particles;
    return {p.position[i], p.velocity[i], p.angular_velocity[i],
            step_velocity_.empty() ? p.velocity[i] : step_velocity_[i], p.radius[i], inv_mass_[i]};
  }
  template <class Law>
  bool evaluate_pair(const Law& law, const RowParticle& row, Index k, double spring_dt, PairContribution& out);
  // The geometry of row's pair with j at offset d = x_j - x_i, |d|^2 = dist2, with the dashpot's
  // velocity at the step where it is kept.
  PairContact row_contact(const RowParticle& row, Index j, const Vec3& d, double dist2, double spring_dt) const;
  // The force on i of a pair that has just separated: the dashpot's share of this step
  // (StepDashpot), central, no torque.
  template <class Law>
  Vec3 release_force_on_i(const Law& law, const RowParticle& row, Index j, const Vec3& d, double dist2,
                          double spring_dt) const;
  // The largest overlap fraction seen and where (a pair, or a wall contact); ties go to the
  // smaller index, as in a serial walk that keeps the first maximum.
  struct LargestOverlap {
    double fraction = 0.0;
    Index at = -1;
    void offer(double f, Index k) {
      if (f > fraction || (f == fraction && k < at)) fraction = f, at = k;
    }
    // offer(overlap / radius, k), dividing only when the quotient can reach the largest: any
    // f = overlap / radius >= fraction (rounded) has overlap >= fraction * radius * (1 - 1e-12)
    // (rounded), as the roundings move each side by a few 1e-16. The same result as offer().
    void offer_overlap(double overlap, double radius, Index k) {
      if (overlap >= fraction * radius * (1.0 - 1e-12)) offer(overlap / radius, k);
    }
    void merge(const LargestOverlap& o) {
      if (o.fraction > fraction || (o.fraction == fraction && o.at >= 0 && (at < 0 || o.at < at))) *this = o;
    }
  };
  // The pair pass of one team member (called in a run of the team): its share of the
  // cross-block pairs, a barrier, then per block its own pairs and block_done(a, b).
  template <class Law, class BlockDone>
  void pair_pass(const Law& law, double spring_dt, int member, int team, LargestOverlap& largest,
                 const BlockDone& block_done);
  // The pair pass of pair_pass() through the lanes (same walk, same order of additions).
  template <class Lanes, class Law, class BlockDone>
  void pair_pass_lanes(const Law& law, const LaneLaw& lane_form, double spring_dt, int member, int team, LargestOverlap& largest,
                       const BlockDone& block_done);
  // Records the largest overlap fraction of a pair pass and the pair that has it.
  void note_largest_overlap(double fraction, Index pair);
  // Calls visit(k, i, wall, radius, gap) for the wall contacts k of the rows [a, b) in contact
  // order, gap being the distance from sphere i's centre to the plane.
  template <class Visit>
  void for_each_wall_contact_of(Index a, Index b, const Visit& visit);
  template <class Lanes, class Law>
  void wall_block_lanes(const Law& law, const LaneLaw& lane_form, double spring_dt, Index a, Index b,
                        LargestOverlap& largest);
  ContactGeometry wall_geometry(std::size_t k, double gap, double spring_dt) const;
  template <class Law>
  void wall_contact_apart(const Law& law, double spring_dt, std::size_t k, double gap, bool releases);
  // The wall contacts of the spheres in rows [a, b), in contact order: forces into the
  // spheres, each contact's force on its sphere kept for the walls' sums.
  template <class Law>
  void wall_block(const Law& law, double spring_dt, Index a, Index b, LargestOverlap& largest);
  // Where the lanes gather the particles' data, with these contact histories.
  LaneSources lane_sources(const ContactHistory* history) const;
  // Splits the rows into team_.size() contiguous blocks with pair_split_'s share of the pairs
  // each (each new split lists the cross-block pairs anew: a scan of the pairs).
  void balance_row_blocks();
  // Splits the rows into the drift's blocks, with drift_split_'s share of the rows each.
  void balance_drift_blocks();
  // The force pass's blocks hold shares of the pairs and the drift's shares of the rows: a row
  // costs the drift about the same whatever its pairs, so one split cannot balance both (with
  // the force pass's blocks, one member waited 17 us of a 0.7 ms dense step at the drift's end).
  TeamSplit pair_split_, drift_split_;
  void list_cross_block_pairs();
  std::vector<Index> cross_pairs_;  // pairs whose partner lies in a later block, ascending
  std::vector<Index> incoming_;     // the same by partner, then pair: start_from_earlier_blocks
  std::vector<Index> incoming_at_;  // list_cross_block_pairs' counts (kept: no allocation per split)
  // Member `member`'s share [from, to) of cross_pairs_.
  std::pair<std::size_t, std::size_t> cross_share(int member, int team) const {
    const std::size_t m = cross_pairs_.size();
    return {m * member / team, m * (member + 1) / team};
  }
  void check_overlap() const;
  double max_wall_travel() const;

  State s_;
  ContactModel law_;
  PairList pairs_;
  WallContacts wall_contacts_;
  std::vector<double> inv_mass_;      // 0 for kinematic particles
  std::vector<std::uint8_t> damped_;  // background damping applies
  // Spin and orientation are advanced only where something can turn the particle (see
  // select_rotating); elsewhere they stay exactly what they were.
  std::vector<std::uint8_t> advance_spin_, advance_orientation_;
  std::vector<Index> orientation_rows_;  // the rows where advance_orientation_ is set, ascending
  std::vector<double> velocity_kick_, spin_kick_;  // dt/2 / m (0 if kinematic), dt/2 / I where spin advances
  // Velocities at the step's time, v_{n-1/2} + dt/2 F_{n-1} / m, for the contact dashpot
  // (lib/contact/damping.hpp); kept only when the law damps contacts.
  std::vector<Vec3> step_velocity_;
  // Position and radius side by side, one 32-byte record per sphere, for the lane pass's
  // filter: a partner's test then reads one cache line instead of two. Kept only for the
  // lanes (kernel_ != scalar); drift_blocks() writes it after each move, refresh_forces() first.
  struct alignas(32) PositionRadius {
    double x, y, z, r;
  };
  std::vector<PositionRadius> position_radius_;
  void copy_position_radius(Index a, Index b) {
    const Particles& p = s_.particles;
    for (Index i = a; i < b; ++i) position_radius_[i] = {p.position[i][0], p.position[i][1], p.position[i][2], p.radius[i]};
  }
  std::vector<std::uint8_t> released_;  // per candidate pair, this pass: separated, dashpot force stored
  // Whether pair k's buffered force (a later-block partner) is to be added in this pass.
  bool buffered(Index k) const { return pairs_.history.touching(k) || (!released_.empty() && released_[k]); }
  void start_from_earlier_blocks(Index a, Index b, bool alone);
  // Set by the step's drift, which zeroes every force and torque it kicks with (start_from_
  // earlier_blocks then has nothing to do on one block); cleared by the force pass.
  bool forces_zeroed_ = false;
  std::vector<Vec3> wall_point_at_build_;
  std::vector<Index> row_block_;    // thread t owns rows [row_block_[t], row_block_[t+1]) in the force pass
  std::vector<Index> drift_block_;  // and drifts rows [drift_block_[t], drift_block_[t+1])
  std::vector<double> member_done_;  // when each member finished its part of a run (s into the step)
  // Which code evaluates the pair law and the bonds: the scalar reference (the law itself, one
  // pair at a time) or lanes (engine/contact_kernel.hpp); all give the same bits.
  SimdPath kernel_ = SimdPath::scalar;
  int threads_ = 1;  // run.threads: the largest team
  OwnedTeam workers_;  // the threads of that team
  std::int64_t verlet_built_at_ = -1;  // step of the last Verlet build
  std::int64_t refreshes_since_build_ = 0;
  TeamChooser team_;  // how many threads run the next step (the result is the same for any)
  double dt_ = 0.0, critical_dt_ = 0.0;
  double max_overlap_ = 0.0;
  Index overlap_i_ = -1, overlap_j_ = -1;
  StepDiagnostics diag_;
};

// Only the pairs the last force pass (or restore_history) flagged, with their geometry now.
template <class Visit>
void Simulation::for_each_touching_in(Index a, Index b, Visit&& visit) const {
  const Particles& p = s_.particles;
  for (Index i = a; i < b; ++i)
    for (Index k = pairs_.first(i); k < pairs_.last(i); ++k) {
      if (!pairs_.history.touching(k)) continue;
      const Index j = pairs_.partner[k];
      ContactView c;
      c.branch = s_.box.min_image(p.position[j] - p.position[i]);
      const double rs = p.radius[i] + p.radius[j];
      const double dist2 = c.branch.squaredNorm();
      if (dist2 >= rs * rs) continue;
      c.i = i;
      c.j = j;
      c.overlap = rs - std::sqrt(dist2);
      c.history = pairs_.history[k];
      visit(static_cast<const ContactView&>(c));
    }
}

template <class Visit>
void Simulation::for_each_wall_touching(Visit&& visit) const {
  const Particles& p = s_.particles;
  for (std::size_t k = 0; k < wall_contacts_.size(); ++k) {
    const PlaneWall& w = s_.walls[wall_contacts_.wall[k]];
    WallContactView c;
    c.wall = wall_contacts_.wall[k];
    c.particle = wall_contacts_.particle[k];
    c.overlap = p.radius[c.particle] - (p.position[c.particle] - w.point).dot(w.normal);
    if (!(c.overlap > 0.0)) continue;
    c.history = wall_contacts_.history[k];
    visit(static_cast<const WallContactView&>(c));
  }
}

}  // namespace gouge
