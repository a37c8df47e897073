"""Checks of `kurmetctl --local tune hop` and `tune train` (tuner jobs of an in-process
server), the lab's way from a tuned state machine to a rulebase trained for it. Run by CTest
(tests/clients/CMakeLists.txt); only the standard library is needed.

Usage: check_tune_hop_train.py --bin DIR CHECK

Checks:
  chain   tune hop over three thrust levels writes a hopping file whose header names the job
          and whose thrust at 0.58 m lies between the levels that bracket it (50-60 motor
          rad for the shipped machine); that file, on a 16-rule grid, is trained by tune
          train, whose rulebase file `rulebase show` reads with its 16 rules
  errors  an objective that is not efficiency or range is a usage error (exit 2); a
          reference height out of range is refused naming spec.hop.reference_height_m and
          the range (exit 1); a training takes no --algorithm (exit 2)
"""

import argparse
import json
import os
import re
import sys

from check_support import require, run_check, run_command, temporary_directory

SMALL_GRID = {
    "h_o": "[0.56, 0.60]",
    "v_o": "[-0.1, 0.1]",
    "dh_d": "[-0.01, 0.01]",
    "dv_d": "[-0.1, 0.1]",
}


def small_grid(text):
    """The hopping file on a 2 x 2 x 2 x 2 grid, 12 test hops a rule at most."""
    for name, value in SMALL_GRID.items():
        text, n = re.subn(rf"(\n\s+{name}: )\[[^\]]*\]", rf"\g<1>{value}", text)
        require(n == 1, f"no fuzzy.centres.{name} in the hopping file")
    for key in ("max_iterations", "hopping_start_max_iterations"):
        text, n = re.subn(rf"(\n\s+{key}: )\d+", r"\g<1>12", text)
        require(n == 1, f"no training.{key} in the hopping file")
    return text


def check_chain(args):
    ctl = os.path.join(args.bin, "kurmetctl")
    tuned = os.path.join(args.dir, "hopping-tuned.yaml")
    job = json.loads(run_command([ctl, "--local", "--json", "tune", "hop", "--thrust-levels",
                                  "50,60,70", "--algorithm", "cobyla", "--max-evals", "2",
                                  "--out", tuned]).stdout)
    require(job["done"] and job["error"] is None, f"the hop job did not succeed: {job}")
    result = job["result"]
    require(job["metadata"]["kind"] == "hop", job["metadata"])
    require(50 < result["baseline_thrust_at_reference_motor_rad"] < 60, result)
    require(result["constraints_ok"], result)
    text = open(tuned).read()
    require(text.startswith("# The hopping state machine tuned by a kurmet tuner job for "
                            "efficiency (cobyla, 2 evaluations, seed 1)"), text[:200])
    require("\n  thrust_time_s: " in text, "no thrust_time_s in the tuned file")

    small = os.path.join(args.dir, "hopping-small.yaml")
    with open(small, "w") as f:
        f.write(small_grid(text))
    rulebase = os.path.join(args.dir, "rulebase.json")
    job = json.loads(run_command([ctl, "--local", "--json", "tune", "train", "--params", small,
                                  "--workers", "2", "--out", rulebase]).stdout)
    require(job["done"] and job["error"] is None, f"the training did not succeed: {job}")
    result = job["result"]
    require(result["rules"] == 16 and job["metadata"]["max_evaluations"] == 32, result)
    require(len(result["unconverged_rules"]) == 16 - result["rules_converged"], result)
    shown = run_command([ctl, "--json", "rulebase", "show", rulebase]).stdout
    shown = json.loads(shown)
    require(shown["rules"] == 16 and shown["converged"] == result["rules_converged"], shown)


def check_errors(args):
    ctl = os.path.join(args.bin, "kurmetctl")
    p = run_command([ctl, "--local", "tune", "hop", "--for", "speed"], expect_code=2)
    require("--for" in p.stderr, p.stderr)
    p = run_command([ctl, "--local", "tune", "hop", "--reference-height", "2"], expect_code=1)
    require("spec.hop.reference_height_m" in p.stderr and "[0.45, 0.8] m" in p.stderr, p.stderr)
    p = run_command([ctl, "--local", "tune", "train", "--algorithm", "cobyla"], expect_code=2)
    require("--algorithm" in p.stderr, p.stderr)


CHECKS = {"chain": check_chain, "errors": check_errors}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("check", choices=sorted(CHECKS))
    args = p.parse_args()
    args.dir = temporary_directory("kurmet-tune-hop-train-test-")
    return run_check(CHECKS, args)


if __name__ == "__main__":
    sys.exit(main())
