#!/usr/bin/env python3
"""Runs the quick study (isa-sim study --quick) and checks the paper claims our model
reproduces, each with margin: a figure near its threshold is a coarser-grid question, not a
pass, so the thresholds sit well away from the measured values (see tools/sim/report)."""
import argparse
import json
import os
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--isa-sim", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    summary_path = os.path.join(args.out, "quick.json")
    subprocess.run([args.isa_sim, "study", "--quick", "--out", args.out, "--json", summary_path],
                   check=True)
    with open(summary_path) as f:
        s = json.load(f)
    failures = []

    def check(ok, text):
        print(("ok    " if ok else "FAIL  ") + text)
        if not ok:
            failures.append(text)

    for plant in ("nominal", "nominal_ideal"):
        smc, lin = s[plant]["smc"], s[plant]["linear"]
        # Paper Sec. 4.2: SMC bandwidth above the linear one (44 vs 28 Hz); ours ~56 vs ~40 Hz.
        check(smc["bandwidth_hz"] is not None and lin["bandwidth_hz"] is not None and
              smc["bandwidth_hz"] > 1.15 * lin["bandwidth_hz"],
              f"{plant}: SMC -3 dB bandwidth {smc['bandwidth_hz']} Hz > 1.15 x linear "
              f"{lin['bandwidth_hz']} Hz")
        # Paper: far less phase lag at 50 Hz (25 vs 150 deg).
        check(smc["phase_at_50hz_deg"] is not None and lin["phase_at_50hz_deg"] is not None and
              smc["phase_at_50hz_deg"] > lin["phase_at_50hz_deg"] + 60.0,
              f"{plant}: SMC phase at 50 Hz {smc['phase_at_50hz_deg']} deg leads the linear "
              f"{lin['phase_at_50hz_deg']} deg by > 60 deg")
        # Paper Sec. 4.3: SMC stable at 3x nominal mass (231 kg); margin: no limit below 1.2 x 231.
        high = smc["mass_limit_high_kg"]
        check(high is None or high > 1.2 * 231.0,
              f"{plant}: SMC high-mass limit {high} kg is beyond 277 kg (3x + 20%) or absent")
        # Sec. 4.1: no overshoot beyond ~2% on the shaped 4 mm step; stable at nominal.
        check(smc["overshoot_pct"] < 3.0 and not smc["step_unstable"],
              f"{plant}: SMC shaped-step overshoot {smc['overshoot_pct']} % < 3 %, stable")
        check(not lin["step_unstable"], f"{plant}: linear stable at nominal")
    # Sec. 4.1: lambda stability limit between 50 and 55 Hz; margin: 48 .. 65 Hz.
    for sensors, limit in s["smc_lambda_limit_hz"].items():
        check(limit is not None and 48.0 < limit < 65.0,
              f"SMC lambda limit ({sensors}) {limit} Hz in (48, 65) Hz")
    # The baseline met its own design targets before any comparison.
    d = s["linear_design"]
    check(abs(d["damping_ratio"] - 0.7) < 0.01 and abs(d["phase_margin_design_deg"] - 60.0) < 1.0,
          f"linear design: damping {d['damping_ratio']}, PM {d['phase_margin_design_deg']} deg")
    if failures:
        print(f"{len(failures)} claim check(s) failed", file=sys.stderr)
        return 1
    print("all claim checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
