// kurmetd --robot galil:// against galil-emu, two real processes over loopback sockets: a
// drop runs through the one service path on the Galil link with sensor telemetry only,
// an emergency stop turns the emulator's motors off and they stay off until the next
// sequence reconnects, and kurmetd killed with kill -9 in the
// middle of a sequence leaves the emulator's motors stopped by its watchdog within 10 ms.
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <thread>

#include "galil/command_channel.hpp"
#include "galil/number_format.hpp"
#include "tests/listening_process.hpp"
#include "tests/real_time_thread.hpp"
#include "tests/server/client_support.hpp"
#include "tests/server/kurmetd_process.hpp"
#include "tests/server/server_target.hpp"

namespace kurmet::testing {
namespace {

/// The servo sample of configs/galil.yaml (TM 500): TM / 1024 ms.
constexpr double kSampleS = 500.0 / 1024.0e3;

struct GalilRig {
  std::unique_ptr<ListeningProcess> emulator;
  std::unique_ptr<KurmetdProcess> kurmetd;
  std::unique_ptr<v1::RobotService::Stub> robot;
};

GalilRig StartRig(const std::string& stem) {
  GalilRig rig;
  rig.emulator = std::make_unique<ListeningProcess>(
      KURMET_GALIL_EMU_PATH, std::vector<std::string>{"--listen", "127.0.0.1:0"});
  const std::string port = std::to_string(rig.emulator->port());
  rig.kurmetd = std::make_unique<KurmetdProcess>(std::vector<std::string>{
      "--robot", "galil://127.0.0.1:" + port, "--galil-set", "connection.udp_port=" + port,
      "--data-dir", MakeTemporaryDirectory(stem).string()});
  rig.robot = v1::RobotService::NewStub(
      grpc::CreateChannel(rig.kurmetd->address(), grpc::InsecureChannelCredentials()));
  return rig;
}

/// A query's number on another handle of the emulator, as a second lab tool would ask.
double Number(galil::CommandChannel& channel, const std::string& line) {
  const galil::Result<std::string> text = channel.Query(line, 2.0);
  if (!text.ok()) {
    ADD_FAILURE() << line << ": " << text.problem();
    return NAN;
  }
  const galil::Result<double> value = galil::ParseGalilNumber(text.value());
  return value.ok() ? value.value() : NAN;
}

bool AllMotorsOff(galil::CommandChannel& channel) {
  for (const char axis : {'A', 'B', 'C', 'D'}) {
    if (Number(channel, std::string("MG _MO") + axis) != 1.0) return false;
  }
  return true;
}

TEST(GalilBackend, ADropRunsThroughTheServicePathOnTheGalilLink) {
  GalilRig rig = StartRig("galil-drop");
  const v1::RobotStatus idle = GetStatus(*rig.robot);
  EXPECT_EQ(idle.backend(), "galil");
  EXPECT_NEAR(idle.control_period_s(), 2 * kSampleS, 1e-12);

  v1::RunSequenceRequest request = DropRequest(1.0);
  request.set_telemetry_decimation(10);
  const SequenceCall call = CallSequence(*rig.robot, request);
  ASSERT_TRUE(call.status.ok()) << call.status.error_message() << "\n" << rig.kurmetd->log();
  ASSERT_TRUE(call.has_result);
  // The robot was held at 0.60 m and let go: its torso settles on its legs, as the
  // simulated drop's does (Sec. 2.5.2), within what the boom encoders resolve.
  ASSERT_FALSE(call.samples.empty());
  EXPECT_EQ(call.samples.front().source(), v1::TELEMETRY_SOURCE_SENSORS);
  EXPECT_NEAR(call.samples.front().torso_height_m(), 0.60, 1e-3);
  EXPECT_LT(call.samples.back().torso_height_m(), 0.59);
  EXPECT_TRUE(GetStatus(*rig.robot).connected());
  // After the sequence the contour ended and the motors hold with the servo on: the
  // watchdog, disarmed, never turned them off while the link sat idle.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  galil::CommandChannel watcher;
  ASSERT_TRUE(watcher.Connect("127.0.0.1", rig.emulator->port(), 2.0).ok());
  EXPECT_EQ(Number(watcher, "MG kwdtrip"), 0.0);
  for (const char axis : {'A', 'B', 'C', 'D'}) {
    EXPECT_EQ(Number(watcher, std::string("MG _MO") + axis), 0.0) << axis;
  }
}

TEST(GalilBackend, AnEmergencyStopTurnsTheMotorsOffMidSequence) {
  GalilRig rig = StartRig("galil-estop");
  SequenceCall call;
  std::thread runner([&] { call = CallSequence(*rig.robot, DropRequest(5.0)); });
  ASSERT_TRUE(WaitUntilRunning(*rig.robot, 0.2));
  grpc::ClientContext context;
  SetDeadline(context, kCallDeadline);
  v1::StopRequest stop;
  stop.set_emergency(true);
  v1::StopResponse response;
  ASSERT_TRUE(rig.robot->Stop(&context, stop, &response).ok());
  runner.join();
  EXPECT_TRUE(response.was_running());
  EXPECT_TRUE(response.motors_off());
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::CANCELLED) << call.status.error_message();
  EXPECT_EQ(ErrorInfoOf(call.status).reason, "EMERGENCY_STOP");
  galil::CommandChannel watcher;
  ASSERT_TRUE(watcher.Connect("127.0.0.1", rig.emulator->port(), 2.0).ok());
  EXPECT_TRUE(AllMotorsOff(watcher));
  // Nothing moves by itself: the link is closed and the motors stay off until a client asks
  // for another sequence, which reconnects and runs; twice, so a reconnect leaves nothing
  // behind that breaks the next one.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(AllMotorsOff(watcher));
  EXPECT_FALSE(GetStatus(*rig.robot).connected());
  for (int again = 0; again < 2; ++again) {
    const SequenceCall next = CallSequence(*rig.robot, DropRequest(0.5));
    EXPECT_TRUE(next.status.ok()) << again << ": " << next.status.error_message() << "\n"
                                  << rig.kurmetd->log();
    EXPECT_TRUE(GetStatus(*rig.robot).connected()) << again;
    EXPECT_EQ(Number(watcher, "MG _MOA"), 0.0) << again << ": the motors hold after the drop";
  }
}

/// A 5 s drop through kurmetd on the emulator, interrupted by `interrupt` once it runs:
/// the emulator's motors must be off, by its watchdog, within 10 ms (emulated time) of the
/// last sample another handle read before the interruption (kurmetd streams segments until
/// then, so its last one goes out after that sample). `resume` runs before the drop's call
/// is awaited; the call is returned.
SequenceCall InterruptADrop(GalilRig& rig, const std::function<void()>& interrupt,
                            const std::function<void()>& resume, const char* what) {
  SequenceCall call;
  std::thread runner([&] { call = CallSequence(*rig.robot, DropRequest(5.0)); });
  galil::CommandChannel watcher;
  const bool running = WaitUntilRunning(*rig.robot, 0.3);
  EXPECT_TRUE(running);
  EXPECT_TRUE(watcher.Connect("127.0.0.1", rig.emulator->port(), 2.0).ok());
  EXPECT_FALSE(AllMotorsOff(watcher));
  double before = 0;
  {
    // Above galil-emu's 60 and kurmetd's 50: the clock read and the interruption follow each
    // other within microseconds even beside busy loops, so the measured time starts at about
    // kurmetd's last segment rather than at this test's own scheduling delay.
    const RealTimeThread quick(70);
    before = Number(watcher, "MG TIME");
    interrupt();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(AllMotorsOff(watcher));
  EXPECT_EQ(Number(watcher, "MG kwdtrip"), 1.0);
  const double stopped_after_s = (Number(watcher, "MG kwdtime") - before) * kSampleS;
  std::cout << "the emulator's motors were off " << stopped_after_s * 1e3
            << " ms after the last sample read before " << what << "\n";
  EXPECT_GT(stopped_after_s, 0.0);
  EXPECT_LE(stopped_after_s, 10e-3);
  resume();
  runner.join();
  return call;
}

/// A thread of the process that runs at SCHED_FIFO (kurmetd's control thread with a Galil,
/// which raises itself as it starts: waited for up to 2 s; none without the privilege).
std::optional<pid_t> RealTimeThreadOf(pid_t pid) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < deadline) {
    for (const auto& task :
         std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
      const pid_t tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
      if (sched_getscheduler(tid) == SCHED_FIFO) return tid;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return std::nullopt;
}

// SIGKILL ends every thread of kurmetd at once, before kill() returns to this test.
TEST(GalilBackend, Kill9MidSequenceStopsTheEmulatorsMotorsWithin10Ms) {
  GalilRig rig = StartRig("galil-kill9");
  InterruptADrop(
      rig, [&] { rig.kurmetd->SignalAndWait(SIGKILL, std::chrono::seconds(5)); }, [] {},
      "the kill");
}

// kill -9 closes kurmetd's socket, which the emulator's watchdog also acts on at once. A
// frozen kurmetd (SIGSTOP: a hung host) keeps it open; the watchdog must then act on the
// queue running dry, as it would on a real controller. SIGSTOP stops a process once one of
// its threads takes the signal: sent to the process, an ordinary thread may take it only
// after waiting for a core under load, while the control thread goes on streaming for a
// few samples. Sent to the control thread (tgkill), it stops the streaming at once.
TEST(GalilBackend, AFrozenKurmetdStopsTheEmulatorsMotorsWithin10Ms) {
  GalilRig rig = StartRig("galil-sigstop");
  const pid_t pid = rig.kurmetd->pid();
  const std::optional<pid_t> control_thread = RealTimeThreadOf(pid);
  const SequenceCall call = InterruptADrop(
      rig,
      [&] {
        if (control_thread) {
          tgkill(pid, *control_thread, SIGSTOP);
        } else {
          kill(pid, SIGSTOP);  // without the privilege for SCHED_FIFO: the process
        }
        int status = 0;
        EXPECT_EQ(waitpid(pid, &status, WUNTRACED), pid);
        EXPECT_TRUE(WIFSTOPPED(status));
      },
      [&] { kill(pid, SIGCONT); }, "kurmetd froze");
  // Thawed, kurmetd finds its link lost: the sequence ends UNAVAILABLE, nothing moves.
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::UNAVAILABLE) << call.status.error_message();
  EXPECT_EQ(ErrorInfoOf(call.status).reason, "ROBOT_DISCONNECTED");
}

}  // namespace
}  // namespace kurmet::testing
