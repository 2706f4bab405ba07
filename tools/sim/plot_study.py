#!/usr/bin/env python3
"""PNG figures of the isa-sim study, from the CSVs `isa-sim study` writes into DIR.

Usage: plot_study.py DIR          (matplotlib, Agg backend: no display needed)
Each figure is named after the paper figure it stands beside (fig8_steps.png, ...)."""
import csv
import os
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    """Rows grouped by (label, parameter), in file order; numbers as floats."""
    groups = OrderedDict()
    if not os.path.exists(path):
        return groups
    with open(path) as f:
        for row in csv.DictReader(f):
            k = (row["label"], float(row.get("parameter", 0) or 0))
            g = groups.setdefault(k, {})
            for name, value in row.items():
                if name in ("label", "parameter"):
                    continue
                try:
                    v = float(value)
                except ValueError:
                    v = float("nan")
                g.setdefault(name, []).append(v)
    return groups


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)
    plt.close(fig)
    print("  " + name)


def steps(out, csv_name, png, title, labels=None, column="position_mm", demand=True,
          ylabel="piston position [mm]", xlim=None):
    groups = read(os.path.join(out, csv_name))
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    shown_demand = False
    for (label, parameter), g in groups.items():
        if labels and label not in labels:
            continue
        if demand and not shown_demand:
            ax.plot(g["time_s"], g["demand_mm"], "k--", lw=1, label="demand")
            shown_demand = True
        ax.plot(g["time_s"], g[column], lw=1.3, label=label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if xlim:
        ax.set_xlim(*xlim)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out, png)


def family(out, csv_name, png, title, prefix, unit, fmt="{:g}", sensors="table4", xlim=None):
    """One line per parameter value for labels starting with prefix and ending with sensors."""
    groups = read(os.path.join(out, csv_name))
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    shown_demand = False
    cmap = plt.get_cmap("viridis")
    chosen = [(k, g) for k, g in groups.items() if k[0].startswith(prefix) and k[0].endswith(sensors)]
    for i, ((label, parameter), g) in enumerate(chosen):
        if not shown_demand:
            ax.plot(g["time_s"], g["demand_mm"], "k--", lw=1, label="demand")
            shown_demand = True
        ax.plot(g["time_s"], g["position_mm"], lw=1.2, color=cmap(i / max(1, len(chosen) - 1)),
                label=fmt.format(parameter) + " " + unit)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("piston position [mm]")
    ax.set_title(title)
    if xlim:
        ax.set_xlim(*xlim)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    save(fig, out, png)


def bode(out, csv_name, png, title):
    groups = read(os.path.join(out, csv_name))
    fig, (ag, ap) = plt.subplots(2, 1, figsize=(7.5, 6), sharex=True)
    for (label, _), g in groups.items():
        style = "-" if label.endswith("table4") else "--"
        ag.semilogx(g["frequency_hz"], g["gain_dB"], style, marker="o", ms=3, label=label)
        ap.semilogx(g["frequency_hz"], g["phase_deg"], style, marker="o", ms=3, label=label)
    ag.axhline(-3, color="k", lw=0.8, ls=":")
    ap.axhline(-90, color="k", lw=0.8, ls=":")
    ag.set_ylabel("gain [dB]")
    ap.set_ylabel("phase [deg]")
    ap.set_xlabel("frequency [Hz]")
    ag.set_title(title)
    for a in (ag, ap):
        a.grid(True, which="both", alpha=0.3)
    ag.legend(fontsize=8)
    save(fig, out, png)


def motion(out, csv_name, png, label, title):
    groups = read(os.path.join(out, csv_name))
    g = next((g for (l, _), g in groups.items() if l == label), None)
    if g is None:
        return
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7), sharex=True)
    axes[0].plot(g["time_s"], g["demand_mm"], "k--", lw=1, label="demand")
    axes[0].plot(g["time_s"], g["position_mm"], lw=1.3, label="piston")
    axes[0].set_ylabel("position [mm]")
    axes[1].plot(g["time_s"], g["demand_velocity_m_s"], "k--", lw=1, label="demand")
    axes[1].plot(g["time_s"], g["velocity_m_s"], lw=1.3, label="piston")
    axes[1].axhline(0.45, color="r", lw=0.8, ls=":", label="0.45 m/s limit")
    axes[1].set_ylabel("velocity [m/s]")
    axes[2].plot(g["time_s"], g["demand_acceleration_m_s2"], "k--", lw=1, label="demand")
    axes[2].plot(g["time_s"], g["acceleration_m_s2"], lw=1.0, label="piston")
    axes[2].set_ylabel("acceleration [m/s$^2$]")
    axes[2].set_xlabel("time [s]")
    axes[0].set_title(title)
    for a in axes:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    save(fig, out, png)


def metric_vs(out, csv_name, png, title, xlabel, logx=False, prefixes=("",)):
    groups = read(os.path.join(out, csv_name))
    series = OrderedDict()
    for (label, parameter), g in groups.items():
        if not any(label.startswith(p) for p in prefixes):
            continue
        s = series.setdefault(label, {"x": [], "settle": [], "over": [], "p2p": [], "bad": []})
        s["x"].append(parameter)
        s["bad"].append(g["unstable"][0] > 0.5)
        s["settle"].append(g["settling_ms"][0])
        s["over"].append(g["overshoot_pct"][0])
        s["p2p"].append(g["final_p2p_um"][0])
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7), sharex=True)
    first_bad = True
    for label, s in series.items():
        for a, k in zip(axes, ("settle", "over", "p2p")):
            (a.semilogx if logx else a.plot)(s["x"], s[k], marker="o", ms=3, label=label)
        bad_x = [x for x, b in zip(s["x"], s["bad"]) if b]
        bad_y = [y for y, b in zip(s["p2p"], s["bad"]) if b]
        if bad_x:
            axes[2].plot(bad_x, bad_y, "rx", ms=8, mew=1.5,
                         label="unstable (criterion)" if first_bad else None)
            first_bad = False
    axes[0].set_ylabel("2% settling [ms]")
    axes[1].set_ylabel("overshoot [%]")
    axes[2].set_ylabel("p-p, last 100 ms [um]")
    axes[2].set_yscale("log")
    axes[2].axhline(5.0, color="r", lw=0.8, ls=":", label="5 um (criterion part 1)")
    axes[2].set_xlabel(xlabel)
    axes[0].set_title(title)
    for a in axes:
        a.grid(True, which="both", alpha=0.3)
    axes[2].legend(fontsize=7)
    save(fig, out, png)


def main():
    out = sys.argv[1]
    print("plot_study.py: " + out)
    steps(out, "nominal_step.csv", "fig8_steps.png",
          "Fig. 8: 4 mm step (four poles at 100 Hz), 77 kg", xlim=(0, 0.12))
    steps(out, "nominal_raw_step.csv", "fig8_raw_steps.png", "4 mm raw step, 77 kg",
          xlim=(0, 0.15))
    bode(out, "nominal_sweep.csv", "fig9_bode.png", "Fig. 9: 1 mm stepped sine, 77 kg")
    family(out, "fig6_eta.csv", "fig6_eta_raw.png", "Fig. 6: SMC, raw 4 mm step, eta", "raw/",
           "m/s$^3$", xlim=(0, 0.15))
    family(out, "fig6_eta.csv", "fig6_eta_shaped.png",
           "Fig. 6: SMC, shaped 4 mm step, eta", "shaped/", "m/s$^3$", xlim=(0, 0.15))
    family(out, "fig7_lambda.csv", "fig7_lambda.png", "Fig. 7: SMC, shaped 4 mm step, lambda", "",
           "Hz")
    metric_vs(out, "fig7_lambda_metrics.csv", "fig7_lambda_metrics.png",
              "Fig. 7: SMC step metrics against lambda", "lambda [Hz]")
    metric_vs(out, "fig6_eta_metrics.csv", "fig6_eta_metrics.png",
              "Fig. 6: SMC step metrics against eta", "eta [m/s$^3$]", logx=True)
    family(out, "fig10_11_mass.csv", "fig10_linear_mass.png",
           "Fig. 10: linear controller, load mass (controller keeps 77 kg)", "linear/", "kg",
           "{:.0f}")
    family(out, "fig10_11_mass.csv", "fig11_smc_mass.png",
           "Fig. 11: SMC, load mass (controller keeps 77 kg)", "smc/", "kg", "{:.0f}")
    family(out, "mass_no_adaptation.csv", "fig10_linear_mass_no_adaptation.png",
           "Linear, load mass, estimator without mass adaptation", "linear/", "kg", "{:.0f}")
    family(out, "mass_no_adaptation.csv", "fig11_smc_mass_no_adaptation.png",
           "SMC, load mass, estimator without mass adaptation", "smc/", "kg", "{:.0f}")
    metric_vs(out, "fig10_11_mass_metrics.csv", "fig10_11_mass_metrics.png",
              "Step metrics against load mass (nominal plant)", "load mass [kg]")
    family(out, "fig12_bulk.csv", "fig12_bulk_linear.png",
           "Fig. 12: linear, bulk modulus (x nominal)", "linear/", "x beta_e")
    family(out, "fig12_bulk.csv", "fig12_bulk_smc.png", "Fig. 12: SMC, bulk modulus (x nominal)",
           "smc/", "x beta_e")
    steps(out, "rig_step.csv", "fig16_rig_steps.png",
          "Fig. 16: test rig (4.65 kN/mm), 4 mm shaped step, 77 kg")
    steps(out, "rig_step.csv", "fig17_rig_force.png",
          "Fig. 17: rod force, SMC, 4 mm step on the test rig", labels=["smc/table4"],
          column="rod_force_N", demand=False, ylabel="rod force [N]", xlim=(0, 0.1))
    bode(out, "rig_sweep.csv", "fig19_rig_bode.png", "Fig. 19: test rig, 1 mm stepped sine")
    family(out, "rig_mass.csv", "fig21_rig_linear_mass.png", "Fig. 21: test rig, linear, load mass",
           "linear/", "kg", "{:.0f}")
    family(out, "rig_mass.csv", "fig22_rig_smc_mass.png", "Fig. 22: test rig, SMC, load mass",
           "smc/", "kg", "{:.0f}")
    steps(out, "rig_damped.csv", "rig_damped_steps.png",
          "Test rig with 5x the assumed compliance damping (sensitivity)")
    for shaping, fig, name in (("raw", "23", "raw step"), ("four_pole", "25", "10 Hz four-pole filter"),
                               ("trajectory", "27", "constrained trajectory + 200 Hz filter")):
        motion(out, "fig23_25_27_30mm.csv", "fig%s_30mm_%s.png" % (fig, shaping),
               shaping + "/table4", "Fig. %s: SMC, 30 mm step, %s" % (fig, name))


if __name__ == "__main__":
    main()
