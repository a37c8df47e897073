#include "control/jump/jump_parameters.hpp"

#include <iomanip>
#include <sstream>
#include <utility>

#include "control/fuzzy/rulebase.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/yaml_fields.hpp"

namespace kurmet::control {
namespace {

using plant::Range;

constexpr char kJumpParametersFile[] = "jump/table-5-1.yaml";
constexpr Range kThrustRange_motor_rad{-200.0, 200.0};  // beyond any joint's range x n_m
// Above the legs' reach in Table 5.1's primary pose (2 x 0.25 m links at 0.35 and 0.40 rad
// from the vertical and the 0.028 m foot: 0.49 m), so that the held start is in the air.
constexpr Range kLaunchHeightRange_m{0.50, 0.80};

template <class Visitor>
void VisitPhase(const std::string& name, JumpPhaseParameters& p, Visitor& v) {
  v.Scalar(name + ".touchdown_deflection_rad.thigh", p.touchdown_deflection_rad.thigh,
           kTouchdownDeflectionRange_rad, "Table 5.1 theta_defl");
  v.Scalar(name + ".touchdown_deflection_rad.shank", p.touchdown_deflection_rad.shank,
           kTouchdownDeflectionRange_rad, "Table 5.1 theta_defl");
  v.Scalar(name + ".hold_time_s.thigh", p.hold_time_s.thigh, kPhaseTimeRange_s, "Table 5.1 T_hd");
  v.Scalar(name + ".hold_time_s.shank", p.hold_time_s.shank, kPhaseTimeRange_s, "Table 5.1 T_hd");
  v.Scalar(name + ".thrust_time_s", p.thrust_time_s, Range{0.001, 2.0}, "Table 5.1 T_thr");
  v.Scalar(name + ".pre_liftoff_time_s", p.pre_liftoff_time_s, Range{0.001, 2.0},
           "Table 5.1 T_pr_lo");
  v.Scalar(name + ".thrust_comm_motor_rad", p.thrust_comm_motor_rad, kThrustRange_motor_rad,
           "Table 5.1 theta_thr,comm");
  v.Scalar(name + ".thrust_diff_motor_rad", p.thrust_diff_motor_rad, kThrustRange_motor_rad,
           "Table 5.1 theta_thr,diff");
}

template <class Visitor>
void VisitJumpParameters(JumpParameters& p, Visitor& v) {
  v.Scalar("launch_height_m", p.launch_height_m, kLaunchHeightRange_m, "Table 5.1 h_o");
  AllJumpsParameters& a = p.all_jumps;
  v.Scalar("all_jumps.pre_touchdown_time_s", a.pre_touchdown_time_s, kPreTouchdownTimeRange_s,
           "Table 3.2 T_pr_td");
  v.Scalar("all_jumps.pre_liftoff_fraction", a.pre_liftoff_fraction, kPreLiftoffFractionRange,
           "Table 3.2 p");
  v.Scalar("all_jumps.pre_liftoff_angle_rad", a.pre_liftoff_angle_rad, kPreLiftoffAngleRange_rad,
           "Table 3.2 theta_pr_lo");
  v.Scalar("all_jumps.pre_tof_time_s", a.pre_tof_time_s, kPreTofTimeRange_s, "Table 3.2 T_pr_tof");
  v.Scalar("all_jumps.zero_usea_deflection_rad", a.zero_usea_deflection_rad,
           kZeroUseaDeflectionRange_rad, "choice");
  VisitPhase("crouch", p.crouch, v);
  VisitPhase("primary", p.primary, v);
  VisitPhase("recovery", p.recovery, v);
}

}  // namespace

StateMachineParameters JumpStateMachine(const StateMachineParameters& hopping,
                                        const AllJumpsParameters& all_jumps,
                                        const JumpPhaseParameters& phase) {
  StateMachineParameters m = hopping;
  m.deflection_from_vertical = true;
  m.pre_touchdown_time_s = all_jumps.pre_touchdown_time_s;
  m.pre_liftoff_fraction = all_jumps.pre_liftoff_fraction;
  m.pre_liftoff_angle_rad = all_jumps.pre_liftoff_angle_rad;
  m.pre_tof_time_s = all_jumps.pre_tof_time_s;
  m.zero_usea_deflection_rad = all_jumps.zero_usea_deflection_rad;
  m.touchdown_deflection_rad = phase.touchdown_deflection_rad;
  m.hold_time_s = phase.hold_time_s;
  m.thrust_time_s = phase.thrust_time_s;
  m.pre_liftoff_time_s = phase.pre_liftoff_time_s;
  // Hopping's rule for a deep thrust is off in the jump's own phases: their thrusts are Table
  // 5.1's, far deeper than hopping's, so it would end the thigh's thrust early in jumps the lag
  // alone lifts off safe (docs/CONTROL.md §4), and the tuner keeps the jump's shank safe at
  // lift-off as a constraint of its own.
  m.pre_liftoff_knee_straight_by_s = kPreLiftoffKneeStraightByRange_s.max;
  return m;
}

HopThrust JumpThrust(const JumpPhaseParameters& phase) {
  const fuzzy::ThrustAngles t =
      fuzzy::ToThrustAngles({phase.thrust_comm_motor_rad, phase.thrust_diff_motor_rad});
  return {t.thigh_motor_rad, t.shank_motor_rad};
}

JumpParameters ParseJumpParameters(const std::string& yaml_text, const std::string& source_name) {
  const YAML::Node root = plant::ParseConfigYaml(yaml_text, source_name, "jump parameters");
  std::vector<std::string> problems;
  JumpParameters params;
  plant::ReadFlatYaml(
      root, {}, "--jump-set", params,
      [](JumpParameters& p, auto& visitor) { VisitJumpParameters(p, visitor); }, &problems);
  if (!problems.empty()) {
    for (auto& p : problems) p = source_name + ": " + p;
    throw plant::ConfigError(std::move(problems), "jump parameters");
  }
  return params;
}

std::string JumpParametersToYaml(const JumpParameters& p, const std::string& header) {
  std::ostringstream out;
  out << std::setprecision(17);
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out << "launch_height_m: " << p.launch_height_m << "\n";
  out << "all_jumps:\n"
      << "  pre_touchdown_time_s: " << p.all_jumps.pre_touchdown_time_s << "\n"
      << "  pre_liftoff_fraction: " << p.all_jumps.pre_liftoff_fraction << "\n"
      << "  pre_liftoff_angle_rad: " << p.all_jumps.pre_liftoff_angle_rad << "\n"
      << "  pre_tof_time_s: " << p.all_jumps.pre_tof_time_s << "\n"
      << "  zero_usea_deflection_rad: " << p.all_jumps.zero_usea_deflection_rad << "\n";
  for (const auto& [name, phase] :
       {std::pair<const char*, const JumpPhaseParameters*>{"crouch", &p.crouch},
        {"primary", &p.primary},
        {"recovery", &p.recovery}}) {
    out << name << ":\n"
        << "  touchdown_deflection_rad: {thigh: " << phase->touchdown_deflection_rad.thigh
        << ", shank: " << phase->touchdown_deflection_rad.shank << "}\n"
        << "  hold_time_s: {thigh: " << phase->hold_time_s.thigh
        << ", shank: " << phase->hold_time_s.shank << "}\n"
        << "  thrust_time_s: " << phase->thrust_time_s << "\n"
        << "  pre_liftoff_time_s: " << phase->pre_liftoff_time_s << "\n"
        << "  thrust_comm_motor_rad: " << phase->thrust_comm_motor_rad << "\n"
        << "  thrust_diff_motor_rad: " << phase->thrust_diff_motor_rad << "\n";
  }
  return out.str();
}

JumpParameters LoadJumpParameters(const std::filesystem::path& path) {
  return ParseJumpParameters(plant::ReadConfigText(path, "jump parameters"), path.string());
}

std::filesystem::path DefaultJumpParametersPath(const std::filesystem::path& config_dir_flag) {
  return plant::FindConfigFile(kJumpParametersFile, config_dir_flag);
}

}  // namespace kurmet::control
