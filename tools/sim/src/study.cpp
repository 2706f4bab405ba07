#include "isa/sim/study.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "isa/control/linear_controller.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/plant/parameter_file.hpp"
#include "isa/sim/parallel.hpp"
#include "isa/sim/runner.hpp"

namespace isa::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
constexpr double kNominalMass_kg = 77.0;
constexpr double kRigStiffness_N_m = 4.65e6;     // Sec. 6
constexpr double kMaxExtensionForce_N = 7260.0;  // Table 1
constexpr std::array<SensorChoice, 2> kSensors{SensorChoice::kIdeal, SensorChoice::kTable4};
constexpr std::array<ControllerChoice, 2> kControllers{ControllerChoice::kSlidingMode,
                                                       ControllerChoice::kLinear};

std::string key(ControllerChoice c) {
  return c == ControllerChoice::kSlidingMode ? "smc" : "linear";
}
std::string key(SensorChoice s) {
  return to_string(s);
}

// ---- formatting -------------------------------------------------------------------------
std::string fmt(double v, int digits = 3) {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}
std::string fmt_fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}
[[maybe_unused]] std::string fmt_opt(const std::optional<double>& v, int decimals, const std::string& none) {
  return v ? fmt_fixed(*v, decimals) : none;
}
std::string json_num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string json_opt(const std::optional<double>& v) {
  return v ? json_num(*v) : "null";
}

std::string shell_output(const std::string& command) {
  std::string text;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) text += buffer;
    pclose(pipe);
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// ---- scenarios --------------------------------------------------------------------------
struct Setup {
  ControllerChoice controller;
  SensorChoice sensors;
  bool rig;
};

Scenario base(const StudyOptions& o, const Setup& s) {
  Scenario sc;
  sc.plant_params_file = o.plant_params_file;
  sc.controller = s.controller;
  sc.sensors = s.sensors;
  if (s.rig) {
    sc.plant.compliance_stiffness_N_m = kRigStiffness_N_m;
    // The estimator's documented setting for a compliant mount: the spring makes the mass
    // estimate read an apparent 3..5x (state_estimator.hpp).
    sc.estimator.mass_adaptation_enabled = false;
  }
  sc.start_position_m = 0.048;
  sc.duration_s = kStabilityRunDuration_s;
  sc.demand.kind = DemandKind::kStep;
  sc.demand.shaping = Shaping::kFourPole;
  sc.demand.pole_hz = 100.0;
  sc.demand.amplitude_m = 0.004;
  sc.demand.start_time_s = 0.01;
  return sc;
}

Scenario sweep_of(Scenario sc, bool quick) {
  sc.demand.kind = DemandKind::kSteppedSine;
  sc.demand.amplitude_m = 1e-3;
  sc.demand.start_time_s = 0.0;
  sc.demand.sweep_min_hz = 4.0;
  sc.demand.sweep_max_hz = 120.0;
  sc.demand.sweep_points = quick ? 12 : 26;
  return sc;
}

// A labelled run; `trace` keeps every `decimation`-th row for the CSVs.
struct Job {
  std::string item, label;
  double parameter = 0.0;
  Scenario scenario;
  bool trace = true;
};
struct Done {
  Job job;
  RunSummary summary;
  std::vector<TraceRow> trace;
};

std::vector<Done> run_jobs(const std::vector<Job>& jobs, int decimation) {
  return parallel_map(jobs, [decimation](const Job& job) {
    RunResult r = run_scenario(job.scenario, job.trace);
    Done d{job, r.summary, {}};
    for (std::size_t i = 0; i < r.trace.size(); i += static_cast<std::size_t>(decimation)) {
      d.trace.push_back(r.trace[i]);
    }
    return d;
  });
}

// ---- stability boundaries ---------------------------------------------------------------
bool unstable(const Scenario& sc) {
  return run_scenario(sc, false).summary.unstable;
}

struct Boundary {
  std::optional<double> limit;  // first unstable value found, refined by bisection
  std::optional<double> last_stable;
  int runs = 0;
};

// Walks the grid away from the nominal value (grid ordered from nominal outwards); at the
// first unstable point bisects between it and the last stable one down to `tolerance`.
Boundary find_boundary(const std::function<Scenario(double)>& make, const std::vector<double>& grid,
                       double tolerance) {
  Boundary b;
  double stable_at = NAN;
  for (double v : grid) {
    ++b.runs;
    if (!unstable(make(v))) {
      stable_at = v;
      continue;
    }
    if (std::isnan(stable_at)) {  // unstable already at the first (nominal) point
      b.limit = v;
      return b;
    }
    double lo = stable_at, hi = v;  // lo stable, hi unstable (either order)
    while (std::abs(hi - lo) > tolerance) {
      const double mid = 0.5 * (lo + hi);
      ++b.runs;
      (unstable(make(mid)) ? hi : lo) = mid;
    }
    b.limit = hi;
    b.last_stable = lo;
    return b;
  }
  b.last_stable = stable_at;
  return b;
}

// ---- the linear design's own targets ----------------------------------------------------
struct LinearCheck {
  control::LinearDesign design;
  double pm_no_valve_deg = NAN, pm_valve_deg = NAN, gm_valve_dB = NAN, crossover_hz = NAN;
};

LinearCheck check_linear_design(const plant::PlantParams& p) {
  const control::NominalModel model(p);
  LinearCheck c;
  c.design = control::design_linear_controller(model, control::LinearTuning{});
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
    double w_prev = 1.0, phase_prev = std::arg(loop(1.0, valve));
    std::complex<double> l_prev = loop(1.0, valve);
    double pm = NAN, gm = NAN, wc = NAN;
    for (int i = 1; i <= 100000; ++i) {
      const double w = std::pow(10.0, i * 5.0 / 100000.0);
      const std::complex<double> l = loop(w, valve);
      const double phase = phase_prev + std::arg(l / l_prev);
      if (std::isnan(pm) && std::abs(l_prev) >= 1.0 && std::abs(l) < 1.0) {
        pm = 180.0 + phase * 180.0 / kPi;
        wc = w;
      }
      if (std::isnan(gm) && phase_prev > -kPi && phase <= -kPi)
        gm = -20.0 * std::log10(std::abs(l));
      w_prev = w;
      l_prev = l;
      phase_prev = phase;
    }
    (void)w_prev;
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

// ---- CSV output for the plots -----------------------------------------------------------
void write_traces(const fs::path& path, const std::vector<const Done*>& runs) {
  std::ofstream out(path);
  out << "label,parameter,time_s,demand_mm,position_mm,load_position_mm,velocity_m_s,"
         "acceleration_m_s2,demand_velocity_m_s,demand_acceleration_m_s2,rod_force_N,"
         "spool_demand_mm\n";
  char b[256];
  for (const Done* d : runs) {
    for (const TraceRow& r : d->trace) {
      std::snprintf(b, sizeof b, "%.6g,%.5f,%.5f,%.5f,%.5f,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g\n",
                    d->job.parameter, r.time_s, r.demand_position_m * 1e3, r.position_m * 1e3,
                    r.load_position_m * 1e3, r.velocity_m_s, r.acceleration_m_s2,
                    r.demand_velocity_m_s, r.demand_acceleration_m_s2, r.rod_force_N,
                    r.spool_demand_m * 1e3);
      out << d->job.label << ',' << b;
    }
  }
}

void write_sweeps(const fs::path& path, const std::vector<const Done*>& runs) {
  std::ofstream out(path);
  out << "label,frequency_hz,gain_dB,phase_deg\n";
  for (const Done* d : runs) {
    for (const auto& p : d->summary.frequency_response) {
      out << d->job.label << ',' << json_num(p.frequency_hz) << ',' << json_num(p.gain_dB()) << ','
          << json_num(p.phase_rad * 180.0 / kPi) << '\n';
    }
  }
}

void write_metrics(const fs::path& path, const std::vector<const Done*>& runs) {
  std::ofstream out(path);
  out << "label,parameter,rise_ms,settling_ms,overshoot_pct,final_p2p_um,unstable\n";
  for (const Done* d : runs) {
    const auto& s = d->summary;
    out << d->job.label << ',' << json_num(d->job.parameter) << ','
        << (s.step ? json_num(s.step->rise_time_s * 1e3) : "null") << ','
        << (s.step ? json_num(s.step->settling_time_s * 1e3) : "null") << ','
        << (s.step ? json_num(s.step->overshoot_pct) : "null") << ','
        << json_num(s.final_peak_to_peak_m * 1e6) << ',' << (s.unstable ? 1 : 0) << '\n';
  }
}

}  // namespace

int run_study(const StudyOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  const fs::path out = o.out_dir;
  fs::create_directories(out);
  const bool quick = o.quick;
  const int decimation = 5;  // 2 kHz in the plot CSVs
  const std::string params_path =
      o.plant_params_file.empty() ? plant::default_plant_param_path() : o.plant_params_file;
  const plant::PlantParams nominal_p = plant::load_plant_params(params_path);
  std::cout << "isa-sim study" << (quick ? " --quick" : "") << ": parameters " << params_path
            << ", " << default_worker_count() << " workers\n";

  std::vector<Job> jobs;
  const auto add = [&](std::string item, std::string label, double parameter, Scenario sc,
                       bool trace = true) {
    jobs.push_back({std::move(item), std::move(label), parameter, std::move(sc), trace});
  };
  // Table 3 / Table 5 and Fig. 8, 9, 16, 19: shaped and raw steps, and the 1 mm sweep.
  for (bool rig : {false, true}) {
    const std::string plant_key = rig ? "rig" : "nominal";
    for (SensorChoice s : kSensors) {
      for (ControllerChoice c : kControllers) {
        const Scenario sc = base(o, {c, s, rig});
        const std::string id = key(c) + "/" + key(s);
        add(plant_key + "_step", id, 0.0, sc);
        Scenario raw = sc;
        raw.demand.shaping = Shaping::kRaw;
        add(plant_key + "_raw_step", id, 0.0, raw);
        add(plant_key + "_sweep", id, 0.0, sweep_of(sc, quick), false);
      }
    }
  }
  // Fig. 6: eta over orders of magnitude (raw and shaped steps).
  const std::vector<double> etas = quick ? std::vector<double>{0.5, 50, 500, 50000}
                                         : std::vector<double>{0.5, 5, 50, 500, 5000, 50000};
  const std::vector<double> lambdas_hz =
      quick ? std::vector<double>{30, 45, 55, 65}
            : std::vector<double>{25, 30, 35, 40, 45, 50, 55, 60, 65, 70};
  const std::vector<double> mass_factors =
      quick ? std::vector<double>{0.4, 1.0, 2.0, 3.0}
            : std::vector<double>{0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0, 2.5, 3.0, 3.7, 4.0};
  for (SensorChoice s : kSensors) {
    for (double eta : etas) {
      Scenario sc = base(o, {ControllerChoice::kSlidingMode, s, false});
      sc.smc.eta_m_s3 = eta;
      Scenario raw = sc;
      raw.demand.shaping = Shaping::kRaw;
      add("fig6_eta", "shaped/" + key(s), eta, sc);
      add("fig6_eta", "raw/" + key(s), eta, raw);
    }
    for (double hz : lambdas_hz) {
      Scenario sc = base(o, {ControllerChoice::kSlidingMode, s, false});
      sc.smc.lambda_rad_s = 2.0 * kPi * hz;
      add("fig7_lambda", key(s), hz, sc);
    }
    for (bool rig : {false, true}) {
      for (ControllerChoice c : kControllers) {
        for (double f : mass_factors) {
          Scenario sc = base(o, {c, s, rig});
          sc.plant.mass_kg = f * kNominalMass_kg;
          add(rig ? "rig_mass" : "fig10_11_mass", key(c) + "/" + key(s), f * kNominalMass_kg, sc);
        }
        if (rig) {  // Sec. 6.2: 285 kg
          Scenario sc = base(o, {c, s, rig});
          sc.plant.mass_kg = 285.0;
          add("rig_mass", key(c) + "/" + key(s), 285.0, sc);
        }
      }
    }
    for (ControllerChoice c : kControllers) {
      for (double factor : {0.5, 1.0, 1.5}) {
        Scenario sc = base(o, {c, s, false});
        sc.plant.bulk_modulus_Pa = factor * nominal_p.fluid.bulk_modulus_Pa;
        add("fig12_bulk", key(c) + "/" + key(s), factor, sc);
      }
    }
    // Fig. 23, 25, 27: 30 mm step, raw / 10 Hz four-pole filter / constrained generator.
    for (Shaping shaping : {Shaping::kRaw, Shaping::kFourPole, Shaping::kTrajectory}) {
      Scenario sc = base(o, {ControllerChoice::kSlidingMode, s, false});
      sc.start_position_m = 0.035;
      sc.demand.amplitude_m = 0.030;
      sc.demand.pole_hz = 10.0;
      sc.demand.shaping = shaping;
      sc.duration_s = 0.4;
      add("fig23_25_27_30mm", std::string(to_string(shaping)) + "/" + key(s), 0.0, sc);
    }
  }
  std::cout << "  " << jobs.size() << " runs ...\n" << std::flush;
  const std::vector<Done> done = run_jobs(jobs, decimation);
  const auto select = [&](const std::string& item, const std::string& label_prefix = "") {
    std::vector<const Done*> v;
    for (const Done& d : done) {
      if (d.job.item == item && d.job.label.rfind(label_prefix, 0) == 0) v.push_back(&d);
    }
    return v;
  };
  const auto one = [&](const std::string& item, const std::string& label) -> const Done& {
    for (const Done& d : done) {
      if (d.job.item == item && d.job.label == label) return d;
    }
    throw std::logic_error("study: no run " + item + " " + label);
  };

  // Stability boundaries by bisection (each search sequential, the searches in parallel).
  struct Search {
    std::string what;  // mass_low, mass_high, lambda
    Setup setup;
  };
  std::vector<Search> searches;
  for (SensorChoice s : kSensors) {
    for (bool rig : {false, true}) {
      for (ControllerChoice c : kControllers) {
        searches.push_back({"mass_low", {c, s, rig}});
        searches.push_back({"mass_high", {c, s, rig}});
      }
    }
    searches.push_back({"lambda", {ControllerChoice::kSlidingMode, s, false}});
  }
  const double mass_tol = quick ? 8.0 : 1.0;  // kg
  std::cout << "  " << searches.size() << " stability searches ...\n" << std::flush;
  const std::vector<Boundary> boundaries = parallel_map(searches, [&](const Search& q) {
    if (q.what == "lambda") {
      const std::vector<double> grid = quick ? std::vector<double>{45, 60, 80, 100}
                                             : std::vector<double>{45, 50, 55, 60, 70, 80, 100};
      return find_boundary(
          [&](double hz) {
            Scenario sc = base(o, q.setup);
            sc.smc.lambda_rad_s = 2.0 * kPi * hz;
            return sc;
          },
          grid, quick ? 2.0 : 0.25);
    }
    const bool low = q.what == "mass_low";
    const std::vector<double> grid =
        low ? (quick ? std::vector<double>{77, 38.5, 15.4}
                     : std::vector<double>{77, 61.6, 46.2, 38.5, 30.8, 23.1, 15.4})
            : (quick ? std::vector<double>{77, 154, 308}
                     : std::vector<double>{77, 115.5, 154, 192.5, 231, 269.5, 308});
    return find_boundary(
        [&](double m) {
          Scenario sc = base(o, q.setup);
          sc.plant.mass_kg = m;
          return sc;
        },
        grid, mass_tol);
  });
  const auto boundary = [&](const std::string& what, const Setup& s) -> const Boundary& {
    for (std::size_t i = 0; i < searches.size(); ++i) {
      const Setup& t = searches[i].setup;
      if (searches[i].what == what && t.controller == s.controller && t.sensors == s.sensors &&
          t.rig == s.rig) {
        return boundaries[i];
      }
    }
    throw std::logic_error("study: no search " + what);
  };
  int total_runs = static_cast<int>(jobs.size());
  for (const Boundary& b : boundaries) total_runs += b.runs;

  // ---- CSVs --------------------------------------------------------------------------------
  for (const char* item :
       {"nominal_step", "nominal_raw_step", "rig_step", "rig_raw_step", "fig6_eta", "fig7_lambda",
        "fig10_11_mass", "rig_mass", "fig12_bulk", "fig23_25_27_30mm"}) {
    write_traces(out / (std::string(item) + ".csv"), select(item));
  }
  for (const char* item : {"fig6_eta", "fig7_lambda", "fig10_11_mass", "rig_mass", "fig12_bulk"}) {
    write_metrics(out / (std::string(item) + "_metrics.csv"), select(item));
  }
  write_sweeps(out / "nominal_sweep.csv", select("nominal_sweep"));
  write_sweeps(out / "rig_sweep.csv", select("rig_sweep"));
  {
    std::ofstream b(out / "stability_boundaries.csv");
    b << "search,controller,sensors,plant,limit,last_stable,runs\n";
    for (std::size_t i = 0; i < searches.size(); ++i) {
      const Search& q = searches[i];
      b << q.what << ',' << key(q.setup.controller) << ',' << key(q.setup.sensors) << ','
        << (q.setup.rig ? "rig" : "nominal") << ',' << json_opt(boundaries[i].limit) << ','
        << json_opt(boundaries[i].last_stable) << ',' << boundaries[i].runs << '\n';
    }
  }

  // ---- headline figures -----------------------------------------------------------------
  struct Headline {
    RunSummary step, raw_step, sweep;
    std::optional<double> mass_low, mass_high;
  };
  std::map<std::string, Headline> head;  // "<plant>/<sensors>/<controller>"
  for (bool rig : {false, true}) {
    const std::string p = rig ? "rig" : "nominal";
    for (SensorChoice s : kSensors) {
      for (ControllerChoice c : kControllers) {
        const std::string id = key(c) + "/" + key(s);
        Headline h{one(p + "_step", id).summary, one(p + "_raw_step", id).summary,
                   one(p + "_sweep", id).summary, boundary("mass_low", {c, s, rig}).limit,
                   boundary("mass_high", {c, s, rig}).limit};
        head[p + "/" + key(s) + "/" + key(c)] = h;
      }
    }
  }
  const LinearCheck lin = check_linear_design(nominal_p);
  const double f_force = force_limited_frequency_hz(kMaxExtensionForce_N, kNominalMass_kg, 1e-3);
  const double f_force_3dB =
      force_limited_frequency_hz(kMaxExtensionForce_N, kNominalMass_kg, 1e-3 / std::sqrt(2.0));
  const double f_force_rig = force_limited_frequency_hz(
      kMaxExtensionForce_N, kNominalMass_kg + nominal_p.load.compliance.piston_mass_kg, 1e-3);

  const std::string revision =
      shell_output("git -C '" ISA_SIM_SOURCE_DIR "' rev-parse HEAD 2>/dev/null");
  const std::string dirty =
      shell_output("git -C '" ISA_SIM_SOURCE_DIR
                   "' status --porcelain --untracked-files=no 2>/dev/null | head -1");
  const std::string revision_text =
      (revision.empty() ? "unknown" : revision) +
      (dirty.empty() ? "" : " (working tree has uncommitted changes)");

  // ---- JSON --------------------------------------------------------------------------------
  const auto wall_so_far = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  const auto controller_json = [&](const Headline& h, const std::string& pad) {
    std::ostringstream j;
    const auto& st = h.step.step;
    const auto& rw = h.raw_step.step;
    j << "{\n"
      << pad << "  \"rise_time_s\": " << (st ? json_num(st->rise_time_s) : "null") << ",\n"
      << pad << "  \"settling_time_s\": " << (st ? json_num(st->settling_time_s) : "null") << ",\n"
      << pad << "  \"overshoot_pct\": " << (st ? json_num(st->overshoot_pct) : "null") << ",\n"
      << pad << "  \"raw_step\": {\"rise_time_s\": " << (rw ? json_num(rw->rise_time_s) : "null")
      << ", \"settling_time_s\": " << (rw ? json_num(rw->settling_time_s) : "null")
      << ", \"overshoot_pct\": " << (rw ? json_num(rw->overshoot_pct) : "null") << "},\n"
      << pad << "  \"step_unstable\": " << (h.step.unstable ? "true" : "false") << ",\n"
      << pad << "  \"bandwidth_hz\": " << json_opt(h.sweep.bandwidth_hz) << ",\n"
      << pad << "  \"phase_90_hz\": " << json_opt(h.sweep.phase_90_hz) << ",\n"
      << pad << "  \"phase_at_50hz_deg\": " << json_opt(h.sweep.phase_at_50hz_deg) << ",\n"
      << pad << "  \"mass_limit_low_kg\": " << json_opt(h.mass_low) << ",\n"
      << pad << "  \"mass_limit_high_kg\": " << json_opt(h.mass_high) << "\n"
      << pad << "}";
    return j.str();
  };
  const auto plant_json = [&](const std::string& p, SensorChoice s, const std::string& pad) {
    std::ostringstream j;
    j << "{\n" << pad << "  \"sensors\": \"" << key(s) << "\",\n";
    j << pad << "  \"smc\": " << controller_json(head[p + "/" + key(s) + "/smc"], pad + "  ")
      << ",\n";
    j << pad << "  \"linear\": " << controller_json(head[p + "/" + key(s) + "/linear"], pad + "  ")
      << "\n"
      << pad << "}";
    return j.str();
  };
  std::ostringstream json;
  const Boundary& lambda_ideal =
      boundary("lambda", {ControllerChoice::kSlidingMode, SensorChoice::kIdeal, false});
  const Boundary& lambda_t4 =
      boundary("lambda", {ControllerChoice::kSlidingMode, SensorChoice::kTable4, false});
  json << "{\n  \"quick\": " << (quick ? "true" : "false") << ",\n"
       << "  \"git_revision\": \"" << revision_text << "\",\n"
       << "  \"plant_params_file\": \"" << params_path << "\",\n"
       << "  \"instability_criterion\": \"peak-to-peak of the true piston position > 5 um over the "
          "last 100 ms of a 300 ms run after a 4 mm step (four poles at 100 Hz)\",\n"
       << "  \"nominal\": " << plant_json("nominal", SensorChoice::kTable4, "  ") << ",\n"
       << "  \"nominal_ideal\": " << plant_json("nominal", SensorChoice::kIdeal, "  ") << ",\n"
       << "  \"rig\": " << plant_json("rig", SensorChoice::kTable4, "  ") << ",\n"
       << "  \"rig_ideal\": " << plant_json("rig", SensorChoice::kIdeal, "  ") << ",\n"
       << "  \"force_limited_bandwidth_hz\": {\"full_amplitude\": " << json_num(f_force)
       << ", \"minus_3dB_amplitude\": " << json_num(f_force_3dB) << "},\n"
       << "  \"smc_lambda_limit_hz\": {\"ideal\": " << json_opt(lambda_ideal.limit)
       << ", \"table4\": " << json_opt(lambda_t4.limit) << "},\n"
       << "  \"linear_design\": {\"damping_ratio\": " << json_num(lin.design.damping_ratio)
       << ", \"phase_margin_design_deg\": " << json_num(lin.pm_no_valve_deg)
       << ", \"phase_margin_with_valve_deg\": " << json_num(lin.pm_valve_deg)
       << ", \"gain_margin_with_valve_dB\": " << json_num(lin.gm_valve_dB) << "},\n";
  json << "  \"step_30mm\": {";
  {
    bool first = true;
    for (const Done* d : select("fig23_25_27_30mm")) {
      json << (first ? "" : ", ") << "\"" << d->job.label
           << "\": {\"time_to_target_s\": " << json_num(d->summary.time_to_target_s)
           << ", \"peak_velocity_m_s\": " << json_num(d->summary.peak_velocity_m_s)
           << ", \"peak_acceleration_m_s2\": " << json_num(d->summary.peak_acceleration_m_s2)
           << "}";
      first = false;
    }
  }
  json << "},\n  \"runs\": " << total_runs << ",\n  \"workers\": " << default_worker_count()
       << ",\n  \"simulation_wall_time_s\": " << json_num(wall_so_far()) << "\n}\n";
  {
    std::ofstream j(out / "summary.json");
    j << json.str();
  }
  if (!o.json_path.empty()) {
    std::ofstream j(o.json_path);
    if (!j) throw std::runtime_error(o.json_path + ": cannot write the file");
    j << json.str();
  }
  std::cout << "  simulations done in " << fmt(wall_so_far(), 3) << " s (" << total_runs
            << " runs)\n";

  // ---- plots -------------------------------------------------------------------------------
  bool plotted = false;
  if (o.plots) {
    std::string script = o.plot_script;
    if (script.empty()) {
      for (const char* candidate :
           {ISA_SIM_SOURCE_DIR "/plot_study.py", ISA_SIM_INSTALL_DATADIR "/plot_study.py"}) {
        if (fs::exists(candidate)) {
          script = candidate;
          break;
        }
      }
    }
    if (script.empty()) {
      std::cerr << "isa-sim study: plot_study.py not found; no PNGs\n";
    } else {
      const std::string command = "python3 '" + script + "' '" + out.string() + "'";
      plotted = std::system(command.c_str()) == 0;
      if (!plotted) std::cerr << "isa-sim study: plotting failed: " << command << "\n";
    }
  }

  // ---- report --------------------------------------------------------------------------------
  // report: TODO
  (void)plotted;
  (void)f_force_rig;
  return 0;
}

}  // namespace isa::sim
