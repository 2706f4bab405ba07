// The closed-loop runner: the service's own closed loop (isa/loop/closed_loop.hpp: backend
// -> estimator -> demand pipeline -> controller selector -> fault monitor -> valve) on the
// simulated plant, one 100 us period at a time, as fast as the CPU allows (no DDS, no real
// time), driven by the scenario's demand streamed as setpoints (stimulus.hpp). The controller
// sees only the sensor frame. Produces a trace (one row per period) and a summary. The
// service's fault monitor runs but does not act: the summary says which fault it would have
// raised first, and when. Not real-time.
#pragma once

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "isa/sim/metrics.hpp"
#include "isa/sim/scenario.hpp"

namespace isa::sim {

struct TraceRow {
  double time_s = 0.0;
  // Demand as the controller receives it.
  double demand_position_m = 0.0, demand_velocity_m_s = 0.0, demand_acceleration_m_s2 = 0.0,
         demand_jerk_m_s3 = 0.0;
  double raw_demand_m = 0.0;  // before shaping
  // True plant signals (tools only).
  double position_m = 0.0, velocity_m_s = 0.0, acceleration_m_s2 = 0.0;
  double load_position_m = 0.0;  // differs from the piston's only with series compliance
  double chamber_pressure_1_Pa = 0.0, chamber_pressure_2_Pa = 0.0, spool_position_m = 0.0;
  double rod_force_N = 0.0;
  // What the sensors read.
  double measured_position_m = 0.0, measured_force_N = 0.0, measured_pressure_1_Pa = 0.0,
         measured_pressure_2_Pa = 0.0, measured_spool_m = 0.0;
  // Estimator.
  double estimated_position_m = 0.0, estimated_velocity_m_s = 0.0,
         estimated_acceleration_m_s2 = 0.0, estimated_mass_ratio = 1.0;
  // Controller internals (the other controller's columns stay 0).
  double spool_demand_m = 0.0;
  double smc_surface_m_s2 = 0.0, smc_boundary_layer_m_s2 = 0.0, smc_switching_gain_m_s3 = 0.0,
         smc_equivalent_control_m_s3 = 0.0, smc_demanded_gain_m_s3 = 0.0;
  int smc_region = 0;
  double linear_loop_demand_m = 0.0, linear_proportional_m = 0.0, linear_acceleration_m = 0.0;
  bool spool_saturated = false;
};

// CSV header and rows of a trace (every `decimation`-th row).
std::string trace_csv_header();
void write_trace_csv(const std::string& path, const std::vector<TraceRow>& trace,
                     int decimation = 1);

struct RunSummary {
  ControllerChoice controller = ControllerChoice::kSlidingMode;
  DemandKind demand = DemandKind::kStep;
  double duration_s = 0.0;
  double wall_time_s = 0.0;
  // Step and ramp: metrics of the true piston position against the raw step.
  std::optional<StepMetrics> step;
  // The project's instability criterion over the last 100 ms (see metrics.hpp).
  double final_peak_to_peak_m = 0.0;
  bool unstable = false;
  // Step: first time after the step start from which |y - target| stays within 2% of the
  // step (the "time to reach the target").
  double time_to_target_s = NAN;
  double peak_velocity_m_s = 0.0, peak_acceleration_m_s2 = 0.0;  // true piston, |max|
  double peak_demand_velocity_m_s = 0.0, peak_demand_acceleration_m_s2 = 0.0;
  double peak_force_N = 0.0;              // rod force, |max|
  double spool_saturated_fraction = 0.0;  // of the periods
  double rms_tracking_error_m = 0.0;      // true position against the demand, after start
  // The first fault causes the service's monitor saw (service::Fault bits; 0: none) and when:
  // the service would have stopped the run there.
  std::uint32_t first_fault = 0;
  double first_fault_time_s = NAN;
  // Sine: gain and phase of position / demand. Stepped sine: the sweep and its crossings.
  std::vector<FrequencyPoint> frequency_response;
  std::optional<double> bandwidth_hz;  // -3 dB
  std::optional<double> phase_90_hz;   // where the phase reaches -90 deg
  std::optional<double> phase_at_50hz_deg;
};

struct RunResult {
  std::vector<TraceRow> trace;  // empty if not kept
  RunSummary summary;
};

// Runs one scenario (validated first; throws config::ConfigError). `keep_trace` false
// drops the rows (sweeps that need only the summary).
RunResult run_scenario(const Scenario& scenario, bool keep_trace = true);

// Human-readable summary and the summary as a JSON object (missing figures are null).
std::string format_summary(const RunSummary& summary);
nlohmann::json summary_json(const RunSummary& summary);

}  // namespace isa::sim
