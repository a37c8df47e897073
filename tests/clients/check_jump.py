"""Checks of the jump command of kurmetctl (--local) and kurmet-sim, run by CTest
(tests/clients/CMakeLists.txt). Only the standard library is needed.

Usage: check_jump.py --bin DIR --configs DIR CHECK

Checks:
  json    kurmetctl --local jump --primary --recovery --json: every JumpResult field, one
          step per hop with every JumpStep field, the launch as run; kurmet-sim jump the same
          steps; the table names each role
  params  --params FILE runs that file's values; a file with a NaN is an error naming the
          key and its range (exit 2 from kurmet-sim, 1 from kurmetctl: the server refuses
          it); a missing file and an unknown launch are usage errors (exit 2)
  plot    --plot FILE.png writes a PNG (its signature, more than a few kB), from both programs
  tune    kurmetctl --local tune jump (a tuner job of an in-process server) from a safe start
          below the shipped tuned jump (its primary comm 200 -> 180 motor rad) climbs at least
          1 cm in 30 evaluations and stays safe; the file
          it writes, run by `jump --params`, jumps as high as the tune reported; a run that
          finds nothing safe writes nothing (exit 1); an unknown algorithm is a usage error
  pareto  kurmetctl --local tune jump --algorithm nsga2 with --objective peak_current_a
          --objective -smallest_joint_margin_rad (a leading '-' after --objective is its
          value): --json has the Pareto front (index, the 16 params, the objectives by name),
          --pareto-csv writes it whole, --out the best safe jump; the text report has the
          front's table; nsga2 without an --objective is refused naming extra_objectives
"""

import argparse
import json
import os
import re
import sys

from check_support import require, run_check, run_command, temporary_directory

RESULT_FIELDS = {
    "primary_height_m", "recovery_tof_height_m", "launch_height_m", "launch_velocity_m_s",
    "peak_current_a", "smallest_hip_margin_rad", "smallest_knee_margin_rad",
    "current_saturated", "joint_limit_contact", "shank_unsafe_at_liftoff", "steps",
    "current_folded_back", "supply_limited"}
STEP_FIELDS = {
    "index", "role", "height_m", "velocity_m_s", "bottom_height_m", "thigh_thrust_motor_rad",
    "shank_thrust_motor_rad", "peak_current_a", "current_saturated", "joint_limit_contact",
    "shank_unsafe_at_liftoff", "hip_margin_at_bottom_rad", "knee_margin_at_bottom_rad",
    "smallest_hip_margin_rad", "smallest_knee_margin_rad", "current_folded_back",
    "supply_limited"}


def jump(args, program, *extra, expect_code=0):
    cmd = [os.path.join(args.bin, program)] + (["--local"] if program == "kurmetctl" else [])
    return run_command(cmd + ["jump", *extra], expect_code)


def params_with(args, old, new):
    """The shipped jump parameters with one text replaced, written to a file."""
    text = open(os.path.join(args.configs, "jump", "table-5-1.yaml")).read()
    require(old in text, f"no '{old}' in the shipped jump parameters")
    path = os.path.join(args.dir, "jump.yaml")
    with open(path, "w") as f:
        f.write(text.replace(old, new))
    return path


def check_json(args):
    j = json.loads(jump(args, "kurmetctl", "--primary", "--recovery", "--json").stdout)
    require(j["kind"] == "jump", f"kind {j['kind']}")
    require(RESULT_FIELDS <= set(j), f"result fields missing: {sorted(RESULT_FIELDS - set(j))}")
    require([s["role"] for s in j["steps"]] == ["primary", "recovery"],
            f"roles {[s['role'] for s in j['steps']]}")
    for i, s in enumerate(j["steps"]):
        require(set(s) == STEP_FIELDS, f"step fields {sorted(set(s) ^ STEP_FIELDS)}")
        require(s["index"] == i + 1, f"step {i + 1} has index {s['index']}")
    require(j["primary_height_m"] == j["steps"][0]["height_m"], "primary_height_m")
    require(j["recovery_tof_height_m"] == j["steps"][1]["height_m"], "recovery_tof_height_m")
    require(j["spec"]["launch"] == "drop" and j["spec"]["primary"], f"spec {j['spec']}")
    require("params_yaml" not in j["spec"], "the spec's documents are left out")
    sim = json.loads(jump(args, "kurmet-sim", "--primary", "--recovery", "--json").stdout)
    require(sim["steps"] == j["steps"], "kurmet-sim jump and kurmetctl --local jump differ")
    table = jump(args, "kurmetctl", "--primary", "--recovery", "--from", "ground").stdout
    for text in ("steps (3)", "crouch", "primary", "recovery", "primary height:"):
        require(text in table, f"'{text}' missing from the table:\n{table}")


def check_params(args):
    # Table 5.1's recovery thrust comm 68 -> 60: the recovery jump alone thrusts 60 + 10.
    f = params_with(args, "thrust_comm_motor_rad: 68.0", "thrust_comm_motor_rad: 60.0")
    j = json.loads(jump(args, "kurmetctl", "--recovery", "--params", f, "--json").stdout)
    require([s["role"] for s in j["steps"]] == ["recovery"], "the recovery alone")
    require(j["steps"][0]["thigh_thrust_motor_rad"] == 70.0,
            f"thigh thrust {j['steps'][0]['thigh_thrust_motor_rad']}, expected 60 + 10")
    require(j["primary_height_m"] is None, "no primary jump: its height is null")
    bad = params_with(args, "thrust_comm_motor_rad: 145.0", "thrust_comm_motor_rad: .nan")
    for program, code in (("kurmetctl", 1), ("kurmet-sim", 2)):
        p = jump(args, program, "--primary", "--params", bad, expect_code=code)
        for text in ("params_yaml", "primary.thrust_comm_motor_rad", "[-200, 200]"):
            require(text in p.stderr, f"{program}: '{text}' missing from: {p.stderr}")
    p = jump(args, "kurmetctl", "--primary", "--params", os.path.join(args.dir, "none.yaml"),
             expect_code=2)
    require("--params: cannot read" in p.stderr, p.stderr)
    p = jump(args, "kurmet-sim", "--primary", "--from", "sideways", expect_code=2)
    require("sideways" in p.stderr and "ground" in p.stderr, p.stderr)
    p = jump(args, "kurmet-sim", expect_code=2)
    require("primary" in p.stderr and "recovery" in p.stderr, p.stderr)


def check_plot(args):
    for program in ("kurmetctl", "kurmet-sim"):
        png = os.path.join(args.dir, program + ".png")
        jump(args, program, "--primary", "--recovery", "--plot", png)
        data = open(png, "rb").read()
        require(data[:8] == b"\x89PNG\r\n\x1a\n", f"{program}: not a PNG")
        require(len(data) > 4000, f"{program}: the PNG has only {len(data)} bytes")


def check_tune(args):
    ctl = os.path.join(args.bin, "kurmetctl")
    tuned = open(os.path.join(args.configs, "jump", "tuned-nominal.yaml")).read()
    # The start: the shipped tuned jump with its primary thrust 20 motor rad weaker.
    primary = tuned.index("\nprimary:")
    comm = re.compile(r"thrust_comm_motor_rad: ([0-9.]+)\n")
    m = comm.search(tuned, primary)
    require(m is not None and float(m.group(1)) > 150, "no primary comm in the tuned file")
    start = os.path.join(args.dir, "start.yaml")
    with open(start, "w") as f:
        f.write(tuned[:m.start()] + f"thrust_comm_motor_rad: {float(m.group(1)) - 20}\n" +
                tuned[m.end():])
    out = os.path.join(args.dir, "tuned.yaml")
    job = json.loads(run_command([ctl, "--local", "--json", "tune", "jump", "--params", start,
                                  "--max-evals", "30", "--out", out]).stdout)
    require(job["done"] and job["error"] is None, f"the job did not succeed: {job}")
    require(job["metadata"]["evaluations_done"] == 30, f"evaluations: {job['metadata']}")
    t = job["result"]
    require(t["constraints_ok"], f"not safe: {t}")
    require(t["primary_height_m"] >= t["baseline_primary_height_m"] + 0.01, f"no climb: {t}")
    require(os.path.exists(out), "the tuned file was not written")
    j = json.loads(jump(args, "kurmetctl", "--primary", "--recovery", "--params", out,
                        "--json").stdout)
    require(j["primary_height_m"] == t["primary_height_m"],
            f"jump --params ran {j['primary_height_m']}, the tune said {t['primary_height_m']}")
    require(not j["joint_limit_contact"] and not j["shank_unsafe_at_liftoff"], f"unsafe: {j}")
    require(0.54 < j["recovery_tof_height_m"] < 0.62, f"recovery TOF {j['recovery_tof_height_m']}")
    none = os.path.join(args.dir, "none.yaml")
    p = run_command([ctl, "--local", "tune", "jump", "--max-evals", "3", "--out", none],
                    expect_code=1)
    require("nothing written" in p.stderr and not os.path.exists(none), p.stderr)
    p = run_command([ctl, "--local", "tune", "jump", "--algorithm", "magic", "--out", none],
                    expect_code=2)
    require("magic" in p.stderr, p.stderr)


def check_pareto(args):
    ctl = os.path.join(args.bin, "kurmetctl")
    # Random jumps are rarely safe: 8 generations of 8 with seed 6 find 12 on the front.
    nsga2 = [ctl, "--local", "tune", "jump", "--algorithm", "nsga2", "--population", "8",
             "--max-evals", "64", "--workers", "2", "--seed", "6"]
    out = os.path.join(args.dir, "best.yaml")
    csv = os.path.join(args.dir, "front.csv")
    job = json.loads(run_command(nsga2[:2] + ["--json"] + nsga2[2:] + [
        "--objective", "peak_current_a", "--objective", "-smallest_joint_margin_rad",
        "--out", out, "--pareto-csv", csv]).stdout)
    require(job["metadata"]["spec"]["extra_objectives"] ==
            ["peak_current_a", "-smallest_joint_margin_rad"], f"spec {job['metadata']['spec']}")
    t = job["result"]
    front = t["pareto_front"]
    require(len(front) >= 2 and t["pareto_front_total"] == len(front), f"front {front}")
    for p in front:
        require(set(p) == {"index", "params", "objectives"}, f"point fields {sorted(p)}")
        require(len(p["params"]) == 16, f"params {p['params']}")
        require(list(p["objectives"]) ==
                ["objective", "peak_current_a", "smallest_joint_margin_rad"],
                f"objectives {p['objectives']}")
        require(p["objectives"]["smallest_joint_margin_rad"] >= 0.01, f"not safe: {p}")
    require(front[0]["objectives"]["objective"] == t["best_objective"], "the best leads")
    require(t["constraints_ok"] and os.path.exists(out), "the best safe jump was not written")
    rows = open(csv).read().splitlines()
    require(len(rows) == len(front) + 1, f"{len(rows)} CSV rows for {len(front)} points")
    require(rows[0].startswith("index,objective,peak_current_a,smallest_joint_margin_rad,"),
            rows[0])
    report = run_command(nsga2 + ["--objective", "peak_current_a,-smallest_joint_margin_rad"])
    for text in ("Pareto front: ", "smallest_joint_margin_rad", "peak_current_a"):
        require(text in report.stdout, f"'{text}' missing from the report:\n{report.stdout}")
    p = run_command(nsga2, expect_code=1)
    require("spec.extra_objectives" in p.stderr, p.stderr)


CHECKS = {"json": check_json, "params": check_params, "plot": check_plot, "tune": check_tune,
          "pareto": check_pareto}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("--configs", required=True)
    p.add_argument("check", choices=sorted(CHECKS))
    args = p.parse_args()
    args.dir = temporary_directory("kurmet-jump-test-")
    return run_check(CHECKS, args)


if __name__ == "__main__":
    sys.exit(main())
