"""Shared by the command-line checks of tests/clients: a failed check, running a command
that must exit with a given code, a temporary directory, and running one named check
(standard library only)."""

import atexit
import shutil
import subprocess
import sys
import tempfile


class CheckFailed(Exception):
    pass


def require(condition, message):
    if not condition:
        raise CheckFailed(message)


def run_command(cmd, expect_code=0, timeout=120):
    """Runs cmd; its CompletedProcess (text output), or CheckFailed naming the command, its
    exit code and output if that is not expect_code."""
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    require(p.returncode == expect_code,
            f"{' '.join(cmd)} exited {p.returncode}, expected {expect_code}:\n"
            f"{p.stdout}\n{p.stderr}")
    return p


def temporary_directory(prefix):
    """A new directory under the system's temporary directory, removed with everything in it
    when the check's process exits, so that runs leave nothing behind in /tmp."""
    path = tempfile.mkdtemp(prefix=prefix)
    atexit.register(shutil.rmtree, path, ignore_errors=True)
    return path


def run_check(checks, args):
    """Runs checks[args.check](args): prints "ok NAME" and returns 0, or prints
    "FAILED NAME: why" on stderr and returns 1."""
    try:
        checks[args.check](args)
    except CheckFailed as e:
        print(f"FAILED {args.check}: {e}", file=sys.stderr)
        return 1
    print(f"ok {args.check}")
    return 0
