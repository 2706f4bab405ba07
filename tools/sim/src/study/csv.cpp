#include "csv.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

namespace isa::sim::study {
namespace {

namespace fs = std::filesystem;

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string num(const std::optional<double>& v) {
  return v ? num(*v) : "null";
}

std::ofstream open(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot write the file");
  return out;
}

std::vector<const Run*> runs_of(const Results& r, const std::string& item) {
  std::vector<const Run*> v;
  for (const Run& run : r.runs) {
    if (run.job.item == item) v.push_back(&run);
  }
  return v;
}

void write_traces(const fs::path& path, const std::vector<const Run*>& runs) {
  std::ofstream out = open(path);
  out << "label,parameter,time_s,demand_mm,position_mm,load_position_mm,velocity_m_s,"
         "acceleration_m_s2,demand_velocity_m_s,demand_acceleration_m_s2,rod_force_N,"
         "spool_demand_mm\n";
  char b[256];
  for (const Run* d : runs) {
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

void write_sweeps(const fs::path& path, const std::vector<const Run*>& runs) {
  std::ofstream out = open(path);
  out << "label,frequency_hz,gain_dB,phase_deg\n";
  for (const Run* d : runs) {
    for (const auto& p : d->summary.frequency_response) {
      out << d->job.label << ',' << num(p.frequency_hz) << ',' << num(p.gain_dB()) << ','
          << num(p.phase_rad * 180.0 / std::numbers::pi) << '\n';
    }
  }
}

void write_metrics(const fs::path& path, const std::vector<const Run*>& runs) {
  std::ofstream out = open(path);
  out << "label,parameter,rise_ms,settling_ms,overshoot_pct,final_p2p_um,unstable\n";
  for (const Run* d : runs) {
    const auto& s = d->summary;
    out << d->job.label << ',' << num(d->job.parameter) << ','
        << (s.step ? num(s.step->rise_time_s * 1e3) : "null") << ','
        << (s.step ? num(s.step->settling_time_s * 1e3) : "null") << ','
        << (s.step ? num(s.step->overshoot_pct) : "null") << ','
        << num(s.final_peak_to_peak_m * 1e6) << ',' << (s.unstable ? 1 : 0) << '\n';
  }
}

void write_boundaries(const fs::path& path, const Results& r, const Context& context) {
  std::ofstream out = open(path);
  out << "search,controller,sensors,plant,mass_adaptation,rig_damping_N_s_m,variant,limit,"
         "last_stable,runs\n";
  for (const Found& f : r.boundaries) {
    const Setup& s = f.search.setup;
    out << to_string(f.search.what) << ',' << key(s.controller) << ',' << key(s.sensors) << ','
        << (s.rig ? "rig" : "nominal") << ',' << (s.mass_adaptation ? 1 : 0) << ','
        << num(s.rig_damping_N_s_m) << ','
        << variants(context).at(static_cast<std::size_t>(s.variant)).name << ','
        << num(f.boundary.limit) << ',' << num(f.boundary.last_stable) << ',' << f.boundary.runs
        << '\n';
  }
}

}  // namespace

void write_csvs(const fs::path& dir, const std::vector<Experiment>& table, const Results& r,
                const Context& context) {
  std::set<std::string> done;
  for (const Experiment& e : table) {
    if (!done.insert(e.item).second) continue;  // an item can span several table rows
    const std::vector<const Run*> runs = runs_of(r, e.item);
    if (e.form == Form::kSweep) {
      write_sweeps(dir / (e.item + ".csv"), runs);
      continue;
    }
    write_traces(dir / (e.item + ".csv"), runs);
    if (e.vary != Vary::kNone) write_metrics(dir / (e.item + "_metrics.csv"), runs);
  }
  write_boundaries(dir / "stability_boundaries.csv", r, context);
}

}  // namespace isa::sim::study
