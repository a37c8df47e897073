"""Checks of the hop command of kurmetctl (--local) and kurmet-sim, run by CTest
(tests/clients/CMakeLists.txt). Only the standard library is needed.

Usage: check_hop.py --bin DIR CHECK

Checks:
  json        kurmetctl --local hop --profile P --rulebase R --json: one record per hop with
              every HopRecord field, the summary, the adaptation; kurmet-sim hop the same hops
  adaptation  --adapt --adaptation F creates F; a second run keeps the first as F.bak and
              writes an F that differs (the adaptation accumulates); a corrupt F is an error
              naming it (exit 2) and leaves it as it was
  plot        --plot FILE.png writes a PNG (its signature, more than a few kB)
"""

import argparse
import itertools
import json
import os
import sys

from check_support import require, run_check, run_command, temporary_directory

RECORD_FIELDS = {
    "index", "desired_height_m", "desired_velocity_m_s", "reference_height_m",
    "reference_velocity_m_s", "height_m", "velocity_m_s", "height_error_m",
    "velocity_error_m_s", "thrust_comm_motor_rad", "thrust_diff_motor_rad",
    "thigh_thrust_motor_rad", "shank_thrust_motor_rad", "bottom_height_m", "peak_current_a",
    "current_saturated", "joint_limit_contact", "shank_unsafe_at_liftoff", "steady",
    "current_folded_back", "supply_limited"}
SUMMARY_FIELDS = {
    "hops", "steady_hops", "steady_max_height_error_m", "steady_max_velocity_error_m_s",
    "transition_max_height_error_m", "transition_max_velocity_error_m_s"}


def write_inputs(directory):
    """A profile of three hops and a rulebase whose every rule thrusts comm 40, diff 7."""
    profile = os.path.join(directory, "profile.yaml")
    with open(profile, "w") as f:
        f.write("segments:\n  - {hops: 2, height_m: 0.58, velocity_m_s: 0.0}\n"
                "  - {hops: 1, height_m: 0.57, velocity_m_s: 0.1}\n")
    centres = {"h_o": [0.54, 0.58, 0.62], "v_o": [-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6],
               "dh_d": [-0.02, 0.0, 0.02], "dv_d": [-0.2, 0.0, 0.2]}
    rules = [{"index": "%d%d%d%d" % d, "thrust_comm_motor_rad": 40.0,
              "thrust_diff_motor_rad": 7.0}
             for d in itertools.product(range(1, 4), range(1, 8), range(1, 4), range(1, 4))]
    rulebase = os.path.join(directory, "rulebase.json")
    with open(rulebase, "w") as f:
        json.dump({"format": "kurmet.rulebase", "version": 1, "centres": centres,
                   "rules": rules}, f)
    return profile, rulebase


def hop(args, program, *extra, expect_code=0):
    cmd = [os.path.join(args.bin, program)] + (["--local"] if program == "kurmetctl" else [])
    return run_command(
        cmd + ["hop", "--profile", args.profile, "--rulebase", args.rulebase, *extra], expect_code)


def check_json(args):
    j = json.loads(hop(args, "kurmetctl", "--json").stdout)
    require(j["kind"] == "hop", f"kind {j['kind']}")
    require(len(j["hops"]) == 3, f"{len(j['hops'])} hop records, expected 3")
    for i, h in enumerate(j["hops"]):
        require(set(h) == RECORD_FIELDS, f"hop record fields {sorted(set(h) ^ RECORD_FIELDS)}")
        require(h["index"] == i + 1, f"hop {i + 1} has index {h['index']}")
    require(j["hops"][2]["desired_velocity_m_s"] == 0.1, "the profile's second segment")
    require(set(j["summary"]) == SUMMARY_FIELDS, f"summary fields {sorted(j['summary'])}")
    require(j["summary"]["hops"] == 3, "summary hops")
    require("kurmet.adaptation" in j["adaptation_json"], "the adaptation is reported")
    require(len(j["spec"]["segments"]) == 2, "the spec as run carries the segments")
    sim = json.loads(hop(args, "kurmet-sim", "--json").stdout)
    require(sim["hops"] == j["hops"], "kurmet-sim hop and kurmetctl --local hop differ")
    table = hop(args, "kurmetctl").stdout
    require("hops (3)" in table and "summary:" in table, f"table:\n{table}")


def check_adaptation(args):
    f = os.path.join(args.dir, "adaptation.json")
    hop(args, "kurmetctl", "--adapt", "--adaptation", f, "--json")
    require(os.path.exists(f), "--adaptation did not create the file")
    require(not os.path.exists(f + ".bak"), "no backup after the first run")
    first = open(f).read()
    hop(args, "kurmetctl", "--adapt", "--adaptation", f, "--json")
    require(os.path.exists(f + ".bak"), "the second run left no .bak")
    require(open(f + ".bak").read() == first, "the .bak is not the first run's adaptation")
    require(open(f).read() != first, "the second run did not accumulate")
    with open(f, "w") as out:
        out.write("{not json")
    p = hop(args, "kurmetctl", "--adapt", "--adaptation", f, expect_code=2)
    require(f in p.stderr, f"the error does not name the file: {p.stderr}")
    require(open(f).read() == "{not json", "a corrupt adaptation file was overwritten")


def check_plot(args):
    png = os.path.join(args.dir, "hops.png")
    hop(args, "kurmetctl", "--plot", png)
    data = open(png, "rb").read()
    require(data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG")
    require(len(data) > 4000, f"the PNG has only {len(data)} bytes")


CHECKS = {"json": check_json, "adaptation": check_adaptation, "plot": check_plot}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("check", choices=sorted(CHECKS))
    args = p.parse_args()
    args.dir = temporary_directory("kurmet-hop-test-")
    args.profile, args.rulebase = write_inputs(args.dir)
    return run_check(CHECKS, args)


if __name__ == "__main__":
    sys.exit(main())
