"""Checks of `cmake --install`, run by CTest (tests/install/CMakeLists.txt).

Usage: check_install.py --cmake CMAKE --build-dir DIR --source-dir DIR CHECK

Each check installs the build tree into a fresh temporary prefix (cmake --install BUILD
--prefix PREFIX; nothing else is copied into it) and runs the installed programs from a
working directory outside the source and build trees, with KURMET_CONFIG_DIR unset unless the
check sets it.

Checks:
  layout      the programs in PREFIX/bin, the configs in PREFIX/share/kurmet/configs (the
              same files as configs/), the Python example and its stubs in
              PREFIX/share/kurmet/python; no RPATH / RUNPATH, every shared library resolved
              and none from the source or build tree; no path of the source tree's or the
              build tree's configs anywhere in the programs (in a build without debug
              information or ASan, no path of either tree at all)
  installed   the programs use the INSTALLED configs: after gravity_m_s2 is edited in
              PREFIX/share/kurmet/configs/plant/kurmet.yaml, kurmet-sim drop, kurmetd (driven
              by kurmetctl status and drop), kurmetctl --local drop and the installed Python
              example give the drop of the build tree's kurmet-sim with --plant-set
              gravity_m_s2=<the edited value>, which differs from the nominal drop
  order       the lookup order: --config-dir beats $KURMET_CONFIG_DIR beats
              PREFIX/share/kurmet/configs, and --plant FILE beats all three, for kurmet-sim,
              kurmetd and kurmetctl --local
  not-found   a missing configs directory or file (from each of the three places) exits 2
              with a message naming the file, the path tried and the three places

Only the standard library is needed here; the Python example needs Debian's python3-grpcio.
"""

import argparse
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile

PLANT = os.path.join("plant", "kurmet.yaml")
DROP = ["drop", "--duration", "0.2", "--json"]
NOMINAL_GRAVITY = "9.81"


class CheckFailed(Exception):
    pass


def require(condition, message):
    if not condition:
        raise CheckFailed(message)


def run(cmd, expect_code=0, env=None, cwd=None, timeout=120):
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env, cwd=cwd)
    if expect_code is not None and proc.returncode != expect_code:
        raise CheckFailed(f"{' '.join(cmd)} exited {proc.returncode}, expected {expect_code}\n"
                          f"--- stdout\n{proc.stdout}--- stderr\n{proc.stderr}")
    return proc


def clean_env(**extra):
    """The caller's environment without anything of kurmet's, plus extra."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("KURMET_")}
    env.update(extra)
    return env


def inside(path, tree):
    path, tree = os.path.realpath(path), os.path.realpath(tree)
    return path == tree or path.startswith(tree + os.sep)


class Install:
    """The build tree installed into a fresh prefix, and a working directory, both outside
    the source and build trees."""

    def __init__(self, args):
        self.args = args
        self.root = os.path.realpath(tempfile.mkdtemp(prefix="kurmet-install-test-"))
        for tree in (args.source_dir, args.build_dir):
            require(not inside(self.root, tree), f"{self.root} is inside {tree}: set TMPDIR")
        self.prefix = os.path.join(self.root, "prefix")
        self.cwd = os.path.join(self.root, "cwd")
        os.mkdir(self.cwd)
        run([args.cmake, "--install", args.build_dir, "--prefix", self.prefix])
        self.bin = os.path.join(self.prefix, "bin")
        self.configs = os.path.join(self.prefix, "share", "kurmet", "configs")
        self.python = os.path.join(self.prefix, "share", "kurmet", "python")

    def program(self, name):
        return os.path.join(self.bin, name)

    def run(self, name, *command, expect_code=0, env=None):
        return run([self.program(name), *command], expect_code, env or clean_env(), self.cwd)

    def drop(self, name, *options, env=None):
        """The drop's JSON document from kurmet-sim or kurmetctl (options before "drop")."""
        return json.loads(self.run(name, *options, *DROP, env=env).stdout)

    def cleanup(self):
        shutil.rmtree(self.root, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.cleanup()


class Kurmetd:
    """The installed kurmetd on 127.0.0.1 port 0; stopped with SIGTERM, which must exit 0."""

    def __init__(self, install, *options, env=None):
        data_dir = tempfile.mkdtemp(prefix="data-", dir=install.root)
        self.log = open(os.path.join(data_dir, "kurmetd.log"), "w+")
        self.proc = subprocess.Popen(
            [install.program("kurmetd"), "--listen", "127.0.0.1:0", "--data-dir", data_dir,
             *options], stdout=subprocess.PIPE, stderr=self.log, text=True, cwd=install.cwd,
            env=env or clean_env())
        line = self.proc.stdout.readline()
        if "listening on" not in line:
            self.proc.wait(timeout=60)
            self.log.seek(0)
            raise CheckFailed(f"kurmetd did not start: {line!r}\n{self.log.read()}")
        self.address = line.strip().split()[-1]

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            code = self.proc.wait(timeout=60)
            self.log.seek(0)
            if exc[0] is None:
                require(code == 0, f"kurmetd exited {code} on SIGTERM:\n{self.log.read()}")


def reference_drop(args, gravity):
    """The build tree's kurmet-sim drop with gravity_m_s2 set on the command line."""
    sim = os.path.join(args.build_dir, "bin", "kurmet-sim")
    out = run([sim, *DROP, "--plant-set", f"gravity_m_s2={gravity}"], env=clean_env()).stdout
    return json.loads(out)


def config_with_gravity(source, destination_dir, gravity):
    """A configs directory whose plant/kurmet.yaml is source's with gravity_m_s2 changed."""
    with open(source) as f:
        text = f.read()
    edited, count = re.subn(r"^gravity_m_s2: *[0-9.]+", f"gravity_m_s2: {gravity}", text,
                            flags=re.M)
    require(count == 1, f"{source}: no gravity_m_s2 line to edit")
    os.makedirs(os.path.join(destination_dir, "plant"), exist_ok=True)
    with open(os.path.join(destination_dir, PLANT), "w") as f:
        f.write(edited)
    return destination_dir


def check_layout(args):
    with Install(args) as inst:
        programs = ["kurmetd", "kurmetctl", "kurmet-sim", "kurmet-worker", "galil-emu"]
        require(sorted(os.listdir(inst.bin)) == sorted(programs), os.listdir(inst.bin))
        source_configs = os.path.join(args.source_dir, "configs")
        for dirpath, _, files in os.walk(source_configs):
            for name in files:
                if not name.endswith(".yaml"):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, name), source_configs)
                installed = os.path.join(inst.configs, rel)
                require(os.path.isfile(installed), f"{rel} is not installed in {inst.configs}")
                with open(installed, "rb") as a, open(os.path.join(source_configs, rel), "rb") as b:
                    require(a.read() == b.read(), f"installed {rel} differs from configs/{rel}")
        for rel in ("kurmet_drop_to_csv.py", "kurmet/v1/robot_service_pb2.py",
                    "kurmet/v1/robot_service_pb2_grpc.py", "google/rpc/error_info_pb2.py"):
            require(os.path.isfile(os.path.join(inst.python, rel)), f"{rel} not in {inst.python}")
        require(os.access(os.path.join(inst.python, "kurmet_drop_to_csv.py"), os.X_OK),
                "the Python example is not executable")

        baked = [os.fsencode(os.path.realpath(p)) for p in
                 (source_configs, os.path.join(args.build_dir, "share"))]
        trees = [os.fsencode(os.path.realpath(p)) for p in (args.source_dir, args.build_dir)]
        for name in programs:
            path = inst.program(name)
            dynamic = run(["readelf", "-d", path]).stdout
            require("RPATH" not in dynamic and "RUNPATH" not in dynamic,
                    f"{name} carries a run path:\n{dynamic}")
            ldd = run(["ldd", path]).stdout
            require("not found" not in ldd, f"{name}: unresolved libraries:\n{ldd}")
            for line in ldd.splitlines():
                for tree in (args.source_dir, args.build_dir):
                    for token in line.split():
                        if token.startswith("/"):
                            require(not inside(token, tree), f"{name} loads {token} from {tree}")
            with open(path, "rb") as f:
                image = f.read()
            # Debug information and ASan's global descriptors name source files: such a
            # build is only checked for the configs' paths, a plain one for both trees'.
            sections = run(["readelf", "-S", "-W", path]).stdout
            plain = ".debug_info" not in sections and "libasan" not in ldd
            for p in baked + (trees if plain else []):
                require(p not in image, f"{name} contains the path {p.decode()}")
            # The programs start from the install alone.
            inst.run(name, "--help")


def check_installed(args):
    nominal = reference_drop(args, NOMINAL_GRAVITY)
    edited_gravity = "9.5"
    edited = reference_drop(args, edited_gravity)
    require(nominal != edited, "gravity_m_s2 does not change the drop: pick another key")
    with Install(args) as inst:
        require(inst.drop("kurmet-sim") == nominal, "the installed kurmet-sim's nominal drop")
        # Edit the installed file; no --plant-set from here on.
        installed_yaml = os.path.join(inst.configs, PLANT)
        config_with_gravity(installed_yaml, inst.configs, edited_gravity)

        got = inst.drop("kurmet-sim")
        require(got == edited, f"kurmet-sim ignores the installed config:\n{got}\nvs\n{edited}")
        got = inst.drop("kurmetctl", "--local")
        require(got == edited, f"kurmetctl --local ignores the installed config:\n{got}")
        with Kurmetd(inst) as kurmetd:
            status = json.loads(
                inst.run("kurmetctl", "--server", kurmetd.address, "--json", "status").stdout)
            require(status["backend"] == "sim" and status["motion_state"] == "idle", status)
            got = inst.drop("kurmetctl", "--server", kurmetd.address)
            require(got == edited, f"kurmetd ignores the installed config:\n{got}")

            # The installed Python example, with no --stubs: they are beside it.
            python = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
            out = os.path.join(inst.cwd, "events.csv")
            run([python, os.path.join(inst.python, "kurmet_drop_to_csv.py"), "--server",
                 kurmetd.address, "--duration", "0.2", "--out", out], env=clean_env(),
                cwd=inst.cwd)
            with open(out) as f:
                rows = list(csv.DictReader(f))
            got = [(r["kind"], float(r["t_s"]), float(r["torso_height_m"])) for r in rows]
            expected = [(e["kind"], e["t_s"], e["torso_height_m"]) for e in edited["events"]]
            require(got == expected, f"the Python example's events {got} vs {expected}")


def check_order(args):
    # The installed file is edited too, so that no other copy of the nominal plant passes.
    gravity = {"install": "9.3", "env": "9.0", "flag": "8.5", "plant": "8.0"}
    want = {k: reference_drop(args, g) for k, g in gravity.items()}
    results = [json.dumps(v, sort_keys=True) for v in want.values()]
    require(len(set(results)) == len(results), "the four gravities must give four drops")
    with Install(args) as inst:
        installed_yaml = os.path.join(inst.configs, PLANT)
        config_with_gravity(installed_yaml, inst.configs, gravity["install"])
        env_dir = config_with_gravity(installed_yaml, os.path.join(inst.root, "env-configs"),
                                      gravity["env"])
        flag_dir = config_with_gravity(installed_yaml, os.path.join(inst.root, "flag-configs"),
                                       gravity["flag"])
        plant_file = os.path.join(
            config_with_gravity(installed_yaml, os.path.join(inst.root, "plant-file"),
                                gravity["plant"]), PLANT)
        with_env = clean_env(KURMET_CONFIG_DIR=env_dir)
        # An empty variable counts as unset.
        cases = [
            ("install", [], clean_env()),
            ("install", [], clean_env(KURMET_CONFIG_DIR="")),
            ("env", [], with_env),
            ("flag", ["--config-dir", flag_dir], with_env),
            ("flag", ["--config-dir", flag_dir], clean_env()),
            ("plant", ["--config-dir", flag_dir, "--plant", plant_file], with_env),
        ]
        for expected, options, env in cases:
            where = f"{options} with KURMET_CONFIG_DIR={env.get('KURMET_CONFIG_DIR')}"
            got = json.loads(inst.run("kurmet-sim", *DROP, *options, env=env).stdout)
            require(got == want[expected], f"kurmet-sim drop {where}: not the {expected} config")
            got = inst.drop("kurmetctl", "--local", *options, env=env)
            require(got == want[expected],
                    f"kurmetctl --local drop {where}: not the {expected} config")
        for expected, options, env in cases[2:]:
            with Kurmetd(inst, *options, env=env) as kurmetd:
                got = inst.drop("kurmetctl", "--server", kurmetd.address)
            require(got == want[expected], f"kurmetd {options}: not the {expected} config")
        # A relative --config-dir is relative to the working directory.
        got = json.loads(inst.run("kurmet-sim", *DROP, "--config-dir",
                                  os.path.relpath(flag_dir, inst.cwd)).stdout)
        require(got == want["flag"], "relative --config-dir")


def check_not_found(args):
    with Install(args) as inst:
        empty = os.path.join(inst.root, "empty")
        os.mkdir(empty)
        missing = os.path.join(inst.root, "no-such-dir")
        # (options, env, the path that must be named as tried, the place that was used)
        cases = [
            (["--config-dir", missing], clean_env(KURMET_CONFIG_DIR=empty), missing,
             "--config-dir"),
            (["--config-dir", empty], clean_env(), os.path.join(empty, PLANT), "--config-dir"),
            ([], clean_env(KURMET_CONFIG_DIR=missing), missing, "$KURMET_CONFIG_DIR"),
            ([], clean_env(KURMET_CONFIG_DIR=empty), os.path.join(empty, PLANT),
             "$KURMET_CONFIG_DIR"),
        ]
        installed_yaml = os.path.join(inst.configs, PLANT)
        # Last, the install's own file and then its whole configs directory removed.
        cases.append(([], clean_env(), installed_yaml, "../share/kurmet/configs"))
        cases.append(([], clean_env(), inst.configs, "../share/kurmet/configs"))

        def check_message(text, tried, used, who):
            require(f"config file {PLANT} not found" in text, f"{who}: file not named:\n{text}")
            require(f"{tried} does not exist" in text, f"{who}: {tried} not named:\n{text}")
            for place in ("--config-dir", "$KURMET_CONFIG_DIR",
                          "../share/kurmet/configs from the program's directory"):
                require(place in text, f"{who}: the place {place} not named:\n{text}")
            line = [ln for ln in text.splitlines() if used in ln and "(used)" in ln]
            require(len(line) == 1, f"{who}: {used} not marked as used:\n{text}")
            require(inst.configs in text, f"{who}: the install's directory not named:\n{text}")

        for i, (options, env, tried, used) in enumerate(cases):
            if i == len(cases) - 2:
                os.remove(installed_yaml)
            if i == len(cases) - 1:
                shutil.rmtree(inst.configs)
            for who, command in (("kurmet-sim", [*DROP, *options]),
                                 ("kurmet-sim bench", ["bench", "--min-seconds", "0", *options]),
                                 ("kurmetctl", ["--local", *options, "status"]),
                                 ("kurmetd", ["--listen", "127.0.0.1:0", *options])):
                name = who.split()[0]
                proc = inst.run(name, *command, expect_code=2, env=env)
                check_message(proc.stderr, tried, used, f"{who} {options}")
            # An explicit --plant FILE needs no configs directory at all.
            plant_file = os.path.join(args.source_dir, "configs", PLANT)
            inst.run("kurmet-sim", *DROP, *options, "--plant", plant_file, env=env)


CHECKS = {
    "layout": check_layout,
    "installed": check_installed,
    "order": check_order,
    "not-found": check_not_found,
}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--cmake", required=True)
    p.add_argument("--build-dir", required=True)
    p.add_argument("--source-dir", required=True)
    p.add_argument("check", choices=sorted(CHECKS))
    args = p.parse_args()
    try:
        CHECKS[args.check](args)
    except CheckFailed as e:
        print(f"check_install.py {args.check}: FAILED\n{e}", file=sys.stderr)
        return 1
    print(f"check_install.py {args.check}: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
