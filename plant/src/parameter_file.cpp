#include "isa/plant/parameter_file.hpp"

#include <cstdlib>
#include <filesystem>

#include "isa/config/yaml_loader.hpp"

namespace isa::plant {
namespace {

using config::FieldVisitor;
using config::Range;

void describe_land(LandParams& land, FieldVisitor& v) {
  v.number("area_gradient_m2_m", land.area_gradient_m2_m, {1e-6, 1.0});
  v.number("gain_ratio", land.gain_ratio, {0.1, 10.0});
  v.number("dual_gain_breakpoint_m", land.dual_gain_breakpoint_m, {0.0, 5e-3});
  v.number("overlap_m", land.overlap_m, {-1e-3, 1e-3});
  v.number("leakage_breakpoint_m", land.leakage_breakpoint_m, {-1e-3, 1e-3});
  v.number("saturation_area_m2", land.saturation_area_m2, {1e-9, 1e-3});
}

void describe_channel(AnalogChannelParams& c, FieldVisitor& v, Range span) {
  v.number("min", c.min, span);
  v.number("max", c.max, span);
  v.integer("bits", c.bits, {4, 24});
  v.number("noise_std", c.noise_std, {0.0, span.max - span.min});
}

void section(FieldVisitor& v, std::string_view name, auto&& body) {
  v.begin_section(name);
  body();
  v.end_section();
}

}  // namespace

void describe(PlantParams& p, FieldVisitor& v) {
  section(v, "geometry", [&] {
    auto& g = p.geometry;
    v.number("piston_diameter_m", g.piston_diameter_m, {1e-3, 1.0});
    v.number("rod_diameter_m", g.rod_diameter_m, {0.0, 1.0});
    v.number("stroke_m", g.stroke_m, {1e-3, 10.0});
    v.number("dead_volume_1_m3", g.dead_volume_1_m3, {1e-9, 1e-2});
    v.number("dead_volume_2_m3", g.dead_volume_2_m3, {1e-9, 1e-2});
  });
  section(v, "fluid", [&] {
    auto& f = p.fluid;
    v.number("supply_pressure_Pa", f.supply_pressure_Pa, {1e5, 1e8});
    v.number("return_pressure_Pa", f.return_pressure_Pa, {0.0, 1e7});
    v.number("bulk_modulus_Pa", f.bulk_modulus_Pa, {1e7, 1e10});
    v.number("density_kg_m3", f.density_kg_m3, {100.0, 2000.0});
    v.number("orifice_coefficient", f.orifice_coefficient, {0.1, 1.0});
    v.number("laminar_transition_pressure_Pa", f.laminar_transition_pressure_Pa, {1e2, 1e7});
    v.number("cavitation_pressure_Pa", f.cavitation_pressure_Pa, {0.0, 1e6});
    v.number("gas_release_band_Pa", f.gas_release_band_Pa, {1e3, 1e7});
  });
  section(v, "relief", [&] {
    v.number("cracking_pressure_Pa", p.relief.cracking_pressure_Pa, {1e5, 1e8});
    v.number("flow_gain_m3_s_Pa", p.relief.flow_gain_m3_s_Pa, {1e-14, 1e-7});
  });
  section(v, "valve", [&] {
    auto& s = p.valve;
    v.number("spool_range_m", s.spool_range_m, {1e-5, 1e-2});
    v.number("natural_frequency_rad_s", s.natural_frequency_rad_s, {10.0, 1e5});
    v.number("damping_ratio", s.damping_ratio, {0.05, 5.0});
    v.number("delay_s", s.delay_s, {0.0, 5e-3});
    v.number("rate_limit_m_s", s.rate_limit_m_s, {1e-4, 100.0});
    section(v, "land_a", [&] { describe_land(s.land_a, v); });
    section(v, "land_b", [&] { describe_land(s.land_b, v); });
    section(v, "land_c", [&] { describe_land(s.land_c, v); });
    section(v, "land_d", [&] { describe_land(s.land_d, v); });
  });
  section(v, "friction", [&] {
    auto& f = p.friction;
    v.number("viscous_N_s_m", f.viscous_N_s_m, {0.0, 1e6});
    v.number("coulomb_N", f.coulomb_N, {0.0, 1e5});
    v.number("static_excess_N", f.static_excess_N, {0.0, 1e5});
    v.number("stribeck_velocity_m_s", f.stribeck_velocity_m_s, {1e-6, 10.0});
    v.number("presliding_stiffness_N_m", f.presliding_stiffness_N_m, {1e4, 1e10});
    v.number("presliding_damping_ratio", f.presliding_damping_ratio, {0.0, 5.0});
  });
  section(v, "load", [&] {
    v.number("mass_kg", p.load.mass_kg, {0.1, 1e5});
    section(v, "compliance", [&] {
      auto& c = p.load.compliance;
      v.flag("enabled", c.enabled);
      v.number("stiffness_N_m", c.stiffness_N_m, {1e3, 1e11});
      v.number("damping_N_s_m", c.damping_N_s_m, {0.0, 1e7});
      v.number("piston_mass_kg", c.piston_mass_kg, {0.01, 1e3});
    });
  });
  section(v, "end_stops", [&] {
    v.number("stiffness_N_m", p.end_stops.stiffness_N_m, {1e5, 1e11});
    v.number("damping_ratio", p.end_stops.damping_ratio, {0.0, 5.0});
  });
  section(v, "sensors", [&] {
    auto& s = p.sensors;
    v.flag("ideal", s.ideal);
    v.flag("noise_enabled", s.noise_enabled);
    v.integer("noise_seed", s.noise_seed, {0.0, 2147483647.0});
    v.number("position_rate_hz", s.position_rate_hz, {1.0, 1e6});
    v.number("position_resolution_m", s.position_resolution_m, {1e-9, 1e-3});
    v.number("position_noise_std_m", s.position_noise_std_m, {0.0, 1e-3});
    section(v, "spool", [&] { describe_channel(s.spool, v, {-1e-2, 1e-2}); });
    section(v, "force", [&] { describe_channel(s.force, v, {-1e6, 1e6}); });
    section(v, "pressure", [&] { describe_channel(s.pressure, v, {-1e6, 1e8}); });
    section(v, "motor_current", [&] { describe_channel(s.motor_current, v, {-1.0, 1.0}); });
  });
  section(v, "integration", [&] {
    v.number("control_period_s", p.integration.control_period_s, {1e-6, 1e-1});
    v.integer("substeps", p.integration.substeps, {1, 1000});
  });
}

namespace {

// Rules that relate several fields; each message names all of them.
void check_cross_fields(const PlantParams& p, config::RangeValidator& out) {
  using config::format_number;
  if (p.geometry.rod_diameter_m >= p.geometry.piston_diameter_m) {
    out.add_problem("geometry.rod_diameter_m = " + format_number(p.geometry.rod_diameter_m) +
                    " must be smaller than geometry.piston_diameter_m = " +
                    format_number(p.geometry.piston_diameter_m));
  }
  if (p.fluid.return_pressure_Pa >= p.fluid.supply_pressure_Pa) {
    out.add_problem(
        "fluid.return_pressure_Pa = " + format_number(p.fluid.return_pressure_Pa) +
        " must be below fluid.supply_pressure_Pa = " + format_number(p.fluid.supply_pressure_Pa));
  }
  const std::pair<const char*, const LandParams*> lands[] = {{"a", &p.valve.land_a},
                                                             {"b", &p.valve.land_b},
                                                             {"c", &p.valve.land_c},
                                                             {"d", &p.valve.land_d}};
  for (const auto& [name, land] : lands) {
    if (!(land->overlap_m < land->leakage_breakpoint_m &&
          land->leakage_breakpoint_m < land->dual_gain_breakpoint_m &&
          land->dual_gain_breakpoint_m < p.valve.spool_range_m)) {
      const std::string l = std::string("valve.land_") + name + ".";
      out.add_problem(l + "overlap_m < " + l + "leakage_breakpoint_m < " + l +
                      "dual_gain_breakpoint_m < valve.spool_range_m is required, got " +
                      format_number(land->overlap_m) + ", " +
                      format_number(land->leakage_breakpoint_m) + ", " +
                      format_number(land->dual_gain_breakpoint_m) + ", " +
                      format_number(p.valve.spool_range_m));
    }
  }
  const std::pair<const char*, const AnalogChannelParams*> channels[] = {
      {"spool", &p.sensors.spool},
      {"force", &p.sensors.force},
      {"pressure", &p.sensors.pressure},
      {"motor_current", &p.sensors.motor_current}};
  for (const auto& [name, c] : channels) {
    if (c->min >= c->max) {
      out.add_problem(std::string("sensors.") + name + ".min = " + format_number(c->min) +
                      " must be below sensors." + name + ".max = " + format_number(c->max));
    }
  }
  if (p.load.compliance.enabled && p.load.compliance.piston_mass_kg >= p.load.mass_kg) {
    out.add_problem(
        "load.compliance.piston_mass_kg = " + format_number(p.load.compliance.piston_mass_kg) +
        " must be below load.mass_kg = " + format_number(p.load.mass_kg) +
        " (the load mass includes the piston)");
  }
}

}  // namespace

void validate(const PlantParams& params) {
  PlantParams copy = params;
  config::RangeValidator validator("plant parameters");
  describe(copy, validator);
  check_cross_fields(params, validator);
  validator.throw_if_problems();
}

PlantParams load_plant_params(const std::string& path) {
  PlantParams params = default_plant_params();
  config::YamlLoader loader(config::load_yaml_file(path), path);
  describe(params, loader);
  loader.finish();
  config::RangeValidator cross(path);
  check_cross_fields(params, cross);
  cross.throw_if_problems();
  return params;
}

std::string default_plant_param_path() {
  if (const char* env = std::getenv("ISA_PLANT_PARAMS"); env != nullptr && *env != '\0') return env;
  const std::filesystem::path installed =
      std::filesystem::path(ISA_INSTALL_DATADIR) / "isa-plant.yaml";
  if (std::filesystem::exists(installed)) return installed.string();
  return std::string(ISA_SOURCE_DIR) + "/plant/config/isa-plant.yaml";
}

}  // namespace isa::plant
