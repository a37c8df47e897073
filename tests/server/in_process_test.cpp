// In-process only: a robot that faults (injected through a test backend) and the runtime's
// orderly shutdown in the middle of a drop.
#include <gtest/gtest.h>

#include <atomic>

#include "plant/plant_config.hpp"
#include "server/server_runtime.hpp"
#include "server/sim_robot_backend.hpp"
#include "tests/server/client_support.hpp"
#include "tests/server/server_target.hpp"

namespace kurmet::testing {
namespace {

// The simulated robot, failing every command from a given tick of each sequence on, as a
// faulted amplifier or a diverged simulation would; counts the hold commands it receives.
class FaultingRobot final : public plant::RobotInterface {
 public:
  FaultingRobot(plant::RobotInterface& robot, long fault_at_tick, std::atomic<int>* holds)
      : robot_(robot), fault_at_tick_(fault_at_tick), holds_(holds) {}
  std::string backend() const override { return robot_.backend(); }
  double control_period_s() const override { return robot_.control_period_s(); }
  plant::RobotStatus Prepare(const plant::StartPose& pose, plant::MotorCommand* holding) override {
    ticks_ = 0;
    return robot_.Prepare(pose, holding);
  }
  plant::SensorReadings Read() override { return robot_.Read(); }
  plant::RobotStatus Write(const plant::MotorCommand& command) override {
    if (++ticks_ >= fault_at_tick_) return {false, "injected amplifier fault"};
    return robot_.Write(command);
  }
  plant::RobotStatus HoldMotors() override {
    ++*holds_;
    if (ticks_ >= fault_at_tick_) return {false, "injected amplifier fault"};
    return robot_.HoldMotors();
  }

 private:
  plant::RobotInterface& robot_;
  const long fault_at_tick_;
  std::atomic<int>* holds_;
  long ticks_ = 0;
};

// The sim backend with a FaultingRobot in front of its robot.
class FaultingBackend final : public server::RobotBackend {
 public:
  FaultingBackend(long fault_at_tick, std::atomic<int>* holds)
      : sim_(std::make_shared<const plant::PlantModel>(
                 plant::LoadPlantModel(plant::DefaultPlantConfigPath())),
             plant::NamedIntegrator("default")),
        robot_(sim_.robot(), fault_at_tick, holds) {}
  std::string name() const override { return "sim"; }
  bool connected() const override { return true; }
  std::string integrator() const override { return sim_.integrator(); }
  bool has_ground_truth() const override { return true; }
  plant::RobotInterface& robot() override { return robot_; }
  const plant::PlantModel& model() const override { return sim_.model(); }
  plant::PlantSample GroundTruth() override { return sim_.GroundTruth(); }

 private:
  server::SimRobotBackend sim_;
  FaultingRobot robot_;
};

server::ServerOptions InProcessOptions() {
  server::ServerOptions options;
  options.listen_address.clear();
  options.data_dir = MakeTemporaryDirectory("in-process");
  return options;
}

TEST(InProcess, ARobotFaultEndsTheDropHoldingAndIsTheLastFault) {
  std::atomic<int> holds{0};
  server::ServerRuntime runtime(InProcessOptions(), std::make_unique<FaultingBackend>(150, &holds));
  auto robot = v1::RobotService::NewStub(runtime.InProcessChannel());
  const v1::RunSequenceRequest request = DropRequest(1.0);
  const SequenceCall call = CallSequence(*robot, request);
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::INTERNAL);
  ErrorInfoView info = ErrorInfoOf(call.status);
  EXPECT_EQ(info.reason, "ROBOT_FAULT");
  EXPECT_EQ(info.metadata["fault"], "injected amplifier fault");
  EXPECT_GE(holds.load(), 1) << "the motors must be commanded to hold after a fault";

  const v1::RobotStatus status = GetStatus(*robot);
  EXPECT_EQ(status.motion_state(), v1::MOTION_STATE_IDLE);
  ASSERT_TRUE(status.has_last_fault());
  EXPECT_EQ(status.last_fault().message(), "injected amplifier fault");
  EXPECT_EQ(status.last_fault().operation(), call.operation);
  EXPECT_NEAR(status.last_fault().t_s(), 0.150, 0.0015);

  // The robot is usable again (the next drop prepares a fresh pose) — and faults again at
  // its tick 150, which the backend counts per drop.
  const SequenceCall again = CallSequence(*robot, request);
  EXPECT_EQ(again.status.error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_EQ(GetStatus(*robot).last_fault().operation(), again.operation);
}

TEST(InProcess, ShutdownMidDropStopsTheRobotAndFinishesStreams) {
  server::ServerOptions options = InProcessOptions();
  options.realtime = true;
  server::ServerRuntime runtime(options);
  auto robot = v1::RobotService::NewStub(runtime.InProcessChannel());
  TelemetryRecorder telemetry(*robot, 100);
  SequenceCall call;
  std::thread runner([&] { call = CallSequence(*robot, DropRequest(5.0)); });
  ASSERT_TRUE(WaitUntilRunning(*robot, 0.2));
  runtime.Shutdown();
  runner.join();
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(ErrorInfoOf(call.status).reason, "SERVER_SHUTTING_DOWN");
  ASSERT_TRUE(telemetry.WaitEnded(std::chrono::seconds(10)));
  const grpc::Status ended = telemetry.Stop();
  EXPECT_TRUE(ended.ok()) << "the telemetry stream ends OK at shutdown: " << ended.error_code()
                          << " " << ended.error_message();
  ASSERT_FALSE(telemetry.samples().empty());
  EXPECT_TRUE(telemetry.samples().back().motors_holding());
}

TEST(InProcess, UnknownRobotBackendsAreStartupErrors) {
  server::ServerOptions options = InProcessOptions();
  options.robot = "galil";
  EXPECT_THROW(server::ServerRuntime{options}, server::StartupError);
  options.robot = "sim";
  options.plant_set = {"ground.kinetic_friction=-1"};
  try {
    server::ServerRuntime runtime(options);
    FAIL() << "an invalid plant must not start";
  } catch (const server::StartupError& e) {
    EXPECT_NE(std::string(e.what()).find("ground.kinetic_friction"), std::string::npos);
  }
}

}  // namespace
}  // namespace kurmet::testing
