#!/usr/bin/python3
"""A small lab script: connect to kurmetd, run a drop test, write its events as CSV.

    /usr/bin/python3 clients/python/kurmet_drop_to_csv.py --server 127.0.0.1:50051 \
        --height 0.6 --duration 3 --out drop_events.csv

Against a kurmetd started with --tls-cert/--tls-key and --auth-token-file, add --tls-ca
(the CA that signed its certificate, or the certificate itself) and --token-file.

It uses Debian's python3-grpcio and python3-protobuf, which belong to Debian's own
interpreter (/usr/bin/python3; another python3 may come first on PATH), and the stubs that
the build generates from proto/ with protoc and grpc_python_plugin into build/python
(--stubs, or the KURMET_PYTHON_STUBS environment variable; an installed copy of this script
finds them beside it, in PREFIX/share/kurmet/python).

Exit codes: 0 success, 1 an error from the server (code, ErrorInfo reason and message are
printed), 2 bad usage.
"""

import argparse
import csv
import os
import sys

# Installed (share/kurmet/python), the stubs are beside the script; in the source tree they
# are in build/python.
HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_STUBS = (HERE if os.path.isdir(os.path.join(HERE, "kurmet", "v1")) else
                 os.path.join(HERE, "..", "..", "build", "python"))


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--server", default="127.0.0.1:50051", help="kurmetd address HOST:PORT")
    p.add_argument("--height", type=float, help="torso height at release (m)")
    p.add_argument("--thigh-deg", type=float, help="thigh link angle (deg)")
    p.add_argument("--shank-deg", type=float, help="shank link angle (deg)")
    p.add_argument("--duration", type=float, help="robot time to run (s)")
    p.add_argument("--out", required=True, help="CSV file for the events")
    p.add_argument("--timeout", type=float, default=120.0, help="deadline of the call (s)")
    p.add_argument("--token-file", help="send the token in this file (kurmetd --auth-token-file)")
    p.add_argument("--tls-ca", help="connect with TLS, the server's certificate checked "
                                    "against this CA (PEM)")
    p.add_argument("--stubs", default=os.environ.get("KURMET_PYTHON_STUBS", DEFAULT_STUBS),
                   help="directory of the generated Python stubs (build/python, or beside an "
                        "installed script)")
    return p.parse_args()


def error_info(rpc_error):
    """The google.rpc.ErrorInfo that kurmetd puts in every error (AIP-193), or None."""
    from google.rpc import error_info_pb2, status_pb2
    for key, value in rpc_error.trailing_metadata() or ():
        if key == "grpc-status-details-bin":
            status = status_pb2.Status.FromString(value)
            for detail in status.details:
                info = error_info_pb2.ErrorInfo()
                if detail.Unpack(info):
                    return info
    return None


def connect(grpc, args):
    """The channel and the call metadata: TLS with --tls-ca, the Bearer token with --token-file
    (its content trimmed, as kurmetd reads it)."""
    metadata = ()
    if args.token_file:
        with open(args.token_file) as f:
            metadata = (("authorization", "Bearer " + f.read().strip()),)
    if args.tls_ca:
        with open(args.tls_ca, "rb") as f:
            credentials = grpc.ssl_channel_credentials(root_certificates=f.read())
        return grpc.secure_channel(args.server, credentials), metadata
    return grpc.insecure_channel(args.server), metadata


def main():
    args = parse_args()
    sys.path.insert(0, os.path.abspath(args.stubs))
    import grpc
    from kurmet.v1 import robot_service_pb2 as pb
    from kurmet.v1 import robot_service_pb2_grpc as pb_grpc

    # Only what was given: the server fills in the defaults (those of kurmet-sim drop).
    request = pb.RunSequenceRequest()
    request.spec.drop.SetInParent()  # the kind: a drop, even with every field at its default
    for field, value in (("torso_height_m", args.height), ("thigh_deg", args.thigh_deg),
                         ("shank_deg", args.shank_deg), ("duration_s", args.duration)):
        if value is not None:
            setattr(request.spec.drop, field, value)

    kinds = {pb.HOP_EVENT_KIND_TOUCHDOWN: "touchdown", pb.HOP_EVENT_KIND_LIFTOFF: "liftoff",
             pb.HOP_EVENT_KIND_TOF: "tof"}
    try:
        channel, metadata = connect(grpc, args)
    except OSError as e:
        print(f"kurmet_drop_to_csv: {e}", file=sys.stderr)
        return 2
    with channel:
        robot = pb_grpc.RobotServiceStub(channel)
        result = None
        operation = ""
        try:
            for update in robot.RunSequence(request, timeout=args.timeout, metadata=metadata):
                which = update.WhichOneof("update")
                if which == "operation":
                    operation = update.operation.name
                    print(f"drop started: {operation}", file=sys.stderr)
                elif which == "event":
                    e = update.event
                    print(f"  {kinds[e.kind]:<10} t = {e.t_s:.4f} s, torso at {e.torso_height_m:.4f} m",
                          file=sys.stderr)
                elif which == "result":
                    result = update.result
        except grpc.RpcError as e:
            info = error_info(e)
            reason = f" ({info.reason})" if info and info.reason else ""
            print(f"kurmet_drop_to_csv: {e.code().name}{reason}: {e.details()}", file=sys.stderr)
            return 1
    if result is None:
        print("kurmet_drop_to_csv: the server sent no result", file=sys.stderr)
        return 1
    with open(args.out, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["kind", "t_s", "torso_height_m"])
        for e in result.events:
            writer.writerow([kinds[e.kind], repr(e.t_s), repr(e.torso_height_m)])
    print(f"{len(result.events)} events written to {args.out}; settled torso height "
          f"{result.drop.settled_torso_height_m:.4f} m ({result.integrator})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
