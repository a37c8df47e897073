#include "tuner/calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "control/simulated_run.hpp"
#include "plant/parameter_access.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "tuner/evaluation_deadline.hpp"

namespace kurmet::tuner {
namespace {

constexpr double kMaxBoundFactor = 1e3;
constexpr int kMaxStride = 1000;
constexpr std::size_t kMaxResiduals = 100000;    // 800 kB per evaluation, stored with each
constexpr double kIdentifiableHalfWidth = 0.10;  // of the value
constexpr double kCorrelated = 0.95;
constexpr double kAtBound = 1e-3;  // of the bound range
constexpr double kZ95 = 1.959963984540054;
constexpr double kNoiseProbe = 1e-9;  // of the bound range
constexpr int kNoiseProbes = 4;
constexpr double kAboveNoise = 3.0;

}  // namespace

const std::vector<std::string>& Section252Keys() {
  static const std::vector<std::string> keys = {
      "usea.pretension_torque_nm",       "usea.hardstop_stiffness_nm_rad",
      "usea.hardstop_damping_nm_s_rad2", "ground.normal_stiffness_n_m",
      "ground.tangential_stiffness_n_m", "ground.normal_damping_n_s_m",
      "ground.tangential_damping_n_s_m", "ground.static_friction",
      "ground.kinetic_friction"};
  return keys;
}

CalibrationProblem::CalibrationProblem(CalibrationSettings settings)
    : settings_(std::move(settings)) {
  const CalibrationSettings& s = settings_;
  if (s.fit.empty()) throw InvalidCalibration("fit", "names no parameter");
  if (!(s.bound_factor > 1 && s.bound_factor <= kMaxBoundFactor)) {
    throw InvalidCalibration("bound_factor", std::to_string(s.bound_factor) +
                                                 " is outside the allowed range (1, " +
                                                 std::to_string(kMaxBoundFactor) + "]");
  }
  if (s.stride < 1 || s.stride > kMaxStride) {
    throw InvalidCalibration("stride", std::to_string(s.stride) +
                                           " is outside the allowed range [1, " +
                                           std::to_string(kMaxStride) + "]");
  }
  std::set<std::string> seen;
  plant::PlantParameters p = s.plant;
  for (std::size_t j = 0; j < s.fit.size(); ++j) {
    const std::string& key = s.fit[j];
    if (!seen.insert(key).second) throw InvalidCalibration("fit", key + " is named twice");
    plant::ScalarParameter found{nullptr, {0, 0}, nullptr};
    try {
      found = plant::FindScalarParameter(p, key);
    } catch (const std::invalid_argument& e) {
      throw InvalidCalibration("fit", e.what());
    }
    const double x0 = *found.value;
    if (!(x0 > 0)) {
      throw InvalidCalibration("fit", key + " starts at " + std::to_string(x0) +
                                          "; a fitted parameter's start must be above 0 (its "
                                          "bounds are start / bound_factor to start x "
                                          "bound_factor)");
    }
    start_.push_back(x0);
    lower_.push_back(std::max(x0 / s.bound_factor, found.range.min));
    upper_.push_back(std::min(x0 * s.bound_factor, found.range.max));
    if (key == "ground.static_friction") static_friction_ = static_cast<int>(j);
    if (key == "ground.kinetic_friction") kinetic_friction_ = static_cast<int>(j);
  }
  const plant::PlantModel model = plant::BuildPlantModel(s.plant);
  control::DropSpec drop = s.drop;
  drop.duration_s = s.log.t_s.back();
  const std::vector<std::string> problems = drop.Check(model);
  if (!problems.empty()) {
    // "field: message", the field one of the drop's (torso_height_m, thigh_deg, shank_deg).
    const std::string& first = problems.front();
    const std::size_t colon = first.find(": ");
    const std::string field =
        colon == std::string::npos ? "torso_height_m" : first.substr(0, colon);
    // The duration is the log's: its problem is the log's.
    throw InvalidCalibration(field == "duration_s" ? "log_csv" : field,
                             colon == std::string::npos ? first : first.substr(colon + 2));
  }
  settings_.drop = drop;
  resolution_ = DropLogResolution(model);
  const double period = model.parameters.integration.control_period_s;
  for (std::size_t row = 0; row < s.log.t_s.size(); row += static_cast<std::size_t>(s.stride)) {
    rows_.push_back(row);
    ticks_.push_back(std::lround(s.log.t_s[row] / period));
  }
  const std::size_t residuals = rows_.size() * kDropLogChannels;
  if (residuals > kMaxResiduals || residuals <= s.fit.size()) {
    throw InvalidCalibration(
        "stride", std::to_string(rows_.size()) + " rows compared (" + std::to_string(residuals) +
                      " residuals); allowed more than the " + std::to_string(s.fit.size()) +
                      " fitted parameters and at most " + std::to_string(kMaxResiduals) +
                      ": a larger stride or a shorter log");
  }
}

std::vector<std::string> CalibrationProblem::constraint_names() const {
  if (static_friction_ < 0 || kinetic_friction_ < 0) return {};
  return {"ground.kinetic_friction - ground.static_friction"};
}

plant::PlantParameters CalibrationProblem::ParametersAt(const std::vector<double>& x) const {
  plant::PlantParameters p = settings_.plant;
  for (std::size_t j = 0; j < settings_.fit.size(); ++j)
    *plant::FindScalarParameter(p, settings_.fit[j]).value = x.at(j);
  return p;
}

Evaluation CalibrationProblem::Evaluate(const std::vector<double>& x, std::uint64_t) const {
  Evaluation e;
  try {
    const plant::PlantParameters p = ParametersAt(x);
    const std::vector<std::string> problems = plant::CheckPlantParameters(p);
    if (!problems.empty()) {
      e.failure = "an inconsistent plant: " + problems.front();
      return e;
    }
    auto model = std::make_shared<const plant::PlantModel>(plant::BuildPlantModel(p));
    // The simulated channels at the compared rows' ticks.
    std::vector<std::array<double, kDropLogChannels>> simulated(rows_.size());
    std::size_t next = 0;
    long tick = 0;
    const std::unique_ptr<control::SequenceController> controller = settings_.drop.MakeController();
    const control::SimulatedRun run = control::RunOnSimulatedRobot(
        model, settings_.integrator, *controller,
        [&](const plant::PlantSample& sample) {
          while (next < ticks_.size() && ticks_[next] == tick)
            simulated[next++] = DropLogChannels(sample);
          ++tick;
        },
        {}, [] { return EvaluationDeadline::Passed(); });
    if (run.run.end == control::RunResult::End::kStopped) {
      e.failure = EvaluationDeadline::Failure();
      return e;
    }
    if (run.run.end != control::RunResult::End::kCompleted || next != rows_.size()) {
      e.failure = std::string("the simulated drop did not complete: ") +
                  control::RunEndName(run.run.end) + ": " + run.run.message;
      return e;
    }
    e.residuals.reserve(residual_count());
    double sum = 0;
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      const auto& logged = settings_.log.values[rows_[k]];
      for (std::size_t c = 0; c < kDropLogChannels; ++c) {
        const double r = (simulated[k][c] - logged[c]) / resolution_[c];
        e.residuals.push_back(r);
        sum += r * r;
      }
    }
    e.ok = true;
    e.objective = 0.5 * sum / static_cast<double>(e.residuals.size());
    if (static_friction_ >= 0 && kinetic_friction_ >= 0) {
      e.constraints = {x[static_cast<std::size_t>(kinetic_friction_)] -
                       x[static_cast<std::size_t>(static_friction_)]};
    }
    e.metrics = {{"residual_rms", std::sqrt(2 * e.objective)}};
  } catch (const std::exception& ex) {
    e = Evaluation{};
    e.failure = ex.what();
  }
  return e;
}

std::vector<FittedParameter> AssessFit(const FitStatistics& fit) {
  const std::size_t n = fit.names.size(), count = fit.residuals.size();
  double sum = 0;
  for (double r : fit.residuals) sum += r * r;
  const double moved = fit.noise_square_norm;

  // The covariance s^2 (J^T J)^-1 in relative units (J scaled by the values), by the
  // eigenvectors of J^T J: directions J leaves flat have no finite variance.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto en = static_cast<Eigen::Index>(n);
  Eigen::VectorXd variance = Eigen::VectorXd::Constant(en, nan);
  Eigen::MatrixXd correlation = Eigen::MatrixXd::Zero(en, en);
  Eigen::VectorXd sensitivity = Eigen::VectorXd::Zero(en);
  const auto& jac = fit.jacobian;
  const bool have_jacobian = jac.size() == n && count > n;
  const double s2 = have_jacobian ? sum / static_cast<double>(count - n) : 1.0;
  if (have_jacobian) {
    Eigen::MatrixXd J(static_cast<Eigen::Index>(count), en);
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t i = 0; i < count; ++i)
        J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
            jac[j][i] * fit.x[j];  // per relative change of the value
    }
    sensitivity = J.colwise().norm().transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(J.transpose() * J);
    const Eigen::VectorXd lambda = eigen.eigenvalues();
    const double floor = lambda.maxCoeff() * 1e-12;
    Eigen::MatrixXd inverse = Eigen::MatrixXd::Zero(en, en);
    std::vector<bool> flat(n, false);
    for (Eigen::Index k = 0; k < lambda.size(); ++k) {
      const Eigen::VectorXd v = eigen.eigenvectors().col(k);
      if (lambda(k) > floor) {
        inverse += v * v.transpose() / lambda(k);
      } else {
        for (std::size_t j = 0; j < n; ++j)
          flat[j] = flat[j] || std::abs(v(static_cast<Eigen::Index>(j))) > 1e-3;
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      if (!flat[j]) variance(jj) = s2 * inverse(jj, jj);
      for (std::size_t k = 0; k < n; ++k) {
        const auto kk = static_cast<Eigen::Index>(k);
        const double d = std::sqrt(inverse(jj, jj) * inverse(kk, kk));
        correlation(jj, kk) = d > 0 ? inverse(jj, kk) / d : 0;
      }
    }
  }
  std::vector<FittedParameter> fitted;
  for (std::size_t j = 0; j < n; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    FittedParameter f;
    f.key = fit.names[j];
    f.value = fit.x[j];
    f.start = fit.start[j];
    // 1.96 standard errors of the residuals' scatter, plus the most the simulation's own
    // noise (norm sqrt(moved)) can move the fit in this parameter, sqrt(moved x
    // (J^T J)^-1_jj) (Cauchy-Schwarz on (J^T J)^-1 J^T dr); relative, times the value.
    const double half_width =
        (kZ95 * std::sqrt(variance(jj)) + std::sqrt(moved * variance(jj) / s2)) * f.value;
    f.ci95_low = f.value - half_width;
    f.ci95_high = f.value + half_width;
    const double range = fit.upper[j] - fit.lower[j];
    if (!have_jacobian) {
      f.why =
          "no Jacobian at the best point (its differences failed, the budget ended first, "
          "or the algorithm is not ipopt)";
    } else if (sensitivity(jj) / f.value * fit.difference_step * range <=
               kAboveNoise * std::sqrt(moved)) {
      // The difference step moved the residuals no more than the simulation's noise does.
      f.why = "no effect on the logged signals above the simulation's own noise";
    } else if (std::isnan(variance(jj))) {
      f.why = "its effect on the log is a combination of the others'";
    } else if (f.value - fit.lower[j] < kAtBound * range ||
               fit.upper[j] - f.value < kAtBound * range) {
      f.why = "at its bound";
    } else if (half_width > kIdentifiableHalfWidth * f.value) {
      std::size_t partner = j;
      for (std::size_t k = 0; k < n; ++k) {
        if (k != j &&
            (partner == j || std::abs(correlation(jj, static_cast<Eigen::Index>(k))) >
                                 std::abs(correlation(jj, static_cast<Eigen::Index>(partner))))) {
          partner = k;
        }
      }
      const double rho = partner == j ? 0 : correlation(jj, static_cast<Eigen::Index>(partner));
      char shown[16];
      std::snprintf(shown, sizeof shown, "%.3f", rho);
      f.why = std::abs(rho) >= kCorrelated
                  ? "correlated with " + fit.names[partner] + " (" + shown + ")"
                  : "a weak effect on the log (the 95 % interval is wider than +-10 %)";
    } else {
      f.identifiable = true;
    }
    fitted.push_back(std::move(f));
  }
  return fitted;
}

CalibrationReport ReportCalibration(const CalibrationProblem& problem,
                                    const OptimiseResult& result) {
  const Evaluation& best = result.best.evaluation;
  if (result.history.empty() || !best.ok) {
    throw std::runtime_error("the calibration has no successful evaluation to report");
  }
  FitStatistics fit;
  fit.names = problem.parameter_names();
  fit.x = result.best.x;
  fit.start = problem.start();
  fit.lower = problem.lower();
  fit.upper = problem.upper();
  fit.residuals = best.residuals;
  fit.jacobian = result.residual_jacobian;
  fit.difference_step = problem.difference_step();
  const std::size_t n = fit.names.size(), count = best.residuals.size();
  // The simulation's own noise: how far the residuals move when every parameter moves by a
  // few kNoiseProbe of its range, far below any effect a parameter has; the mean square over
  // kNoiseProbes such moves (one is a single draw of a jumpy function).
  double moved = 0;
  int probes = 0;
  for (int k = 1; k <= kNoiseProbes; ++k) {
    std::vector<double> probe = result.best.x;
    const double sign = k % 2 == 0 ? -1.0 : 1.0;
    for (std::size_t j = 0; j < n; ++j)
      probe[j] += sign * k * kNoiseProbe * (fit.upper[j] - fit.lower[j]);
    const Evaluation probed = problem.Evaluate(probe, result.best.seed);
    if (!probed.ok || probed.residuals.size() != count) continue;
    ++probes;
    for (std::size_t i = 0; i < count; ++i) {
      const double d = probed.residuals[i] - best.residuals[i];
      moved += d * d;
    }
  }
  if (probes > 0) moved /= probes;
  fit.noise_square_norm = moved;

  CalibrationReport report;
  double sum = 0;
  for (double r : best.residuals) sum += r * r;
  report.residual_rms = std::sqrt(sum / static_cast<double>(count));
  report.simulation_noise_rms = std::sqrt(moved / static_cast<double>(count));
  report.fitted = AssessFit(fit);
  return report;
}

}  // namespace kurmet::tuner
