#include "linear_check.hpp"

#include <complex>
#include <numbers>

#include "isa/control/nominal_model.hpp"

namespace isa::sim::study {

LinearCheck check_linear_design(const plant::PlantParams& p, const control::LinearTuning& tuning) {
  constexpr double kPi = std::numbers::pi;
  const control::NominalModel model(p);
  LinearCheck c;
  c.design = control::design_linear_controller(model, tuning);
  const auto& d = c.design;
  const double wn = d.natural_frequency_rad_s, zn = d.open_loop_damping, kv = d.velocity_gain_1_s;
  const auto loop = [&](double w, bool valve) {
    using C = std::complex<double>;
    const C s(0.0, w);
    C g = kv * wn * wn / (s * (s * s + 2.0 * zn * wn * s + wn * wn));
    if (valve) {
      const double ws = p.valve.natural_frequency_rad_s, zs = p.valve.damping_ratio;
      const double h = p.integration.control_period_s;
      g *= ws * ws / (s * s + 2.0 * zs * ws * s + ws * ws) * std::exp(-s * p.valve.delay_s) *
           ((1.0 - std::exp(-s * h)) / (s * h));
    }
    return d.proportional_gain * g / (1.0 + d.acceleration_gain_s2 * s * s * g);
  };
  for (bool valve : {false, true}) {
    std::complex<double> l_prev = loop(1.0, valve);
    double phase_prev = std::arg(l_prev);
    double pm = NAN, gm = NAN, wc = NAN;
    for (int i = 1; i <= 100000; ++i) {
      const double w = std::pow(10.0, i * 5.0 / 100000.0);
      const std::complex<double> l = loop(w, valve);
      const double phase = phase_prev + std::arg(l / l_prev);  // unwrapped
      if (std::isnan(pm) && std::abs(l_prev) >= 1.0 && std::abs(l) < 1.0) {
        pm = 180.0 + phase * 180.0 / kPi;
        wc = w;
      }
      if (std::isnan(gm) && phase_prev > -kPi && phase <= -kPi) {
        gm = -20.0 * std::log10(std::abs(l));
      }
      l_prev = l;
      phase_prev = phase;
    }
    if (valve) {
      c.pm_valve_deg = pm;
      c.gm_valve_dB = gm;
      c.crossover_hz = wc / (2.0 * kPi);
    } else {
      c.pm_no_valve_deg = pm;
    }
  }
  return c;
}

}  // namespace isa::sim::study
