#include "plant/force_cache.hpp"

namespace kurmet::plant {

ForceCache::ForceCache(const PlantModel& model, HybridState hybrid)
    : model_(model), hybrid_(std::move(hybrid)) {}

const GroundedFootPoints& ForceCache::grounded() const {
  if (!grounded_valid_) {
    grounded_ = FindGroundedFootPoints(model_, hybrid_);
    grounded_valid_ = true;
  }
  return grounded_;
}

void ForceCache::Recompute(const StateVector& y, FootPoints points) const {
  const bool all = points == FootPoints::kAll;
  CalcForces(model_, hybrid_, input_, y, eval_, all ? nullptr : &grounded());
  ++stats_.force_evaluations;
  y_ = y;
  forces_valid_ = true;
  all_points_ = all;
  contact_valid_ = true;
  motor_terms_valid_ = true;
  accelerations_valid_ = false;
}

void ForceCache::Refresh() const {
  if (!contact_valid_) {
    CalcContactForces(model_, hybrid_, eval_, all_points_ ? nullptr : &grounded());
    ++stats_.contact_force_updates;
    contact_valid_ = true;
  }
  if (!motor_terms_valid_) {
    CalcMotorTerms(model_, input_, y_, eval_);
    ++stats_.motor_term_updates;
    motor_terms_valid_ = true;
  }
}

void ForceCache::RecomputeAccelerations() const {
  CalcAccelerations(model_, hybrid_, y_, eval_);
  ++stats_.acceleration_evaluations;
  accelerations_valid_ = true;
}

void ForceCache::SetInput(const PlantInput& input) {
  if (input.commanded_current_a == input_.commanded_current_a) return;
  input_ = input;
  motor_terms_valid_ = false;
}

bool ForceCache::SetContactPoint(int c, const ContactPointState& state) {
  ContactPointState& current = hybrid_.contact[c];
  if (state.mode == current.mode && state.anchor_m == current.anchor_m &&
      state.slip_direction == current.slip_direction) {
    return false;
  }
  if ((state.mode == ContactMode::kAir) != (current.mode == ContactMode::kAir)) {
    forces_valid_ = false;
    grounded_valid_ = false;
  }
  contact_valid_ = false;
  accelerations_valid_ = false;
  current = state;
  return true;
}

void ForceCache::SetJointLocked(int joint, bool locked) {
  if (hybrid_.joint_locked[joint] == locked) return;
  hybrid_.joint_locked[joint] = locked;
  accelerations_valid_ = false;
}

}  // namespace kurmet::plant
