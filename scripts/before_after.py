#!/usr/bin/env python3
"""Before/after, byte for byte (issue 26 item 8): run every subcommand of two `wip` binaries on
small representative arguments and compare what they print and write.

Usage:
  python3 scripts/before_after.py --before /tmp/before/wip --after build/analysis/wip \
      [--python-before DIR --python-after DIR] [--expect-differ CASE[:FILE] ...] \
      [--only REGEX] [--list] [--keep] [--jobs N]

Each case runs in WORK/before/CASE and WORK/after/CASE (relative output names, so that echoed
paths agree); its exit status, stdout, stderr and every file it writes must be the same bytes,
but for the wall times (MASKS). A Python module directory (one holding the package wip/, such as
build/python, or the package itself) adds the Python cases: each result's to_dict() as JSON.
One line per case: `same`, or `differs:` and what. Exit status 1 if a case differs that is not
on the --expect-differ list (CASE, or CASE:FILE for one file of it; FILE is exit, stdout,
stderr or a written file's name); a change made on purpose is listed there. The cases' grids
and budgets are small (seconds each); scripts/compare_numbers.py tells by how much two runs'
numbers differ where the bytes do."""
import argparse, json, os, re, shutil, subprocess, sys, tempfile
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROBOT = os.path.join(ROOT, "examples", "robot.toml")
LOG = os.path.join(ROOT, "examples", "robot_log.csv")
T1 = ["--threads", "1"]
# Wall times are the one thing two runs of the same binary print differently.
MASKS = [re.compile(rb'("(?:seconds|[a-z_]*_seconds)": )[-+0-9.eE]+'),  # JSON
         re.compile(rb'(per log, )[0-9.]+( s\))')]                         # identify's text
# tests/cli_test.cc's small study: every section of the report in seconds.
SMALL_STUDY = ('title = "small"\n[model]\npresets = ["paper"]\n[pid]\nmap_points = 5\n'
               '[tuning]\nenabled = false\n[soft]\ntau = 1000.0\n')
SUBCOMMANDS = ["simulate", "uneven", "equilibria", "separatrix", "basin", "sweep", "rh", "map",
               "tune", "cycle", "continue", "identify", "report", "derive"]
ROBOT_ARGS = ["--params", ROBOT]
TUNE = ["--objective", "decay", "--bound", "k1:1:3", "--bound", "k2:0:1", "--bound", "k3:0:0.3",
        "--global-evaluations", "10", "--local-evaluations", "10", "--history", "history.csv"]


def cli_cases():
    """(name, argv without the binary): from tests/cli_test.cc and the README, each in seconds."""
    c = [("help", ["--help"]), ("version", ["--version"])]
    c += [(f"{s}/help", [s, "--help"]) for s in SUBCOMMANDS]
    sim = ["simulate", "--tau", "20", "--dt-out", "0.5", "--out", "traj.csv", "--json"]
    soft = ["simulate", "--surface", "soft", "--alpha0", "-0.1", "--alpha-dot0", "-0.1", "--tau", "200",
            "--dt-out", "0.5", "--out", "traj.csv", "--json"]
    c += [("simulate/flat", sim), ("simulate/text", ["simulate", "--tau", "1"]),
          ("simulate/incline", sim + ["--surface", "incline", "--eps", "0.1"]),
          ("simulate/soft", soft), ("simulate/soft/tanh", soft + ["--method", "tanh"]),
          ("simulate/curve", sim + ["--surface", "curve", "--curve", "bumps:0.05,0.5"]),
          ("simulate/rk4-threshold", sim + ["--method", "rk4", "--threshold", "alpha:0.2:down"]),
          ("simulate/robot", ["simulate", *ROBOT_ARGS, "--k1", "6", "--alpha0", "0.1", "--tau", "5",
                              "--json"]),
          ("simulate/robot/soft", ["simulate", *ROBOT_ARGS, "--surface", "soft", "--nu", "0.1",
                                   "--tau", "50", "--json"])]
    eq = ["equilibria", "--out", "eq.csv", "--json"]
    c += [("equilibria/flat", eq), ("equilibria/text", ["equilibria"]),
          ("equilibria/incline", eq + ["--surface", "incline", "--eps", "0.2"]),
          ("equilibria/soft", eq + ["--surface", "soft", "--nu", "0.1"]),
          ("equilibria/soft/branch", ["equilibria", "--surface", "soft", "--nu", "0.5", "--k3", "0",
                                      "--branch", "1", "--json"]),
          ("equilibria/robot", ["equilibria", *ROBOT_ARGS, "--k3", "0", "--json"])]
    c += [("separatrix/flat", ["separatrix", "--out", "curve.csv", "--json"]),
          ("separatrix/incline", ["separatrix", "--surface", "incline", "--eps", "0.2", "--model",
                                  "physical-l", "--json"]),
          ("separatrix/robot", ["separatrix", *ROBOT_ARGS, "--json"])]
    basin = ["basin", "--grid", "12x10", "--tau", "50", *T1, "--out", "grid.csv", "--json"]
    c += [("basin/flat", basin), ("basin/scalar", basin + ["--engine", "scalar"]),
          ("basin/incline", basin + ["--surface", "incline", "--eps", "0.1"]),
          ("basin/soft", ["basin", "--surface", "soft", "--nu", "0.1", "--grid", "6x6", "--tau", "50",
                          *T1, "--json"]),
          ("basin/robot", ["basin", *ROBOT_ARGS, "--k1", "6", "--grid", "4x4", "--tau", "5", *T1,
                           "--json"])]
    sweep = ["sweep", "--steps", "6", *T1, "--out", "sweep.csv", "--json"]
    c += [("sweep/equilibria", sweep + ["--param", "k1", "--from", "0.5", "--to", "3"]),
          ("sweep/area", sweep + ["--param", "eps", "--from", "0", "--to", "0.3", "--quantity", "area"]),
          ("sweep/threshold", sweep + ["--param", "zeta", "--from", "5", "--to", "15", "--quantity",
                                       "threshold", "--surface", "incline", "--eps", "0.1"]),
          ("sweep/fold", ["sweep", "--steps", "8", *T1, "--json", "--param", "k1", "--from", "0.5",
                          "--to", "3", "--surface", "incline", "--eps", "0.02"]),
          ("sweep/soft", sweep + ["--param", "k1", "--from", "1", "--to", "3", "--surface", "soft"]),
          ("sweep/robot", ["sweep", *ROBOT_ARGS, "--param", "k1", "--from", "1", "--to", "2",
                           "--steps", "3", *T1, "--json"])]
    c += [("rh/flat", ["rh", "--out", "rh.csv", "--json"]), ("rh/text", ["rh"]),
          ("rh/k3", ["rh", "--k3", "0.45", "--json"]),
          ("rh/incline", ["rh", "--surface", "incline", "--eps", "0.1", "--model", "physical",
                          "--k1", "6", "--json"]),
          ("rh/soft", ["rh", "--surface", "soft", "--nu", "0.1", "--json"]),
          ("rh/robot", ["rh", *ROBOT_ARGS, "--json"])]
    c += [("map/spectral", ["map", "--x", "k2:0:1:12", "--y", "k3:0:1:10", *T1, "--out", "map.csv",
                            "--boundary-out", "boundary.csv", "--json"]),
          ("map/hurwitz", ["map", "--x", "k1:0.5:3:9", "--y", "k2:0:1:8", "--metric", "hurwitz", *T1,
                           "--json"]),
          ("map/basin-area", ["map", "--x", "k2:0:1:4", "--y", "k3:0:1:4", "--metric", "basin_area",
                              *T1, "--json"]),
          ("map/robot", ["map", *ROBOT_ARGS, "--x", "k2:0.5:2:6", "--y", "k3:0:1:5", *T1, "--json"])]
    c += [("tune/flat", ["tune", *TUNE, "--out", "tune.csv", "--json"]),
          ("tune/robot", ["tune", *ROBOT_ARGS, "--objective", "decay", "--bound", "k1:5:20",
                          "--bound", "k2:0.5:3", "--global-evaluations", "10", "--local-evaluations",
                          "10", "--history", "", "--json"])]
    c += [("cycle/soft", ["cycle", "--cycles", "1", *T1, "--out", "cycle.csv", "--json"]),
          ("cycle/noise", ["cycle", "--noise", "1e-6", "--runs", "2", "--noise-horizon", "900",
                           "--cycles", "1", *T1, "--json"]),
          ("cycle/robot", ["cycle", *ROBOT_ARGS, "--model", "paper", "--cycles", "1", *T1, "--json"])]
    c += [("continue/k3", ["continue", "--param", "k3", "--from", "0.05", "--to", "1", "--out",
                           "branch.csv", "--json"]),
          ("continue/eps", ["continue", "--model", "physical-l", "--k3", "0", "--k2", "0.05",
                            "--param", "eps", "--from", "0", "--to", "0.4", "--json"]),
          ("continue/hopf", ["continue", "--param", "k3", "--from", "0.01", "--to", "2", "--start",
                             "hopf", "--param2", "eps", "--from2", "0.4", "--to2", "0", "--json"]),
          ("continue/robot", ["continue", *ROBOT_ARGS, "--param", "k3", "--from", "0.05", "--to", "1",
                              "--json"])]
    c += [("uneven/curve", ["uneven", "--surface", "curve", "--curve", "bumps:0.05,0.5", "--tau", "50",
                            "--beta", "-10:10", "--out", "uneven.csv", "--json"]),
          ("uneven/physical", ["uneven", "--model", "physical", "--surface", "curve", "--curve",
                               "bumps:0.1,1", "--tau", "50", "--beta", "-5:5", "--json"])]
    c += [("identify/readme", ["identify", *ROBOT_ARGS, "--data", LOG, "--fit", "zeta,motor_gain",
                               "--out", "identified.toml", "--json"]),
          ("identify/text", ["identify", *ROBOT_ARGS, "--data", LOG, "--fit", "zeta"])]
    c += [("derive/check-paper", ["derive", "--check-paper", "--states", "20", "--latex", "derive.tex",
                                  "--json"]),
          ("derive/soft", ["derive", "--surface", "soft", "--states", "20", "--json"])]
    c += [("report/small", ["report", "--study", "small.toml", "--out", "rep", *T1, "--json"])]
    c += [("error/rho", ["simulate", "--rho", "-1", "--json"]),
          ("error/grid", ["basin", "--grid", "0x5", "--json"]),
          ("error/other-ground", ["separatrix", "--surface", "soft", "--nu", "0.1", "--json"]),
          ("error/unknown", ["foo"])]
    return c


# (name, function, keywords): python/tests/test_cli_equivalence.py's kind of call, and the robot.
PYTHON_CASES = [
    ("py/simulate", "simulate", dict(tau=20.0, dt_out=0.5)),
    ("py/simulate/soft", "simulate", dict(surface="soft", alpha0=-0.1, alpha_dot0=-0.1, tau=200.0)),
    ("py/simulate/robot", "simulate", dict(params=ROBOT, k1=6.0, alpha0=0.1, tau=5.0)),
    ("py/equilibria", "equilibria", dict(surface="incline", eps=0.2)),
    ("py/equilibria/soft", "equilibria", dict(surface="soft", nu=0.05)),
    ("py/equilibria/robot", "equilibria", dict(params=ROBOT, k3=0.0)),
    ("py/separatrix", "separatrix", dict(params=ROBOT)),
    ("py/basin", "basin", dict(grid=(12, 10), tau=50.0, threads=1)),
    ("py/basin/robot", "basin", dict(params=ROBOT, k1=6.0, grid=(4, 4), tau=5.0, threads=1)),
    ("py/sweep", "sweep", dict(param="eps", from_=0.0, to=0.3, steps=7, quantity="area")),
    ("py/sweep/robot", "sweep", dict(params=ROBOT, param="k1", from_=1.0, to=2.0, steps=3)),
    ("py/rh", "rh", dict(params=ROBOT)),
    ("py/map", "stability_map", dict(params=ROBOT, x="k2:0.5:2:6", y="k3:0:1:5")),
    ("py/tune", "tune", dict(params=ROBOT, objective="decay", bound=["k1:5:20", "k2:0.5:3"],
                             global_evaluations=10, local_evaluations=10)),
    ("py/cycle", "cycle", dict(params=ROBOT, model="paper", cycles=1)),
    ("py/continue", "continue_branch", dict(params=ROBOT, param="k3", from_=0.05, to=1.0)),
    ("py/identify", "identify", dict(params=ROBOT, data=LOG, fit="zeta,motor_gain")),
]
# Debian's interpreter, whose dist-packages hold NumPy, as python/CMakeLists.txt chooses it.
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
# Runs in a child python with the module on its path: one JSON line per case.
PYTHON_RUNNER = r"""
import json, sys, wip
def plain(o):
    return o.tolist() if hasattr(o, "tolist") else str(o)
for name, function, kwargs in json.loads(sys.argv[1]):
    try:
        out, status = getattr(wip, function)(**kwargs).to_dict(), "0"
    except Exception as e:
        out, status = {"error": type(e).__name__ + ": " + str(e)}, "raised"
    print(json.dumps({"case": name, "status": status, "result": out}, default=plain))
"""


def run_cli(binary, d, argv):
    """Runs one case in the fresh directory d; the run's exit status, stdout and stderr are
    written beside its files."""
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    if "small.toml" in argv:
        with open(os.path.join(d, "small.toml"), "w") as f:
            f.write(SMALL_STUDY)
    # argv[0] "wip" for both: the help's usage line names it.
    p = subprocess.run(["wip"] + argv, executable=binary, cwd=d, capture_output=True)
    for name, data in [("_exit", str(p.returncode).encode()), ("_stdout", p.stdout),
                       ("_stderr", p.stderr)]:
        with open(os.path.join(d, name), "wb") as f:
            f.write(data)


def run_python(module_dir, d, cases):
    """The Python cases with the module at module_dir: d/CASE/_stdout holds a case's to_dict()
    (or the exception it raised, and _exit "raised")."""
    os.makedirs(d, exist_ok=True)  # no CLI case may have made it (--only)
    if os.path.exists(os.path.join(module_dir, "__init__.py")):  # the package itself
        os.makedirs(os.path.join(d, "_path"), exist_ok=True)
        link = os.path.join(d, "_path", "wip")
        if not os.path.exists(link):
            os.symlink(os.path.abspath(module_dir), link)
        module_dir = os.path.join(d, "_path")
    env = dict(os.environ, PYTHONPATH=os.path.abspath(module_dir))
    spec = json.dumps([[n, f, k] for n, f, k in cases])
    p = subprocess.run([PYTHON, "-c", PYTHON_RUNNER, spec], cwd=d, env=env, capture_output=True)
    if p.returncode != 0:
        sys.exit(f"the Python cases failed with {module_dir}:\n{p.stderr.decode(errors='replace')}")
    for line in p.stdout.splitlines():
        row = json.loads(line)
        case_dir = os.path.join(d, row["case"].replace("/", "_"))
        os.makedirs(case_dir, exist_ok=True)
        # Keys sorted: to_dict() is a dict, compared as the CLI's JSON object is, whatever the order
        # its keys were inserted in.
        text = json.dumps(row["result"], indent=1, sort_keys=True)
        for name, data in [("_exit", row["status"]), ("_stdout", text)]:
            with open(os.path.join(case_dir, name), "w") as f:
                f.write(data)


def files(d):
    """Every file under d by its path relative to d (the case's outputs, and _exit, _stdout,
    _stderr)."""
    return sorted(os.path.relpath(os.path.join(p, f), d) for p, _, fs in os.walk(d) for f in fs)


def read(path):
    with open(path, "rb") as f:
        data = f.read()
    for mask in MASKS:
        data = mask.sub(rb"\1<seconds>", data)
    return data


def compare(db, da):
    """The names of the files that differ between two case directories (`exit`, `stdout`,
    `stderr` for the run itself), a file present on one side only included."""
    fb, fa = files(db), files(da)
    out = []
    for name in sorted(set(fb) | set(fa)):
        if name == "small.toml":  # the input of report/small
            continue
        if name not in fa:
            out.append(name.lstrip("_") + " (only before)")
        elif name not in fb:
            out.append(name.lstrip("_") + " (only after)")
        elif read(os.path.join(db, name)) != read(os.path.join(da, name)):
            out.append(name.lstrip("_"))
    return out


def expected(case, name, expect):
    """Whether file `name` of `case` is on the --expect-differ list (the case, or CASE:FILE)."""
    return case in expect or f"{case}:{name.split(' ')[0]}" in expect


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before", required=True, help="the wip binary before the change")
    ap.add_argument("--after", required=True, help="the wip binary after it")
    ap.add_argument("--python-before", help="a module directory (build/python) before the change")
    ap.add_argument("--python-after", help="the module directory after it")
    ap.add_argument("--expect-differ", action="append", default=[], metavar="CASE[:FILE]",
                    help="a case (or one file of it) that differs on purpose")
    ap.add_argument("--only", help="run only the cases whose name matches this regex")
    ap.add_argument("--list", action="store_true", help="print the cases and exit")
    ap.add_argument("--keep", action="store_true", help="keep the work directory")
    ap.add_argument("--jobs", type=int, default=1, help="cases run at once (default 1)")
    args = ap.parse_args()
    if bool(args.python_before) != bool(args.python_after):
        ap.error("--python-before and --python-after go together")
    cli = [c for c in cli_cases() if not args.only or re.search(args.only, c[0])]
    py = [c for c in PYTHON_CASES if args.python_before and (not args.only or re.search(args.only, c[0]))]
    if args.list:
        for name, argv in cli:
            print(f"{name:<24} wip {' '.join(argv)}")
        for name, function, kwargs in py:
            print(f"{name:<24} wip.{function}(**{kwargs})")
        return 0
    work = tempfile.mkdtemp(prefix="wip-before-after-")
    side = {"before": os.path.abspath(args.before), "after": os.path.abspath(args.after)}
    case_dir = lambda s, name: os.path.join(work, s, name.replace("/", "_"))
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        runs = [pool.submit(run_cli, side[s], case_dir(s, name), argv)
                for name, argv in cli for s in side]
        if py:
            modules = {"before": args.python_before, "after": args.python_after}
            runs += [pool.submit(run_python, modules[s], os.path.join(work, s), py) for s in side]
        for r in runs:
            r.result()
    unexpected = 0
    for name in [c[0] for c in cli] + [c[0] for c in py]:
        differ = compare(case_dir("before", name), case_dir("after", name))
        if not differ:
            status = read(os.path.join(case_dir("before", name), "_exit")).decode()
            print(f"{name:<24} same" + (f" (exit status {status} in both)" if status != "0" else ""))
            continue
        bad = [n for n in differ if not expected(name, n, args.expect_differ)]
        unexpected += bool(bad)
        note = "" if bad else " (expected)"
        print(f"{name:<24} differs{note}: {', '.join(differ)}")
    names = {c[0] for c in cli_cases() + PYTHON_CASES}
    stale = [e for e in args.expect_differ if e.split(":")[0] not in names]
    for e in stale:
        print(f"--expect-differ {e}: no such case")
    print(f"{len(cli) + len(py)} cases, {unexpected} differ unexpectedly"
          + (f"; work directory kept: {work}" if args.keep else ""))
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if unexpected or stale else 0


if __name__ == "__main__":
    sys.exit(main())
