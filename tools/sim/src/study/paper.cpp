#include "paper.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace isa::sim::study {
namespace {

constexpr std::array kPaper{
    // Sec. 4.2, simulation, 77 kg.
    PaperValue{"linear_rise_ms", 13, "ms", "Table 3", "linear rise time"},
    PaperValue{"linear_settling_ms", 43, "ms", "Table 3", "linear settling time"},
    PaperValue{"linear_overshoot_pct", 5, "%", "Table 3", "linear overshoot"},
    PaperValue{"linear_bandwidth_hz", 28, "Hz", "Table 3, Sec. 4.2", "linear -3 dB, 1 mm"},
    PaperValue{"smc_rise_ms", 16, "ms", "Table 3", "SMC rise time"},
    PaperValue{"smc_settling_ms", 31, "ms", "Table 3", "SMC settling time"},
    PaperValue{"smc_overshoot_pct", 1, "%", "Table 3", "SMC overshoot"},
    PaperValue{"smc_bandwidth_hz", 44, "Hz", "Table 3, Sec. 4.2", "SMC -3 dB, 1 mm"},
    PaperValue{"linear_phase_50hz_deg", -150, "deg", "Sec. 4.2, Fig. 9",
               "linear phase lag at 50 Hz"},
    PaperValue{"smc_phase_50hz_deg", -25, "deg", "Sec. 4.2, Fig. 9", "SMC phase lag at 50 Hz"},
    // Sec. 4.1, the SMC's tuning.
    PaperValue{"lambda_limit_low_hz", 50, "Hz", "Sec. 4.1, Fig. 7",
               "performance deteriorated between lambda = 50 ..."},
    PaperValue{"lambda_limit_high_hz", 55, "Hz", "Sec. 4.1, Fig. 7",
               "... and 55 Hz, on the limit of stability"},
    PaperValue{"eta_chosen_m_s3", 500, "m/s^3", "Sec. 4.1, Fig. 6",
               "eta = 500: larger values had a diminishing impact"},
    // Sec. 4.3, robustness, simulation.
    PaperValue{"linear_mass_high_kg", 192, "kg", "Sec. 4.3, Fig. 10",
               "linear unstable at 2.5x mass"},
    PaperValue{"smc_mass_stable_kg", 231, "kg", "Sec. 4.3, Fig. 11",
               "SMC: no sign of instability up to 3x mass"},
    PaperValue{"smc_overshoot_3x_pct", 45, "%", "Sec. 4.3, Fig. 11", "SMC overshoot at 3x mass"},
    PaperValue{"linear_mass_low_kg", 46, "kg", "Sec. 4.3", "linear unstable at a light mass"},
    PaperValue{"smc_mass_low_kg", 31, "kg", "Sec. 4.3", "SMC unstable at a light mass"},
    PaperValue{"bulk_low_factor", 0.5, "1", "Sec. 4.3, Fig. 12", "bulk modulus 50 % of nominal"},
    PaperValue{"bulk_high_factor", 1.5, "1", "Sec. 4.3, Fig. 12", "bulk modulus 150 % of nominal"},
    // Sec. 6, the test rig (experiment).
    PaperValue{"rig_stiffness_N_m", 4.65e6, "N/m", "Sec. 6", "series compliance of the rig"},
    PaperValue{"rig_linear_rise_ms", 16, "ms", "Table 5", "rig linear rise time"},
    PaperValue{"rig_linear_settling_ms", 80, "ms", "Table 5", "rig linear settling time"},
    PaperValue{"rig_linear_overshoot_pct", 14, "%", "Table 5", "rig linear overshoot"},
    PaperValue{"rig_linear_phase90_hz", 19, "Hz", "Table 5, Sec. 6, Fig. 19",
               "rig linear \"90 bandwidth\""},
    PaperValue{"rig_smc_rise_ms", 16, "ms", "Table 5", "rig SMC rise time"},
    PaperValue{"rig_smc_settling_ms", 75, "ms", "Table 5", "rig SMC settling time"},
    PaperValue{"rig_smc_overshoot_pct", 19, "%", "Table 5", "rig SMC overshoot"},
    PaperValue{"rig_smc_phase90_hz", 38, "Hz", "Table 5, Sec. 6, Fig. 19",
               "rig SMC \"90 bandwidth\""},
    PaperValue{"rig_heavy_mass_kg", 285, "kg", "Sec. 6, Fig. 21, 22",
               "rig load at which the linear controller became unstable"},
    PaperValue{"rig_smc_overshoot_heavy_pct", 20, "%", "Sec. 6, Fig. 22",
               "rig SMC overshoot at 285 kg"},
    // Sec. 7, the 30 mm step.
    PaperValue{"step30_raw_ms", 100, "ms", "Sec. 7, Fig. 23, 27", "30 mm raw step to target"},
    PaperValue{"step30_trajectory_ms", 80, "ms", "Sec. 7, Fig. 27",
               "30 mm constrained trajectory to target"},
    PaperValue{"trajectory_velocity_m_s", 0.45, "m/s", "Sec. 7", "generator velocity limit"},
    PaperValue{"trajectory_jerk_m_s3", 2000, "m/s^3", "Sec. 7", "generator jerk limit"},
    // The actuator.
    PaperValue{"nominal_mass_kg", 77, "kg", "Sec. 4, Sec. 6", "nominal load mass"},
    PaperValue{"max_extension_force_N", 7260, "N", "Table 1, Table 4", "maximum extension force"},
};

}  // namespace

std::span<const PaperValue> paper_values() {
  return kPaper;
}

double paper(std::string_view id) {
  for (const PaperValue& p : kPaper) {
    if (p.id == id) return p.value;
  }
  throw std::logic_error("study: no paper value " + std::string(id));
}

}  // namespace isa::sim::study
