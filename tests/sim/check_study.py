#!/usr/bin/env python3
"""Runs the quick study (isa-sim study --quick) and checks it.

Always: every verdict in summary.json is consistent with its own conditions (each condition's
"holds" recomputed from its value, operator and threshold; the result from the conditions),
and report.md shows each verdict. With the shipped parameter file: the paper claims our model
reproduces, each with margin (a figure near its threshold is a coarser-grid question, not a
pass, so the thresholds sit well away from the measured values; see tools/sim/report).
With --params FILE --expect ID=RESULT: the verdict ID must come out as RESULT (a parameter
that breaks a claim must make the report say so)."""
import argparse
import json
import os
import subprocess
import sys

OPS = {
    "<": lambda v, t: v < t,
    "<=": lambda v, t: v <= t,
    ">": lambda v, t: v > t,
    ">=": lambda v, t: v >= t,
}


def condition_holds(c):
    value = c["value"]
    if value is None:
        return bool(c["none_passes"]) if c["op"] != "is" else False
    if c["op"] == "is":
        return value == c["threshold"]
    if c["op"] == "between":
        return c["threshold"][0] <= value <= c["threshold"][1]
    if c["op"] == "within":
        return abs(value - c["threshold"]) <= c["tolerance"] * abs(c["threshold"])
    return OPS[c["op"]](value, c["threshold"])


def expected_result(conditions):
    holding = sum(1 for c in conditions if condition_holds(c))
    if holding == len(conditions):
        return "reproduced"
    return "partly" if holding else "not reproduced"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--isa-sim", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--params", help="plant parameter file (default: the shipped one)")
    ap.add_argument("--set-valve-delay", type=float,
                    help="run with a copy of the shipped parameter file with this valve delay [s]")
    ap.add_argument("--expect", action="append", default=[], metavar="ID=RESULT",
                    help="verdict ID must be RESULT (reproduced, partly, not reproduced)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    params = args.params
    if args.set_valve_delay is not None:
        shipped = os.path.join(os.path.dirname(__file__), "..", "..", "plant", "config",
                               "isa-plant.yaml")
        with open(shipped) as f:
            text = f.read()
        old = "  delay_s: 0.2e-3\n"
        if old not in text:
            print("FAIL  the shipped parameter file has no '" + old.strip() + "' line",
                  file=sys.stderr)
            return 1
        params = os.path.join(args.out, "isa-plant-modified.yaml")
        with open(params, "w") as f:
            f.write(text.replace(old, "  delay_s: %r\n" % args.set_valve_delay))
    summary_path = os.path.join(args.out, "quick.json")
    command = [args.isa_sim, "study", "--quick", "--no-plots", "--out", args.out, "--json",
               summary_path]
    if params:
        command += ["--params", params]
    subprocess.run(command, check=True)
    with open(summary_path) as f:
        s = json.load(f)
    with open(os.path.join(args.out, "report.md")) as f:
        report = f.read()
    failures = []

    def check(ok, text):
        print(("ok    " if ok else "FAIL  ") + text)
        if not ok:
            failures.append(text)

    # The verdicts: computed from their conditions, with their sources, and in the report.
    verdicts = {v["id"]: v for v in s["verdicts"]}
    check(len(verdicts) >= 20, f"{len(verdicts)} verdicts in summary.json")
    for v in s["verdicts"]:
        for c in v["conditions"]:
            check(condition_holds(c) == c["holds"],
                  f"{v['id']}: condition '{c['quantity']}' {c['value']} {c['op']} "
                  f"{c['threshold']} holds={c['holds']}")
        check(v["result"] == expected_result(v["conditions"]),
              f"{v['id']}: result '{v['result']}' follows from its conditions")
        check(bool(v["source"]) and bool(v["paper"]), f"{v['id']}: has a source and a paper value")
        row = f"| {v['claim']} | {v['source']} | {v['paper']} | {v['ours']} |"
        check(row in report and f"**{v['result']}** |" in report.split(row, 1)[-1].split("\n")[0],
              f"{v['id']}: report.md shows the verdict '{v['result']}'")
    for expectation in args.expect:
        vid, result = expectation.split("=", 1)
        got = verdicts.get(vid, {}).get("result")
        check(got == result, f"{vid}: verdict '{got}', expected '{result}'")
    if params:
        return finish(failures)

    # Margin checks of the claims with the shipped parameters.
    for plant in ("nominal", "nominal_ideal"):
        smc, lin = s[plant]["smc"], s[plant]["linear"]
        # Paper Sec. 4.2: SMC bandwidth above the linear one (44 vs 28 Hz); ours ~56 vs ~41 Hz.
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
    # The claims that hold with margin must also be the verdicts' (the verdicts are computed,
    # not written: these are the ones whose figures sit far from their thresholds).
    for vid in ("bandwidth_order", "phase_50hz", "smc_mass_high", "rig_stable", "step30_order"):
        check(verdicts[vid]["result"] == "reproduced", f"{vid}: reproduced")
    return finish(failures)


def finish(failures):
    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
