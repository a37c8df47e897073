// Calibration against logs whose parameters are known: a synthetic drop made on the plant
// with chosen values (the truth the fit must find), and the drop log's reader on bad input.
// The identifiability the report gives is checked against the thesis' own explanation
// (Sec. 2.5.2): the feet slide through every stance, so static friction leaves no trace.
#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <string>

#include "control/simulated_run.hpp"
#include "plant/parameter_access.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "tuner/calibration.hpp"

namespace kurmet::tuner {
namespace {

plant::PlantParameters Nominal() {
  return plant::LoadPlantParameters(plant::DefaultPlantConfigPath());
}

// The drop of Sec. 2.5.2, shortened to its first touchdown, flight and second touchdown.
control::DropSpec ShortDrop() {
  control::DropSpec d;
  d.duration_s = 1.0;
  return d;
}

std::string LogOf(plant::PlantParameters truth, double noise, std::uint64_t seed = 1) {
  return SimulateDropLog(std::make_shared<const plant::PlantModel>(plant::BuildPlantModel(truth)),
                         plant::NamedIntegrator("default"), ShortDrop(), noise, seed);
}

CalibrationSettings Settings(const std::string& log, std::vector<std::string> fit) {
  CalibrationSettings s;
  s.plant = Nominal();
  s.integrator = plant::NamedIntegrator("default");
  s.drop = ShortDrop();
  s.log = ParseDropLog(log, "test log");
  s.fit = std::move(fit);
  return s;
}

TEST(DropLog, ReadsBackTheSensorChannelsOfTheSimulatedDrop) {
  const plant::PlantParameters p = Nominal();
  auto model = std::make_shared<const plant::PlantModel>(plant::BuildPlantModel(p));
  std::vector<std::array<double, kDropLogChannels>> truth;
  const auto controller = ShortDrop().MakeController();
  control::RunOnSimulatedRobot(
      model, plant::NamedIntegrator("default"), *controller, [&](const plant::PlantSample& s) {
        truth.push_back({s.boom_elevation_rad, s.joint_angle_rad[0], s.joint_angle_rad[1],
                         s.joint_angle_rad[2], s.joint_angle_rad[3], s.motor_angle_rad[0],
                         s.motor_angle_rad[1], s.motor_angle_rad[2], s.motor_angle_rad[3]});
      });
  const DropLog clean = ParseDropLog(LogOf(p, 0), "clean");
  ASSERT_EQ(clean.values.size(), truth.size());
  EXPECT_NEAR(clean.t_s.back(), 1.0, 1e-9);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    for (std::size_t c = 0; c < kDropLogChannels; ++c)
      ASSERT_EQ(clean.values[k][c], truth[k][c]) << "row " << k << " channel " << c;
  }
  // One resolution of Gaussian noise: 1001 samples per channel put the sample standard
  // deviation within 10 % of it.
  const DropLog noisy = ParseDropLog(LogOf(p, 1.0, 7), "noisy");
  const auto resolution = DropLogResolution(*model);
  for (std::size_t c = 0; c < kDropLogChannels; ++c) {
    double sum = 0, square = 0;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const double d = (noisy.values[k][c] - truth[k][c]) / resolution[c];
      sum += d;
      square += d * d;
    }
    const double n = static_cast<double>(truth.size());
    EXPECT_NEAR(sum / n, 0.0, 0.12) << DropLogColumns()[c];
    EXPECT_NEAR(std::sqrt(square / n - (sum / n) * (sum / n)), 1.0, 0.1) << DropLogColumns()[c];
  }
}

TEST(DropLog, NamesTheLineAndColumnOfWhatItCannotRead) {
  const std::string good = LogOf(Nominal(), 0);
  const std::string header = good.substr(0, good.find('\n') + 1);
  auto error_of = [](const std::string& csv) {
    try {
      ParseDropLog(csv, "drop.csv");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(""), "drop.csv: the log is empty");
  // A header behind a UTF-8 byte order mark (a spreadsheet's export) reads as without it.
  EXPECT_EQ(ParseDropLog("\xEF\xBB\xBF" + good, "bom.csv").values.size(),
            ParseDropLog(good, "plain.csv").values.size());
  EXPECT_NE(error_of("t_s,boom_elevation_rad\n0,0\n").find("line 1: no column 'right_hip_rad'"),
            std::string::npos);
  // Row 3 (line 4) with its elevation made NaN, then cut short, then out of order.
  std::vector<std::string> lines;
  for (std::size_t at = 0, next; (next = good.find('\n', at)) != std::string::npos; at = next + 1)
    lines.push_back(good.substr(at, next - at));
  auto with_line = [&](std::size_t i, const std::string& text) {
    std::string csv;
    for (std::size_t k = 0; k < lines.size(); ++k) csv += (k == i ? text : lines[k]) + "\n";
    return csv;
  };
  // boom_elevation_rad is the sixth cell.
  std::string nan_row = lines[3];
  std::size_t cell = 0;
  for (int comma = 0; comma < 5; ++comma) cell = nan_row.find(',', cell) + 1;
  nan_row = nan_row.substr(0, cell) + "nan" + nan_row.substr(nan_row.find(',', cell));
  EXPECT_EQ(error_of(with_line(3, nan_row)),
            "drop.csv: line 4, column 'boom_elevation_rad': 'nan' is not a finite number");
  EXPECT_EQ(error_of(with_line(3, "0.002,0.5")),
            "drop.csv: line 4, column 'boom_elevation_rad': missing");
  EXPECT_NE(error_of(with_line(3, lines[2])).find("line 4, column 't_s'"), std::string::npos);
  EXPECT_NE(error_of(header + lines[5] + "\n").find("the log starts at the release"),
            std::string::npos);
  EXPECT_EQ(error_of(header + lines[1] + "\n" + lines[2] + "\n"),
            "drop.csv: 2 rows; a drop log needs at least 10");
}

TEST(Calibration, RefusesFitKeysThatAreNotRealPlantParameters) {
  const std::string log = LogOf(Nominal(), 0);
  auto error_of = [&](std::vector<std::string> fit) {
    try {
      CalibrationProblem problem(Settings(log, std::move(fit)));
    } catch (const InvalidCalibration& e) {
      EXPECT_EQ(e.field(), "fit");
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of({"ground.friction"}),
            "fit: plant key 'ground.friction' is not a parameter of the plant configuration");
  EXPECT_EQ(error_of({"legs.right_thigh_com_m"}),
            "fit: plant key 'legs.right_thigh_com_m' is not a real number (an integer or a "
            "vector)");
  EXPECT_EQ(error_of({"usea.pretension_torque_nm", "usea.pretension_torque_nm"}),
            "fit: usea.pretension_torque_nm is named twice");
  EXPECT_NE(error_of({"boom.yaw_damping_nm_s_rad"}).find("must be above 0"), std::string::npos);
}

TEST(Calibration, TheTruthLeavesNoResidualOnANoiseFreeLog) {
  plant::PlantParameters truth = Nominal();
  truth.usea.pretension_torque_nm = 2.4;
  const CalibrationProblem problem(
      Settings(LogOf(truth, 0), {"usea.pretension_torque_nm", "ground.kinetic_friction"}));
  const Evaluation at_truth = problem.Evaluate({2.4, truth.ground.kinetic_friction}, 0);
  ASSERT_TRUE(at_truth.ok) << at_truth.failure;
  EXPECT_EQ(at_truth.residuals.size(), problem.residual_count());
  EXPECT_EQ(at_truth.objective, 0.0);
  const Evaluation at_start = problem.Evaluate(problem.start(), 0);
  ASSERT_TRUE(at_start.ok) << at_start.failure;
  EXPECT_GT(at_start.objective, 1.0);  // 0.4 N m of pretension moves the sensors by many counts
}

TEST(Calibration, RecoversThePretensionAndKineticFrictionThatMadeTheLog) {
  KURMET_RELEASE_ONLY("CalibrationJob.FitsTheLog...");
  plant::PlantParameters truth = Nominal();
  truth.usea.pretension_torque_nm = 2.4;  // +20 % from the start, 2 N m (Table A.7)
  truth.ground.kinetic_friction = 0.255;  // -15 % from 0.3 (Table A.10)
  CalibrationSettings s =
      Settings(LogOf(truth, 1.0, 3),
               {"usea.pretension_torque_nm", "ground.kinetic_friction", "ground.static_friction"});
  const CalibrationProblem problem(s);
  OptimiserSettings o;
  o.algorithm = "ipopt";
  o.max_evaluations = 200;
  o.workers = 2;
  o.max_stall_evaluations = 30;
  const OptimiseResult result = Optimise(problem, o);
  ASSERT_TRUE(result.best.evaluation.ok);
  const CalibrationReport report = ReportCalibration(problem, result);
  ASSERT_EQ(report.fitted.size(), 3u);
  const FittedParameter& tau = report.fitted[0];
  const FittedParameter& mu_k = report.fitted[1];
  const FittedParameter& mu_s = report.fitted[2];
  EXPECT_NEAR(tau.value, 2.4, 0.05 * 2.4) << result.stop_reason;
  EXPECT_NEAR(mu_k.value, 0.255, 0.05 * 0.255);
  EXPECT_TRUE(tau.identifiable) << tau.why;
  // mu_k's 1 % step moves the residuals about as much as the simulation's own noise does
  // (CONTROL.md §6): recovered, but not called identifiable either way.
  EXPECT_LE(tau.ci95_low, 2.4);
  EXPECT_GE(tau.ci95_high, 2.4);
  // Sec. 2.5.2: the feet slide through every stance, so mu_s does not act.
  EXPECT_FALSE(mu_s.identifiable);
  EXPECT_EQ(mu_s.why, "no effect on the logged signals above the simulation's own noise");
  EXPECT_LT(report.simulation_noise_rms, 1.0);
  // The fit's residuals are the noise put in, one resolution rms, with the simulation's own.
  EXPECT_GT(report.residual_rms, 1.0);
  EXPECT_LT(report.residual_rms, std::hypot(1.0, report.simulation_noise_rms) + 0.1);
}

// A linear least-squares fit, r = A (x - x_fit) + e: the intervals against s^2 (A^T A)^-1
// computed here directly, and each reason a parameter is not identifiable.
FitStatistics LinearFit(const std::vector<std::vector<double>>& columns) {
  FitStatistics f;
  const std::size_t n = columns.size(), count = columns[0].size();
  for (std::size_t j = 0; j < n; ++j) f.names.push_back(std::string(1, char('a' + j)));
  f.x = {2.0, 3.0, 5.0};
  f.x.resize(n, 1.0);
  f.start = f.x;
  f.lower.assign(n, 0.1);
  f.upper.assign(n, 100.0);
  for (std::size_t i = 0; i < count; ++i)
    f.residuals.push_back(0.1 * (static_cast<double>((i * 7) % 11) - 5.0));
  f.jacobian = columns;
  f.difference_step = 0.01;
  return f;
}

std::vector<double> Column(std::size_t count, double (*g)(double)) {
  std::vector<double> c;
  for (std::size_t i = 0; i < count; ++i) c.push_back(g(static_cast<double>(i)));
  return c;
}

TEST(Calibration, IntervalsAreTheGaussNewtonCovariancePlusTheNoisesMostAndNameWhyNot) {
  constexpr std::size_t kCount = 40;
  const auto a = Column(kCount, [](double i) { return std::sin(i); });
  const auto b = Column(kCount, [](double i) { return std::cos(0.3 * i); });
  const auto c = Column(kCount, [](double) { return 1.0; });
  FitStatistics fit = LinearFit({a, b, c});
  Eigen::MatrixXd A(kCount, 3);
  for (std::size_t i = 0; i < kCount; ++i) {
    A(static_cast<Eigen::Index>(i), 0) = a[i];
    A(static_cast<Eigen::Index>(i), 1) = b[i];
    A(static_cast<Eigen::Index>(i), 2) = c[i];
  }
  const Eigen::MatrixXd inverse = (A.transpose() * A).inverse();
  double sum = 0;
  for (double r : fit.residuals) sum += r * r;
  const double s2 = sum / (kCount - 3);
  for (const double noise : {0.0, 0.04}) {
    fit.noise_square_norm = noise;
    const std::vector<FittedParameter> out = AssessFit(fit);
    ASSERT_EQ(out.size(), 3u);
    for (Eigen::Index j = 0; j < 3; ++j) {
      const double half =
          1.959963984540054 * std::sqrt(s2 * inverse(j, j)) + std::sqrt(noise * inverse(j, j));
      const FittedParameter& f = out[static_cast<std::size_t>(j)];
      EXPECT_NEAR(f.ci95_high - f.value, half, 1e-9 * half) << f.key;
      EXPECT_NEAR(f.value - f.ci95_low, half, 1e-9 * half) << f.key;
      EXPECT_TRUE(f.identifiable) << f.key << ": " << f.why;
    }
  }

  // b and c proportional: neither can be told from the other; a still can.
  const auto b2 = Column(kCount, [](double i) { return 2.0 * std::cos(0.3 * i); });
  fit = LinearFit({a, b, b2});
  std::vector<FittedParameter> out = AssessFit(fit);
  EXPECT_TRUE(out[0].identifiable) << out[0].why;
  EXPECT_EQ(out[1].why, "its effect on the log is a combination of the others'");
  EXPECT_EQ(out[2].why, "its effect on the log is a combination of the others'");

  // c nearly b: both wide, each named as the other's partner.
  const auto b3 =
      Column(kCount, [](double i) { return std::cos(0.3 * i) + 1e-3 * std::sin(2 * i); });
  fit = LinearFit({a, b, b3});
  out = AssessFit(fit);
  EXPECT_EQ(out[1].why.rfind("correlated with c (", 0), 0u) << out[1].why;
  EXPECT_EQ(out[2].why.rfind("correlated with b (", 0), 0u) << out[2].why;

  // A value on its bound; a parameter without effect above the noise.
  fit = LinearFit({a, b, c});
  fit.x[0] = fit.lower[0];
  EXPECT_EQ(AssessFit(fit)[0].why, "at its bound");
  fit = LinearFit({a, b, std::vector<double>(kCount, 1e-9)});
  fit.noise_square_norm = 1e-6;
  EXPECT_EQ(AssessFit(fit)[2].why,
            "no effect on the logged signals above the simulation's own noise");
  fit.jacobian.clear();
  EXPECT_EQ(AssessFit(fit)[0].why.rfind("no Jacobian at the best point", 0), 0u);
}

}  // namespace
}  // namespace kurmet::tuner
