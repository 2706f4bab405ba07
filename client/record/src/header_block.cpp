#include "isa/record/header_block.hpp"

#include <charconv>
#include <cstring>
#include <string_view>

#include "isa/record/telemetry_csv.hpp"

namespace isa::record {
namespace {

constexpr const char kFormat[] = "isa-record csv 1";
constexpr const char kUnknown[] = "unknown";

std::string shortest(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

const char* controller_name(isa_v2_ControllerKind kind) {
  switch (kind) {
    case isa_v2_CONTROLLER_SLIDING_MODE:
      return "sliding_mode";
    case isa_v2_CONTROLLER_LINEAR:
      return "linear";
  }
  return "?";
}

const char* demand_source_name(isa_v2_DemandSource source) {
  switch (source) {
    case isa_v2_DEMAND_RAW:
      return "raw";
    case isa_v2_DEMAND_LINEAR_FILTER:
      return "linear_filter";
    case isa_v2_DEMAND_CONSTRAINED_TRAJECTORY:
      return "constrained_trajectory";
  }
  return "?";
}

const char* backend_name(isa_v2_BackendKind backend) {
  switch (backend) {
    case isa_v2_BACKEND_SIMULATED:
      return "simulated";
    case isa_v2_BACKEND_HARDWARE:
      return "hardware";
  }
  return "?";
}

class Block {
 public:
  void line(std::string_view key, std::string_view value) {
    text_ += "# ";
    text_ += key;
    text_ += ": ";
    text_ += value;
    text_ += '\n';
  }
  std::string& text() { return text_; }

 private:
  std::string text_;
};

// The meaning of the enum and bit columns (idl/isa.idl).
void legend(Block& block) {
  block.line("enum controller_kind", "0=sliding_mode 1=linear");
  block.line("enum inversion_region", "1..6=SMC gain inversion region 0=linear controller");
  block.line("enum state", "0=INIT 1=DISABLED 2=HOLD 3=ACTIVE 4=STOPPING 5=FAULT");
  block.line("bits sensor_saturation",
             "0x1=position 0x2=spool 0x4=force 0x8=supply_pressure 0x10=return_pressure "
             "0x20=chamber_pressure_1 0x40=chamber_pressure_2 0x80=motor_current");
  block.line("bits active_faults",
             "0x1=following_error 0x2=supply_pressure_loss 0x4=position_sensor "
             "0x8=spool_sensor 0x10=force_sensor 0x20=pressure_sensor 0x40=hard_stroke_limit "
             "0x80=estimator_diverged 0x100=controller_output 0x200=backend_link "
             "0x400=rt_overrun 0x800=sustained_oscillation");
  block.line("bits limit_flags", "0x1=spool_saturated 0x2=soft_stroke 0x4=setpoint_stale");
}

// The provenance and tuning lines: key and how to read it from Status.
struct ProvenanceField {
  const char* key;
  std::string (*value)(const isa_v2_Status& status);
};
using S = isa_v2_Status;
constexpr ProvenanceField kProvenance[] = {
    {"actuator_name", [](const S& s) { return std::string(s.actuator_name); }},
    {"service_version", [](const S& s) { return std::string(s.service_version); }},
    {"git_revision", [](const S& s) { return std::string(s.git_revision); }},
    {"plant_parameter_file", [](const S& s) { return std::string(s.plant_parameter_file); }},
    {"backend", [](const S& s) { return std::string(backend_name(s.backend)); }},
    {"controller_kind", [](const S& s) { return std::string(controller_name(s.controller_kind)); }},
    {"demand_source", [](const S& s) { return std::string(demand_source_name(s.demand_source)); }},
    {"smc.lambda_rad_s", [](const S& s) { return shortest(s.smc.lambda_rad_s); }},
    {"smc.eta_m_s3", [](const S& s) { return shortest(s.smc.eta_m_s3); }},
    {"smc.gain_bound", [](const S& s) { return shortest(s.smc.gain_bound); }},
    {"smc.g_factor", [](const S& s) { return shortest(s.smc.g_factor); }},
    {"linear.damping_ratio", [](const S& s) { return shortest(s.linear.damping_ratio); }},
    {"linear.phase_margin_rad", [](const S& s) { return shortest(s.linear.phase_margin_rad); }},
    {"linear.dual_gain_compensation",
     [](const S& s) { return std::string(s.linear.dual_gain_compensation ? "true" : "false"); }},
};

}  // namespace

std::string header_block(std::uint32_t actuator_id, const std::optional<isa_v2_Status>& status,
                         const RecordingInfo& info, unsigned file_index) {
  Block block;
  block.line("format", kFormat);
  block.line("columns",
             "one row per Telemetry sample (idl/isa_v2.idl, isa::v2::Telemetry) in arrival order; "
             "header \"name [unit]\", SI units; - dimensionless, id, count, enum and bits as "
             "listed below");
  block.line("recorder_version", info.recorder_version);
  block.line("start_time_utc", info.start_time_utc);
  block.line("file_index", std::to_string(file_index));
  block.line("actuator_id", std::to_string(actuator_id));
  for (const ProvenanceField& field : kProvenance)
    block.line(field.key, status ? field.value(*status) : std::string(kUnknown));
  legend(block);
  block.text() += header_row();
  return std::move(block.text());
}

bool same_provenance(const isa_v2_Status& a, const isa_v2_Status& b) {
  auto same_text = [](const char* x, const char* y) { return std::strcmp(x, y) == 0; };
  return same_text(a.actuator_name, b.actuator_name) &&
         same_text(a.service_version, b.service_version) &&
         same_text(a.git_revision, b.git_revision) &&
         same_text(a.plant_parameter_file, b.plant_parameter_file) && a.backend == b.backend &&
         a.controller_kind == b.controller_kind && a.demand_source == b.demand_source &&
         a.smc.lambda_rad_s == b.smc.lambda_rad_s && a.smc.eta_m_s3 == b.smc.eta_m_s3 &&
         a.smc.gain_bound == b.smc.gain_bound && a.smc.g_factor == b.smc.g_factor &&
         a.linear.damping_ratio == b.linear.damping_ratio &&
         a.linear.phase_margin_rad == b.linear.phase_margin_rad &&
         a.linear.dual_gain_compensation == b.linear.dual_gain_compensation;
}

}  // namespace isa::record
