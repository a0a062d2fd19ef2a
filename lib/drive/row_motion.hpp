// Prescribed motion of a kinematic group: its velocity as a function of time since start.
// Used by probes (strain steps, strain cycles); it holds no state worth checkpointing.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "drive/controller.hpp"

namespace gouge {

class RowMotion : public Controller {
 public:
  using Profile = std::function<Vec3(double elapsed)>;
  RowMotion(const State& s, const std::string& group, Profile profile);

  void before_step(Simulation& sim) override;
  void write(const h5::File&) const override {}
  void read(const h5::File&) override {}
  std::unique_ptr<CheckpointPart> clone() const override { return std::make_unique<RowMotion>(*this); }

  void set_profile(Profile profile, double start_time);
  const std::vector<Index>& members(const Particles& p) const { return members_.rows(p); }
  Vec3 total_force(const State& s) const;  // on the group, from the last force pass
  Vec3 displacement() const { return displacement_; }

 private:
  TrackedRows members_;
  Profile profile_;
  double start_ = 0.0;
  Vec3 displacement_ = Vec3::Zero();
};

}  // namespace gouge
