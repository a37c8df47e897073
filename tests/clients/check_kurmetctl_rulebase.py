"""Checks of `kurmetctl rulebase ...` (no server), run by CTest (tests/clients/CMakeLists.txt).

Usage: check_kurmetctl_rulebase.py --kurmetctl FILE CHECK

Checks:
  eval          rows from stdin and --at against values computed here by hand: a rulebase
                linear in its centres (interpolated exactly inside the grid, saturated
                outside) and the thesis' single-rule example; comments and blank lines skipped
  show          the summary and one rule (text and --json): counts, the non-converged rules,
                the thrust angles of Eq. 3.1-3.2
  fll           export to FLL and import back: the same rulebase, the documented FLL lines
  curves        the PNG of Figs. 4.1-4.4 is a real PNG of the expected size, the data table
                has its rows; without gnuplot on PATH a clear error and exit 1
  errors        missing or malformed files and rows: the message names the file (and the rule
                or line) and the exit code is 2; an unwritable output exits 1

Only the standard library is needed.
"""

import argparse
import json
import os
import struct
import subprocess
import sys

from check_support import CheckFailed, require, run_check, temporary_directory

H = [0.54, 0.58, 0.62]
V = [-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6]
DH = [-0.02, 0.0, 0.02]
DV = [-0.2, 0.0, 0.2]
CENTRES = [H, V, DH, DV]

# A function linear in the inputs: comm = 60 + 100 h + 12 v + 250 dh - 30 dv, diff = ...
COMM = (60.0, [100.0, 12.0, 250.0, -30.0])
DIFF = (7.0, [-5.0, -9.0, 3.0, 20.0])


def run(args, *command, stdin=None, expect_code=0, env=None):
    proc = subprocess.run([args.kurmetctl, *command], input=stdin, capture_output=True, text=True,
                          timeout=120, env=env)
    if expect_code is not None and proc.returncode != expect_code:
        raise CheckFailed(f"kurmetctl {' '.join(command)} exited {proc.returncode}, expected "
                          f"{expect_code}\n--- stdout\n{proc.stdout}--- stderr\n{proc.stderr}")
    return proc


def linear(coefficients, x):
    a, b = coefficients
    return a + sum(bi * xi for bi, xi in zip(b, x))


def indices():
    for a in range(3):
        for b in range(7):
            for c in range(3):
                for d in range(3):
                    yield (a, b, c, d)


def write_rulebase(path, outputs, training=None, skip=(), metadata=None):
    """outputs(centre) -> (comm, diff); training: index -> record."""
    rules = []
    for digits in indices():
        index = "".join(str(k + 1) for k in digits)
        if index in skip:
            continue
        centre = [CENTRES[i][digits[i]] for i in range(4)]
        comm, diff = outputs(centre)
        rule = {"index": index, "thrust_comm_motor_rad": comm, "thrust_diff_motor_rad": diff}
        if training and index in training:
            rule["training"] = training[index]
        rules.append(rule)
    doc = {"format": "kurmet.rulebase", "version": 1,
           "centres": {"h_o": H, "v_o": V, "dh_d": DH, "dv_d": DV}, "rules": rules}
    if metadata is not None:
        doc["metadata"] = metadata
    with open(path, "w") as f:
        json.dump(doc, f, indent=1)
    return path


def linear_rulebase(path):
    return write_rulebase(path, lambda c: (linear(COMM, c), linear(DIFF, c)))


def single_rule_rulebase(path):
    # Only rule 2422 (h_o 0.58, v_o 0, dh_d 0, dv_d 0) has outputs: 61.8 and 7.4 (Sec. 3.4).
    return write_rulebase(path, lambda c: (61.8, 7.4) if c == [0.58, 0.0, 0.0, 0.0] else (0, 0))


def rows(text):
    return [[float(x) for x in line.split()] for line in text.splitlines()]


def check_eval(args):
    tmp = temporary_directory("kurmet-rb-eval-")
    lin = linear_rulebase(os.path.join(tmp, "linear.json"))
    states = [
        [0.58, 0.0, 0.0, 0.0],       # a rule centre
        [0.55, 0.13, -0.007, 0.05],  # inside the grid: the linear function exactly
        [0.61, -0.55, 0.019, -0.19],
        [0.70, 0.9, 0.05, -0.5],     # beyond every input: saturated at the outer centres
        [0.40, -2.0, -0.03, 0.3],
    ]
    stdin = "# h_o v_o dh_d dv_d\n" + "\n".join(" ".join(repr(x) for x in s) for s in states[:2])
    stdin += "\n\n   \n" + "\n".join("\t".join(repr(x) for x in s) for s in states[2:]) + "\n"
    got = rows(run(args, "rulebase", "eval", lin, stdin=stdin).stdout)
    require(len(got) == len(states), f"{len(got)} rows for {len(states)} states")
    for state, (comm, diff) in zip(states, got):
        clamped = [min(max(x, c[0]), c[-1]) for x, c in zip(state, CENTRES)]
        require(abs(comm - linear(COMM, clamped)) < 1e-9, f"comm at {state}: {comm}")
        require(abs(diff - linear(DIFF, clamped)) < 1e-9, f"diff at {state}: {diff}")
    # Full precision: printed as %.17g.
    first = run(args, "rulebase", "eval", lin, stdin="0.55 0.13 -0.007 0.05\n").stdout.split()
    require(len(first) == 2 and all(x == "%.17g" % float(x) for x in first), first)
    require(any(len(x.lstrip("-").replace(".", "")) == 17 for x in first), first)

    single = single_rule_rulebase(os.path.join(tmp, "single.json"))
    # v_o = 0.1: mu_2422 = mu_2522 = 0.5 (Sec. 3.4); h_o = 0.55 besides: mu_0.58 = 0.25.
    got = rows(run(args, "rulebase", "eval", single, "--at", "0.58,0.1,0,0").stdout)
    require(abs(got[0][0] - 30.9) < 1e-9 and abs(got[0][1] - 3.7) < 1e-9, got)
    got = rows(run(args, "rulebase", "eval", single, "--at", "0.55,0.1,0,0").stdout)
    require(abs(got[0][0] - 0.125 * 61.8) < 1e-9 and abs(got[0][1] - 0.125 * 7.4) < 1e-9, got)
    doc = json.loads(run(args, "--json", "rulebase", "eval", single, "--at", "0.58,0.1,0,0").stdout)
    require([a["index"] for a in doc["active"]] == ["2422", "2522"], doc)
    require(all(abs(a["certainty"] - 0.5) < 1e-12 for a in doc["active"]), doc)
    require(abs(doc["thrust_thigh_motor_rad"] - (30.9 + 3.7)) < 1e-9, doc)
    require(abs(doc["thrust_shank_motor_rad"] - (30.9 - 3.7)) < 1e-9, doc)


def check_show(args):
    tmp = temporary_directory("kurmet-rb-show-")
    training = {
        "2422": {"iterations": 120, "converged": True, "height_error_m": 0.0004,
                 "velocity_error_m_s": -0.003},
        "2421": {"iterations": 300, "converged": False, "height_error_m": 0.0031,
                 "velocity_error_m_s": 0.02},
        "1111": {"iterations": 0, "converged": False, "height_error_m": None,
                 "velocity_error_m_s": None},
    }
    path = write_rulebase(os.path.join(tmp, "rb.json"),
                          lambda c: (61.8, 7.4) if c == [0.58, 0.0, 0.0, 0.0] else (50.0, 1.0),
                          training, metadata={"note": "check"})
    text = run(args, "rulebase", "show", path).stdout
    require("189 (3 x 7 x 3 x 3)" in text, text)
    require("trained   3, converged 1, never trained 186" in text, text)
    require("2421  300 iterations, NOT converged" in text and "1111  0 iterations" in text, text)
    require("-0.6, -0.4, -0.2, 0, 0.2, 0.4, 0.6 m/s" in text, text)
    doc = json.loads(run(args, "rulebase", "show", path, "--json").stdout)
    require(doc["rules"] == 189 and doc["trained"] == 3 and doc["converged"] == 1, doc)
    require([r["index"] for r in doc["not_converged"]] == ["1111", "2421"], doc)
    require(doc["centres"]["v_o"] == V and doc["metadata"] == {"note": "check"}, doc)
    one = run(args, "rulebase", "show", path, "--rule", "2422").stdout
    require("h_o = 0.58 m, v_o = 0 m/s, dh_d = 0 m, dv_d = 0 m/s" in one, one)
    require("theta_thr,comm = 61.8 rad, theta_thr,diff = 7.4 rad" in one, one)
    require("thigh 69.2 rad, shank 54.4 rad" in one, one)  # Eq. 3.1-3.2 by hand
    require("120 iterations, converged" in one, one)
    doc = json.loads(run(args, "--json", "rulebase", "show", path, "--rule", "2421").stdout)
    require(doc["premise"] == {"h_o": 0.58, "v_o": 0.0, "dh_d": 0.0, "dv_d": -0.2}, doc)
    require(doc["thrust_thigh_motor_rad"] == 51.0 and doc["thrust_shank_motor_rad"] == 49.0, doc)
    require(doc["training"]["converged"] is False and doc["training"]["iterations"] == 300, doc)
    bad = run(args, "rulebase", "show", path, "--rule", "2822", expect_code=2)
    require("--rule 2822 is not a rule of" in bad.stderr and "v_o 1..7" in bad.stderr, bad.stderr)


def check_fll(args):
    tmp = temporary_directory("kurmet-rb-fll-")
    training = {"3733": {"iterations": 7, "converged": True, "height_error_m": -0.0002,
                         "velocity_error_m_s": 0.004}}
    path = write_rulebase(os.path.join(tmp, "rb.json"),
                          lambda c: (linear(COMM, c), linear(DIFF, c)), training,
                          metadata={"a": [1, 2]})
    fll = os.path.join(tmp, "rb.fll")
    run(args, "rulebase", "export", path, "--fll", fll, "--name", "kurmet_check")
    text = open(fll).read()
    for line in ("Engine: kurmet_check\n", "  term: mf1 Ramp -0.4 -0.6\n",
                 "  term: mf2 Triangle -0.6 -0.4 -0.2\n", "  conjunction: AlgebraicProduct\n",
                 "  defuzzifier: WeightedAverage TakagiSugeno\n",
                 "# kurmet-training: 3733 iterations=7 converged=true"):
        require(line in text, f"FLL lacks {line!r}")
    require(text.count("  rule: if ") == 189, "one FLL rule per rule")
    back = os.path.join(tmp, "back.json")
    out = run(args, "rulebase", "import", "--fll", fll, "--out", back).stdout
    require(out == f"wrote {back} (189 rules)\n", out)
    original = json.load(open(path))
    imported = json.load(open(back))
    require(imported["centres"] == original["centres"], imported["centres"])
    require(imported["metadata"] == {"a": [1, 2]}, imported.get("metadata"))
    by_index = {r["index"]: r for r in imported["rules"]}
    for rule in original["rules"]:
        require(by_index[rule["index"]] == rule, f"{rule} came back as {by_index[rule['index']]}")


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    require(head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG")
    require(head[12:16] == b"IHDR", "no IHDR chunk first")
    return struct.unpack(">II", head[16:24])


def check_curves(args):
    tmp = temporary_directory("kurmet-rb-curves-")
    path = linear_rulebase(os.path.join(tmp, "rb.json"))
    png, data = os.path.join(tmp, "curves.png"), os.path.join(tmp, "curves.dat")
    out = run(args, "rulebase", "curves", path, "--plot", png, "--data", data).stdout
    require(out == f"wrote {png} and {data}\n", out)
    require(png_size(png) == (1600, 1200), f"PNG size {png_size(png)}")
    require(os.path.getsize(png) > 30000, f"PNG only {os.path.getsize(png)} bytes: empty plot?")
    table = [line for line in open(data) if line.strip() and not line.startswith("#")]
    require(len(table) == 2 * 241, f"{len(table)} rows")
    # Fig. 4.1's first curve (h_o = 0.54) at v_o = -0.6: the linear function there.
    first = [float(x) for x in table[0].split()]
    require(len(first) == 1 + 3 * 4, first)
    centre = [0.54, -0.6, 0.0, 0.0]
    require(abs(first[1] - linear(COMM, centre)) < 1e-9, first)
    require(abs(first[3] - linear(COMM, centre) - linear(DIFF, centre)) < 1e-9, first)
    # No gnuplot: a clear error, exit 1, and no PNG.
    env = dict(os.environ, PATH=os.path.join(tmp, "no-such-dir"))
    missing = os.path.join(tmp, "never.png")
    bad = run(args, "rulebase", "curves", path, "--plot", missing, expect_code=1, env=env)
    require("gnuplot is not installed" in bad.stderr and "gnuplot-nox" in bad.stderr, bad.stderr)
    require(not os.path.exists(missing), "a PNG without gnuplot")


def check_errors(args):
    tmp = temporary_directory("kurmet-rb-errors-")
    good = linear_rulebase(os.path.join(tmp, "good.json"))
    none = os.path.join(tmp, "none.json")
    for command in (["show", none], ["eval", none, "--at", "0.58,0,0,0"],
                    ["export", none, "--fll", os.path.join(tmp, "x.fll")],
                    ["curves", none, "--plot", os.path.join(tmp, "x.png")]):
        bad = run(args, "rulebase", *command, expect_code=2)
        require(f"{none}: cannot open" in bad.stderr, bad.stderr)
    missing_rule = write_rulebase(os.path.join(tmp, "missing.json"), lambda c: (1, 2),
                                  skip={"2421"})
    bad = run(args, "rulebase", "show", missing_rule, expect_code=2)
    require(f"{missing_rule}: 1 of 189 rule is missing: 2421" in bad.stderr, bad.stderr)
    cut = os.path.join(tmp, "cut.json")
    with open(cut, "w") as f:
        f.write(open(good).read()[:3000])
    bad = run(args, "rulebase", "eval", cut, "--at", "0.58,0,0,0", expect_code=2)
    require(f"{cut}: not valid JSON at line" in bad.stderr, bad.stderr)
    bad = run(args, "--json", "rulebase", "show", cut, expect_code=2)
    require(json.loads(bad.stdout)["error"]["message"].startswith(f"{cut}: not valid JSON"),
            bad.stdout)
    # A malformed row: the rows before it are printed, the error names the line.
    bad = run(args, "rulebase", "eval", good, stdin="0.58 0 0 0\n\n0.58 0 0\n0.58 0 0 0\n",
              expect_code=2)
    require(len(bad.stdout.splitlines()) == 1, bad.stdout)
    require("stdin line 3: expected 4 numbers" in bad.stderr, bad.stderr)
    bad = run(args, "rulebase", "eval", good, stdin="0.58 0 0 0\n0.58 nan 0 0\n", expect_code=2)
    require("stdin line 2: v_o \"nan\" is not a finite number" in bad.stderr, bad.stderr)
    bad = run(args, "rulebase", "eval", good, "--at", "0.58,0,zero,0", expect_code=2)
    require("dh_d \"zero\" is not a finite number" in bad.stderr, bad.stderr)
    # A malformed FLL line is named.
    fll = os.path.join(tmp, "good.fll")
    run(args, "rulebase", "export", good, "--fll", fll)
    lines = open(fll).read().split("\n")
    at = next(k for k, l in enumerate(lines) if l.startswith("  term: mf4 Triangle")) + 1
    lines[at - 1] = "  term: mf4 Triangle -0.2 zero 0.2"
    with open(fll, "w") as f:
        f.write("\n".join(lines))
    bad = run(args, "rulebase", "import", "--fll", fll, "--out", os.path.join(tmp, "o.json"),
              expect_code=2)
    require(f"{fll}: line {at}: term mf4: parameter \"zero\" is not a number" in bad.stderr,
            bad.stderr)
    require(not os.path.exists(os.path.join(tmp, "o.json")), "wrote a rulebase from a bad FLL")
    # Output into a directory that does not exist: a runtime error, exit 1.
    bad = run(args, "rulebase", "export", good, "--fll", os.path.join(tmp, "no", "x.fll"),
              expect_code=1)
    require("cannot create the temporary file" in bad.stderr, bad.stderr)
    # Usage.
    for command in (["rulebase", "--help"], ["rulebase", "eval", "--help"]):
        require("Usage" in run(args, *command).stdout, command)
    run(args, "rulebase", expect_code=2)
    run(args, "rulebase", "eval", expect_code=2)


CHECKS = {
    "eval": check_eval,
    "show": check_show,
    "fll": check_fll,
    "curves": check_curves,
    "errors": check_errors,
}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--kurmetctl", required=True)
    p.add_argument("check", choices=sorted(CHECKS))
    args = p.parse_args()
    return run_check(CHECKS, args)


if __name__ == "__main__":
    sys.exit(main())
