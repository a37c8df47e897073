"""Smoke checks of the kurmet-sim binary, run by CTest (tests/clients/CMakeLists.txt).

Usage: check_kurmet_sim.py KURMET_SIM CHECK [ARGS...]

Checks:
  drop-json                  drop --json --duration 1.5 prints the documented JSON shape
  drop-table                 drop prints the readable event table
  drop-csv FILE              drop --csv FILE writes one row per ms with a header carrying units
  drop-sweep                 drop succeeds from a sweep of leg poses (thigh -20..-5 deg)
  scripted-hop-json          scripted-hop --json --truth: the same document shape as drop's,
                             the host's and the true events in the same order
  bad-input FIELD -- ARGS    kurmet-sim ARGS exits with code 2 and names FIELD on stderr
  bench-json                 bench ... --json prints the runs array

Only the Python standard library is used, so Debian's /usr/bin/python3 is enough.
"""

import csv
import json
import math
import subprocess
import sys

from check_support import CheckFailed, require

EVENT_KINDS = {"touchdown", "liftoff", "tof"}
# Unit suffixes of the CSV columns (SI; aesthetics.md naming convention).
UNIT_SUFFIXES = ("_s", "_m", "_m_s", "_rad", "_a", "_nm", "_n", "_j")
# Dimensionless columns, named as such.
UNITLESS_COLUMNS = {"right_foot_contact", "left_foot_contact"}
CONTROL_PERIOD_S = 0.001


def run(binary, args, expect_code=0):
    proc = subprocess.run([binary, *args], capture_output=True, text=True, timeout=600)
    if expect_code is not None and proc.returncode != expect_code:
        raise CheckFailed(
            f"kurmet-sim {' '.join(args)} exited with {proc.returncode}, expected {expect_code}\n"
            f"--- stdout\n{proc.stdout}--- stderr\n{proc.stderr}")
    return proc


def is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def parse_json(text, what):
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise CheckFailed(f"{what} is not JSON ({e}):\n{text}")


def check_drop_json(binary):
    duration_s = 1.5
    proc = run(binary, ["drop", "--json", "--duration", str(duration_s)])
    doc = parse_json(proc.stdout, "drop --json output")
    require(isinstance(doc, dict), "drop --json must print a JSON object")
    require("events" in doc, "missing key 'events'")
    require("settled_torso_height_m" in doc, "missing key 'settled_torso_height_m'")
    require(is_number(doc["settled_torso_height_m"]), "settled_torso_height_m must be a number")
    events = doc["events"]
    require(isinstance(events, list), "'events' must be an array")
    require(len(events) > 0, "a drop from 0.60 m must at least touch down")
    previous_t = -math.inf
    for i, e in enumerate(events):
        require(isinstance(e, dict), f"events[{i}] must be an object")
        for key in ("kind", "t_s", "torso_height_m"):
            require(key in e, f"events[{i}] lacks '{key}'")
        require(e["kind"] in EVENT_KINDS,
                f"events[{i}].kind = {e['kind']!r}, allowed {sorted(EVENT_KINDS)}")
        require(is_number(e["t_s"]), f"events[{i}].t_s must be a number")
        require(is_number(e["torso_height_m"]), f"events[{i}].torso_height_m must be a number")
        require(0.0 <= e["t_s"] <= duration_s, f"events[{i}].t_s = {e['t_s']} outside the run")
        require(e["t_s"] >= previous_t, f"events[{i}] is out of time order")
        require(0.0 < e["torso_height_m"] < 0.60 + 1e-9,
                f"events[{i}].torso_height_m = {e['torso_height_m']} m: a passive drop from "
                "0.60 m stays below it")
        previous_t = e["t_s"]
    require(events[0]["kind"] == "touchdown", "the first event of a drop is its touchdown")
    print(f"drop --json: {len(events)} events, settled at {doc['settled_torso_height_m']:.4f} m")


def check_drop_table(binary):
    proc = run(binary, ["drop", "--duration", "1.0"])
    for text in ("touchdown", "settled torso height"):
        require(text in proc.stdout, f"drop output lacks {text!r}:\n{proc.stdout}")
    print(proc.stdout, end="")


def check_drop_csv(binary, path):
    duration_s = 0.25
    run(binary, ["drop", "--duration", str(duration_s), "--csv", path])
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    require(len(rows) > 1, f"{path} has no data rows")
    header, data = rows[0], rows[1:]
    require(header[0] == "t_s", f"first column is {header[0]!r}, expected 't_s'")
    require(len(set(header)) == len(header), "duplicate column names")
    for name in ("torso_height_m", "mechanical_energy_j"):
        require(name in header, f"missing column {name!r}")
    for name in header:
        require(name in UNITLESS_COLUMNS or name.endswith(UNIT_SUFFIXES),
                f"column {name!r} does not name its unit (one of {', '.join(UNIT_SUFFIXES)})")
    expected_rows = round(duration_s / CONTROL_PERIOD_S) + 1  # t = 0 and every tick after it
    require(len(data) == expected_rows, f"{len(data)} rows, expected {expected_rows} (one per ms)")
    for i, row in enumerate(data):
        require(len(row) == len(header), f"row {i + 1} has {len(row)} fields, header {len(header)}")
        try:
            values = [float(v) for v in row]
        except ValueError:
            raise CheckFailed(f"row {i + 1} is not numeric: {row}")
        require(all(math.isfinite(v) for v in values), f"row {i + 1} has a non-finite value")
        require(abs(values[0] - i * CONTROL_PERIOD_S) < 1e-9,
                f"row {i + 1}: t_s = {values[0]}, expected {i * CONTROL_PERIOD_S}")
    print(f"drop --csv: {len(data)} rows x {len(header)} columns")


def check_drop_sweep(binary):
    # Symmetric poses like the hop controller's touchdown pose (Table 3.2: 0.26 rad = 14.9 deg),
    # every 0.5 deg: the simulation must not fail (e.g. a chattering hybrid state) in any.
    failures = []
    poses = [5.0 + 0.5 * i for i in range(31)]
    for deg in poses:
        args = ["drop", "--thigh-deg", f"{-deg:g}", "--shank-deg", f"{deg:g}", "--json"]
        proc = run(binary, args, expect_code=None)
        if proc.returncode != 0:
            failures.append(f"kurmet-sim {' '.join(args)}: exit {proc.returncode}: "
                            f"{proc.stderr.strip()}")
            continue
        doc = parse_json(proc.stdout, "drop --json output")
        if not doc["events"] or doc["events"][0]["kind"] != "touchdown":
            failures.append(f"kurmet-sim {' '.join(args)}: no touchdown")
    require(not failures, f"{len(failures)} of {len(poses)} poses failed:\n" + "\n".join(failures))
    print(f"drop: all {len(poses)} poses ran")


def check_scripted_hop_json(binary):
    proc = run(binary, ["scripted-hop", "--json", "--truth"])
    doc = parse_json(proc.stdout, "scripted-hop --json output")
    for key in ("kind", "spec", "events", "duration_s", "integrator", "hop_tof_height_m",
                "true_events"):
        require(key in doc, f"missing key {key!r}")
    require(doc["kind"] == "scripted_hop", f"kind = {doc['kind']!r}")
    require(doc["spec"]["hold_s"] == 0.06 and doc["spec"]["thigh_thrust_motor_rad"] == 60,
            f"the spec as run, defaults resolved: {doc['spec']}")
    kinds = [e["kind"] for e in doc["events"]]
    require(kinds == ["touchdown", "liftoff", "tof"], f"events {kinds}")
    require(kinds == [e["kind"] for e in doc["true_events"]], "host and truth differ in events")
    # The thrust lifts the torso above its release height (only it can inject energy).
    require(is_number(doc["hop_tof_height_m"]) and doc["hop_tof_height_m"] > 0.60,
            f"hop_tof_height_m = {doc['hop_tof_height_m']}")
    require(doc["hop_tof_height_m"] == doc["events"][2]["torso_height_m"],
            "the result is the host's TOF")
    print(f"scripted-hop --json: TOF {doc['hop_tof_height_m']:.4f} m")


def check_bad_input(binary, field, args):
    proc = run(binary, args, expect_code=2)
    require(field in proc.stderr,
            f"kurmet-sim {' '.join(args)}: stderr does not name {field!r}:\n{proc.stderr}")
    require(proc.stdout.strip() == "", f"nothing belongs on stdout on bad input:\n{proc.stdout}")
    print(f"exit 2 as expected: {proc.stderr.strip()}")


def check_bench_json(binary):
    args = ["bench", "--scenario", "drop", "--integrator", "default", "--min-seconds", "0",
            "--json"]
    proc = run(binary, args)
    doc = parse_json(proc.stdout, "bench --json output")
    require(isinstance(doc, dict) and isinstance(doc.get("runs"), list),
            "bench --json must print an object with a 'runs' array")
    runs = doc["runs"]
    require(len(runs) >= 2, "expected the 'default' run and the baseline run")
    for i, r in enumerate(runs):
        for key in ("scenario", "method", "rtf", "tof_height_error_m", "baseline"):
            require(key in r, f"runs[{i}] lacks '{key}'")
        require(r["scenario"] == "drop", f"runs[{i}].scenario = {r['scenario']!r}")
        require(isinstance(r["method"], str) and r["method"], f"runs[{i}].method must be a name")
        require(is_number(r["rtf"]) and r["rtf"] > 0, f"runs[{i}].rtf must be a positive number")
        require(isinstance(r["baseline"], bool), f"runs[{i}].baseline must be true or false")
        require(is_number(r["tof_height_error_m"]) and r["tof_height_error_m"] >= 0,
                f"runs[{i}].tof_height_error_m must be a non-negative number (the drop has a TOF)")
    baselines = [r for r in runs if r["baseline"]]
    require(len(baselines) == 1, f"exactly one baseline run expected, got {len(baselines)}")
    require(len(runs) - len(baselines) >= 1, "no run of the requested integrator")
    print(json.dumps(doc, indent=2))


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    binary, check, rest = argv[1], argv[2], argv[3:]
    try:
        if check == "drop-json":
            check_drop_json(binary)
        elif check == "drop-table":
            check_drop_table(binary)
        elif check == "drop-csv" and len(rest) == 1:
            check_drop_csv(binary, rest[0])
        elif check == "drop-sweep":
            check_drop_sweep(binary)
        elif check == "scripted-hop-json":
            check_scripted_hop_json(binary)
        elif check == "bad-input" and len(rest) >= 3 and rest[1] == "--":
            check_bad_input(binary, rest[0], rest[2:])
        elif check == "bench-json":
            check_bench_json(binary)
        else:
            print(__doc__, file=sys.stderr)
            return 2
    except CheckFailed as e:
        print(f"FAILED: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
