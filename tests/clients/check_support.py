"""Shared by the command-line checks of tests/clients: a failed check and running one
named check (standard library only)."""

import sys


class CheckFailed(Exception):
    pass


def require(condition, message):
    if not condition:
        raise CheckFailed(message)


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
