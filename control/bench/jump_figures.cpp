// kurmet-jump-figures: the figures of the high jump (docs/CONTROL.md §5) on the simulated
// robot, printed as Markdown: the primary and recovery jumps of Table 5.1 from the drop
// launch and from each launch, the hopping launch's sequence ten times, and a sweep of
// Table 5.1's primary-jump values one at a time around their values.
//
//   kurmet-jump-figures [--section table-5-1|launches|repeat|sweep]...
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "control/fuzzy/rulebase_file.hpp"
#include "control/hop_sequence.hpp"
#include "control/jump/high_jump.hpp"
#include "control/runner.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/simulated_robot.hpp"

namespace {

using namespace kurmet;
using control::JumpParameters;
using control::JumpRecord;

struct Setup {
  std::shared_ptr<const plant::PlantModel> model;
  control::HoppingParameters hopping;
  JumpParameters jump;
  std::shared_ptr<const control::fuzzy::Rulebase>
      rulebase;  // the shipped one, for the hopping launch
  std::shared_ptr<const control::fuzzy::Adaptation> adaptation;
};

struct Jumped {
  bool completed = false;
  std::string message;
  std::vector<JumpRecord> jumps;
};

Jumped JumpOnce(const Setup& setup, const JumpParameters& jump,
                control::JumpLaunch launch = control::JumpLaunch::kDrop) {
  control::HighJumpSettings settings;
  settings.launch = launch;
  settings.recovery = true;
  control::HighJumpController controller(setup.hopping, jump, *setup.model, settings,
                                         setup.rulebase.get(), setup.adaptation.get());
  plant::SimulatedRobot robot(setup.model, plant::NamedIntegrator("default"));
  const control::RunResult r = control::RunController(robot, *setup.model, controller);
  return {r.end == control::RunResult::End::kCompleted, r.message, controller.records()};
}

/// The table's header; first_column: a leading column's title, or none.
void Header(const char* first_column = nullptr) {
  if (first_column) std::printf("| %s ", first_column);
  std::printf(
      "| primary TOF (m) | recovery TOF (m) | primary peak PD current (A) | primary hip / knee "
      "margin at the bottom (rad) | primary smallest hip / knee margin (rad) | lowest torso (m) "
      "| flags |\n");
  std::printf(first_column ? "|---|---|---|---|---|---|---|---|\n"
                           : "|---|---|---|---|---|---|---|\n");
}

std::string Row(const Jumped& j) {
  char text[512];
  if (j.jumps.size() < 2) {
    const std::string height =
        j.jumps.empty() ? "-" : std::to_string(std::lround(j.jumps[0].hop.height_m * 1000)) + " mm";
    std::snprintf(text, sizeof text, "| %s | | | | | | %s |", height.c_str(),
                  j.completed ? "" : ("fault: " + j.message).c_str());
    return text;
  }
  const JumpRecord& p = j.jumps[0];
  const JumpRecord& r = j.jumps[1];
  std::string flags;
  for (const JumpRecord* x : {&p, &r}) {
    const char* which = x == &p ? "primary" : "recovery";
    if (x->hop.joint_limit_contact)
      flags += std::string(flags.empty() ? "" : ", ") + which + ": joint limit";
    if (x->hop.shank_unsafe_at_liftoff)
      flags += std::string(flags.empty() ? "" : ", ") + which + ": shank unsafe at lift-off";
  }
  std::snprintf(text, sizeof text, "| %.3f | %.3f | %.0f | %.3f / %.3f | %.3f / %.3f | %.3f | %s |",
                p.hop.height_m, r.hop.height_m, p.hop.peak_current_a, p.at_bottom.hip_rad,
                p.at_bottom.knee_rad, p.smallest.hip_rad, p.smallest.knee_rad,
                std::min(p.hop.bottom_height_m, r.hop.bottom_height_m), flags.c_str());
  return text;
}

void Table51(const Setup& setup) {
  std::printf("## Table 5.1 from the drop launch (%.2f m TOF)\n\n", setup.jump.launch_height_m);
  Header();
  std::printf("%s\n\n", Row(JumpOnce(setup, setup.jump)).c_str());
}

// The record of the first hop of this role, or nullptr.
const JumpRecord* Find(const Jumped& j, control::JumpRole role) {
  for (const JumpRecord& r : j.jumps) {
    if (r.role == role) return &r;
  }
  return nullptr;
}

std::string Fixed(double v, int digits = 3) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

void Launches(const Setup& setup, const JumpParameters& jump, const char* file) {
  std::printf("## The primary and recovery jumps from each launch, %s\n\n", file);
  std::printf(
      "| launch | hops | launch TOF (m, m/s) | primary TOF (m) | recovery TOF (m) | last TOF (m) | "
      "primary peak PD current (A) | primary knee margin at the bottom (rad) | smallest hip / "
      "knee margin of any hop (rad) | lowest torso (m) | end |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (control::JumpLaunch launch :
       {control::JumpLaunch::kDrop, control::JumpLaunch::kGround, control::JumpLaunch::kHopping}) {
    const Jumped j = JumpOnce(setup, jump, launch);
    const JumpRecord* p = Find(j, control::JumpRole::kPrimary);
    const JumpRecord* r = Find(j, control::JumpRole::kRecovery);
    double lowest = 1e9, hip = 1e9, knee = 1e9;
    for (const JumpRecord& x : j.jumps) {
      lowest = std::min(lowest, x.hop.bottom_height_m);
      hip = std::min(hip, x.smallest.hip_rad);
      knee = std::min(knee, x.smallest.knee_rad);
    }
    std::string before = "-";
    if (p && p != &j.jumps.front()) {
      const JumpRecord& b = *(p - 1);
      before = Fixed(b.hop.height_m) + ", " + Fixed(b.hop.velocity_m_s);
    } else if (p) {
      before = "held at " + Fixed(setup.jump.launch_height_m, 2);
    }
    std::printf("| %s | %zu | %s | %s | %s | %s | %s | %s | %s / %s | %.3f | %s |\n",
                control::JumpLaunchName(launch), j.jumps.size(), before.c_str(),
                p ? Fixed(p->hop.height_m).c_str() : "-", r ? Fixed(r->hop.height_m).c_str() : "-",
                j.jumps.empty() ? "-" : Fixed(j.jumps.back().hop.height_m).c_str(),
                p ? Fixed(p->hop.peak_current_a, 0).c_str() : "-",
                p ? Fixed(p->at_bottom.knee_rad).c_str() : "-", Fixed(hip).c_str(),
                Fixed(knee).c_str(), lowest,
                j.completed ? "completed" : ("fault: " + j.message).c_str());
  }
  std::printf("\n");
}

// The hopping launch's whole sequence ten times: each the same to the last bit.
void Repeat(const Setup& setup) {
  constexpr int kRuns = 10;
  std::printf("## From hopping, %d times in a row\n\n", kRuns);
  const Jumped first = JumpOnce(setup, setup.jump, control::JumpLaunch::kHopping);
  int completed = first.completed ? 1 : 0, identical = 1;
  for (int i = 1; i < kRuns; ++i) {
    const Jumped j = JumpOnce(setup, setup.jump, control::JumpLaunch::kHopping);
    completed += j.completed ? 1 : 0;
    bool same = j.jumps.size() == first.jumps.size();
    for (std::size_t k = 0; same && k < j.jumps.size(); ++k) {
      same = j.jumps[k].hop.height_m == first.jumps[k].hop.height_m &&
             j.jumps[k].hop.velocity_m_s == first.jumps[k].hop.velocity_m_s &&
             j.jumps[k].hop.tof_t_s == first.jumps[k].hop.tof_t_s;
    }
    identical += same ? 1 : 0;
  }
  std::printf(
      "| runs | completed (no fall, no fault) | identical to the first, every hop's TOF "
      "time, height and velocity |\n|---|---|---|\n| %d | %d | %d |\n\n",
      kRuns, completed, identical);
  std::printf(
      "| hop | role | TOF height (m) | TOF velocity (m/s) | bottom (m) | peak PD current "
      "(A) | smallest knee margin (rad) |\n|---|---|---|---|---|---|---|\n");
  for (std::size_t k = 0; k < first.jumps.size(); ++k) {
    const JumpRecord& r = first.jumps[k];
    std::printf("| %zu | %s | %.3f | %+.3f | %.3f | %.0f | %.3f |\n", k + 1,
                control::JumpRoleName(r.role), r.hop.height_m, r.hop.velocity_m_s,
                r.hop.bottom_height_m, r.hop.peak_current_a, r.smallest.knee_rad);
  }
  std::printf("\n");
}

void Sweep(const Setup& setup) {
  struct Knob {
    const char* name;
    std::function<double&(JumpParameters&)> value;
    std::vector<double> offsets;  // added to the Table 5.1 value
  };
  const std::vector<Knob> knobs = {
      {"primary theta_defl thigh (rad)",
       [](JumpParameters& j) -> double& { return j.primary.touchdown_deflection_rad.thigh; },
       {-0.10, -0.05, 0.05}},
      {"primary theta_defl shank (rad)",
       [](JumpParameters& j) -> double& { return j.primary.touchdown_deflection_rad.shank; },
       {-0.10, -0.05, 0.05}},
      {"primary T_hd thigh (s)",
       [](JumpParameters& j) -> double& { return j.primary.hold_time_s.thigh; },
       {-0.04, -0.02, 0.02, 0.04}},
      {"primary T_hd shank (s)",
       [](JumpParameters& j) -> double& { return j.primary.hold_time_s.shank; },
       {-0.04, -0.02, 0.02, 0.04}},
      {"primary T_thr (s)",
       [](JumpParameters& j) -> double& { return j.primary.thrust_time_s; },
       {-0.04, -0.02, 0.02, 0.04}},
      {"primary T_pr_lo (s)",
       [](JumpParameters& j) -> double& { return j.primary.pre_liftoff_time_s; },
       {-0.02, 0.02, 0.04}},
      {"primary theta_thr,comm (motor rad)",
       [](JumpParameters& j) -> double& { return j.primary.thrust_comm_motor_rad; },
       {-40.0, -20.0, 20.0}},
      {"primary theta_thr,diff (motor rad)",
       [](JumpParameters& j) -> double& { return j.primary.thrust_diff_motor_rad; },
       {-10.0, -5.0, 5.0, 10.0}},
  };
  std::printf("## Table 5.1's primary-jump values one at a time\n\n");
  Header("value");
  const std::string baseline = Row(JumpOnce(setup, setup.jump));
  for (const Knob& k : knobs) {
    JumpParameters base = setup.jump;
    const double table = k.value(base);
    for (double offset : k.offsets) {
      JumpParameters j = setup.jump;
      k.value(j) = table + offset;
      std::printf("| %s = %g %s\n", k.name, table + offset, Row(JumpOnce(setup, j)).c_str());
    }
    std::printf("| %s = %g (Table 5.1) %s\n", k.name, table, baseline.c_str());
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sections;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--section") == 0 && i + 1 < argc) {
      sections.emplace_back(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: kurmet-jump-figures [--section table-5-1|launches|repeat|sweep]...\n");
      return 2;
    }
  }
  if (sections.empty()) sections = {"table-5-1", "launches", "repeat", "sweep"};
  Setup setup;
  setup.model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  setup.hopping = control::LoadHoppingParameters(control::DefaultHoppingConfigPath());
  setup.jump = control::LoadJumpParameters(control::DefaultJumpParametersPath());
  setup.rulebase = std::make_shared<const control::fuzzy::Rulebase>(
      control::fuzzy::ReadRulebaseFile(plant::FindConfigFile(control::kShippedRulebaseFile)));
  setup.adaptation = std::make_shared<const control::fuzzy::Adaptation>(setup.rulebase->centres());
  for (const std::string& s : sections) {
    if (s == "table-5-1") {
      Table51(setup);
    } else if (s == "launches") {
      Launches(setup, setup.jump, "configs/jump/table-5-1.yaml");
      Launches(setup,
               control::LoadJumpParameters(plant::FindConfigFile("jump/recovery-retuned.yaml")),
               "configs/jump/recovery-retuned.yaml");
    } else if (s == "repeat") {
      Repeat(setup);
    } else if (s == "sweep") {
      Sweep(setup);
    } else {
      std::fprintf(stderr, "unknown section %s\n", s.c_str());
      return 2;
    }
    std::fflush(stdout);
  }
  return 0;
}
