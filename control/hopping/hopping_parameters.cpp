#include "control/hopping/hopping_parameters.hpp"

#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/yaml_fields.hpp"

namespace kurmet::control {
namespace {

using plant::Range;

template <class Visitor>
void VisitHoppingParameters(HoppingParameters& p, Visitor& v) {
  auto& m = p.state_machine;
  v.Flag("state_machine.deflection_from_vertical", m.deflection_from_vertical,
         "false: from the virtual leg (Sec. 3.2.1); true: from the vertical (Table 5.1)");
  v.Scalar("state_machine.touchdown_deflection_rad.thigh", m.touchdown_deflection_rad.thigh,
           kTouchdownDeflectionRange_rad, "Table 3.2 theta_defl");
  v.Scalar("state_machine.touchdown_deflection_rad.shank", m.touchdown_deflection_rad.shank,
           kTouchdownDeflectionRange_rad, "Table 3.2 theta_defl");
  v.Scalar("state_machine.pre_touchdown_time_s", m.pre_touchdown_time_s, kPreTouchdownTimeRange_s,
           "Table 3.2 T_pr_td");
  v.Scalar("state_machine.hold_time_s.thigh", m.hold_time_s.thigh, kPhaseTimeRange_s,
           "Table 3.2 T_hd");
  v.Scalar("state_machine.hold_time_s.shank", m.hold_time_s.shank, kPhaseTimeRange_s,
           "Table 3.2 T_hd");
  v.Scalar("state_machine.thrust_time_s", m.thrust_time_s, Range{0.001, 2.0}, "Table 3.2 T_thr");
  v.Scalar("state_machine.pre_liftoff_fraction", m.pre_liftoff_fraction, kPreLiftoffFractionRange,
           "Table 3.2 p");
  v.Scalar("state_machine.pre_liftoff_angle_rad", m.pre_liftoff_angle_rad,
           kPreLiftoffAngleRange_rad, "Table 3.2 theta_pr_lo");
  v.Scalar("state_machine.pre_liftoff_shank_factor", m.pre_liftoff_shank_factor, Range{0.0, 4.0},
           "Table 3.1 (2) or Sec. 3.2.1 (1)");
  v.Scalar("state_machine.pre_liftoff_time_s", m.pre_liftoff_time_s, Range{0.001, 2.0},
           "Table 3.2 T_pr_lo");
  v.Scalar("state_machine.pre_liftoff_thigh_max_lag_s", m.pre_liftoff_thigh_max_lag_s,
           kPreLiftoffThighMaxLagRange_s,
           "choice: the thigh leaves THRUST at the latest this long after the shank (2: the "
           "p-triggers alone, Sec. 3.2.1)");
  v.Scalar("state_machine.pre_liftoff_knee_straight_by_s", m.pre_liftoff_knee_straight_by_s,
           kPreLiftoffKneeStraightByRange_s,
           "choice: the thigh leaves THRUST once the knee the motors aim at could not be straight "
           "this long after the shank left (2: off)");
  v.Scalar("state_machine.pre_liftoff_assumed_motor_rate_rad_s",
           m.pre_liftoff_assumed_motor_rate_rad_s, kPreLiftoffAssumedMotorRateRange_rad_s,
           "choice: the link-side rate each motor is assumed to close the knee's gap at in "
           "PRE_LO (not commanded)");
  v.Scalar("state_machine.pre_tof_time_s", m.pre_tof_time_s, kPreTofTimeRange_s,
           "Table 3.2 T_pr_tof");
  v.Scalar("state_machine.zero_usea_deflection_rad", m.zero_usea_deflection_rad,
           kZeroUseaDeflectionRange_rad, "choice");
  v.Flag("state_machine.hop_velocity_least_squares", m.hop_velocity_least_squares,
         "choice: the hop velocity as the least-squares slope of the flight's positions (true) "
         "or their displacement over the flight's time (false, Sec. 3.1)");
  auto& vl = m.virtual_leg;
  v.Scalar("state_machine.virtual_leg.angle_scale_rad", vl.angle_scale_rad, Range{-1.0, 1.0},
           "Table 3.2");
  v.Scalar("state_machine.virtual_leg.velocity_scale_m_s", vl.velocity_scale_m_s,
           Range{0.01, 100.0}, "Table 3.2");
  v.Scalar("state_machine.virtual_leg.height_ref_m", vl.height_ref_m, Range{0.0, 2.0}, "Table 3.2");
  v.Scalar("state_machine.virtual_leg.height_scale_m", vl.height_scale_m, Range{0.001, 100.0},
           "Table 3.2");
  v.Scalar("state_machine.virtual_leg.max_angle_rad", vl.max_angle_rad, Range{0.0, 1.0}, "choice");

  v.Scalar("safety.fall_torso_height_m", p.safety.fall_torso_height_m, Range{0.0, 1.0}, "choice");
  v.Scalar("safety.joint_limit_margin_rad", p.safety.joint_limit_margin_rad, Range{0.0, 0.5},
           "choice");

  v.Scalar("safety.joint_limit_fault_rad", p.safety.joint_limit_fault_rad, Range{0.0, 1.0},
           "choice");
  v.Scalar("safety.max_hop_time_s", p.safety.max_hop_time_s, Range{0.1, 60.0}, "choice");

  v.Scalar("reference.max_height_step_m", p.reference.max_height_step_m, Range{0.0, 1.0},
           "Sec. 4.3");
  v.Scalar("reference.max_velocity_step_m_s", p.reference.max_velocity_step_m_s, Range{0.0, 2.0},
           "Sec. 4.3");

  v.Scalar("adaptation.height_gain_rad_m", p.adaptation.height_gain_rad_m, Range{0.0, 1000.0},
           "Eq. 3.7 K1");
  v.Scalar("adaptation.velocity_gain_rad_m_s", p.adaptation.velocity_gain_rad_m_s,
           Range{0.0, 1000.0}, "Eq. 3.8 K2");
  v.Flag("adaptation.normalised", p.adaptation.normalised,
         "choice: updates divided by the active rules' summed squared certainties (true), Eq. "
         "3.7-3.8 as printed (false)");
  v.Scalar("adaptation.height_shared_fraction", p.adaptation.height_shared_fraction,
           Range{0.0, 1.0},
           "choice: the share of each comm update that moves every rule of the hop's v_o cells "
           "alike (0: Eq. 3.7 alone)");
  v.Scalar("adaptation.velocity_shared_fraction", p.adaptation.velocity_shared_fraction,
           Range{0.0, 1.0},
           "choice: the share of each diff update that moves every rule of the hop's v_o cells "
           "alike (0: Eq. 3.8 alone)");

  auto& t = p.training;
  v.Scalar("training.height_tolerance_m", t.height_tolerance_m, Range{1e-6, 0.1},
           "Table 3.4 delta_h");
  v.Scalar("training.velocity_tolerance_m_s", t.velocity_tolerance_m_s, Range{1e-6, 1.0},
           "Table 3.4 delta_v");
  v.Scalar("training.height_weight_rad_m", t.height_weight_rad_m, Range{0.0, 1e4}, "Table 3.4 w_h");
  v.Scalar("training.velocity_weight_rad_m_s", t.velocity_weight_rad_m_s, Range{0.0, 1e4},
           "Table 3.4 w_v");
  v.Integer("training.max_iterations", t.max_iterations, Range{1, 100000}, "choice");
  v.Flag("training.accelerated", t.accelerated,
         "choice: Newton steps on finite differences (true), Table 3.4 (false)");
  v.Flag("training.hopping_start_pass", t.hopping_start_pass,
         "choice: a second pass from the TOF after a warm-up hop (true)");
  v.Integer("training.hopping_start_max_iterations", t.hopping_start_max_iterations,
            Range{1, 100000}, "choice");
  v.Scalar("training.finite_difference_motor_rad", t.finite_difference_motor_rad, Range{1e-3, 20.0},
           "choice");
  v.Scalar("training.max_step_motor_rad", t.max_step_motor_rad, Range{0.01, 150.0}, "choice");
  v.Scalar("training.first_rule_comm_motor_rad", t.first_rule_comm_motor_rad, Range{0.0, 150.0},
           "Sec. 3.4");
  v.Scalar("training.first_rule_diff_motor_rad", t.first_rule_diff_motor_rad, Range{-150.0, 150.0},
           "Sec. 3.4");

  static const char* const kInputs[] = {"h_o", "v_o", "dh_d", "dv_d"};
  for (int i = 0; i < 4; ++i) {
    v.List(std::string("fuzzy.centres.") + kInputs[i], p.centres[i], 2, 9, Range{-10.0, 10.0},
           "Table 3.3");
  }
}

void CheckCentresIncrease(const HoppingParameters& p, const std::set<std::string>& bad,
                          std::vector<std::string>& problems) {
  static const char* const kInputs[] = {"h_o", "v_o", "dh_d", "dv_d"};
  for (int i = 0; i < 4; ++i) {
    const std::string key = std::string("fuzzy.centres.") + kInputs[i];
    if (bad.contains(key)) continue;
    for (std::size_t k = 1; k < p.centres[i].size(); ++k) {
      if (!(p.centres[i][k] > p.centres[i][k - 1])) {
        problems.push_back(key + ": the centres must increase strictly");
        break;
      }
    }
  }
}

}  // namespace

HoppingParameters ParseHoppingParameters(const std::string& yaml_text,
                                         const std::string& source_name,
                                         const std::vector<std::string>& overrides) {
  const YAML::Node root = plant::ParseConfigYaml(yaml_text, source_name, "hopping configuration");
  std::vector<std::string> problems;
  HoppingParameters params;
  const std::set<std::string> bad = plant::ReadFlatYaml(
      root, overrides, "--hopping-set", params,
      [](HoppingParameters& p, auto& visitor) { VisitHoppingParameters(p, visitor); }, &problems);
  CheckCentresIncrease(params, bad, problems);
  if (!problems.empty()) {
    for (auto& p : problems) p = source_name + ": " + p;
    throw plant::ConfigError(std::move(problems), "hopping configuration");
  }
  return params;
}

HoppingParameters LoadHoppingParameters(const std::filesystem::path& path,
                                        const std::vector<std::string>& overrides) {
  return ParseHoppingParameters(plant::ReadConfigText(path, "hopping configuration"), path.string(),
                                overrides);
}

std::filesystem::path DefaultHoppingConfigPath(const std::filesystem::path& config_dir_flag) {
  return plant::FindConfigFile(kHoppingConfigFile, config_dir_flag);
}

}  // namespace kurmet::control
