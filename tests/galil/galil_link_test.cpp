// The Galil link (galil/galil_link.hpp) against galil-emu over loopback sockets: connect,
// a held start, the pace of the controller's sample clock, a drop that agrees with the
// simulated robot's, and the faults: the emulator killed mid-run, the host gone silent
// (the watchdog turns the motors off), a controller that is not there.
#include "galil/galil_link.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <thread>

#include "control/drop.hpp"
#include "control/runner.hpp"
#include "galil/command_channel.hpp"
#include "galil/number_format.hpp"
#include "plant/config_location.hpp"
#include "plant/held_pose.hpp"
#include "plant/plant_config.hpp"
#include "plant/sensors.hpp"
#include "plant/simulated_robot.hpp"
#include "tests/listening_process.hpp"
#include "tests/real_time_thread.hpp"

namespace kurmet::galil {
namespace {

using testing::ListeningProcess;

/// galil-emu at KURMET_GALIL_TEST_EMU_SPEED: real time, or slower in the sanitizer tree.
std::unique_ptr<ListeningProcess> StartEmulator(std::vector<std::string> args = {}) {
  std::vector<std::string> all{"--listen", "127.0.0.1:0", "--speed", KURMET_GALIL_TEST_EMU_SPEED};
  all.insert(all.end(), args.begin(), args.end());
  return std::make_unique<ListeningProcess>(KURMET_GALIL_EMU_PATH, all);
}

GalilConfig ConfigFor(const ListeningProcess& emulator) {
  GalilConfig config = LoadGalilConfig(DefaultGalilConfigPath());
  config.host = "127.0.0.1";
  config.tcp_port = emulator.port();
  config.udp_port = emulator.port();
  return config;
}

/// The host's model as kurmetd builds it for --robot galil://: ticking at the segment.
std::shared_ptr<const plant::PlantModel> HostModel(const GalilConfig& config) {
  return std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath(), HostModelOverrides(config)));
}

/// The link's thread is the test's: it gets the priority kurmetd's control thread gets
/// (server/robot_owner.cpp), so that a loaded machine does not starve the contour (the
/// emulator runs above it). Without the permission the tests still run, less robustly.
class GalilLinkTest : public ::testing::Test {
 protected:
  testing::RealTimeThread realtime_{50};
};

/// A second handle on the emulator, as another tool would open one: the value of a query.
double QueryNumber(CommandChannel& channel, const std::string& line) {
  const Result<std::string> text = channel.Query(line, 1.0);
  if (!text.ok()) ADD_FAILURE() << line << ": " << text.problem();
  const Result<double> value = ParseGalilNumber(text.ok() ? text.value() : "nan");
  return value.ok() ? value.value() : NAN;
}

TEST_F(GalilLinkTest, PreparesTheHeldPoseAndPacesOnTheControllersSampleClock) {
  const auto emulator = StartEmulator();
  const GalilConfig config = ConfigFor(*emulator);
  const auto model = HostModel(config);
  GalilLink link(config, model);
  const plant::StartPose pose{0.60, -10.0 * M_PI / 180.0, 10.0 * M_PI / 180.0, 0.0};
  plant::MotorCommand holding;
  const plant::RobotStatus prepared = link.Prepare(pose, &holding);
  ASSERT_TRUE(prepared.ok) << prepared.message << "\n" << emulator->log();
  EXPECT_TRUE(link.connected());

  // The holding setpoints are the pose's, as the host's model computes them.
  const plant::HeldPose held = plant::MakeHeldPose(*model, pose);
  const double count_rad = 2.0 * M_PI / config.motor_counts_per_rev;
  for (int m = 0; m < plant::kNumMotors; ++m) {
    EXPECT_NEAR(holding.motor_setpoint_rad[m], held.motor_setpoints_rad[m], 1e-12) << m;
  }
  // Held by the hand: the boom encoders read the pose's height (Eq. C.1), within what
  // a boom count moves the torso (0.63 mm at the boom's 1 m per 10000-count revolution).
  const plant::DecodedSensors start = plant::DecodeSensors(*model, link.Read());
  EXPECT_NEAR(start.torso_height_m, 0.60, 1e-3);
  EXPECT_EQ(link.Read().t_s, 0.0);
  // The motors hold the pose's USEA preload with a proportional loop (KI 0): once the
  // servo takes the load they sit off their setpoints by its steady error, a few counts
  // (the simulated robot starts exactly on them, before its first servo sample).
  for (int m = 0; m < plant::kNumMotors; ++m) {
    EXPECT_NEAR(start.motor_angle_rad[m], held.motor_setpoints_rad[m], 5 * count_rad) << m;
  }

  // Every Write is one contour segment: 2^DT samples of the controller's clock (TM / 1024
  // ms each), whatever the host's clock says.
  constexpr int kTicks = 200;
  for (int k = 0; k < kTicks; ++k) {
    const plant::RobotStatus s = link.Write(holding);
    ASSERT_TRUE(s.ok) << s.message;
  }
  const double segment_s = std::ldexp(config.sample_time_tm / 1024.0e3, config.contour_dt);
  EXPECT_DOUBLE_EQ(link.control_period_s(), segment_s);
  EXPECT_NEAR(link.Read().t_s, kTicks * segment_s, 1.01 * segment_s);
  // The hand let go at the first Write: the robot has fallen onto its feet.
  EXPECT_LT(plant::DecodeSensors(*model, link.Read()).torso_height_m, 0.59);
}

TEST_F(GalilLinkTest, ADropAgreesWithTheSimulatedRobotsTickByTick) {
  control::DropSpec spec;
  spec.duration_s = 1.0;
  struct Trace {
    std::vector<double> t_s, height_m;
  };
  auto run = [&](plant::RobotInterface& robot, const plant::PlantModel& model) {
    control::DropController drop(spec);
    Trace trace;
    control::RunHooks hooks;
    hooks.on_observation = [&](const control::Observation& o, bool) {
      trace.t_s.push_back(o.t_s);
      trace.height_m.push_back(o.sensors.torso_height_m);
    };
    const control::RunResult r = control::RunController(robot, model, drop, hooks);
    EXPECT_EQ(r.end, control::RunResult::End::kCompleted) << r.message;
    return trace;
  };
  const auto emulator = StartEmulator();
  const GalilConfig config = ConfigFor(*emulator);
  const auto galil_model = HostModel(config);
  GalilLink link(config, galil_model);
  const Trace galil = run(link, *galil_model);

  const auto sim_model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  plant::SimulatedRobot sim(sim_model, plant::NamedIntegrator("default"));
  const Trace simulated = run(sim, *sim_model);
  ASSERT_GT(galil.t_s.size(), 900u);
  ASSERT_GT(simulated.t_s.size(), 900u);

  // Each Galil tick against the simulated trace at the same robot time (linear
  // interpolation between its 1 ms ticks).
  double largest_m = 0;
  double lowest_galil_m = 1, lowest_sim_m = 1;
  for (std::size_t k = 0; k < galil.t_s.size(); ++k) {
    const double t = galil.t_s[k];
    if (t > simulated.t_s.back()) break;
    const auto after = std::lower_bound(simulated.t_s.begin(), simulated.t_s.end(), t);
    const std::size_t j = static_cast<std::size_t>(after - simulated.t_s.begin());
    double h = simulated.height_m[j];
    if (j > 0 && simulated.t_s[j] > t) {
      const double f = (t - simulated.t_s[j - 1]) / (simulated.t_s[j] - simulated.t_s[j - 1]);
      h = simulated.height_m[j - 1] + f * (simulated.height_m[j] - simulated.height_m[j - 1]);
    }
    largest_m = std::max(largest_m, std::abs(galil.height_m[k] - h));
    lowest_galil_m = std::min(lowest_galil_m, galil.height_m[k]);
    lowest_sim_m = std::min(lowest_sim_m, h);
  }
  RecordProperty("largest_height_difference_m", std::to_string(largest_m));
  std::cout << "largest torso height difference " << largest_m * 1e3 << " mm; lowest "
            << lowest_galil_m << " m (galil) vs " << lowest_sim_m << " m (sim)\n";
  // The robot really dropped (Sec. 2.5.2: the torso falls by centimetres before it rebounds).
  EXPECT_LT(lowest_sim_m, 0.58);
  // Tolerance: the two differ in the servo sample (the emulator's Galil servoes at TM 500,
  // 488 us; the simulated robot at 1 ms), the tick (976.6 us against 1 ms) and the
  // quantisation of the 12-bit potentiometers; a boom count is 0.63 mm of height.
  EXPECT_LT(largest_m, 5e-3);
}

TEST_F(GalilLinkTest, TheEmulatorKilledMidRunIsALinkFaultAndNoMoreMotion) {
  auto emulator = StartEmulator();
  const GalilConfig config = ConfigFor(*emulator);
  GalilLink link(config, HostModel(config));
  plant::MotorCommand holding;
  const plant::RobotStatus prepared = link.Prepare(plant::StartPose{}, &holding);
  ASSERT_TRUE(prepared.ok) << prepared.message;
  for (int k = 0; k < 20; ++k) {
    const plant::RobotStatus s = link.Write(holding);
    ASSERT_TRUE(s.ok) << s.message;
  }
  emulator->SignalAndWait(SIGKILL, std::chrono::seconds(5));
  const plant::RobotStatus s = link.Write(holding);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("galil"), std::string::npos) << s.message;
  EXPECT_FALSE(link.connected());
  // It stays faulted: no write goes out until a new Prepare (which reconnects).
  EXPECT_FALSE(link.Write(holding).ok);
  EXPECT_FALSE(link.HoldMotors().ok);
}

TEST_F(GalilLinkTest, TheWatchdogTurnsTheMotorsOffWhenTheHostFallsSilent) {
  const auto emulator = StartEmulator();
  const GalilConfig config = ConfigFor(*emulator);
  GalilLink link(config, HostModel(config));
  plant::MotorCommand holding;
  const plant::RobotStatus prepared = link.Prepare(plant::StartPose{}, &holding);
  ASSERT_TRUE(prepared.ok) << prepared.message;
  for (int k = 0; k < 50; ++k) {
    const plant::RobotStatus s = link.Write(holding);
    ASSERT_TRUE(s.ok) << s.message;
  }
  // The host stops streaming (a hung control thread); another tool watches the controller.
  CommandChannel watcher;
  ASSERT_TRUE(watcher.Connect("127.0.0.1", emulator->port(), 1.0).ok());
  const double last_sample = static_cast<double>(link.last_record().sample_number);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(QueryNumber(watcher, "MG kwdtrip"), 1.0);
  for (const char axis : {'A', 'B', 'C', 'D'}) {
    EXPECT_EQ(QueryNumber(watcher, std::string("MG _MO") + axis), 1.0) << axis;
  }
  // Within issue 12's 10 ms of the last good exchange (the last record the link took came
  // at most one segment after its last segment went out): samples of TM / 1024 ms.
  const double sample_s = config.sample_time_tm / 1024.0e3;
  const double trip_samples =
      std::fmod(QueryNumber(watcher, "MG kwdtime") - last_sample + 65536.0, 65536.0);
  std::cout << "watchdog tripped " << trip_samples * sample_s * 1e3
            << " ms after the last record the host took\n";
  EXPECT_LE(trip_samples * sample_s, 10e-3);
  EXPECT_GT(trip_samples * sample_s, 0.0);
  // The host's next segment is refused (the contour ended), and the link says why.
  const plant::RobotStatus late = link.Write(holding);
  EXPECT_FALSE(late.ok);
  EXPECT_NE(late.message.find("the controller's watchdog had turned the motors off"),
            std::string::npos)
      << late.message;
}

TEST_F(GalilLinkTest, NoControllerIsAFaultNamingTheAddress) {
  GalilConfig config = LoadGalilConfig(DefaultGalilConfigPath());
  config.host = "127.0.0.1";
  config.tcp_port = 9;  // discard: nothing listens there on a test machine
  GalilLink link(config, HostModel(config));
  plant::MotorCommand holding;
  const plant::RobotStatus s = link.Prepare(plant::StartPose{}, &holding);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("127.0.0.1:9"), std::string::npos) << s.message;
  EXPECT_FALSE(link.connected());
}

}  // namespace
}  // namespace kurmet::galil
