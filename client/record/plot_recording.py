#!/usr/bin/env python3
"""PNG plots of an isa-record recording (python3, numpy and matplotlib with the Agg backend).

Usage: plot_recording.py RECORDING.csv [MORE.csv ...] [--out DIR] [--step-metrics]

Several files (the rotated parts of one actuator's recording, in order) are joined. Writes
into DIR (default: beside the first file, named after it):
  <name>-position.png   piston position and demand [mm]
  <name>-pressures.png  chamber 1 and 2, supply and return pressures [bar]
  <name>-spool.png      spool command and spool position [mm]
  <name>-smc.png        SMC sliding surface s with the boundary layer +/-phi as a band
The title comes from the header block: actuator name and id, controller, demand source and
lambda.

--step-metrics prints, for each step of the demand, the piston's rise time (10-90 %), 2 %
settling time and overshoot, defined as in isa-sim and isactl (isa::signal::step_metrics,
service/signal/include/isa/signal/step_metrics.hpp).
A step is a move of the demand between two rest levels: the demand is at rest at a sample
when it stays within 1 um over the next 20 ms; a step goes from one rest stretch to the next,
if their levels are at least --min-step-mm apart. It starts at the first sample whose demand
leaves the old level by more than 1 um (a raw step: the sample it jumps; a shaped demand: its
first move, so the shaping counts in the response) and its window runs to the end of the new
level (the next move, or the recording's end). Rise: first crossings of 10 % and 90 % of the
step, interpolated; settling: the last time the piston leaves +/-2 % of the step around the
new level, from the step's start; overshoot: the peak beyond the new level, in % of the step.
"""
import argparse
import os
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REST_TOLERANCE_M = 1e-6
REST_WINDOW_S = 0.020


def read_recording(paths):
    """(header dict of the first file, {column name without unit: numpy array})."""
    header = {}
    names = None
    rows = []
    for index, path in enumerate(paths):
        file_names = None
        with open(path) as f:
            for line in f:
                if line.startswith("# "):
                    key, _, value = line[2:].rstrip("\n").partition(": ")
                    if index == 0:
                        header[key] = value
                elif file_names is None:
                    file_names = [c.split(" [")[0] for c in line.strip().split(",")]
                elif line.strip():
                    rows.append([float(x) for x in line.split(",")])
        if names is None:
            names = file_names
        elif file_names != names:
            sys.exit(f"{path}: its columns differ from {paths[0]}'s")
    if not rows:
        sys.exit(f"{paths[0]}: no samples")
    data = np.array(rows)
    return header, {name: data[:, i] for i, name in enumerate(names)}


def title(header):
    name = header.get("actuator_name", "unknown")
    return (f"{name} (actuator {header.get('actuator_id', '?')}): "
            f"{header.get('controller_kind', '?')}, demand {header.get('demand_source', '?')}, "
            f"lambda {header.get('smc.lambda_rad_s', '?')} rad/s")


def save(figure, path):
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    print(path)


def plot_all(header, c, t, out_prefix):
    figures = [
        ("position", "position [mm]",
         [("piston_position", "piston", 1e3), ("demand_position", "demand", 1e3)]),
        ("pressures", "pressure [bar]",
         [("chamber_pressure_1", "chamber 1", 1e-5), ("chamber_pressure_2", "chamber 2", 1e-5),
          ("supply_pressure", "supply", 1e-5), ("return_pressure", "return", 1e-5)]),
        ("spool", "spool [mm]",
         [("spool_command", "command", 1e3), ("spool_position", "position", 1e3)]),
    ]
    for name, ylabel, curves in figures:
        figure, axis = plt.subplots(figsize=(9, 4.5))
        for column, label, scale in curves:
            axis.plot(t, c[column] * scale, label=label, linewidth=1)
        axis.set_xlabel("time [s]")
        axis.set_ylabel(ylabel)
        axis.set_title(title(header), fontsize=9)
        axis.grid(True, alpha=0.3)
        axis.legend()
        save(figure, f"{out_prefix}-{name}.png")

    figure, axis = plt.subplots(figsize=(9, 4.5))
    phi = np.abs(c["boundary_layer"])
    axis.fill_between(t, -phi, phi, color="tab:orange", alpha=0.25, label="boundary layer +/-phi")
    axis.plot(t, c["surface"], label="s", linewidth=1)
    axis.set_xlabel("time [s]")
    axis.set_ylabel("s, phi [m/s^2]")
    axis.set_title(title(header), fontsize=9)
    axis.grid(True, alpha=0.3)
    axis.legend()
    save(figure, f"{out_prefix}-smc.png")


def rest_window(t):
    dt = np.median(np.diff(t)) if len(t) > 1 else REST_WINDOW_S
    return max(2, int(round(REST_WINDOW_S / dt)))


def rest_mask(d, window):
    """True where the demand stays within REST_TOLERANCE_M over the next `window` samples."""
    if len(d) < window:
        return np.zeros(len(d), dtype=bool)
    view = np.lib.stride_tricks.sliding_window_view(d, window)
    spread = np.max(np.abs(view - view[:, :1]), axis=1)
    mask = np.zeros(len(d), dtype=bool)
    mask[:len(spread)] = spread < REST_TOLERANCE_M
    return mask


def stretches(mask):
    """(first, last) index pairs of the runs of True in mask."""
    edges = np.diff(np.concatenate(([0], mask.astype(int), [0])))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1))


def first_crossing(t, y, level, rising):
    """Time y first reaches level (interpolated), or nan."""
    above = y >= level if rising else y <= level
    hits = np.flatnonzero(above)
    if len(hits) == 0:
        return float("nan")
    i = hits[0]
    if i == 0:
        return t[0]
    return t[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (t[i] - t[i - 1])


def step_metrics(t, y, start_time, start, target):
    amplitude = target - start
    rising = amplitude > 0
    rise = (first_crossing(t, y, start + 0.9 * amplitude, rising)
            - first_crossing(t, y, start + 0.1 * amplitude, rising))
    band = 0.02 * abs(amplitude)
    error = np.abs(y - target)
    outside = np.flatnonzero(error > band)
    settling = 0.0
    if len(outside) > 0:
        k = outside[-1]
        leave = t[k]
        if k + 1 < len(t):  # interpolate the band crossing
            leave += (error[k] - band) / (error[k] - error[k + 1]) * (t[k + 1] - t[k])
        settling = leave - start_time
    beyond = (y - target) if rising else (target - y)
    overshoot = max(0.0, np.max(beyond)) / abs(amplitude) * 100
    return rise, settling, overshoot, len(outside) == 0 or outside[-1] < len(t) - 1


def print_step_metrics(c, t, min_step_m):
    d = c["demand_position"]
    y = c["piston_position"]
    window = rest_window(t)
    rests = stretches(rest_mask(d, window))
    found = 0
    print("step  time_s  from_mm  to_mm  rise_ms  settling_ms  overshoot_pct  settled")
    for (_, old_last), (new_first, new_last) in zip(rests, rests[1:]):
        start, target = d[old_last], d[new_first]
        if abs(target - start) < min_step_m:
            continue
        # The step starts at the first sample that leaves the old level; the new level holds
        # to the end of its last rest window.
        begin = old_last + np.flatnonzero(np.abs(d[old_last:] - start) > REST_TOLERANCE_M)[0]
        end = min(new_last + window, len(t))
        rise, settling, overshoot, settled = step_metrics(t[begin:end], y[begin:end], t[begin],
                                                          start, target)
        found += 1
        print(f"{found:4d}  {t[begin]:6.3f}  {start * 1e3:7.3f}  {target * 1e3:5.3f}  "
              f"{rise * 1e3:7.2f}  {settling * 1e3:11.2f}  {overshoot:13.2f}  "
              f"{'yes' if settled else 'no'}")
    if found == 0:
        print("no step in the demand (see --help for how steps are found)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("recording", nargs="+", help="isa-record CSV file(s), in order")
    parser.add_argument("--out", help="directory for the PNGs (default: beside the recording)")
    parser.add_argument("--step-metrics", action="store_true",
                        help="print rise, settling and overshoot of each demand step")
    parser.add_argument("--min-step-mm", type=float, default=0.1,
                        help="smallest demand change counted as a step [mm] (default 0.1)")
    args = parser.parse_args()

    header, c = read_recording(args.recording)
    t = (c["sample_time"] - c["sample_time"][0]) * 1e-9
    out = args.out or os.path.dirname(os.path.abspath(args.recording[0]))
    os.makedirs(out, exist_ok=True)
    stem = os.path.splitext(os.path.basename(args.recording[0]))[0]
    plot_all(header, c, t, os.path.join(out, stem))
    if args.step_metrics:
        print_step_metrics(c, t, args.min_step_mm * 1e-3)


if __name__ == "__main__":
    main()
