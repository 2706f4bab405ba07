#include "summary.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "isa/control/linear_demand_filter.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/control/trajectory_generator.hpp"
#include "isa/sim/metrics.hpp"
#include "linear_check.hpp"
#include "paper.hpp"
#include "verdicts.hpp"

namespace isa::sim::study {
namespace {

using nlohmann::json;
constexpr double kPi = std::numbers::pi;

json opt(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

json step_json(const std::optional<StepMetrics>& m) {
  if (!m)
    return {{"rise_time_s", nullptr}, {"settling_time_s", nullptr}, {"overshoot_pct", nullptr}};
  return {{"rise_time_s", m->rise_time_s},
          {"settling_time_s", m->settling_time_s},
          {"overshoot_pct", m->overshoot_pct}};
}

json run_json(const Run& r) {
  const RunSummary& s = r.summary;
  json j = step_json(s.step);
  j["item"] = r.job.item;
  j["label"] = r.job.label;
  j["parameter"] = r.job.parameter;
  j["unstable"] = s.unstable;
  j["final_peak_to_peak_m"] = s.final_peak_to_peak_m;
  j["time_to_target_s"] = s.time_to_target_s;
  j["demand_arrival_s"] = opt(r.demand_arrival_s);
  j["peak_velocity_m_s"] = s.peak_velocity_m_s;
  j["peak_acceleration_m_s2"] = s.peak_acceleration_m_s2;
  j["peak_demand_velocity_m_s"] = s.peak_demand_velocity_m_s;
  j["peak_demand_acceleration_m_s2"] = s.peak_demand_acceleration_m_s2;
  j["bandwidth_hz"] = opt(s.bandwidth_hz);
  j["phase_90_hz"] = opt(s.phase_90_hz);
  j["phase_at_50hz_deg"] = opt(s.phase_at_50hz_deg);
  return j;
}

json setup_json(const Setup& s, const Context& context) {
  return {{"controller", key(s.controller)},
          {"sensors", key(s.sensors)},
          {"plant", s.rig ? "rig" : "nominal"},
          {"mass_adaptation", s.mass_adaptation},
          {"rig_damping_N_s_m", s.rig_damping_N_s_m},
          {"variant", variants(context).at(static_cast<std::size_t>(s.variant)).name}};
}

class Lookup {
 public:
  explicit Lookup(const Results& r) : r_(r) {}
  const Run& run(const std::string& item, const std::string& label) const {
    for (const Run& d : r_.runs) {
      if (d.job.item == item && d.job.label == label) return d;
    }
    throw std::logic_error("study: no run " + item + " " + label);
  }
  const Boundary& boundary(Limit what, const Setup& s) const {
    for (const Found& f : r_.boundaries) {
      if (f.search.what == what && f.search.setup == s) return f.boundary;
    }
    throw std::logic_error(std::string("study: no search ") + to_string(what));
  }

 private:
  const Results& r_;
};

json linear_design_json(const LinearCheck& c) {
  const auto& d = c.design;
  return {{"velocity_gain_1_s", d.velocity_gain_1_s},
          {"natural_frequency_hz", d.natural_frequency_rad_s / (2 * kPi)},
          {"open_loop_damping", d.open_loop_damping},
          {"proportional_gain", d.proportional_gain},
          {"acceleration_gain_s2", d.acceleration_gain_s2},
          {"damping_ratio", d.damping_ratio},
          {"phase_margin_design_deg", c.pm_no_valve_deg},
          {"phase_margin_with_valve_deg", c.pm_valve_deg},
          {"gain_margin_with_valve_dB", c.gm_valve_dB},
          {"crossover_with_valve_hz", c.crossover_hz}};
}

// The headline block of one plant and sensor choice (the Table 3 / Table 5 figures).
json headline(const Lookup& l, const std::string& plant, SensorChoice s) {
  const bool rig = plant == "rig";
  json j{{"sensors", key(s)}};
  for (ControllerChoice c : {ControllerChoice::kSlidingMode, ControllerChoice::kLinear}) {
    const std::string id = std::string(key(c)) + "/" + key(s);
    const Run& step = l.run(plant + "_step", id);
    const Run& raw = l.run(plant + "_raw_step", id);
    const Run& sweep = l.run(plant + "_sweep", id);
    json h = step_json(step.summary.step);
    h["raw_step"] = step_json(raw.summary.step);
    h["step_unstable"] = step.summary.unstable;
    h["bandwidth_hz"] = opt(sweep.summary.bandwidth_hz);
    h["phase_90_hz"] = opt(sweep.summary.phase_90_hz);
    h["phase_at_50hz_deg"] = opt(sweep.summary.phase_at_50hz_deg);
    h["mass_limit_low_kg"] = opt(l.boundary(Limit::kMassLow, {c, s, rig}).limit);
    h["mass_limit_high_kg"] = opt(l.boundary(Limit::kMassHigh, {c, s, rig}).limit);
    const bool paper_like = !rig && s == SensorChoice::kTable4;
    h["mass_limit_low_kg_no_mass_estimate"] =
        paper_like ? opt(l.boundary(Limit::kMassLow, {c, s, false, false}).limit) : json(nullptr);
    h["mass_limit_high_kg_no_mass_estimate"] =
        paper_like ? opt(l.boundary(Limit::kMassHigh, {c, s, false, false}).limit) : json(nullptr);
    j[key(c)] = h;
  }
  return j;
}

json variants_json(const Context& context, const Lookup& l) {
  json v = json::array();
  const std::vector<Variant> all = variants(context);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Variant& variant = all[i];
    const std::string& name = variant.name;
    Setup s{ControllerChoice::kSlidingMode, SensorChoice::kTable4};
    s.variant = static_cast<int>(i);
    Setup paper_like = s;
    paper_like.mass_adaptation = false;
    const Boundary& lambda = l.boundary(Limit::kLambda, s);
    json j{
        {"name", name},
        {"description", variant.description},
        {"valve_delay_s", variant.valve_delay_s},
        {"step", step_json(l.run("variants_step", name).summary.step)},
        {"raw_step", step_json(l.run("variants_raw_step", name).summary.step)},
        {"step_unstable", l.run("variants_step", name).summary.unstable},
        {"bandwidth_hz", opt(l.run("variants_sweep", name).summary.bandwidth_hz)},
        {"phase_at_50hz_deg", opt(l.run("variants_sweep", name).summary.phase_at_50hz_deg)},
        {"lambda_limit_hz", opt(lambda.limit)},
        {"lambda_last_stable_hz", opt(lambda.last_stable)},
        {"mass_limit_low_kg", opt(l.boundary(Limit::kMassLow, s).limit)},
        {"mass_limit_high_kg", opt(l.boundary(Limit::kMassHigh, s).limit)},
        {"mass_limit_low_kg_no_mass_estimate", opt(l.boundary(Limit::kMassLow, paper_like).limit)},
        {"mass_limit_high_kg_no_mass_estimate",
         opt(l.boundary(Limit::kMassHigh, paper_like).limit)}};
    v.push_back(j);
  }
  return v;
}

// 10-90 % rise of the shaping filter itself (four equal poles at `pole_hz`), by sampling.
double four_pole_rise_s(double pole_hz) {
  constexpr double kDt = 1e-6;
  double t10 = NAN, t90 = NAN;
  for (double t = 0.0; std::isnan(t90) && t < 1.0; t += kDt) {
    const double y = control::four_pole_step_response(t, 0.0, 1.0, pole_hz).position_m;
    if (std::isnan(t10) && y >= 0.1) t10 = t;
    if (y >= 0.9) t90 = t;
  }
  return t90 - t10;
}

}  // namespace

json summarize(const Context& context, const Provenance& provenance, const Results& results) {
  const Lookup l(results);
  const plant::PlantParams& p = context.nominal;
  json j;
  j["quick"] = context.quick;
  j["command"] = provenance.command;
  j["git_revision"] = provenance.git_revision;
  j["plant_params_file"] = provenance.plant_params_file;
  j["instability_criterion"] =
      "after a 4 mm step (four poles at 100 Hz) in a 300 ms run, over the last 100 ms: true "
      "piston position > 5 um peak-to-peak, >= 2 direction reversals (1 um hysteresis), and a "
      "detrended peak-to-peak above half that of the 100 ms before (growing or sustained, not "
      "decaying)";
  json paper_table = json::object();
  for (const PaperValue& v : paper_values()) {
    paper_table[std::string(v.id)] = {{"value", v.value},
                                      {"unit", std::string(v.unit)},
                                      {"source", std::string(v.source)},
                                      {"what", std::string(v.what)}};
  }
  j["paper"] = paper_table;

  const control::SmcTuning smc;
  const Scenario sweep = scenario(context, {}, Form::kSweep);
  j["settings"] = {
      {"smc",
       {{"lambda_hz", smc.lambda_rad_s / (2 * kPi)},
        {"eta_m_s3", smc.eta_m_s3},
        {"gain_bound", smc.gain_bound},
        {"g_factor", smc.g_factor}}},
      {"sweep_points", sweep.demand.sweep_points},
      {"shaping_rise_s", four_pole_rise_s(scenario(context, {}, Form::kStep).demand.pole_hz)},
      {"mass_tolerance_kg", search_tolerance(context, Limit::kMassLow)},
      {"lambda_tolerance_hz", search_tolerance(context, Limit::kLambda)},
      {"valve_delay_s", p.valve.delay_s},
      {"valve_natural_frequency_hz", p.valve.natural_frequency_rad_s / (2 * kPi)},
      {"rig_damping_file_N_s_m", p.load.compliance.damping_N_s_m},
      {"rig_damping_sensitivity_N_s_m", kRigDampingSensitivity_N_s_m},
      {"rig_piston_mass_kg", p.load.compliance.piston_mass_kg},
      {"reference_valve_delay_s", kReferenceValveDelay_s}};

  control::LinearTuning incremental;
  incremental.incremental_velocity_gain = true;
  j["linear_design"] = linear_design_json(check_linear_design(p, control::LinearTuning{}));
  j["linear_design_incremental"] = linear_design_json(check_linear_design(p, incremental));

  j["nominal"] = headline(l, "nominal", SensorChoice::kTable4);
  j["nominal_ideal"] = headline(l, "nominal", SensorChoice::kIdeal);
  j["rig"] = headline(l, "rig", SensorChoice::kTable4);
  j["rig_ideal"] = headline(l, "rig", SensorChoice::kIdeal);

  const double f_max = paper("max_extension_force_N"), m0 = paper("nominal_mass_kg");
  j["force_limited_bandwidth_hz"] = {
      {"full_amplitude", force_limited_frequency_hz(f_max, m0, 1e-3)},
      {"minus_3dB_amplitude", force_limited_frequency_hz(f_max, m0, 1e-3 / std::sqrt(2.0))}};
  json lambda, lambda_stable;
  for (SensorChoice s : {SensorChoice::kIdeal, SensorChoice::kTable4}) {
    const Boundary& b = l.boundary(Limit::kLambda, {ControllerChoice::kSlidingMode, s});
    lambda[key(s)] = opt(b.limit);
    lambda_stable[key(s)] = opt(b.last_stable);
  }
  j["smc_lambda_limit_hz"] = lambda;
  j["smc_lambda_last_stable_hz"] = lambda_stable;

  json step30 = json::object();
  for (const Run& r : results.runs) {
    if (r.job.item != "fig23_25_27_30mm") continue;
    step30[r.job.label] = {
        {"time_to_target_s", r.summary.time_to_target_s},
        {"demand_arrival_s", opt(r.demand_arrival_s)},
        {"peak_velocity_m_s", r.summary.peak_velocity_m_s},
        {"peak_acceleration_m_s2", r.summary.peak_acceleration_m_s2},
        {"peak_demand_velocity_m_s", r.summary.peak_demand_velocity_m_s},
        {"peak_demand_acceleration_m_s2", r.summary.peak_demand_acceleration_m_s2}};
  }
  j["step_30mm"] = step30;
  const control::MotionLimits rest =
      control::ConstrainedTrajectoryGenerator(control::NominalModel(p), {})
          .limits(0.0, p.fluid.supply_pressure_Pa, p.fluid.return_pressure_Pa);
  j["generator_rest_limits"] = {{"max_acceleration_m_s2", rest.max_acceleration_m_s2},
                                {"min_acceleration_m_s2", rest.min_acceleration_m_s2},
                                {"velocity_m_s", rest.max_velocity_m_s},
                                {"jerk_m_s3", rest.jerk_m_s3}};
  j["variants"] = variants_json(context, l);

  json runs = json::array();
  for (const Run& r : results.runs) runs.push_back(run_json(r));
  j["results"] = runs;
  json boundaries = json::array();
  for (const Found& f : results.boundaries) {
    json b = setup_json(f.search.setup, context);
    b["search"] = to_string(f.search.what);
    b["limit"] = opt(f.boundary.limit);
    b["last_stable"] = opt(f.boundary.last_stable);
    b["runs"] = f.boundary.runs;
    b["tolerance"] = f.boundary.tolerance;
    boundaries.push_back(b);
  }
  j["boundaries"] = boundaries;
  j["run_count"] = results.total_runs;
  j["workers"] = results.workers;
  j["simulation_wall_time_s"] = results.simulation_wall_time_s;
  j["verdicts"] = verdicts(j);
  return j;
}

const nlohmann::json* find_run(const nlohmann::json& summary, const std::string& item,
                               const std::string& label, double parameter) {
  for (const nlohmann::json& r : summary.at("results")) {
    if (r.at("item") == item && r.at("label") == label &&
        std::abs(r.at("parameter").get<double>() - parameter) < 1e-6) {
      return &r;
    }
  }
  return nullptr;
}

}  // namespace isa::sim::study
