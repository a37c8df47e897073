"""Checks of `kurmetctl --local tune calibrate` (a tuner job of an in-process server), run by
CTest (tests/clients/CMakeLists.txt). Only the standard library is needed.

Usage: check_calibrate.py --bin DIR CHECK

Checks:
  fit     a drop logged by `kurmet-sim drop --csv` on the plant with its pretension at
          2.4 N m (the nominal 2) is fitted back to within 5 %; the plant file --out writes
          loads in `kurmet-sim drop --plant`, which then settles where the log did (1 mm)
  errors  a log with a NaN is refused naming spec.calibrate.log_csv, its line and column
          (exit 1); an unknown fit key names spec.calibrate.fit; a missing --log file and no
          --log at all are usage errors (exit 2)
"""

import argparse
import csv
import json
import os
import sys

from check_support import require, run_check, run_command, temporary_directory


def log_drop(args, path, *plant_set):
    sim = os.path.join(args.bin, "kurmet-sim")
    cmd = [sim, "drop", "--duration", "1", "--csv", path]
    for s in plant_set:
        cmd += ["--plant-set", s]
    run_command(cmd)


def last_height(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return float(rows[-1]["torso_height_m"])


def check_fit(args):
    ctl = os.path.join(args.bin, "kurmetctl")
    log = os.path.join(args.dir, "drop.csv")
    log_drop(args, log, "usea.pretension_torque_nm=2.4")
    out = os.path.join(args.dir, "fitted.yaml")
    job = json.loads(run_command([ctl, "--local", "--json", "tune", "calibrate", "--log", log,
                                  "--fit", "usea.pretension_torque_nm", "--max-evals", "40",
                                  "--out", out]).stdout)
    require(job["done"] and job["error"] is None, f"the job did not succeed: {job}")
    fitted = job["result"]["fitted"]["usea.pretension_torque_nm"]
    require(abs(fitted["value"] - 2.4) <= 0.05 * 2.4, f"fitted {fitted}")
    require(fitted["start"] == 2.0, f"start {fitted}")
    require(os.path.exists(out), "the fitted plant was not written")
    again = os.path.join(args.dir, "again.csv")
    sim = os.path.join(args.bin, "kurmet-sim")
    run_command([sim, "drop", "--duration", "1", "--plant", out, "--csv", again])
    require(abs(last_height(again) - last_height(log)) < 1e-3,
            f"the fitted plant settles at {last_height(again)}, the log at {last_height(log)}")


def check_errors(args):
    ctl = os.path.join(args.bin, "kurmetctl")
    log = os.path.join(args.dir, "drop.csv")
    log_drop(args, log)
    lines = open(log).read().split("\n")
    cells = lines[3].split(",")
    cells[5] = "nan"  # boom_elevation_rad of the third row
    lines[3] = ",".join(cells)
    bad = os.path.join(args.dir, "nan.csv")
    with open(bad, "w") as f:
        f.write("\n".join(lines))
    p = run_command([ctl, "--local", "tune", "calibrate", "--log", bad], expect_code=1)
    require("spec.calibrate.log_csv" in p.stderr and
            "line 4, column 'boom_elevation_rad': 'nan' is not a finite number" in p.stderr,
            p.stderr)
    p = run_command([ctl, "--local", "tune", "calibrate", "--log", log, "--fit",
                     "usea.pretension_torque_nm,ground.friction"], expect_code=1)
    require("spec.calibrate.fit" in p.stderr and "ground.friction" in p.stderr, p.stderr)
    p = run_command([ctl, "--local", "tune", "calibrate", "--log",
                     os.path.join(args.dir, "missing.csv")], expect_code=2)
    require("--log" in p.stderr and "missing.csv" in p.stderr, p.stderr)
    p = run_command([ctl, "--local", "tune", "calibrate"], expect_code=2)
    require("--log" in p.stderr, p.stderr)


CHECKS = {"fit": check_fit, "errors": check_errors}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("check", choices=sorted(CHECKS))
    args = p.parse_args()
    args.dir = temporary_directory("kurmet-calibrate-test-")
    return run_check(CHECKS, args)


if __name__ == "__main__":
    sys.exit(main())
