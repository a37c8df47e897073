#include "clients/common/rulebase_train.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "clients/common/sequence_output.hpp"
#include "control/fuzzy/rulebase_file.hpp"
#include "control/hopping/hopping_parameters.hpp"
#include "control/hopping/rulebase_training.hpp"
#include "plant/integrator.hpp"

namespace kurmet::clients {
void AddTrainOptions(CLI::App& command, TrainOptions& options, bool add_json) {
  command.add_option("--out", options.out_path, "Write the trained rulebase here (JSON)")
      ->required()
      ->type_name("FILE");
  command.add_option("--threads", options.threads, "Training threads (0: every hardware thread)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  command
      .add_option("--hopping", options.hopping_path,
                  "Train for this hopping configuration (a `kurmetctl tune hop` result; "
                  "default: control/hopping.yaml of the configs directory)")
      ->type_name("FILE");
  if (add_json) command.add_flag("--json", options.json, "Machine-readable report");
}

int RunTrain(const std::string& program, const TrainOptions& options, const PlantOptions& plant) {
  std::shared_ptr<const plant::PlantModel> model;
  control::HoppingParameters parameters;
  plant::IntegratorSettings integrator;
  try {
    model = plant.Load();
    parameters = control::LoadHoppingParameters(
        options.hopping_path.empty() ? control::DefaultHoppingConfigPath(plant.config_dir)
                                     : std::filesystem::path(options.hopping_path));
    integrator = plant::NamedIntegrator("default");
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitUsage;
  }
  const bool terminal = isatty(STDERR_FILENO) != 0;
  control::TrainingOptions training;
  training.threads = options.threads;
  training.on_progress = [terminal](const control::TrainingProgress& p) {
    // One line rewritten on a terminal, a line per rule otherwise (a log).
    std::cerr << (terminal ? "\r" : "");
    if (p.passes > 1) std::cerr << "pass " << p.pass << " of " << p.passes << ", ";
    std::cerr << "rules " << p.rules_done << " of " << p.rules_total << ", " << p.test_hops
              << " test hops, elapsed " << std::fixed << std::setprecision(1) << p.elapsed_s
              << " s, ETA " << p.eta_s << " s" << (terminal ? "   " : "\n") << std::flush;
    std::cerr.unsetf(std::ios::floatfield);
  };
  control::TrainingSummary summary;
  control::fuzzy::Rulebase rulebase(control::fuzzy::MembershipCentres{});
  try {
    rulebase = control::TrainRulebase(model, integrator, parameters, training, &summary);
    if (terminal) std::cerr << "\n";
    control::fuzzy::WriteRulebaseFile(options.out_path, rulebase);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitError;
  }

  if (options.json) {
    nlohmann::json j;
    j["out"] = options.out_path;
    j["rules"] = nlohmann::json::array();
    for (int flat = 0; flat < rulebase.size(); ++flat) {
      const auto& rule = rulebase.rule(flat);
      const control::fuzzy::RuleTraining t = rule.training.value_or(control::fuzzy::RuleTraining{});
      j["rules"].push_back({{"index", control::fuzzy::ToString(rulebase.Index(flat))},
                            {"iterations", t.iterations},
                            {"converged", t.converged},
                            {"height_error_m", JsonNumber(t.height_error_m)},
                            {"velocity_error_m_s", JsonNumber(t.velocity_error_m_s)},
                            {"thrust_comm_motor_rad", rule.outputs.thrust_comm_motor_rad},
                            {"thrust_diff_motor_rad", rule.outputs.thrust_diff_motor_rad}});
    }
    nlohmann::json unconverged = nlohmann::json::array();
    for (int flat : summary.unconverged) {
      unconverged.push_back(control::fuzzy::ToString(rulebase.Index(flat)));
    }
    j["summary"] = {{"rules", summary.rules},
                    {"converged", summary.converged},
                    {"test_hops", summary.test_hops},
                    {"elapsed_s", summary.elapsed_s},
                    {"unconverged", unconverged}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "rule  iterations  converged  height err (m)  velocity err (m/s)  comm (rad)"
                 "  diff (rad)\n";
    for (int flat = 0; flat < rulebase.size(); ++flat) {
      const auto& rule = rulebase.rule(flat);
      const control::fuzzy::RuleTraining t = rule.training.value_or(control::fuzzy::RuleTraining{});
      std::cout << std::setw(4) << control::fuzzy::ToString(rulebase.Index(flat)) << std::setw(12)
                << t.iterations << std::setw(11) << (t.converged ? "yes" : "NO") << std::fixed
                << std::setprecision(4) << std::setw(16) << t.height_error_m << std::setw(20)
                << t.velocity_error_m_s << std::setprecision(2) << std::setw(12)
                << rule.outputs.thrust_comm_motor_rad << std::setw(12)
                << rule.outputs.thrust_diff_motor_rad << "\n";
      std::cout.unsetf(std::ios::floatfield);
    }
    std::cout << "\n"
              << summary.converged << " of " << summary.rules << " rules converged, "
              << summary.test_hops << " test hops, " << std::fixed << std::setprecision(1)
              << summary.elapsed_s << " s\n";
    std::cout.unsetf(std::ios::floatfield);
    if (!summary.unconverged.empty()) {
      std::cout << "unconverged rules:";
      for (int flat : summary.unconverged) {
        std::cout << " " << control::fuzzy::ToString(rulebase.Index(flat));
      }
      std::cout << "\n";
    }
    std::cout << "rulebase written to " << options.out_path << "\n";
  }
  return kExitOk;
}

}  // namespace kurmet::clients
