#include "verdicts.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "summary.hpp"

namespace isa::sim::study {
namespace {

using nlohmann::json;

std::optional<double> num(const json& v) {
  if (v.is_number()) return v.get<double>();
  return std::nullopt;
}

std::string fixed(const std::optional<double>& v, int decimals, const std::string& none) {
  if (!v || !std::isfinite(*v)) return none;
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, *v);
  return b;
}

// The summary's figures, by name.
class Figures {
 public:
  explicit Figures(const json& s) : s_(s) {}
  double paper(const char* id) const { return s_.at("paper").at(id).at("value").get<double>(); }
  std::string source(const char* id) const {
    return s_.at("paper").at(id).at("source").get<std::string>();
  }
  std::optional<double> head(const char* plant, const char* controller, const char* field) const {
    return num(s_.at(plant).at(controller).at(field));
  }
  bool head_unstable(const char* plant, const char* controller) const {
    return s_.at(plant).at(controller).at("step_unstable").get<bool>();
  }
  const json* run(const std::string& item, const std::string& label, double parameter) const {
    return find_run(s_, item, label, parameter);
  }
  std::optional<double> run_value(const std::string& item, const std::string& label,
                                  double parameter, const char* field) const {
    const json* r = run(item, label, parameter);
    return r ? num(r->at(field)) : std::nullopt;
  }
  std::optional<bool> run_unstable(const std::string& item, const std::string& label,
                                   double parameter) const {
    const json* r = run(item, label, parameter);
    if (!r) return std::nullopt;
    return r->at("unstable").get<bool>();
  }
  const json& summary() const { return s_; }

 private:
  const json& s_;
};

class Verdict {
 public:
  Verdict(std::string id, std::string claim, std::string source, std::string paper)
      : j_{{"id", std::move(id)},
           {"claim", std::move(claim)},
           {"source", std::move(source)},
           {"paper", std::move(paper)},
           {"conditions", json::array()}} {}

  // value op threshold; a missing value (none found) holds iff `none_passes`.
  Verdict& compare(const std::string& quantity, const std::optional<double>& value, const char* op,
                   double threshold, bool none_passes = false, const std::string& none = "") {
    bool holds = none_passes;
    if (value) {
      const std::string o = op;
      holds = o == "<"    ? *value < threshold
              : o == "<=" ? *value <= threshold
              : o == ">"  ? *value > threshold
                          : *value >= threshold;
    }
    add({{"quantity", quantity},
         {"value", value ? json(*value) : json(nullptr)},
         {"op", op},
         {"threshold", threshold},
         {"none_passes", none_passes},
         {"none_means", none},
         {"holds", holds}});
    return *this;
  }
  // low <= value <= high (a missing value fails).
  Verdict& between(const std::string& quantity, const std::optional<double>& value, double low,
                   double high) {
    add({{"quantity", quantity},
         {"value", value ? json(*value) : json(nullptr)},
         {"op", "between"},
         {"threshold", {low, high}},
         {"none_passes", false},
         {"none_means", ""},
         {"holds", value && low <= *value && *value <= high}});
    return *this;
  }
  // |value - target| <= tolerance |target|.
  Verdict& near(const std::string& quantity, std::optional<double> value, double target,
                double tolerance = kNearTolerance, bool none_passes = false,
                const std::string& none = "") {
    const bool holds =
        value ? std::abs(*value - target) <= tolerance * std::abs(target) : none_passes;
    add({{"quantity", quantity},
         {"value", value ? json(*value) : json(nullptr)},
         {"op", "within"},
         {"threshold", target},
         {"tolerance", tolerance},
         {"none_passes", none_passes},
         {"none_means", none},
         {"holds", holds}});
    return *this;
  }
  Verdict& is(const std::string& quantity, std::optional<bool> value, bool expected) {
    add({{"quantity", quantity},
         {"value", value ? json(*value) : json(nullptr)},
         {"op", "is"},
         {"threshold", expected},
         {"none_passes", false},
         {"none_means", ""},
         {"holds", value && *value == expected}});
    return *this;
  }
  Verdict& ours(std::string text) {
    j_["ours"] = std::move(text);
    return *this;
  }
  Verdict& note(std::string text) {
    j_["note"] = std::move(text);
    return *this;
  }
  json done() {
    int holding = 0;
    const auto& c = j_.at("conditions");
    for (const json& x : c) holding += x.at("holds").get<bool>() ? 1 : 0;
    j_["result"] = holding == static_cast<int>(c.size()) ? "reproduced"
                   : holding > 0                         ? "partly"
                                                         : "not reproduced";
    if (!j_.contains("note")) j_["note"] = "";
    return j_;
  }

 private:
  void add(json c) { j_["conditions"].push_back(std::move(c)); }
  json j_;
};

std::string kg(const std::optional<double>& v, const std::string& none) {
  return v ? fixed(v, 0, "") + " kg" : none;
}

}  // namespace

json verdicts(const json& summary) {
  const Figures f(summary);
  json v = json::array();
  const char* n = "nominal";
  const double near_pct = kNearTolerance * 100.0;
  const std::string near_text = "within " + fixed(near_pct, 0, "") + " %";

  // Sec. 4.2 / Table 3.
  const auto bw_s = f.head(n, "smc", "bandwidth_hz"), bw_l = f.head(n, "linear", "bandwidth_hz");
  v.push_back(Verdict("bandwidth_order", "SMC bandwidth above the linear one",
                      f.source("smc_bandwidth_hz"),
                      fixed(f.paper("smc_bandwidth_hz"), 0, "") + " vs " +
                          fixed(f.paper("linear_bandwidth_hz"), 0, "") + " Hz")
                  .compare("SMC / linear -3 dB bandwidth",
                           bw_s && bw_l ? std::optional(*bw_s / *bw_l) : std::nullopt, ">", 1.0)
                  .ours(fixed(bw_s, 1, "n/a") + " vs " + fixed(bw_l, 1, "n/a") + " Hz")
                  .done());
  v.push_back(Verdict("bandwidth_figures", "the two bandwidths themselves",
                      f.source("smc_bandwidth_hz"),
                      fixed(f.paper("smc_bandwidth_hz"), 0, "") + " / " +
                          fixed(f.paper("linear_bandwidth_hz"), 0, "") + " Hz")
                  .near("SMC -3 dB bandwidth [Hz]", bw_s, f.paper("smc_bandwidth_hz"))
                  .near("linear -3 dB bandwidth [Hz]", bw_l, f.paper("linear_bandwidth_hz"))
                  .ours(fixed(bw_s, 1, "n/a") + " / " + fixed(bw_l, 1, "n/a") + " Hz")
                  .note(near_text + " of the paper's")
                  .done());
  const auto ph_s = f.head(n, "smc", "phase_at_50hz_deg");
  const auto ph_l = f.head(n, "linear", "phase_at_50hz_deg");
  v.push_back(Verdict("phase_50hz", "SMC phase lag at 50 Hz far smaller than the linear one",
                      f.source("smc_phase_50hz_deg"),
                      fixed(-f.paper("smc_phase_50hz_deg"), 0, "") + " vs " +
                          fixed(-f.paper("linear_phase_50hz_deg"), 0, "") + " deg")
                  .compare("SMC phase - linear phase at 50 Hz [deg]",
                           ph_s && ph_l ? std::optional(*ph_s - *ph_l) : std::nullopt, ">", 60.0)
                  .ours(fixed(ph_s ? std::optional(-*ph_s) : std::nullopt, 0, "n/a") + " vs " +
                        fixed(ph_l ? std::optional(-*ph_l) : std::nullopt, 0, "n/a") + " deg")
                  .note("\"far smaller\": by more than 60 deg")
                  .done());
  const auto os_l = f.head(n, "linear", "overshoot_pct"), os_s = f.head(n, "smc", "overshoot_pct");
  v.push_back(
      Verdict("step_overshoot", "similar steps; linear small overshoot, SMC ~1 %",
              f.source("linear_overshoot_pct"),
              "linear " + fixed(f.paper("linear_overshoot_pct"), 0, "") + " %, SMC " +
                  fixed(f.paper("smc_overshoot_pct"), 0, "") + " %")
          .near("linear overshoot [%]", os_l, f.paper("linear_overshoot_pct"), 0.5)
          .compare("SMC overshoot [%]", os_s, "<=", 2.0 * f.paper("smc_overshoot_pct"))
          .ours("linear " + fixed(os_l, 1, "n/a") + " %, SMC " + fixed(os_s, 1, "n/a") + " %")
          .note("linear within 50 % of the paper's, SMC at most twice the paper's")
          .done());

  // Sec. 4.1: lambda and eta.
  const auto lam = num(summary.at("smc_lambda_limit_hz").at("table4"));
  const auto lam_ok = num(summary.at("smc_lambda_last_stable_hz").at("table4"));
  v.push_back(Verdict("lambda_limit", "lambda stability limit between 50 and 55 Hz",
                      f.source("lambda_limit_low_hz"),
                      fixed(f.paper("lambda_limit_low_hz"), 0, "") + "-" +
                          fixed(f.paper("lambda_limit_high_hz"), 0, "") + " Hz")
                  .between("lambda limit (first unstable, to the bisection tolerance) [Hz]", lam,
                           f.paper("lambda_limit_low_hz"), f.paper("lambda_limit_high_hz"))
                  .ours("stable at " + fixed(lam_ok, 2, "n/a") + ", unstable at " +
                        fixed(lam, 2, "none below 100") + " Hz")
                  .note("the shipped valve delay, 0.2 ms, was chosen so that the paper's "
                        "piecewise inversion reproduces this (isa-plant.yaml): with it, a "
                        "consistency check, not a prediction")
                  .done());
  {
    std::optional<double> lo, hi, at500;
    bool all = true;
    for (const json& r : summary.at("results")) {
      if (r.at("item") != "fig6_eta" || r.at("label") != "shaped/table4") continue;
      const auto s = num(r.at("settling_time_s"));
      if (!s || r.at("unstable").get<bool>()) {
        all = false;
        continue;
      }
      lo = lo ? std::min(*lo, *s) : *s;
      hi = hi ? std::max(*hi, *s) : *s;
      if (std::abs(r.at("parameter").get<double>() - f.paper("eta_chosen_m_s3")) < 1e-9) at500 = s;
    }
    std::optional<double> spread;
    if (all && lo && hi && at500) spread = (*hi - *lo) / *at500;
    const auto raw500 =
        f.run_value("fig6_eta", "raw/table4", f.paper("eta_chosen_m_s3"), "settling_time_s");
    v.push_back(
        Verdict("eta_effect", "eta has a small effect on the step", f.source("eta_chosen_m_s3"),
                "small impact on response time; eta = 500")
            .compare("shaped step: settling spread over eta / settling at 500", spread, "<", 0.2)
            .ours("shaped-step settling " + fixed(lo ? std::optional(*lo * 1e3) : lo, 1, "n/a") +
                  "-" + fixed(hi ? std::optional(*hi * 1e3) : hi, 1, "n/a") +
                  " ms over eta; raw step at 500: " +
                  fixed(raw500 ? std::optional(*raw500 * 1e3) : raw500, 1, "n/a") + " ms")
            .note("the raw step is not the paper's claim: its reaching phase depends on eta "
                  "(Fig. 6 table)")
            .done());
  }

  // Sec. 4.3: mass, shipped and paper-like estimator.
  const auto lim = [&](const char* c, const char* field) { return f.head(n, c, field); };
  const char* none_high = "none to 308 kg";
  const char* none_low = "none to 15 kg";
  struct MassClaim {
    const char* id;
    const char* claim;
    const char* paper_id;
    const char* controller;
    const char* field;
    bool high;
  };
  for (const MassClaim& m : {MassClaim{"linear_mass_high", "linear unstable at 2.5x mass",
                                       "linear_mass_high_kg", "linear", "mass_limit_high_kg", true},
                             MassClaim{"linear_mass_low", "light mass: linear unstable",
                                       "linear_mass_low_kg", "linear", "mass_limit_low_kg", false},
                             MassClaim{"smc_mass_low", "light mass: SMC unstable",
                                       "smc_mass_low_kg", "smc", "mass_limit_low_kg", false}}) {
    for (bool paper_like : {false, true}) {
      const std::string field = std::string(m.field) + (paper_like ? "_no_mass_estimate" : "");
      const auto value = lim(m.controller, field.c_str());
      v.push_back(Verdict(std::string(m.id) + (paper_like ? "_paper_like" : ""),
                          std::string(m.claim) + (paper_like ? " (paper-like estimator)" : ""),
                          f.source(m.paper_id), fixed(f.paper(m.paper_id), 0, "") + " kg")
                      .near("limit [kg]", value, f.paper(m.paper_id))
                      .ours(kg(value, m.high ? none_high : none_low))
                      .note(near_text + " of the paper's")
                      .done());
    }
  }
  const double m3x = f.paper("smc_mass_stable_kg");
  for (bool paper_like : {false, true}) {
    const std::string field =
        std::string("mass_limit_high_kg") + (paper_like ? "_no_mass_estimate" : "");
    const auto high = lim("smc", field.c_str());
    const std::string item = paper_like ? "mass_no_adaptation" : "fig10_11_mass";
    const auto os = f.run_value(item, "smc/table4", m3x, "overshoot_pct");
    const std::string suffix = paper_like ? "_paper_like" : "";
    v.push_back(Verdict("smc_mass_high" + suffix,
                        std::string("SMC stable to 3x mass") +
                            (paper_like ? " (paper-like estimator)" : ""),
                        f.source("smc_mass_stable_kg"),
                        "no instability to " + fixed(m3x, 0, "") + " kg")
                    .compare("high-mass limit [kg]", high, ">", 1.1 * m3x, true, none_high)
                    .ours("limit " + kg(high, none_high))
                    .note("no limit below 1.1 x the paper's 231 kg")
                    .done());
    v.push_back(Verdict("smc_overshoot_3x" + suffix,
                        std::string("SMC overshoot at 3x mass") +
                            (paper_like ? " (paper-like estimator)" : ""),
                        f.source("smc_overshoot_3x_pct"),
                        fixed(f.paper("smc_overshoot_3x_pct"), 0, "") + " %")
                    .near("overshoot at 231 kg [%]", os, f.paper("smc_overshoot_3x_pct"))
                    .ours(fixed(os, 1, "n/a") + " %")
                    .note(near_text + " of the paper's")
                    .done());
  }

  // Sec. 4.3, Fig. 12: bulk modulus.
  {
    const double lo = f.paper("bulk_low_factor"), hi = f.paper("bulk_high_factor");
    const auto dev = [&](const char* c) -> std::optional<double> {
      const auto a = f.run_value("fig12_bulk", std::string(c) + "/table4", lo, "overshoot_pct");
      const auto b = f.run_value("fig12_bulk", std::string(c) + "/table4", 1.0, "overshoot_pct");
      if (!a || !b) return std::nullopt;
      return std::abs(*a - *b);
    };
    const auto d_l = dev("linear"), d_s = dev("smc");
    const auto smc_lo = f.run_unstable("fig12_bulk", "smc/table4", lo);
    const auto smc_hi = f.run_unstable("fig12_bulk", "smc/table4", hi);
    v.push_back(Verdict("bulk_modulus", "lower bulk modulus hurts the linear controller more",
                        f.source("bulk_low_factor"), "linear deviates more, particularly at 50 %")
                    .compare("linear - SMC overshoot change at 50 % [points]",
                             d_l && d_s ? std::optional(*d_l - *d_s) : std::nullopt, ">", 0.0)
                    .is("SMC unstable at 50 %", smc_lo, false)
                    .is("SMC unstable at 150 %", smc_hi, false)
                    .ours("overshoot change at 50 %: linear " + fixed(d_l, 1, "n/a") + ", SMC " +
                          fixed(d_s, 1, "n/a") + " points; SMC at 150 %: " +
                          (smc_hi ? (*smc_hi ? "unstable" : "stable") : "n/a"))
                    .done());
  }

  // Sec. 6, Table 5: the rig, 77 kg.
  const char* r = "rig";
  v.push_back(Verdict("rig_stable", "rig, 77 kg: both controllers stable", "Table 5, Fig. 16",
                      "both stable")
                  .is("linear unstable", f.head_unstable(r, "linear"), false)
                  .is("SMC unstable", f.head_unstable(r, "smc"), false)
                  .ours(std::string("linear ") +
                        (f.head_unstable(r, "linear") ? "unstable" : "stable") + ", SMC " +
                        (f.head_unstable(r, "smc") ? "unstable" : "stable"))
                  .done());
  const auto ms = [](std::optional<double> s) {
    return s ? std::optional(*s * 1e3) : std::nullopt;
  };
  const auto rl_set = ms(f.head(r, "linear", "settling_time_s"));
  const auto rs_set = ms(f.head(r, "smc", "settling_time_s"));
  const auto rl_os = f.head(r, "linear", "overshoot_pct"),
             rs_os = f.head(r, "smc", "overshoot_pct");
  v.push_back(Verdict("rig_step", "rig, 77 kg: settling and overshoot", "Table 5",
                      fixed(f.paper("rig_linear_settling_ms"), 0, "") + " / " +
                          fixed(f.paper("rig_smc_settling_ms"), 0, "") + " ms, " +
                          fixed(f.paper("rig_linear_overshoot_pct"), 0, "") + " / " +
                          fixed(f.paper("rig_smc_overshoot_pct"), 0, "") + " % (linear / SMC)")
                  .near("linear settling [ms]", rl_set, f.paper("rig_linear_settling_ms"))
                  .near("SMC settling [ms]", rs_set, f.paper("rig_smc_settling_ms"))
                  .near("linear overshoot [%]", rl_os, f.paper("rig_linear_overshoot_pct"))
                  .near("SMC overshoot [%]", rs_os, f.paper("rig_smc_overshoot_pct"))
                  .ours(fixed(rl_set, 1, "n/a") + " / " + fixed(rs_set, 1, "n/a") + " ms, " +
                        fixed(rl_os, 1, "n/a") + " / " + fixed(rs_os, 1, "n/a") + " %")
                  .note(near_text + " of the paper's")
                  .done());
  const auto p90_s = f.head(r, "smc", "phase_90_hz"), p90_l = f.head(r, "linear", "phase_90_hz");
  v.push_back(Verdict("rig_phase90_order", "rig: SMC \"90 bandwidth\" above the linear one",
                      f.source("rig_smc_phase90_hz"),
                      fixed(f.paper("rig_smc_phase90_hz"), 0, "") + " vs " +
                          fixed(f.paper("rig_linear_phase90_hz"), 0, "") + " Hz")
                  .compare("SMC -90 deg frequency [Hz] above the linear one", p90_s, ">",
                           p90_l.value_or(120.0), true, "above 120 Hz")
                  .ours("-90 deg: SMC " + fixed(p90_s, 1, "> 120") + ", linear " +
                        fixed(p90_l, 1, "> 120") + " Hz")
                  .done());
  v.push_back(Verdict("rig_phase90_figures", "rig: the \"90 bandwidths\" themselves",
                      f.source("rig_smc_phase90_hz"),
                      fixed(f.paper("rig_smc_phase90_hz"), 0, "") + " / " +
                          fixed(f.paper("rig_linear_phase90_hz"), 0, "") + " Hz")
                  .near("SMC -90 deg frequency [Hz]", p90_s, f.paper("rig_smc_phase90_hz"))
                  .near("linear -90 deg frequency [Hz]", p90_l, f.paper("rig_linear_phase90_hz"))
                  .ours(fixed(p90_s, 1, "> 120") + " / " + fixed(p90_l, 1, "> 120") + " Hz")
                  .note(near_text + " of the paper's; the paper's \"90 bandwidth\" read as the "
                                    "-90 deg frequency")
                  .done());
  const double heavy = f.paper("rig_heavy_mass_kg");
  const auto l285 = f.run_unstable("rig_mass", "linear/table4", heavy);
  const auto s285 = f.run_unstable("rig_mass", "smc/table4", heavy);
  const auto s285_os = f.run_value("rig_mass", "smc/table4", heavy, "overshoot_pct");
  v.push_back(Verdict("rig_285kg", "rig at 285 kg: linear unstable, SMC stable",
                      f.source("rig_heavy_mass_kg"), "linear unstable, SMC stable")
                  .is("linear unstable at 285 kg", l285, true)
                  .is("SMC unstable at 285 kg", s285, false)
                  .ours(std::string("linear ") + (l285 ? (*l285 ? "unstable" : "stable") : "n/a") +
                        ", SMC " + (s285 ? (*s285 ? "unstable" : "stable") : "n/a"))
                  .done());
  v.push_back(
      Verdict("rig_285kg_smc_overshoot", "rig at 285 kg: SMC overshoot",
              f.source("rig_smc_overshoot_heavy_pct"),
              fixed(f.paper("rig_smc_overshoot_heavy_pct"), 0, "") + " %")
          .near("SMC overshoot at 285 kg [%]", s285_os, f.paper("rig_smc_overshoot_heavy_pct"))
          .ours(fixed(s285_os, 1, "n/a") + " %")
          .note(near_text + " of the paper's")
          .done());

  // Sec. 7: 30 mm.
  const json& s30 = summary.at("step_30mm");
  const auto t_raw = ms(num(s30.at("raw/table4").at("time_to_target_s")));
  const auto t_traj = ms(num(s30.at("trajectory/table4").at("time_to_target_s")));
  v.push_back(Verdict("step30_order",
                      "30 mm: the constrained trajectory reaches the target sooner than the raw "
                      "step",
                      f.source("step30_trajectory_ms"),
                      fixed(f.paper("step30_trajectory_ms"), 0, "") + " vs " +
                          fixed(f.paper("step30_raw_ms"), 0, "") + " ms")
                  .compare("trajectory / raw time to target",
                           t_raw && t_traj ? std::optional(*t_traj / *t_raw) : std::nullopt, "<",
                           1.0)
                  .ours(fixed(t_traj, 1, "n/a") + " vs " + fixed(t_raw, 1, "n/a") + " ms")
                  .done());
  v.push_back(Verdict("step30_figures", "30 mm: the times to target themselves",
                      f.source("step30_trajectory_ms"),
                      fixed(f.paper("step30_trajectory_ms"), 0, "") + " / " +
                          fixed(f.paper("step30_raw_ms"), 0, "") + " ms")
                  .near("trajectory time to target [ms]", t_traj, f.paper("step30_trajectory_ms"))
                  .near("raw time to target [ms]", t_raw, f.paper("step30_raw_ms"))
                  .ours(fixed(t_traj, 1, "n/a") + " / " + fixed(t_raw, 1, "n/a") + " ms")
                  .note(near_text + " of the paper's; time to target = 2 % settling")
                  .done());
  return v;
}

}  // namespace isa::sim::study
