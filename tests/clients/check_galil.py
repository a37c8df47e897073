#!/usr/bin/env python3
"""The Table 4.1 hop profile on the Galil link against the simulated robot (issue 12): the
same profile, rulebase and controllers through `kurmetd --robot galil://` on galil-emu and
through `kurmetctl --local` on the simulated robot, compared hop by hop.

The two robots differ where the link must: the Galil servoes at its own sample (488 us at
TM 500, the simulated robot at 1 ms), a tick is one contour segment (976.6 us, not 1 ms),
and a setpoint takes effect link.buffered_segments (3) ticks after it is written. So the
hops agree to a stated tolerance, not to the bit: every hop's TOF height within 1.5 cm and
velocity within 5 cm/s, no fall, every hop made.

usage: check_galil.py KURMETCTL KURMETD GALIL_EMU CONFIGS_DIR hop-agreement
"""

import argparse
import json
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from check_support import CheckFailed, require, run_check, run_command

HEIGHT_TOLERANCE_M = 0.015
VELOCITY_TOLERANCE_M_S = 0.05


def start_listening(cmd):
    """Starts a server that prints '... listening on HOST:PORT' first; (process, port)."""
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = p.stdout.readline()
    m = re.search(r"listening on [0-9.]+:(\d+)", line)
    if not m:
        p.kill()
        raise CheckFailed(f"{cmd[0]} did not start: {line!r} {p.stderr.read()}")
    return p, int(m.group(1))


def hop_agreement(args):
    profile = str(Path(args.configs) / "profiles" / "table-4-1.yaml")
    emulator, emu_port = start_listening([args.emu, "--listen", "127.0.0.1:0"])
    kurmetd = None
    try:
        with tempfile.TemporaryDirectory() as data_dir:
            kurmetd, port = start_listening([
                args.kurmetd, "--listen", "127.0.0.1:0", "--robot",
                f"galil://127.0.0.1:{emu_port}", "--galil-set",
                f"connection.udp_port={emu_port}", "--data-dir", data_dir])
            started = time.monotonic()
            galil = json.loads(run_command(
                [args.kurmetctl, "--server", f"127.0.0.1:{port}", "hop", "--profile", profile,
                 "--json"], timeout=300).stdout)
            print(f"the profile on galil-emu took {time.monotonic() - started:.1f} s")
    finally:
        if kurmetd:
            kurmetd.terminate()
            kurmetd.wait(30)
        emulator.terminate()
        emulator.wait(30)
    simulated = json.loads(run_command(
        [args.kurmetctl, "--local", "hop", "--profile", profile, "--json"]).stdout)
    require("hops" in galil, f"the Galil run has no hops: {galil}")
    require(len(galil["hops"]) == len(simulated["hops"]) == 30,
            f"{len(galil['hops'])} hops on the Galil, {len(simulated['hops'])} simulated; "
            "Table 4.1 has 30")
    worst_h = worst_v = 0.0
    for g, s in zip(galil["hops"], simulated["hops"]):
        dh = abs(g["height_m"] - s["height_m"])
        dv = abs(g["velocity_m_s"] - s["velocity_m_s"])
        worst_h, worst_v = max(worst_h, dh), max(worst_v, dv)
        require(dh <= HEIGHT_TOLERANCE_M and dv <= VELOCITY_TOLERANCE_M_S,
                f"hop {g['index']}: {g['height_m']:.4f} m, {g['velocity_m_s']:.4f} m/s on the "
                f"Galil against {s['height_m']:.4f} m, {s['velocity_m_s']:.4f} m/s simulated")
    print(f"largest differences: {worst_h * 100:.2f} cm, {worst_v * 100:.2f} cm/s")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("kurmetctl")
    parser.add_argument("kurmetd")
    parser.add_argument("emu")
    parser.add_argument("configs")
    parser.add_argument("check", choices=["hop-agreement"])
    return run_check({"hop-agreement": hop_agreement}, parser.parse_args())


if __name__ == "__main__":
    sys.exit(main())
