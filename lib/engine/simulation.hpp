// Advances a State in time: neighbour search, contact, wall, bond and body forces, and
// velocity-Verlet integration of translation and rotation, with run-time guards.
#pragma once
#include <cstdint>
#include <string>

#include "contact/contact_law.hpp"
#include "engine/state.hpp"
#include "neighbor/pair_list.hpp"
#include "walls/walls.hpp"

namespace gouge {

struct EnergyBudget {
  double kinetic_translational = 0, kinetic_rotational = 0;
  double contact_elastic = 0, bond_elastic = 0, gravitational = 0;
  double total() const {
    return kinetic_translational + kinetic_rotational + contact_elastic + bond_elastic + gravitational;
  }
};

// One touching pair as the contact law sees it at the current positions, velocities and springs.
struct PairForce {
  Index i, j;               // storage indices (i < j in pair-list order)
  Vec3 branch;              // x_j - x_i, minimum image
  Vec3 normal;              // branch / |branch|
  double overlap;           // r_i + r_j - |branch|
  Vec3 contact_point;       // x_i + (r_i - overlap / 2) normal, where the force pass applies it
  double normal_force;      // elastic plus damping; positive is repulsive
  Vec3 tangential_force;    // friction force on i (on j: its negative)
};

struct StepDiagnostics {
  double max_overlap_fraction = 0.0;  // largest overlap / smaller radius of the last step
  std::int64_t neighbor_builds = 0;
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
  const PairList& pairs() const { return pairs_; }
  const WallContacts& wall_contacts() const { return wall_contacts_; }
  const StepDiagnostics& diagnostics() const { return diag_; }

  // Recomputes forces at the current positions without advancing the tangential springs.
  void refresh_forces();
  // Every touching pair's force by the force pass's own geometry and law, evaluated on copies
  // of the springs with no time advance (spring_dt = 0): analysis without side effects.
  std::vector<PairForce> touching_pair_forces() const;

 private:
  void validate_scene() const;
  // Storage in cell order (at step 0 only, so a restarted run keeps the order it had), so that
  // neighbours sit close in memory.
  void sort_spatially();
  void choose_time_step();
  void select_rotating();
  void build_neighbors();
  void restore_history();
  void compute_forces(double spring_dt);
  struct PairContribution {
    Vec3 force_on_i, torque_on_i, torque_on_j;
    double overlap_fraction;
  };
  // The row particle's data, loaded once per row: the compiler cannot keep it in registers
  // across the pair loop's stores by itself (they might alias).
  struct RowParticle {
    Vec3 x, v, w;
    double r, inv_m;
  };
  RowParticle row_particle(Index i) const {
    const Particles& p = s_.particles;
    return {p.position[i], p.velocity[i], p.angular_velocity[i], p.radius[i], inv_mass_[i]};
  }
  template <class Law>
  bool evaluate_pair(const Law& law, const RowParticle& row, Index k, double spring_dt, PairContribution& out);
  template <class Law> void pair_pass(const Law& law, double spring_dt);
  template <class Law> void wall_pass(const Law& law, double spring_dt);
  // Splits the rows into threads_ contiguous blocks of about equal pair count.
  void balance_row_blocks();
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
  std::vector<Vec3> wall_point_at_build_;
  std::vector<Index> row_block_;  // thread t owns rows [row_block_[t], row_block_[t+1])
  int threads_ = 1;
  double dt_ = 0.0, critical_dt_ = 0.0;
  double max_overlap_ = 0.0;
  Index overlap_i_ = -1, overlap_j_ = -1;
  StepDiagnostics diag_;
};

}  // namespace gouge
