#include "isa/sim/runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "isa/loop/closed_loop.hpp"
#include "isa/plant/simulated_plant.hpp"
#include "isa/signal/frequency_response_fit.hpp"
#include "isa/sim/streamed_loop.hpp"
#include "stimulus.hpp"

namespace isa::sim {
namespace {

using control::Demand;

// The trace's numeric columns, in CSV order.
struct Column {
  const char* name;
  double TraceRow::*member;
};
constexpr Column kColumns[] = {
    {"time_s", &TraceRow::time_s},
    {"demand_position_m", &TraceRow::demand_position_m},
    {"demand_velocity_m_s", &TraceRow::demand_velocity_m_s},
    {"demand_acceleration_m_s2", &TraceRow::demand_acceleration_m_s2},
    {"demand_jerk_m_s3", &TraceRow::demand_jerk_m_s3},
    {"raw_demand_m", &TraceRow::raw_demand_m},
    {"position_m", &TraceRow::position_m},
    {"velocity_m_s", &TraceRow::velocity_m_s},
    {"acceleration_m_s2", &TraceRow::acceleration_m_s2},
    {"load_position_m", &TraceRow::load_position_m},
    {"chamber_pressure_1_Pa", &TraceRow::chamber_pressure_1_Pa},
    {"chamber_pressure_2_Pa", &TraceRow::chamber_pressure_2_Pa},
    {"spool_position_m", &TraceRow::spool_position_m},
    {"rod_force_N", &TraceRow::rod_force_N},
    {"measured_position_m", &TraceRow::measured_position_m},
    {"measured_force_N", &TraceRow::measured_force_N},
    {"measured_pressure_1_Pa", &TraceRow::measured_pressure_1_Pa},
    {"measured_pressure_2_Pa", &TraceRow::measured_pressure_2_Pa},
    {"measured_spool_m", &TraceRow::measured_spool_m},
    {"estimated_position_m", &TraceRow::estimated_position_m},
    {"estimated_velocity_m_s", &TraceRow::estimated_velocity_m_s},
    {"estimated_acceleration_m_s2", &TraceRow::estimated_acceleration_m_s2},
    {"estimated_mass_ratio", &TraceRow::estimated_mass_ratio},
    {"spool_demand_m", &TraceRow::spool_demand_m},
    {"smc_surface_m_s2", &TraceRow::smc_surface_m_s2},
    {"smc_boundary_layer_m_s2", &TraceRow::smc_boundary_layer_m_s2},
    {"smc_switching_gain_m_s3", &TraceRow::smc_switching_gain_m_s3},
    {"smc_equivalent_control_m_s3", &TraceRow::smc_equivalent_control_m_s3},
    {"smc_demanded_gain_m_s3", &TraceRow::smc_demanded_gain_m_s3},
    {"linear_loop_demand_m", &TraceRow::linear_loop_demand_m},
    {"linear_proportional_m", &TraceRow::linear_proportional_m},
    {"linear_acceleration_m", &TraceRow::linear_acceleration_m},
};

// Estimator configuration for the sensor choice: with ideal sensors the encoder value is
// exact and new every period, so the filter is designed for that (1 nm "resolution").
control::StateEstimator::Params estimator_params(const Scenario& s, double period_s) {
  control::StateEstimator::Params p = s.estimator;
  p.period_s = period_s;
  if (s.sensors == SensorChoice::kIdeal) {
    p.position_sample_period_s = period_s;
    p.position_resolution_m = 1e-9;
    p.position_noise_std_m = 0.0;
  }
  return p;
}

// The service's closed loop as the study runs it: the scenario's nominal model, estimator,
// controller and demand shaping; soft limits at the stroke ends; faults detected but not
// acted on (the study measures the controller, unstable ones included).
loop::ClosedLoopParams closed_loop_params(const Scenario& s, const plant::PlantParams& plant_p,
                                          const plant::PlantParams& nominal_p,
                                          const Stimulus& stimulus) {
  loop::ClosedLoopParams p;
  p.period_s = plant_p.integration.control_period_s;
  p.nominal = nominal_p;
  p.device = plant_p;
  p.estimator = estimator_params(s, p.period_s);
  p.pipeline.shaper.linear_filter.pole_frequency_hz = s.demand.pole_hz;
  p.pipeline.shaper.trajectory = s.demand.trajectory;
  p.pipeline.motion.trajectory = s.demand.trajectory;
  p.pipeline.motion.soft_limits = {0.0, plant_p.geometry.stroke_m};
  p.tuning.controller = s.controller == ControllerChoice::kSlidingMode
                            ? control::ControllerKind::kSlidingMode
                            : control::ControllerKind::kLinear;
  p.tuning.demand_source = stimulus.source();
  p.tuning.smc = s.smc;
  p.tuning.linear = s.linear;
  p.act_on_faults = false;
  return p;
}

}  // namespace

std::string trace_csv_header() {
  std::string header;
  for (const auto& column : kColumns) header += std::string(column.name) + ",";
  return header + "smc_region,spool_saturated";
}

void write_trace_csv(const std::string& path, const std::vector<TraceRow>& trace, int decimation) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the file");
  out << trace_csv_header() << '\n';
  char buffer[32];
  for (std::size_t i = 0; i < trace.size();
       i += static_cast<std::size_t>(std::max(1, decimation))) {
    const TraceRow& row = trace[i];
    for (const auto& column : kColumns) {
      std::snprintf(buffer, sizeof buffer, "%.9g,", row.*column.member);
      out << buffer;
    }
    out << row.smc_region << ',' << (row.spool_saturated ? 1 : 0) << '\n';
  }
}

RunResult run_scenario(const Scenario& scenario, bool keep_trace) {
  scenario.validate();
  const auto wall_start = std::chrono::steady_clock::now();
  const plant::PlantParams plant_p = plant_params(scenario);
  const plant::PlantParams nominal_p = nominal_params(scenario);
  plant::SimulatedPlant plant(plant_p, scenario.start_position_m);
  const Stimulus stimulus(scenario);
  loop::ClosedLoop loop(plant, closed_loop_params(scenario, plant_p, nominal_p, stimulus));
  // The loop closes at the start position and follows the stimulus (stimulus.hpp).
  StreamedLoop streamed(plant, loop, [&](std::int64_t t_ns) { return stimulus.setpoint(t_ns); });
  const double dt = plant.control_period_s();
  const DemandSpec& d = scenario.demand;
  const std::vector<Stimulus::Segment>& segments = stimulus.segments();

  const double duration = scenario.total_duration_s();
  const auto periods = static_cast<long>(std::lround(duration / dt));
  const double y0 = scenario.start_position_m;
  RunResult result;
  RunSummary& sum = result.summary;
  sum.controller = scenario.controller;
  sum.demand = d.kind;
  sum.duration_s = duration;
  std::vector<double> t_log, y_log, r_log;
  t_log.reserve(static_cast<std::size_t>(periods));
  y_log.reserve(static_cast<std::size_t>(periods));
  r_log.reserve(static_cast<std::size_t>(periods));
  if (keep_trace) result.trace.reserve(static_cast<std::size_t>(periods));
  long saturated = 0;
  double error_sq = 0.0;
  long error_count = 0;
  bool diverged = false;
  for (long i = 0; i < periods; ++i) {
    const double t = static_cast<double>(i) * dt;
    const loop::LoopSample& out = streamed.step(i);  // the plant is then at t + dt
    if (out.active_faults != 0 && sum.first_fault == 0) {
      sum.first_fault = out.active_faults;
      sum.first_fault_time_s = t;
    }
    const control::Demand& demand = out.demand;
    TraceRow row;
    row.spool_demand_m = out.spool_command_m;
    if (out.controller == control::ControllerKind::kSlidingMode) {
      row.smc_surface_m_s2 = out.smc.surface_m_s2;
      row.smc_boundary_layer_m_s2 = out.smc.boundary_layer_m_s2;
      row.smc_switching_gain_m_s3 = out.smc.switching_gain_m_s3;
      row.smc_equivalent_control_m_s3 = out.smc.equivalent_control_m_s3;
      row.smc_demanded_gain_m_s3 = out.smc.demanded_gain_m_s3;
      row.smc_region = out.smc.inversion_region;
      row.spool_saturated = out.smc.spool_saturated;
    } else {
      row.linear_loop_demand_m = out.linear.loop_demand_m;
      row.linear_proportional_m = out.linear.proportional_term_m;
      row.linear_acceleration_m = out.linear.acceleration_term_m;
      row.spool_saturated = out.linear.spool_saturated;
    }
    const double raw = stimulus.raw_m(t);
    const control::StateEstimate& estimate = out.estimate;
    const plant::StateVector& x = plant.state();
    const plant::PlantSignals signals = plant.signals();
    row.time_s = t + dt;
    row.demand_position_m = demand.position_m;
    row.demand_velocity_m_s = demand.velocity_m_s;
    row.demand_acceleration_m_s2 = demand.acceleration_m_s2;
    row.demand_jerk_m_s3 = demand.jerk_m_s3;
    row.raw_demand_m = raw;
    row.position_m = x[plant::kPistonPosition];
    row.velocity_m_s = x[plant::kPistonVelocity];
    row.acceleration_m_s2 = signals.piston_acceleration_m_s2;
    row.load_position_m = x[plant::kLoadPosition];
    row.chamber_pressure_1_Pa = x[plant::kChamberPressure1];
    row.chamber_pressure_2_Pa = x[plant::kChamberPressure2];
    row.spool_position_m = x[plant::kSpoolPosition];
    row.rod_force_N = signals.rod_force_N;
    const plant::SensorFrame& read = plant.sensor_frame();
    row.measured_position_m = read.piston_position_m;
    row.measured_force_N = read.force_N;
    row.measured_pressure_1_Pa = read.chamber_pressure_1_Pa;
    row.measured_pressure_2_Pa = read.chamber_pressure_2_Pa;
    row.measured_spool_m = read.spool_position_m;
    row.estimated_position_m = estimate.position_m;
    row.estimated_velocity_m_s = estimate.velocity_m_s;
    row.estimated_acceleration_m_s2 = estimate.acceleration_m_s2;
    row.estimated_mass_ratio = out.mass_ratio;

    t_log.push_back(row.time_s);
    y_log.push_back(row.position_m);
    r_log.push_back(row.demand_position_m);
    if (row.spool_saturated) ++saturated;
    if (t >= d.start_time_s) {
      const double e = row.position_m - row.demand_position_m;
      error_sq += e * e;
      ++error_count;
      sum.peak_velocity_m_s = std::max(sum.peak_velocity_m_s, std::abs(row.velocity_m_s));
      sum.peak_acceleration_m_s2 =
          std::max(sum.peak_acceleration_m_s2, std::abs(row.acceleration_m_s2));
      sum.peak_demand_velocity_m_s =
          std::max(sum.peak_demand_velocity_m_s, std::abs(row.demand_velocity_m_s));
      sum.peak_demand_acceleration_m_s2 =
          std::max(sum.peak_demand_acceleration_m_s2, std::abs(row.demand_acceleration_m_s2));
      sum.peak_force_N = std::max(sum.peak_force_N, std::abs(row.rod_force_N));
    }
    if (keep_trace) result.trace.push_back(row);
    if (!std::isfinite(row.position_m)) {
      diverged = true;
      break;
    }
  }
  sum.spool_saturated_fraction =
      periods > 0 ? static_cast<double>(saturated) / static_cast<double>(periods) : 0.0;
  sum.rms_tracking_error_m = error_count > 0 ? std::sqrt(error_sq / error_count) : 0.0;

  if (d.kind == DemandKind::kStep || d.kind == DemandKind::kRamp) {
    if (!diverged) {
      sum.step = step_metrics(t_log, y_log, d.start_time_s, y0, d.amplitude_m,
                              std::min(kStabilityWindow_s, 0.5 * duration));
      sum.final_peak_to_peak_m = sum.step->final_peak_to_peak_m;
      if (sum.step->settled) sum.time_to_target_s = sum.step->settling_time_s;
    }
  } else {
    // Sine: peak-to-peak of the error over the last window (a limit cycle would show there).
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < t_log.size(); ++i) {
      if (t_log[i] < t_log.back() - kStabilityWindow_s) continue;
      lo = std::min(lo, y_log[i] - r_log[i]);
      hi = std::max(hi, y_log[i] - r_log[i]);
    }
    sum.final_peak_to_peak_m = hi - lo;
  }
  // The study's instability criterion (metrics.hpp): oscillating, not merely decaying.
  sum.unstable =
      diverged || !std::isfinite(sum.final_peak_to_peak_m) || (sum.step && is_unstable(*sum.step));

  // Gain and phase of position / demand over [from, to): the one sine fitter (the service's
  // SWEEP uses it too), fed the logged window.
  const auto fit = [&](double f, double from, double to) {
    signal::FrequencyResponseFit fitter;
    fitter.reset(2.0 * std::numbers::pi * f, y0);
    for (std::size_t i = 0; i < t_log.size(); ++i) {
      if (t_log[i] >= from && t_log[i] < to) fitter.add(t_log[i], r_log[i], y_log[i]);
    }
    const signal::FrequencyResponseFit::Result h = fitter.result();
    if (!h.valid) throw std::invalid_argument("run_scenario: too few samples to fit a sine");
    return FrequencyPoint{f, h.gain, h.phase_rad};
  };
  if (!diverged && d.kind == DemandKind::kSine) {
    // Whole cycles after settling: the second half of the run, rounded to cycles.
    const double cycle = 1.0 / d.frequency_hz;
    const double end = duration;
    const double cycles = std::floor((end - d.start_time_s) / 2.0 / cycle);
    if (cycles >= 1.0)
      sum.frequency_response.push_back(fit(d.frequency_hz, end - cycles * cycle, end));
  }
  if (!diverged && d.kind == DemandKind::kSteppedSine) {
    for (const Stimulus::Segment& s : segments) {
      sum.frequency_response.push_back(fit(s.frequency_hz, s.measure_from_s, s.end_s - 0.5 * dt));
    }
    unwrap_phase(sum.frequency_response);
    sum.bandwidth_hz = bandwidth_hz(sum.frequency_response);
    sum.phase_90_hz = phase_crossing_hz(sum.frequency_response, -std::numbers::pi / 2.0);
    if (const auto p = phase_at_hz(sum.frequency_response, 50.0)) {
      sum.phase_at_50hz_deg = *p * 180.0 / std::numbers::pi;
    }
  }
  sum.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

namespace {

// The fault bits by name ("following_error", ...), for people and the JSON.
nlohmann::json fault_names(std::uint32_t faults) {
  nlohmann::json names = nlohmann::json::array();
  for (int b = 0; b < service::kFaultCount; ++b) {
    if ((faults & (1u << b)) != 0)
      names.push_back(std::string(service::fault_name(static_cast<service::Fault>(1u << b))));
  }
  return names;
}

std::string number_or_null(double v, double scale = 1.0) {
  if (!std::isfinite(v)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v * scale);
  return buffer;
}
std::string number_or_null(const std::optional<double>& v, double scale = 1.0) {
  return v ? number_or_null(*v, scale) : "null";
}

}  // namespace

std::string format_summary(const RunSummary& s) {
  std::ostringstream out;
  out << "controller " << to_string(s.controller) << ", demand " << to_string(s.demand) << ", "
      << s.duration_s << " s simulated in " << s.wall_time_s << " s\n";
  if (s.step) {
    out << "  rise (10-90%) " << number_or_null(s.step->rise_time_s, 1e3) << " ms, 2% settling "
        << number_or_null(s.step->settling_time_s, 1e3) << " ms, overshoot "
        << number_or_null(s.step->overshoot_pct) << " %\n";
  }
  out << "  peak velocity " << s.peak_velocity_m_s << " m/s (demand " << s.peak_demand_velocity_m_s
      << "), peak acceleration " << s.peak_acceleration_m_s2 << " m/s^2 (demand "
      << s.peak_demand_acceleration_m_s2 << "), peak rod force " << s.peak_force_N << " N\n";
  out << "  rms tracking error " << s.rms_tracking_error_m * 1e6 << " um, spool saturated "
      << s.spool_saturated_fraction * 100.0 << " % of periods\n";
  if (s.first_fault != 0) {
    out << "  the service's fault monitor would have stopped the run at "
        << s.first_fault_time_s * 1e3 << " ms: " << fault_names(s.first_fault).dump() << "\n";
  }
  out << (s.step ? "  peak-to-peak over the last 100 ms "
                 : "  tracking-error peak-to-peak over the last 100 ms ")
      << s.final_peak_to_peak_m * 1e6 << " um";
  if (s.step) out << ", " << s.step->final_reversals << " reversals";
  out << ": "
      << (s.unstable ? "UNSTABLE (a sustained or growing oscillation, see metrics.hpp)" : "stable")
      << "\n";
  for (const auto& p : s.frequency_response) {
    out << "  " << p.frequency_hz << " Hz: gain " << p.gain_dB() << " dB, phase "
        << p.phase_rad * 180.0 / std::numbers::pi << " deg\n";
  }
  if (s.demand == DemandKind::kSteppedSine) {
    out << "  -3 dB bandwidth " << number_or_null(s.bandwidth_hz) << " Hz, -90 deg at "
        << number_or_null(s.phase_90_hz) << " Hz, phase at 50 Hz "
        << number_or_null(s.phase_at_50hz_deg) << " deg\n";
  }
  return out.str();
}

nlohmann::json summary_json(const RunSummary& s) {
  using nlohmann::json;
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  const auto step = [&](double StepMetrics::*field) {
    return s.step ? json((*s.step).*field) : json(nullptr);
  };
  json response = json::array();
  for (const FrequencyPoint& p : s.frequency_response) {
    response.push_back({{"frequency_hz", p.frequency_hz},
                        {"gain_dB", p.gain_dB()},
                        {"phase_deg", p.phase_rad * 180.0 / std::numbers::pi}});
  }
  // Non-finite numbers are written as null by nlohmann::json.
  return {{"controller", to_string(s.controller)},
          {"demand", to_string(s.demand)},
          {"duration_s", s.duration_s},
          {"wall_time_s", s.wall_time_s},
          {"rise_time_s", step(&StepMetrics::rise_time_s)},
          {"settling_time_s", step(&StepMetrics::settling_time_s)},
          {"overshoot_pct", step(&StepMetrics::overshoot_pct)},
          {"final_peak_to_peak_m", s.final_peak_to_peak_m},
          {"unstable", s.unstable},
          {"peak_velocity_m_s", s.peak_velocity_m_s},
          {"peak_acceleration_m_s2", s.peak_acceleration_m_s2},
          {"peak_force_N", s.peak_force_N},
          {"rms_tracking_error_m", s.rms_tracking_error_m},
          {"spool_saturated_fraction", s.spool_saturated_fraction},
          {"first_fault", fault_names(s.first_fault)},
          {"first_fault_time_s", s.first_fault_time_s},
          {"bandwidth_hz", opt(s.bandwidth_hz)},
          {"phase_90_hz", opt(s.phase_90_hz)},
          {"phase_at_50hz_deg", opt(s.phase_at_50hz_deg)},
          {"frequency_response", response}};
}

}  // namespace isa::sim
