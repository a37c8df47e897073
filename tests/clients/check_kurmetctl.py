"""Checks of kurmetctl and the Python lab example, run by CTest (tests/clients/CMakeLists.txt)
against a real kurmetd started on a free port (127.0.0.1:0; kurmetd prints the port).

Usage: check_kurmetctl.py --bin DIR --python-example FILE --stubs DIR CHECK

Checks:
  local-vs-server   kurmetctl --local drop --json and kurmetctl --server drop --json print
                    identical JSON, identical to kurmet-sim drop --json; the same for
                    scripted-hop
  drop-csv          kurmetctl drop --csv writes the file kurmet-sim drop --csv writes
  exit-codes        --help on every command (0), bad usage (2), an error from the server (1,
                    with its code, reason and message), no server (1)
  status-stop       status / stop / health / operations as JSON, over TCP and --local
  stop-mid-drop     kurmetctl stop ends a running drop: the drop exits 1 with CANCELLED
                    (STOPPED), the robot is idle
  telemetry         kurmetctl telemetry --csv records a drop and ends cleanly on SIGINT
  python-example    clients/python/kurmet_drop_to_csv.py writes the drop's events as CSV,
                    the same events as kurmet-sim, and reports server errors with exit 1
  security          against kurmetd with TLS (a certificate made by openssl here) and a
                    token: kurmetctl --tls-ca --token-file drops and stops, without the token
                    a drop is UNAUTHENTICATED (exit 1), without --tls-ca nothing connects,
                    a missing token file is bad usage (exit 2); the Python example the same

Only the standard library is needed here; the example itself needs Debian's python3-grpcio.
"""

import argparse
import csv
import json
import os
import signal
import subprocess
import sys
import time

from check_support import CheckFailed, require, run_check, temporary_directory


class Kurmetd:
    """kurmetd on 127.0.0.1 port 0; stopped with SIGTERM, which must exit 0."""

    def __init__(self, bin_dir, *args):
        self.data_dir = temporary_directory("kurmet-ctl-test-")
        self.log = open(os.path.join(self.data_dir, "kurmetd.log"), "w+")
        self.proc = subprocess.Popen(
            [os.path.join(bin_dir, "kurmetd"), "--listen", "127.0.0.1:0", "--data-dir",
             self.data_dir, *args], stdout=subprocess.PIPE, stderr=self.log, text=True)
        line = self.proc.stdout.readline()
        require("listening on" in line, f"kurmetd did not start: {line!r}")
        self.address = line.strip().split()[-1]

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        code = self.proc.wait(timeout=60)
        self.log.seek(0)
        require(code == 0, f"kurmetd exited {code} on SIGTERM; log:\n{self.log.read()}")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.proc.poll() is None:
            if exc[0] is None:
                self.stop()
            else:
                self.proc.kill()
                self.proc.wait()


def run(cmd, expect_code=0, timeout=300):
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if expect_code is not None and proc.returncode != expect_code:
        raise CheckFailed(f"{' '.join(cmd)} exited {proc.returncode}, expected {expect_code}\n"
                          f"--- stdout\n{proc.stdout}--- stderr\n{proc.stderr}")
    return proc


def ctl(args, *command, expect_code=0):
    return run([os.path.join(args.bin, "kurmetctl"), *command], expect_code)


def sim(args, *command):
    return run([os.path.join(args.bin, "kurmet-sim"), *command])


def check_local_vs_server(args):
    drop = ["drop", "--json", "--duration", "1.2", "--height", "0.58", "--thigh-deg", "-12"]
    local = ctl(args, "--local", *drop).stdout
    with Kurmetd(args.bin) as kurmetd:
        remote = ctl(args, "--server", kurmetd.address, *drop).stdout
    reference = sim(args, "drop", "--json", "--duration", "1.2", "--height", "0.58",
                    "--thigh-deg", "-12").stdout
    require(local == remote, f"--local and --server differ:\n{local}\n---\n{remote}")
    require(local == reference, f"kurmetctl and kurmet-sim differ:\n{local}\n---\n{reference}")
    doc = json.loads(local)
    require(set(doc) == {"kind", "spec", "events", "duration_s", "integrator",
                         "settled_torso_height_m"}, f"keys: {set(doc)}")
    require(doc["kind"] == "drop" and doc["spec"]["torso_height_m"] == 0.58, doc)
    require(len(doc["events"]) >= 3, "the drop must hop")
    # Every kind takes the same path: the scripted hop too.
    hop = ["scripted-hop", "--json", "--hold", "0.05"]
    local = ctl(args, "--local", *hop).stdout
    reference = sim(args, *hop).stdout
    require(local == reference, f"scripted-hop: kurmetctl and kurmet-sim differ:\n{local}\n---\n"
            f"{reference}")
    doc = json.loads(local)
    require(doc["kind"] == "scripted_hop" and doc["spec"]["hold_s"] == 0.05, doc)
    require(doc["hop_tof_height_m"] > 0.6, f"the scripted hop must rise above its release: {doc}")


def check_drop_csv(args):
    tmp = temporary_directory("kurmet-ctl-csv-")
    ours, theirs = os.path.join(tmp, "ctl.csv"), os.path.join(tmp, "sim.csv")
    with Kurmetd(args.bin) as kurmetd:
        ctl(args, "--server", kurmetd.address, "drop", "--duration", "0.3", "--csv", ours)
    sim(args, "drop", "--duration", "0.3", "--csv", theirs)
    a, b = open(ours).read(), open(theirs).read()
    require(a.count("\n") == 302, f"expected a header and 301 rows, got {a.count(chr(10))} lines")
    require(a == b, "kurmetctl drop --csv differs from kurmet-sim drop --csv")


def check_exit_codes(args):
    for command in ([], ["status"], ["health"], ["drop"], ["scripted-hop"], ["telemetry"], ["stop"],
                    ["operations"]):
        out = ctl(args, *command, "--help").stdout
        require("Usage" in out or "usage" in out.lower(), f"kurmetctl {command} --help: {out}")
    ctl(args, "--no-such-option", "status", expect_code=2)
    ctl(args, "drop", "--height", "abc", expect_code=2)
    ctl(args, expect_code=2)  # no command
    ctl(args, "--local", "--plant-set", "foot.radius_m=-1", "status", expect_code=2)
    bad = ctl(args, "--local", "drop", "--height", "nan", expect_code=1)
    require("INVALID_ARGUMENT (FIELD_OUT_OF_RANGE)" in bad.stderr and "torso_height_m" in bad.stderr
            and "allowed range" in bad.stderr, f"server error not reported: {bad.stderr}")
    bad = ctl(args, "--local", "--json", "drop", "--duration", "-1", expect_code=1)
    error = json.loads(bad.stdout)["error"]
    require(error["code"] == "INVALID_ARGUMENT"
            and error["metadata"]["field"] == "spec.drop.duration_s", f"JSON error: {error}")
    # No server at this address (port 1 on loopback is never kurmetd).
    down = ctl(args, "--server", "127.0.0.1:1", "--timeout", "5", "status", expect_code=1)
    require("UNAVAILABLE" in down.stderr, down.stderr)


def check_status_stop(args):
    with Kurmetd(args.bin) as kurmetd:
        server = ["--server", kurmetd.address, "--json"]
        for target in (server, ["--local", "--json"]):
            status = json.loads(ctl(args, *target, "status").stdout)
            require(status["backend"] == "sim" and status["motion_state"] == "idle", status)
            require(status["current_sequence"] is None and status["last_fault"] is None, status)
            stop = json.loads(ctl(args, *target, "stop").stdout)
            require(stop == {"was_running": False, "operation": "", "motors_off": False}, stop)
            # An emergency stop on the simulated robot: nothing to turn off, it holds.
            estop = json.loads(ctl(args, *target, "stop", "--estop").stdout)
            require(estop == {"was_running": False, "operation": "", "motors_off": False}, estop)
            health = json.loads(ctl(args, *target, "health").stdout)
            require(health["status"] == "SERVING", health)
        ctl(args, "--server", kurmetd.address, "drop", "--duration", "0.05")
        listed = json.loads(ctl(args, *server, "operations").stdout)
        require(len(listed["operations"]) == 1, listed)
        name = listed["operations"][0]["name"]
        one = json.loads(ctl(args, *server, "operations", name, "--wait").stdout)
        require(one["done"] is True and "response" in one, one)
        missing = ctl(args, *server, "operations", "operations/drop-99", expect_code=1)
        require("NOT_FOUND (OPERATION_NOT_FOUND)" in missing.stderr, missing.stderr)


def wait_running(args, address):
    for _ in range(600):
        status = json.loads(ctl(args, "--server", address, "--json", "status").stdout)
        if status["motion_state"] == "running" and status["current_sequence"]["t_s"] > 0.2:
            return status
        time.sleep(0.01)
    raise CheckFailed("the drop never ran")


def check_stop_mid_drop(args):
    with Kurmetd(args.bin, "--realtime") as kurmetd:
        drop = subprocess.Popen([os.path.join(args.bin, "kurmetctl"), "--server", kurmetd.address,
                                 "drop", "--duration", "5"], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        wait_running(args, kurmetd.address)
        out = ctl(args, "--server", kurmetd.address, "stop").stdout
        require(out.startswith("stopped operations/drop-"), out)
        _, err = drop.communicate(timeout=60)
        require(drop.returncode == 1, f"drop exited {drop.returncode}")
        require("CANCELLED (STOPPED)" in err, err)
        status = json.loads(ctl(args, "--server", kurmetd.address, "--json", "status").stdout)
        require(status["motion_state"] == "idle", status)


def check_telemetry(args):
    path = os.path.join(temporary_directory("kurmet-ctl-tel-"), "telemetry.csv")
    with Kurmetd(args.bin, "--realtime") as kurmetd:
        telemetry = subprocess.Popen(
            [os.path.join(args.bin, "kurmetctl"), "--server", kurmetd.address, "telemetry",
             "--rate-hz", "100", "--csv", path], stderr=subprocess.PIPE, text=True)
        # kurmetctl writes the header once the server has subscribed the stream.
        for _ in range(3000):
            if os.path.exists(path) and os.path.getsize(path) > 0:
                break
            time.sleep(0.01)
        require(os.path.getsize(path) > 0, "the telemetry stream was never set up")
        ctl(args, "--server", kurmetd.address, "drop", "--duration", "0.5")
        time.sleep(0.3)
        telemetry.send_signal(signal.SIGINT)
        _, err = telemetry.communicate(timeout=60)
        require(telemetry.returncode == 0, f"telemetry exited {telemetry.returncode}: {err}")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    require(rows and rows[0]["operation"].startswith("operations/drop-"), "no samples")
    # 0.5 s of drop plus the 0.1 s hold are not recorded: only the drop ran its whole time,
    # sampled every 10 ms: 50 or 51 rows.
    require(50 <= len(rows) <= 51, f"{len(rows)} rows")
    require(all(r["motors_holding"] == "0" for r in rows), "a finished drop does not hold")
    times = [float(r["t_s"]) for r in rows]
    require(all(abs(b - a - 0.01) < 1e-9 for a, b in zip(times, times[1:])), "not every 10 ms")


def check_python_example(args):
    out = os.path.join(temporary_directory("kurmet-py-"), "events.csv")
    python = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
    example = [python, args.python_example, "--stubs", args.stubs]
    with Kurmetd(args.bin) as kurmetd:
        run([*example, "--server", kurmetd.address, "--duration", "1.5", "--out", out])
        bad = run([*example, "--server", kurmetd.address, "--height", "nan", "--out", out + ".x"],
                  expect_code=1)
    require("INVALID_ARGUMENT (FIELD_OUT_OF_RANGE)" in bad.stderr and "torso_height_m" in bad.stderr,
            bad.stderr)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    reference = json.loads(sim(args, "drop", "--json", "--duration", "1.5").stdout)["events"]
    require(len(rows) == len(reference) >= 3, f"{len(rows)} events, expected {len(reference)}")
    for row, want in zip(rows, reference):
        require(row["kind"] == want["kind"], f"{row} vs {want}")
        require(float(row["t_s"]) == want["t_s"], f"{row} vs {want}")
        require(float(row["torso_height_m"]) == want["torso_height_m"], f"{row} vs {want}")


def check_security(args):
    tmp = temporary_directory("kurmet-ctl-security-")
    cert, key = os.path.join(tmp, "server.crt"), os.path.join(tmp, "server.key")
    run(["openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1",
         "-nodes", "-days", "1", "-subj", "/CN=localhost", "-addext",
         "subjectAltName=DNS:localhost,IP:127.0.0.1", "-keyout", key, "-out", cert])
    token, wrong = os.path.join(tmp, "token"), os.path.join(tmp, "wrong")
    for path, text in ((token, "ctl-test-token-5b1e\n"), (wrong, "not-it\n")):
        with open(path, "w") as f:
            f.write(text)
        os.chmod(path, 0o600)
    with Kurmetd(args.bin, "--tls-cert", cert, "--tls-key", key, "--auth-token-file",
                 token) as kurmetd:
        tls = ["--server", kurmetd.address, "--tls-ca", cert]
        drop = json.loads(ctl(args, *tls, "--token-file", token, "--json", "drop", "--duration",
                              "0.1").stdout)
        require(drop["kind"] == "drop" and drop["duration_s"] == 0.1, drop)
        stop = json.loads(ctl(args, *tls, "--token-file", token, "--json", "stop").stdout)
        require(stop["was_running"] is False, stop)
        status = json.loads(ctl(args, *tls, "--json", "status").stdout)  # read-only: open
        require(status["motion_state"] == "idle", status)
        for command, reason in ((["drop"], "TOKEN_MISSING"),
                                (["--token-file", wrong, "stop"], "TOKEN_INVALID")):
            refused = ctl(args, *tls, *command, expect_code=1)
            require(f"UNAUTHENTICATED ({reason})" in refused.stderr, refused.stderr)
        plain = ctl(args, "--server", kurmetd.address, "--token-file", token, "--timeout", "5",
                    "status", expect_code=1)
        require("UNAVAILABLE" in plain.stderr, plain.stderr)
        missing = ctl(args, *tls, "--token-file", os.path.join(tmp, "none"), "status",
                      expect_code=2)
        require(os.path.join(tmp, "none") in missing.stderr, missing.stderr)

        out = os.path.join(tmp, "events.csv")
        python = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
        example = [python, args.python_example, "--stubs", args.stubs, "--server",
                   kurmetd.address, "--tls-ca", cert, "--duration", "0.3"]
        run([*example, "--token-file", token, "--out", out])
        with open(out) as f:
            require(len(list(csv.DictReader(f))) >= 1, "no events written")
        refused = run([*example, "--out", out + ".x"], expect_code=1)
        require("UNAUTHENTICATED (TOKEN_MISSING)" in refused.stderr, refused.stderr)


CHECKS = {
    "local-vs-server": check_local_vs_server,
    "drop-csv": check_drop_csv,
    "exit-codes": check_exit_codes,
    "status-stop": check_status_stop,
    "stop-mid-drop": check_stop_mid_drop,
    "telemetry": check_telemetry,
    "python-example": check_python_example,
    "security": check_security,
}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("--python-example", required=True)
    p.add_argument("--stubs", required=True)
    p.add_argument("check", choices=sorted(CHECKS))
    args = p.parse_args()
    return run_check(CHECKS, args)


if __name__ == "__main__":
    sys.exit(main())
