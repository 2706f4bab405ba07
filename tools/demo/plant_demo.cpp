// isa-plant-demo: drives the simulated ISA open loop through a few manoeuvres and prints what
// it did (velocities, pressures, forces). The quick start's main job until the service lands.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "isa/config/field_visitor.hpp"
#include "isa/plant/parameter_file.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace {

using isa::plant::SimulatedPlant;

struct Manoeuvre {
  const char* name;
  double start_position_m;
  double spool_m;
  double external_force_N;
  double duration_s;
};

void run(const isa::plant::PlantParams& params, const Manoeuvre& m) {
  SimulatedPlant plant(params, m.start_position_m);
  plant.set_external_force(m.external_force_N);
  plant.apply_valve_command(m.spool_m);
  const auto periods = static_cast<long>(m.duration_s / plant.control_period_s());
  double peak_speed = 0.0;
  for (long i = 0; i < periods; ++i) {
    plant.advance();
    const double v = plant.state()[isa::plant::kPistonVelocity];
    peak_speed = std::max(peak_speed, std::abs(v));
  }
  const auto& s = plant.state();
  const auto& f = plant.sensor_frame();
  std::printf(
      "%-34s %8.2f -> %7.3f mm  v %8.1f mm/s (peak %6.1f)  P1 %6.1f  P2 %6.1f bar  F %7.0f N\n",
      m.name, m.start_position_m * 1e3, s[isa::plant::kPistonPosition] * 1e3,
      s[isa::plant::kPistonVelocity] * 1e3, peak_speed * 1e3, f.chamber_pressure_1_Pa * 1e-5,
      f.chamber_pressure_2_Pa * 1e-5, f.force_N);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Drive the simulated ISA open loop and print what it did."};
  std::string param_file = isa::plant::default_plant_param_path();
  double mass_kg = 0.0;
  app.add_option("--params", param_file, "plant parameter file (YAML)")->capture_default_str();
  app.add_option("--mass-kg", mass_kg, "override the load mass [kg]");
  CLI11_PARSE(app, argc, argv);

  try {
    isa::plant::PlantParams params = isa::plant::load_plant_params(param_file);
    if (mass_kg > 0.0) params.load.mass_kg = mass_kg;
    isa::plant::validate(params);
    std::printf("isa-plant-demo: parameters %s, load %.1f kg (open loop, sensor readings)\n",
                param_file.c_str(), params.load.mass_kg);
    const double full = params.valve.spool_range_m;
    const Manoeuvre manoeuvres[] = {
        {"full spool extension, 60 ms", 0.010, full, 0.0, 0.060},
        {"full spool retraction, 60 ms", 0.090, -full, 0.0, 0.060},
        {"quarter spool extension, 100 ms", 0.010, 0.25 * full, 0.0, 0.100},
        {"spool centred, 5 kN push, 1 s", 0.050, 0.0, 5000.0, 1.0},
        {"spool centred, 9 kN push, 30 ms", 0.050, 0.0, 9000.0, 0.030},
        {"full extension into the stop, 0.4 s", 0.050, full, 0.0, 0.4},
    };
    for (const auto& m : manoeuvres) run(params, m);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isa-plant-demo: %s\n", e.what());
    return 2;
  }
  return 0;
}
