#!/usr/bin/env python3
"""Compare the frequency responses of two isa-sim study folders (e.g. before and after a
change to the sine fitter): per sweep point the gain and phase differences, and per run the
-3 dB bandwidth, the -90 deg frequency and the phase at 50 Hz from summary.json; then
whether any verdict changed.

    compare_sweeps.py BEFORE_DIR AFTER_DIR
"""
import csv
import json
import statistics
import sys

SWEEPS = ["nominal_sweep.csv", "rig_sweep.csv", "rig_damped_sweep.csv",
          "linear_incremental_kv_sweep.csv", "variants_sweep.csv"]
FIGURES = ["bandwidth_hz", "phase_90_hz", "phase_at_50hz_deg"]


def points(folder):
    rows = []
    for name in SWEEPS:
        with open(f"{folder}/{name}") as f:
            rows += [(name, r["label"], float(r["frequency_hz"]), float(r["gain_dB"]),
                      float(r["phase_deg"])) for r in csv.DictReader(f)]
    return rows


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    before, after = sys.argv[1], sys.argv[2]
    a, b = points(before), points(after)
    if [p[:3] for p in a] != [p[:3] for p in b]:
        sys.exit("the two studies do not have the same sweep points")
    gain = [abs(x[3] - y[3]) for x, y in zip(a, b)]
    phase = [abs(x[4] - y[4]) for x, y in zip(a, b)]
    low = [i for i, p in enumerate(a) if p[2] <= 60.0]
    print(f"{len(a)} sweep points: |d gain| median {statistics.median(gain):.3g} dB, "
          f"max {max(gain):.3g} dB; |d phase| median {statistics.median(phase):.3g} deg, "
          f"max {max(phase):.3g} deg")
    print(f"  at or below 60 Hz ({len(low)} points): |d gain| max "
          f"{max(gain[i] for i in low):.3g} dB, |d phase| max {max(phase[i] for i in low):.3g} deg")
    print(f"  points with |d gain| > 0.1 dB: {sum(g > 0.1 for g in gain)}, "
          f"with |d phase| > 1 deg: {sum(p > 1.0 for p in phase)}")
    with open(f"{before}/summary.json") as f:
        sa = json.load(f)
    with open(f"{after}/summary.json") as f:
        sb = json.load(f)
    for key in FIGURES:
        diffs = [(abs(x[key] - y[key]), x["item"], x["label"], x[key], y[key])
                 for x, y in zip(sa["results"], sb["results"])
                 if x.get(key) is not None and y.get(key) is not None]
        if diffs:
            d = max(diffs)
            print(f"{key}: {len(diffs)} runs, max |diff| {d[0]:.3g} ({d[1]} {d[2]}: "
                  f"{d[3]:.4f} -> {d[4]:.4f})")
    changed = [(x["id"], x["result"], y["result"]) for x, y in zip(sa["verdicts"], sb["verdicts"])
               if x["result"] != y["result"]]
    print("verdicts: " + ("unchanged" if not changed else
                          "; ".join(f"{i}: {r0} -> {r1}" for i, r0, r1 in changed)))


if __name__ == "__main__":
    main()
