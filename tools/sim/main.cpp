// isa-sim: closed-loop runs of the simulated ISA as fast as the CPU allows, and the study.
//   isa-sim run [--scenario FILE] [flags] [--csv FILE] [--json FILE] [--print-scenario]
//   isa-sim study --out DIR [--json FILE] [--quick] [--params FILE] [--no-plots]
//   isa-sim report --summary FILE --out FILE
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <numbers>

#include "isa/config/field_visitor.hpp"
#include "isa/sim/plots.hpp"
#include "isa/sim/runner.hpp"
#include "isa/sim/scenario.hpp"
#include "isa/sim/study.hpp"

namespace {

// Flags override the scenario file's values (NaN / empty: keep).
struct RunFlags {
  std::string scenario_file, csv_path, json_path, params_file, controller, sensors, demand, shaping,
      inversion;
  double mass_kg = NAN, bulk_modulus_Pa = NAN, compliance_N_m = NAN, nominal_mass_kg = NAN,
         nominal_bulk_modulus_Pa = NAN, lambda_hz = NAN, eta_m_s3 = NAN, amplitude_mm = NAN,
         frequency_hz = NAN, pole_hz = NAN, duration_s = NAN;
  int decimation = 0;
  bool print_scenario = false;
};

int run_command(const RunFlags& f) {
  isa::sim::Scenario s;
  if (!f.scenario_file.empty()) s = isa::sim::load_scenario(f.scenario_file);
  // Flags are parsed through the same strict loader as the file: one set of names and ranges.
  std::string overrides;
  const auto add = [&](const std::string& line) { overrides += line + "\n"; };
  const auto num = [](double v) { return isa::config::format_number(v); };
  if (!f.params_file.empty()) s.plant_params_file = f.params_file;
  std::string plant, nominal, controller, smc, demand;
  if (!std::isnan(f.mass_kg)) plant += "  mass_kg: " + num(f.mass_kg) + "\n";
  if (!std::isnan(f.bulk_modulus_Pa))
    plant += "  bulk_modulus_Pa: " + num(f.bulk_modulus_Pa) + "\n";
  if (!std::isnan(f.compliance_N_m))
    plant += "  compliance_stiffness_N_m: " + num(f.compliance_N_m) + "\n";
  if (!std::isnan(f.nominal_mass_kg)) nominal += "    mass_kg: " + num(f.nominal_mass_kg) + "\n";
  if (!std::isnan(f.nominal_bulk_modulus_Pa))
    nominal += "    bulk_modulus_Pa: " + num(f.nominal_bulk_modulus_Pa) + "\n";
  if (!std::isnan(f.lambda_hz))
    smc += "    lambda_rad_s: " + num(2.0 * std::numbers::pi * f.lambda_hz) + "\n";
  if (!std::isnan(f.eta_m_s3)) smc += "    eta_m_s3: " + num(f.eta_m_s3) + "\n";
  if (!f.inversion.empty()) smc += "    inversion: " + f.inversion + "\n";
  if (!f.controller.empty()) controller += "  kind: " + f.controller + "\n";
  if (!nominal.empty()) controller += "  nominal:\n" + nominal;
  if (!smc.empty()) controller += "  smc:\n" + smc;
  if (!f.demand.empty()) demand += "  kind: " + f.demand + "\n";
  if (!f.shaping.empty()) demand += "  shaping: " + f.shaping + "\n";
  if (!std::isnan(f.amplitude_mm)) demand += "  amplitude_m: " + num(f.amplitude_mm * 1e-3) + "\n";
  if (!std::isnan(f.frequency_hz)) demand += "  frequency_hz: " + num(f.frequency_hz) + "\n";
  if (!std::isnan(f.pole_hz)) demand += "  pole_hz: " + num(f.pole_hz) + "\n";
  if (!f.sensors.empty()) add("sensors: " + f.sensors);
  if (!std::isnan(f.duration_s)) add("duration_s: " + num(f.duration_s));
  if (f.decimation > 0) add("csv_decimation: " + std::to_string(f.decimation));
  if (!plant.empty()) add("plant:\n" + plant);
  if (!controller.empty()) add("controller:\n" + controller);
  if (!demand.empty()) add("demand:\n" + demand);
  if (!overrides.empty()) {
    // The flags, as YAML, laid over the scenario so far and parsed again by the strict loader.
    YAML::Node doc = YAML::Load(isa::sim::to_yaml(s));
    const YAML::Node over = YAML::Load(overrides);
    std::function<void(YAML::Node, const YAML::Node&)> overlay = [&](YAML::Node a,
                                                                     const YAML::Node& b) {
      for (const auto& entry : b) {
        const std::string key = entry.first.Scalar();
        if (a[key].IsDefined() && a[key].IsMap() && entry.second.IsMap()) {
          overlay(a[key], entry.second);
        } else {
          a[key] = entry.second;
        }
      }
    };
    overlay(doc, over);
    YAML::Emitter out;
    out << doc;
    s = isa::sim::parse_scenario(out.c_str(), "command-line flags");
  }
  if (f.print_scenario) {
    std::cout << isa::sim::to_yaml(s);
    return 0;
  }
  const isa::sim::RunResult result = isa::sim::run_scenario(s);
  std::cout << isa::sim::format_summary(result.summary);
  if (!f.csv_path.empty()) {
    isa::sim::write_trace_csv(f.csv_path, result.trace, s.csv_decimation);
    std::cout << "trace written to " << f.csv_path << "\n";
  }
  if (!f.json_path.empty()) {
    std::ofstream out(f.json_path);
    if (!out) throw std::runtime_error(f.json_path + ": cannot write the file");
    out << isa::sim::summary_json(result.summary).dump(2) << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isa-sim: closed-loop simulation of the ISA as fast as the CPU allows"};
  app.require_subcommand(1);
  RunFlags flags;
  CLI::App* run = app.add_subcommand("run", "one scenario: summary, optional CSV trace and JSON");
  run->add_option("--scenario", flags.scenario_file, "scenario file (YAML)")
      ->check(CLI::ExistingFile);
  run->add_option("--params", flags.params_file,
                  "plant parameter file (default: the installed one)");
  run->add_option("--controller", flags.controller, "smc or linear");
  run->add_option("--sensors", flags.sensors, "ideal or table4");
  run->add_option("--demand", flags.demand, "step, ramp, sine or stepped_sine");
  run->add_option("--shaping", flags.shaping, "raw, four_pole or trajectory (steps and ramps)");
  run->add_option("--amplitude-mm", flags.amplitude_mm, "step size or sine amplitude [mm]");
  run->add_option("--frequency-hz", flags.frequency_hz, "sine frequency [Hz]");
  run->add_option("--pole-hz", flags.pole_hz, "four-pole shaping frequency [Hz]");
  run->add_option("--duration-s", flags.duration_s, "simulated time [s]");
  run->add_option("--mass-kg", flags.mass_kg, "plant load mass (the controller keeps its nominal)");
  run->add_option("--bulk-modulus-Pa", flags.bulk_modulus_Pa, "plant bulk modulus");
  run->add_option("--compliance-N-m", flags.compliance_N_m,
                  "series compliance stiffness (test rig: 4.65e6)");
  run->add_option("--nominal-mass-kg", flags.nominal_mass_kg, "the controller's nominal mass");
  run->add_option("--nominal-bulk-modulus-Pa", flags.nominal_bulk_modulus_Pa,
                  "the controller's nominal bulk modulus");
  run->add_option("--lambda-hz", flags.lambda_hz, "SMC lambda [Hz]");
  run->add_option("--eta-m-s3", flags.eta_m_s3, "SMC eta [m/s^3]");
  run->add_option("--inversion", flags.inversion, "SMC gain inversion: piecewise or exact");
  run->add_option("--csv", flags.csv_path, "write the trace (CSV)");
  run->add_option("--csv-decimation", flags.decimation, "write every N-th period");
  run->add_option("--json", flags.json_path, "write the summary (JSON)");
  run->add_flag("--print-scenario", flags.print_scenario,
                "print the resolved scenario as YAML and exit");

  isa::sim::StudyOptions study;
  bool plots = true;
  std::string plot_script;
  CLI::App* st = app.add_subcommand(
      "study", "the whole simulation study: CSVs, summary.json, report.md, then the PNGs");
  st->add_option("--out", study.out_dir, "output folder")->required();
  st->add_option("--json", study.json_path, "also write the summary JSON here");
  st->add_flag("--quick", study.quick, "the reduced version CI runs");
  st->add_option("--params", study.plant_params_file, "plant parameter file");
  st->add_flag("--no-plots{false}", plots, "skip the PNGs (plot_study.py)");
  st->add_option("--plot-script", plot_script, "path of plot_study.py");

  std::string summary_path, report_path;
  CLI::App* rep =
      app.add_subcommand("report", "render report.md again from a study's summary.json");
  rep->add_option("--summary", summary_path, "summary.json of a study")
      ->required()
      ->check(CLI::ExistingFile);
  rep->add_option("--out", report_path, "report file to write")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) return run_command(flags);
    if (*rep) return isa::sim::render_report_file(summary_path, report_path);
    const int status = isa::sim::run_study(study);
    if (status != 0 || !plots) return status;
    // The PNGs, explicitly after the study: the data and the report do not depend on them.
    const isa::sim::PlotOutcome outcome = isa::sim::plot_study(study.out_dir, plot_script);
    if (!outcome.plotted) {
      std::cerr << "isa-sim study: " << outcome.message << " (the CSVs, summary.json and "
                << "report.md are complete; --no-plots skips this step)\n";
      return 3;
    }
    std::cout << "  PNGs: " << outcome.message << "\n";
    return 0;
  } catch (const isa::config::ConfigError& e) {
    std::cerr << "isa-sim: invalid configuration:\n" << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "isa-sim: " << e.what() << "\n";
    return 1;
  }
}
