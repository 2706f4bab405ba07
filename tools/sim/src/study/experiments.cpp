#include "experiments.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "isa/sim/metrics.hpp"
#include "paper.hpp"

namespace isa::sim::study {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::array<SensorChoice, 2> kSensors{SensorChoice::kIdeal, SensorChoice::kTable4};
constexpr std::array<ControllerChoice, 2> kControllers{ControllerChoice::kSlidingMode,
                                                       ControllerChoice::kLinear};

std::vector<double> times(std::vector<double> factors, double scale) {
  for (double& f : factors) f *= scale;
  return factors;
}

// Every controller x sensors combination of one plant configuration.
std::vector<Setup> all_setups(bool rig) {
  std::vector<Setup> v;
  for (SensorChoice s : kSensors) {
    for (ControllerChoice c : kControllers) v.push_back({c, s, rig});
  }
  return v;
}

Setup smc(SensorChoice s) {
  return {ControllerChoice::kSlidingMode, s};
}

std::string delay_name(double delay_s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2g ms", delay_s * 1e3);
  return b;
}

}  // namespace

const char* to_string(Limit limit) {
  switch (limit) {
    case Limit::kMassLow:
      return "mass_low";
    case Limit::kMassHigh:
      return "mass_high";
    case Limit::kLambda:
      return "lambda";
  }
  return "?";
}

const char* key(ControllerChoice c) {
  return c == ControllerChoice::kSlidingMode ? "smc" : "linear";
}
const char* key(SensorChoice s) {
  return to_string(s);
}

std::vector<Variant> variants(const Context& context) {
  // Each inversion at the file's delay and at the reference's 0.3 ms (unless the file has it);
  // the first is the baseline, the configuration of every other experiment.
  const double file_delay_s = context.nominal.valve.delay_s;
  std::vector<double> delays{file_delay_s};
  if (std::abs(file_delay_s - kReferenceValveDelay_s) > 1e-9) {
    delays.push_back(kReferenceValveDelay_s);
  }
  std::vector<Variant> v;
  for (control::GainInversionKind inversion :
       {control::GainInversionKind::kPiecewise, control::GainInversionKind::kExact}) {
    for (double delay_s : delays) {
      const bool file = delay_s == file_delay_s;
      const std::string kind = control::to_string(inversion);
      v.push_back({v.empty() ? "baseline" : kind + "/" + delay_name(delay_s),
                   kind + " inversion, valve delay " + delay_name(delay_s) +
                       (file ? " (the parameter file's)" : " (isa-parameters.md)"),
                   delay_s, inversion});
    }
  }
  return v;
}

std::vector<Experiment> experiments(const Context& context) {
  const double m0 = paper("nominal_mass_kg");
  const std::vector<double> mass_factors_full{0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0,
                                              1.5, 2.0, 2.5, 3.0, 3.7, 4.0};
  const std::vector<double> mass_factors_quick{0.4, 1.0, 2.0, 3.0};
  std::vector<double> rig_mass_full = times(mass_factors_full, m0);
  std::vector<double> rig_mass_quick = times(mass_factors_quick, m0);
  rig_mass_full.push_back(paper("rig_heavy_mass_kg"));  // Sec. 6.2: 285 kg
  rig_mass_quick.push_back(paper("rig_heavy_mass_kg"));
  const std::vector<double> bulk{paper("bulk_low_factor"), 1.0, paper("bulk_high_factor")};

  std::vector<Setup> smc_both{smc(SensorChoice::kIdeal), smc(SensorChoice::kTable4)};
  std::vector<Setup> per_sensor_nominal = all_setups(false);
  std::vector<Setup> per_sensor_rig = all_setups(true);
  std::vector<Setup> paper_like, damped_rig;
  for (ControllerChoice c : kControllers) {
    paper_like.push_back({c, SensorChoice::kTable4, false, false});
    damped_rig.push_back({c, SensorChoice::kTable4, true, false, kRigDampingSensitivity_N_s_m});
  }
  std::vector<Setup> by_variant;
  for (std::size_t i = 0; i < variants(context).size(); ++i) {
    Setup s = smc(SensorChoice::kTable4);
    s.variant = static_cast<int>(i);
    by_variant.push_back(s);
  }
  Setup incremental{ControllerChoice::kLinear, SensorChoice::kTable4};
  incremental.incremental_kv = true;

  using enum Form;
  return {
      // Table 3 / Table 5 and Fig. 8, 9, 16, 19: shaped and raw steps, and the 1 mm sweep.
      {"nominal_step", kStep, Vary::kNone, {}, {}, per_sensor_nominal},
      {"nominal_raw_step", kRawStep, Vary::kNone, {}, {}, per_sensor_nominal},
      {"nominal_sweep", kSweep, Vary::kNone, {}, {}, per_sensor_nominal, "", false},
      {"rig_step", kStep, Vary::kNone, {}, {}, per_sensor_rig},
      {"rig_raw_step", kRawStep, Vary::kNone, {}, {}, per_sensor_rig},
      {"rig_sweep", kSweep, Vary::kNone, {}, {}, per_sensor_rig, "", false},
      // Fig. 6: eta over orders of magnitude (shaped and raw steps).
      {"fig6_eta",
       kStep,
       Vary::kEta,
       {0.5, 5, 50, 500, 5000, 50000},
       {0.5, 50, 500, 50000},
       smc_both,
       "shaped"},
      {"fig6_eta",
       kRawStep,
       Vary::kEta,
       {0.5, 5, 50, 500, 5000, 50000},
       {0.5, 50, 500, 50000},
       smc_both,
       "raw"},
      // Fig. 7: lambda.
      {"fig7_lambda",
       kStep,
       Vary::kLambdaHz,
       {25, 30, 35, 40, 45, 50, 55, 60, 65, 70},
       {30, 45, 55, 65},
       smc_both},
      // Fig. 10, 11, 21, 22: load mass (the controllers keep 77 kg).
      {"fig10_11_mass", kStep, Vary::kMassKg, times(mass_factors_full, m0),
       times(mass_factors_quick, m0), per_sensor_nominal},
      {"rig_mass", kStep, Vary::kMassKg, rig_mass_full, rig_mass_quick, per_sensor_rig},
      // Fig. 12: bulk modulus.
      {"fig12_bulk", kStep, Vary::kBulkFactor, bulk, bulk, per_sensor_nominal},
      // Fig. 23, 25, 27: 30 mm step, raw / 10 Hz four-pole filter / constrained generator.
      {"fig23_25_27_30mm", kStep30mmRaw, Vary::kNone, {}, {}, smc_both, "raw"},
      {"fig23_25_27_30mm", kStep30mmFourPole, Vary::kNone, {}, {}, smc_both, "four_pole"},
      {"fig23_25_27_30mm", kStep30mmTrajectory, Vary::kNone, {}, {}, smc_both, "trajectory"},
      // Sensitivities beside the headline runs (never replacing them): the estimator without
      // its online mass estimate (the paper's controllers had none); the rig with 5x the
      // assumed compliance damping; the linear design with the incremental Kv.
      {"mass_no_adaptation", kStep, Vary::kMassKg, times(mass_factors_full, m0),
       times(mass_factors_quick, m0), paper_like},
      {"rig_damped", kStep, Vary::kNone, {}, {}, damped_rig},
      {"rig_damped_sweep", kSweep, Vary::kNone, {}, {}, damped_rig, "", false},
      {"rig_damped_mass", kStep, Vary::kMassKg, {154, 231, 285}, {154, 231, 285}, damped_rig},
      {"linear_incremental_kv", kStep, Vary::kNone, {}, {}, {incremental}},
      {"linear_incremental_kv_sweep", kSweep, Vary::kNone, {}, {}, {incremental}, "", false},
      // Beyond the paper: the variants (inversion x valve delay), SMC, Table 4 sensors.
      {"variants_step", kStep, Vary::kNone, {}, {}, by_variant},
      {"variants_raw_step", kRawStep, Vary::kNone, {}, {}, by_variant},
      {"variants_sweep", kSweep, Vary::kNone, {}, {}, by_variant, "", false},
  };
}

std::vector<Search> searches(const Context& context) {
  std::vector<Search> v;
  for (SensorChoice s : kSensors) {
    for (bool rig : {false, true}) {
      for (ControllerChoice c : kControllers) {
        v.push_back({Limit::kMassLow, {c, s, rig}});
        v.push_back({Limit::kMassHigh, {c, s, rig}});
      }
    }
    v.push_back({Limit::kLambda, smc(s)});
  }
  for (ControllerChoice c : kControllers) {
    for (const Setup& setup :
         {Setup{c, SensorChoice::kTable4, false, false},
          Setup{c, SensorChoice::kTable4, true, false, kRigDampingSensitivity_N_s_m}}) {
      v.push_back({Limit::kMassLow, setup});
      v.push_back({Limit::kMassHigh, setup});
    }
  }
  const int variant_count = static_cast<int>(variants(context).size());
  for (int variant = 1; variant < variant_count; ++variant) {  // the baseline's are above
    for (bool adaptation : {true, false}) {
      Setup s{ControllerChoice::kSlidingMode, SensorChoice::kTable4, false, adaptation};
      s.variant = variant;
      if (adaptation) v.push_back({Limit::kLambda, s});
      v.push_back({Limit::kMassLow, s});
      v.push_back({Limit::kMassHigh, s});
    }
  }
  return v;
}

std::string label(const Experiment& e, const Setup& s, const Context& context) {
  if (e.item.rfind("variants_", 0) == 0) return variants(context).at(s.variant).name;
  if (!e.label_prefix.empty()) return e.label_prefix + "/" + key(s.sensors);
  return std::string(key(s.controller)) + "/" + key(s.sensors);
}

Scenario scenario(const Context& context, const Setup& s, Form form) {
  Scenario sc;
  sc.plant_params_file = context.plant_params_file;
  sc.controller = s.controller;
  sc.sensors = s.sensors;
  if (s.rig) {
    sc.plant.compliance_stiffness_N_m = paper("rig_stiffness_N_m");
    // The estimator's documented setting for a compliant mount: the spring makes the mass
    // estimate read an apparent 3..5x (state_estimator.hpp).
    sc.estimator.mass_adaptation_enabled = false;
    sc.plant.compliance_damping_N_s_m = s.rig_damping_N_s_m;
  }
  if (!s.mass_adaptation) sc.estimator.mass_adaptation_enabled = false;
  sc.linear.incremental_velocity_gain = s.incremental_kv;
  const Variant& variant = variants(context).at(static_cast<std::size_t>(s.variant));
  sc.plant.valve_delay_s = variant.valve_delay_s;
  sc.smc.inversion = variant.inversion;
  sc.start_position_m = 0.048;
  sc.duration_s = kStabilityRunDuration_s;
  sc.demand.kind = DemandKind::kStep;
  sc.demand.shaping = Shaping::kFourPole;
  sc.demand.pole_hz = 100.0;
  sc.demand.amplitude_m = 0.004;
  sc.demand.start_time_s = 0.01;
  switch (form) {
    case Form::kStep:
      break;
    case Form::kRawStep:
      sc.demand.shaping = Shaping::kRaw;
      break;
    case Form::kSweep:
      sc.demand.kind = DemandKind::kSteppedSine;
      sc.demand.amplitude_m = 1e-3;
      sc.demand.start_time_s = 0.0;
      sc.demand.sweep_min_hz = 4.0;
      sc.demand.sweep_max_hz = 120.0;
      sc.demand.sweep_points = context.quick ? 12 : 26;
      break;
    case Form::kStep30mmRaw:
    case Form::kStep30mmFourPole:
    case Form::kStep30mmTrajectory:
      sc.start_position_m = 0.035;
      sc.demand.amplitude_m = 0.030;
      sc.demand.pole_hz = 10.0;
      sc.demand.shaping = form == Form::kStep30mmRaw        ? Shaping::kRaw
                          : form == Form::kStep30mmFourPole ? Shaping::kFourPole
                                                            : Shaping::kTrajectory;
      sc.duration_s = 0.4;
      break;
  }
  return sc;
}

namespace {

void vary(Scenario& sc, Vary what, double value, const Context& context) {
  switch (what) {
    case Vary::kNone:
      return;
    case Vary::kEta:
      sc.smc.eta_m_s3 = value;
      return;
    case Vary::kLambdaHz:
      sc.smc.lambda_rad_s = 2.0 * kPi * value;
      return;
    case Vary::kMassKg:
      sc.plant.mass_kg = value;
      return;
    case Vary::kBulkFactor:
      sc.plant.bulk_modulus_Pa = value * context.nominal.fluid.bulk_modulus_Pa;
      return;
  }
}

}  // namespace

std::vector<Job> jobs(const std::vector<Experiment>& table, const Context& context) {
  std::vector<Job> v;
  for (const Experiment& e : table) {
    std::vector<double> values = context.quick ? e.quick : e.full;
    if (values.empty()) values.push_back(0.0);
    for (const Setup& s : e.setups) {
      for (double value : values) {
        Scenario sc = scenario(context, s, e.form);
        vary(sc, e.vary, value, context);
        v.push_back({e.item, label(e, s, context), value, s, std::move(sc), e.trace});
      }
    }
  }
  return v;
}

Scenario search_scenario(const Context& context, const Search& search, double value) {
  Scenario sc = scenario(context, search.setup, Form::kStep);
  vary(sc, search.what == Limit::kLambda ? Vary::kLambdaHz : Vary::kMassKg, value, context);
  return sc;
}

std::vector<double> search_grid(const Context& context, Limit what) {
  const bool q = context.quick;
  switch (what) {
    case Limit::kLambda:
      return q ? std::vector<double>{45, 60, 80, 100}
               : std::vector<double>{45, 50, 55, 60, 70, 80, 100};
    case Limit::kMassLow:
      return q ? std::vector<double>{77, 38.5, 15.4}
               : std::vector<double>{77, 61.6, 46.2, 38.5, 30.8, 23.1, 15.4};
    case Limit::kMassHigh:
      return q ? std::vector<double>{77, 154, 308}
               : std::vector<double>{77, 115.5, 154, 192.5, 231, 269.5, 308};
  }
  return {};
}

double search_tolerance(const Context& context, Limit what) {
  // The lambda claim is a 5 Hz interval: bracket the limit to 0.25 Hz in both versions, so
  // the verdict does not depend on the grid. Mass: 1 kg, 8 kg in the quick version.
  if (what == Limit::kLambda) return 0.25;
  return context.quick ? 8.0 : 1.0;
}

}  // namespace isa::sim::study
