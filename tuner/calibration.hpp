// Calibration (Sec. 2.5.2, issue 11): the plant parameters the thesis calls unknown, fitted
// to a logged drop by bounded nonlinear least squares (Ipopt, tuner/ipopt_search.hpp). Each
// evaluation simulates the drop of the log's pose on the plant with the candidate values,
// through the one runner, and returns the residuals (simulated - logged) / resolution of every
// sensor channel (tuner/drop_log.hpp) at every stride-th row; the objective is half their mean
// square. The simulation is deterministic: the seed is unused.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/drop.hpp"
#include "plant/integrator.hpp"
#include "plant/plant_parameters.hpp"
#include "tuner/drop_log.hpp"
#include "tuner/optimiser.hpp"
#include "tuner/problem.hpp"

namespace kurmet::tuner {

/// The parameters Sec. 2.5.2 lists: tau_p, K_c, lambda_c, K_g,n, K_g,t, B_g,n, B_g,t, mu_s, mu_k.
const std::vector<std::string>& Section252Keys();

struct CalibrationSettings {
  plant::PlantParameters plant;  // the start: the nominal values (and the parameters not fitted)
  plant::IntegratorSettings integrator;
  control::DropSpec drop;  // the pose of the log's drop; its duration is the log's
  DropLog log;
  std::vector<std::string> fit = Section252Keys();  // dotted plant keys, scalars
  // Each fitted value's bounds: [start / bound_factor, start x bound_factor], within the
  // loader's range for the key.
  double bound_factor = 4.0;
  int stride = 5;  // every stride-th row of the log is compared
};

/// A calibration that cannot run: field names the setting ("fit", "stride", "bound_factor",
/// or the drop's "torso_height_m", "thigh_deg", "shank_deg").
class InvalidCalibration : public InvalidSetting {
 public:
  using InvalidSetting::InvalidSetting;
};

class CalibrationProblem final : public Problem {
 public:
  /// Throws InvalidCalibration: a fit key that is not a real plant parameter (or twice), a
  /// start of 0 for a key scaled by bound_factor, a bad stride or bound_factor, more than
  /// 100000 residuals or no more than the fitted parameters (stride), a drop pose the plant
  /// cannot hold, a log longer than a drop may last (log_csv).
  explicit CalibrationProblem(CalibrationSettings settings);

  std::vector<std::string> parameter_names() const override { return settings_.fit; }
  std::vector<double> lower() const override { return lower_; }
  std::vector<double> upper() const override { return upper_; }
  std::vector<double> start() const override { return start_; }
  /// mu_k - mu_s when both are fitted (the loader's friction order), else none.
  std::vector<std::string> constraint_names() const override;
  std::vector<std::string> metric_names() const override { return {"residual_rms"}; }
  std::size_t residual_count() const override { return rows_.size() * kDropLogChannels; }
  Evaluation Evaluate(const std::vector<double>& x, std::uint64_t seed) const override;
  /// 1 % of the bound range: the drop's position servos act on quantised encoder counts, so
  /// the residuals jump by a fraction of a resolution under changes of 1e-8 in a parameter;
  /// a step of 1e-2 moves them by many resolutions.
  double difference_step() const override { return 1e-2; }

  /// The plant with x's values in place.
  plant::PlantParameters ParametersAt(const std::vector<double>& x) const;
  const CalibrationSettings& settings() const { return settings_; }

 private:
  CalibrationSettings settings_;
  std::vector<double> lower_, upper_, start_;
  std::vector<std::size_t> rows_;  // the log rows compared
  std::vector<long> ticks_;        // the simulation tick of each
  std::array<double, kDropLogChannels> resolution_{};
  int static_friction_ = -1, kinetic_friction_ = -1;  // their places in fit, if fitted
};

/// One fitted parameter, with what the fit's Jacobian says of it.
struct FittedParameter {
  std::string key;
  double value = 0;
  double start = 0;
  // The 95 % interval: value -/+ (1.96 standard errors from the Gauss-Newton covariance
  // s^2 (J^T J)^-1, s^2 the residuals' mean square over N - p, plus the most the
  // simulation's own noise can move the fit, |dr_noise| sqrt((J^T J)^-1_jj)). NaN: no
  // Jacobian, or J^T J singular in this parameter's direction. It does not hold the bias
  // of parameters that are not fitted and are wrong.
  double ci95_low = 0, ci95_high = 0;
  bool identifiable = false;  // the interval within +-10 % of the value, off the bounds
  std::string why;            // when not: the reason ("no effect on the log", ...)
};

struct CalibrationReport {
  std::vector<FittedParameter> fitted;
  double residual_rms = 0;  // of the weighted residuals (in sensor resolutions)
  // How far the residuals move (rms, in resolutions, over 4 probes) when the parameters move
  // by a few 1e-9 of their ranges: the simulation's own noise (its position servos act on
  // quantised counts). A parameter whose difference step moves them no more than 3 x this
  // has no visible effect.
  double simulation_noise_rms = 0;
};

/// What a least-squares fit's assessment reads: the parameters (names, best values, starts,
/// bounds), the weighted residuals at the best and their Jacobian there (columns per
/// parameter, in its units), the difference step (a fraction of each range) and the
/// simulation's noise: the mean square norm of the residuals' change under tiny moves.
struct FitStatistics {
  std::vector<std::string> names;
  std::vector<double> x, start, lower, upper;
  std::vector<double> residuals;
  std::vector<std::vector<double>> jacobian;
  double difference_step = 0;
  double noise_square_norm = 0;
};

/// Each parameter's 95 % interval and identifiability (FittedParameter) from the fit.
std::vector<FittedParameter> AssessFit(const FitStatistics& fit);

/// Reads the fit's result: values, intervals and identifiability from
/// result.residual_jacobian, and the simulation's noise from 4 more evaluations next to the
/// best (not an optimiser's evaluations: they are not recorded). The best evaluation must have
/// succeeded.
CalibrationReport ReportCalibration(const CalibrationProblem& problem,
                                    const OptimiseResult& result);

}  // namespace kurmet::tuner
