// The plant's forces at one state, computed once and reused until something they depend on
// changes.
//
// Drake's cache rule (systems/framework/cache_doxygen.h): a cached value is reached only
// through an accessor, and every accessor first brings the value up to date. The forces
// depend on the continuous state y (an argument of every accessor, compared with the one the
// cache holds), on the discrete state and on the input; the cache owns those two, so every
// change passes through a setter that marks stale exactly what depends on it:
//
//   change                                              recomputed at the next access
//   a different y                                       everything
//   a contact point between air and ground              everything (the visited points change)
//   any other contact-state change (stick <-> slip,     the contact forces
//     anchor, slip direction)
//   the input (amplifier current commands)              the motor terms (CalcMotorTerms)
//   a joint lock                                        the joint accelerations
//
// The joint accelerations are computed only when asked for (Accelerations()). The cache also
// holds the workspace of the evaluations (PlantEvaluation, including the incremental joint
// sines and cosines), so a value read from it is the value the integrator used. Reading
// never changes a result: the accessors are const, and what they recompute is a function of
// the cached inputs only. Not thread-safe (one thread, like the simulator).
#pragma once

#include "plant/plant_dynamics.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_state.hpp"

namespace kurmet::plant {

/// Which foot points an evaluation visits: all of them (the guards need every height, a
/// touchdown its position), or only those on the ground (all the right-hand side needs; the
/// others keep stale positions, velocities and forces).
enum class FootPoints { kAll, kGrounded };

/// How often the cache computed each part (for tests and profiling).
struct ForceCacheStats {
  long force_evaluations = 0;         // CalcForces
  long contact_force_updates = 0;     // CalcContactForces alone
  long motor_term_updates = 0;        // CalcMotorTerms alone
  long acceleration_evaluations = 0;  // CalcAccelerations
};

class ForceCache {
 public:
  /// model must outlive the cache.
  ForceCache(const PlantModel& model, HybridState hybrid);
  /// Everything, the evaluations cached with their validity: a copy evaluates exactly as
  /// the original would (PlantSimulator's copy).
  ForceCache(const ForceCache&) = default;
  ForceCache& operator=(const ForceCache&) = delete;

  const HybridState& hybrid() const { return hybrid_; }
  const PlantInput& input() const { return input_; }

  /// Forces at y for the current discrete state and input: kinematics, USEA, gearbox, motor
  /// terms, joint limits, contact forces (CalcForces). joint_acceleration is not current.
  const PlantEvaluation& Forces(const StateVector& y, FootPoints points = FootPoints::kAll) const {
    if (!forces_valid_ || (points == FootPoints::kAll && !all_points_) || y != y_) {
      Recompute(y, points);
    } else if (!contact_valid_ || !motor_terms_valid_) {
      Refresh();
    }
    return eval_;
  }
  /// Forces(y, points) and the joint accelerations at y (CalcAccelerations).
  const PlantEvaluation& Accelerations(const StateVector& y,
                                       FootPoints points = FootPoints::kAll) const {
    Forces(y, points);
    if (!accelerations_valid_) RecomputeAccelerations();
    return eval_;
  }

  /// The foot points on the ground, by leg (FindGroundedFootPoints of hybrid()).
  const GroundedFootPoints& grounded() const;
  const ForceCacheStats& stats() const { return stats_; }

  void SetInput(const PlantInput& input);
  /// Returns true if the point's state changed.
  bool SetContactPoint(int contact_point, const ContactPointState& state);
  void SetJointLocked(int joint, bool locked);

 private:
  // Everything at y (CalcForces); the contact forces and motor terms at y_; the
  // accelerations at y_.
  void Recompute(const StateVector& y, FootPoints points) const;
  void Refresh() const;
  void RecomputeAccelerations() const;

  const PlantModel& model_;
  HybridState hybrid_;
  PlantInput input_;
  // What the evaluation in eval_ is current for.
  mutable PlantEvaluation eval_;
  mutable StateVector y_ = StateVector::Zero();
  mutable GroundedFootPoints grounded_;
  mutable bool grounded_valid_ = false;       // grounded_ lists hybrid_'s grounded points
  mutable bool forces_valid_ = false;         // eval_ holds CalcForces at y_ ...
  mutable bool all_points_ = false;           // ... for every foot point, not only those down
  mutable bool contact_valid_ = false;        // ... with the contact forces of hybrid_
  mutable bool motor_terms_valid_ = false;    // ... and the motor terms of input_
  mutable bool accelerations_valid_ = false;  // ... and the joint accelerations
  mutable ForceCacheStats stats_;
};

}  // namespace kurmet::plant
