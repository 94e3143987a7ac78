#!/usr/bin/env python3
"""Before/after check of the `wip` CLI (issue 13): run a fixed set of cases with two
binaries and compare every number they print or write, within tolerances. (Was
before_after.py; that name is now the byte-for-byte check of issue 26. This one says by how much
the numbers move where a change is meant to move them.)

Usage:
  python3 scripts/compare_numbers.py --before /tmp/before/wip --after build/analysis/wip \
      [--work DIR] [--keep] [--jobs 1|2] [--only REGEX] [--list] \
      [--cause PATTERN=TEXT ...] [--exclude PATTERN ...]

Cases: every subcommand on every preset (paper, physical, physical-l) and every ground it
accepts (flat, incline --eps 0.1, soft --nu 0.1, curve --curve bumps:0.05,0.5), with --json on
stdout and --out (and --boundary-out, --history, --latex) to files in a per-case directory;
a few method/event/objective variants; each subcommand once on the grounds it does not list
(mostly refusals, which must fail alike); two bad values; and `wip report --out rep --json`.
`--list` prints them all.  Grids and budgets are small; `--threads 1` where
a subcommand takes it, and at most two processes run at once (--jobs).  Each case runs in
WORK/before/CASE and WORK/after/CASE with relative output names, so echoed paths agree.

Comparison: stdout is parsed as JSON and walked in parallel with the other side; CSV files
are compared cell by cell (comment lines '#' and the header row as text); .tex files, other
text and stderr line by line, the numbers inside a differing line compared numerically.
Every differing value gets a key CASE:FILE:PATH (PATH: JSON path, CSV column[row label]
where the label is the row's first cell when it is text, else the row index; Lnnn plus the
line's text for text files), and a class:
  identical   equal text / equal value                              (not listed)
  <=1e-12     |a-b| <= 1e-12 max(|a|,|b|), or |a-b| <= 1e-15 (a value that is zero but for
              rounding): the root/area level; allowed everywhere
  <=tol       |a-b| <= 1e-6 max(1,|a|,|b|) where the key matches INTEGRATION (trajectories,
              events, periods, ...): within the integration tolerance
  <=print     a number printed with fewer than 15 digits (both sides alike) that differs by
              at most one unit of its last printed digit: a rounding flip of the printout
  format      same value, different spelling (1 vs 1.0)
  work        a work counter (steps, rhs_evaluations, ...): listed, never fails
  excluded    keys matching EXCLUDE (messages, timings, version; --exclude): counted only
  explained   a DIFFERENT field whose key matches a CAUSES entry marked EXPLAINED: a change
              of the computation made on purpose, argued in CAUSES; listed, does not fail
  DIFFERENT   anything else, a missing/extra key, file or row, different text
A JSON stdout whose values all agree but whose bytes differ (layout, number spelling) gets one
`format` row.  The table shows one row per field and class, array and row indices folded to
[*] (the worst cell shown, "+N like it"); every single value is in WORK/differences.tsv.
Causes: CAUSES below and --cause PATTERN=TEXT (regexes searched in the key; --cause first)
are printed beside each difference.
Verdict: `VERDICT: identical` (no difference but excluded ones), `VERDICT: equivalent (N
fields within tolerance: ...)`, or `VERDICT: DIFFERENT (N fields)`.  Exit status 1 for
DIFFERENT, which includes a case whose exit status differs, or that fails in both with a
different stderr; a case failing in both alike is listed and is fine.
"""
import argparse, csv, difflib, io, json, math, os, re, shutil, subprocess, sys, tempfile, time
from concurrent.futures import ThreadPoolExecutor

PRESETS = ["paper", "physical", "physical-l"]
GROUNDS = {"flat": [], "incline": ["--eps", "0.1"], "soft": ["--nu", "0.1"],
           "curve": ["--curve", "bumps:0.05,0.5"]}
T1 = ["--threads", "1"]

ROOT_REL, ROOT_ABS, INTEG_TOL = 1e-12, 1e-15, 1e-6

# Keys whose values come from an integrated trajectory (regex, searched in CASE:FILE:PATH).
INTEGRATION = [
    r"^(simulate|cycle)/",                       # every value of a trajectory or cycle
    r"^map/[^:]*/basin_area:",                   # basin areas of a map
    r"^tune/[^:]*/(ise|basin|robust):",          # objectives that integrate
    r"[.:\[](tau|time|period|half_period|stick_dwell|dwell|switch_times?|first_stick_entry|"
    r"first_switch|amplitude|contraction|state|trajectory|agreement|area_trajectory|"
    r"level_drift|simulated_deviation|noise)\b",
    r"^report:rep/(flat-trajectories|incline-caught|soft-pd|soft-pid|soft-pid-zoom|"
    r"soft-cycle|soft-cycle-summary|tuning)\.csv:",
    r"^report:rep/key-numbers\.csv:value\[(soft_|tune_)",
    r"^report:stdout:key_numbers\.(soft_|tune_)",
    r"^report:rep/presets-compared\.csv:soft_period",
    r"^report:rep/claims\.csv:evidence\[(soft_pd|beta_linear|a_plus|switching_random|pid_soft|"
    r"loop_bounds_caught)\]",
    r"^report:rep/report\.tex:L\d+ (.*(soft|stick|cycle|period|dwell|switch|trajector|caught|"
    r"\\tau|settles)|(decay|ise) &)",
]
WORK = [r"[.:](steps|rejected|rhs_evaluations|function_evaluations|evaluations|iterations|"
        r"cells)(\[[^]]*\])?$"]
EXCLUDE = [
    r"[.:](message|pdf_message|seconds|elapsed|wall|wall_s|wip_version|version)(\[|$)",
    # fields the trust and reliability issues change on purpose: add them here or --exclude
]
# (regex searched in the key, cause): printed beside each difference. A DIFFERENT field whose
# key matches an EXPLAINED cause is classed `explained`: a change of the computation, made on
# purpose and argued here, that the verdict lists but does not fail on.
CAUSES = [
    (r"^equilibria/[^:]*:(eq\.csv:enclosure_(lo|hi)|stdout:equilibria\[\d+\]\.enclosure)",
     "EXPLAINED: the certifying enclosure of a root at alpha = 0 comes from the one "
     "StationaryFunction on SecondOrder<Interval> (G', G'' by forward differentiation, not the "
     "hand-written closed forms): a tighter interval-Newton enclosure, the root and its proof unchanged"),
    (r"^(separatrix/[^:]*:curve\.csv|report:rep/(flat-separatrix|incline-loop|incline-other)\.csv)"
     r":alpha_dot",
     "EXPLAINED: level-set speed sqrt((E_s - V)/K) next to a saddle or turning point, where w ~ 1e-8 "
     "to 1e-10: the saddle moved by an ulp (Newton polish on the exact slope of the one G), E_s by "
     "rounding, so alpha' moves by < 1e-10 absolute; the turning point is now exactly 0"),
    (r"^sweep/physical-l/[^:]*/threshold:.*eps_max",
     "EXPLAINED: at k1 = 1 the fold in eps is at +-0.0050357 (flat ground is mirror-symmetric, "
     "G(-a; -e) = -G(a; e)); the baseline reported the mirror image, outside the scanned range "
     "[0, pi/2), and FindFolds now reflects it back: the positive eps_max"),
    (r"^derive/",
     "EXPLAINED: proofs added: on every straight ground StationaryFunction G = a alpha'' with "
     "StationaryTaylor G' and G''; on every ground the blocked wheel (StickAlphaDdot, "
     "BlockedWheelFunction g with BlockedWheelTaylor g', g''); on flat and soft ground the "
     "stick-slip law (StickFriction, StickFrictionRate; on soft ground the rest rule: the holding "
     "sgn = f/nu, s beta'' = (s f - nu)/D on each slip branch, ModeAtRest at random states); the "
     "checks after them move (arrays compare by index)"),
    (r"^report:(rep/derivation-checks\.csv|stdout:key_numbers\.symbolic_checks|"
     r"rep/key-numbers\.csv:value\[symbolic_checks|rep/report\.tex:L\d+[+-]? .*(Stationary|StickAlphaDdot|"
     r"BlockedWheel|StickFriction|checks))",
     "EXPLAINED: the report's derivation section lists the new proofs of the stationary "
     "function, of the blocked wheel and (flat ground) of the stick friction and its rate per "
     "preset and ground, and counts them"),
    (r"^equilibria/[^:]*/soft:stdout:blocked_wheel\[\d+\]\.required_friction",
     "the blocked wheel's friction is |c_b (h0 + k1 alpha)|, the rest torque of the proved "
     "BlockedWheelFunction: the same value to an ulp"),
    (r"^uneven/[^:]*:stdout:(rest_points\[\d+\]\.enclosure|tilt_enclosures)",
     "EXPLAINED: the tilts' enclosures come from the one BlockedWheelFunction on "
     "SecondOrder<Interval> (g', g'' by forward differentiation, not the hand-written closed forms): "
     "a different interval-Newton enclosure of the same certified root"),
    (r"/other-ground:stderr:L1",
     "EXPLAINED: the model options are resolved by the library's one Resolve (model_choice.h), "
     "shared with Python: another ground's parameter is refused as \"surface = 'soft' does not use "
     "it: allowed only with surface = 'incline'\" (was \"--surface soft\"), the same field and range"),
    (r"^(separatrix/|report:rep/incline-caught)", "the saddle moved by an ulp (Newton polish on "
     "the exact slope): the traced manifold starts 1e-16 away"),
]
ORDER = ["DIFFERENT", "explained", "<=tol", "<=print", "<=1e-12", "format", "work"]
NUM = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
MASKS = [(re.compile(r"\bwip \d+\.\d+\.\d+\S*"), "wip <version>"),
         (re.compile(r"\b\d+(\.\d+)? s\b"), "<seconds> s")]


def cases():
    """(id, argv) for every case; argv excludes the binary."""
    out = []
    def add(cid, *argv):
        out.append((cid, [str(a) for a in argv]))
    accepts = {"simulate": ["flat", "incline", "soft", "curve"], "equilibria": ["flat", "incline", "soft"],
               "separatrix": ["flat", "incline"], "basin": ["flat", "incline", "soft"],
               "sweep": ["flat", "incline", "soft"], "rh": ["flat", "incline", "soft"],
               "map": ["flat", "incline", "soft"], "tune": ["flat", "incline", "soft", "curve"],
               "cycle": ["soft"], "uneven": ["curve"], "derive": ["flat", "incline", "soft", "curve"]}
    base = {"simulate": ["--tau", 20, "--dt-out", 0.05, "--out", "traj.csv"],
            "equilibria": ["--out", "eq.csv"], "separatrix": ["--out", "curve.csv"],
            "basin": ["--grid", "40x40", "--tau", 50, *T1, "--out", "grid.csv"],
            "sweep": ["--quantity", "equilibria", "--steps", 6, *T1, "--out", "sweep.csv"],
            "rh": ["--out", "rh.csv"],
            "map": ["--x", "k2:0:1:15", "--y", "k3:0:1:15", *T1, "--out", "map.csv",
                    "--boundary-out", "boundary.csv"],
            "tune": ["--objective", "decay", "--bound", "k1:1:3", "--bound", "k2:0:1",
                     "--bound", "k3:0:0.3", "--global-evaluations", 10, "--local-evaluations",
                     10, "--history", "history.csv", "--out", "tune.csv"],
            "cycle": ["--cycles", 2, *T1, "--out", "cycle.csv"],
            "uneven": ["--tau", 50, "--beta", "-10:10", "--out", "uneven.csv"],
            "derive": ["--check-paper", "--states", 100, "--latex", "derive.tex"]}
    for sub, grounds in accepts.items():
        for m in PRESETS:
            for g in grounds:
                extra = GROUNDS[g] if sub != "derive" else []
                add(f"{sub}/{m}/{g}", sub, "--model", m, "--surface", g, *extra, *base[sub], "--json")
        for g in sorted(set(GROUNDS) - set(grounds)):   # grounds it does not take: fail alike
            add(f"{sub}/paper/{g}/other-ground", sub, "--surface", g, *GROUNDS[g], "--json")
    for m in PRESETS:                                   # sweep: every quantity
        for g in ["flat", "incline", "soft"]:
            for q in ["area", "threshold"] if g != "soft" else ["threshold"]:
                add(f"sweep/{m}/{g}/{q}", "sweep", "--model", m, "--surface", g, *GROUNDS[g],
                    "--quantity", q, "--steps", 6, *T1, "--out", "sweep.csv", "--json")
        add(f"separatrix/{m}/flat/k1=7.5", "separatrix", "--model", m, "--k1", 7.5, "--out", "curve.csv", "--json")
        add(f"basin/{m}/flat/k1=7.5", "basin", "--model", m, "--k1", 7.5, "--grid", "40x40", "--tau", 50, *T1,
            "--out", "grid.csv", "--json")
    sim = ["simulate", "--json", "--out", "traj.csv", "--dt-out", 0.5]
    soft = ["--surface", "soft", "--alpha0", -0.1, "--alpha-dot0", -0.1, "--tau", 800]
    for meth in ["filippov", "naive-sign", "tanh", "moreau-jean"]:   # stick/slip events
        add(f"simulate/paper/soft/{meth}", *sim, *soft, "--method", meth)
    for meth in ["rk4", "rk78"]:
        add(f"simulate/paper/flat/{meth}", *sim, "--method", meth, "--tau", 20)
    add("simulate/paper/flat/caught", *sim, "--stop-when-caught", "--tau", 100)
    add("simulate/paper/flat/threshold", *sim, "--threshold", "alpha:0.1:down", "--tau", 20)
    add("simulate/paper/flat/torque-limit", *sim, "--torque-limit", 0.5, "--tau", 20)
    add("simulate/paper/flat/wheel-limit", *sim, "--wheel-speed-limit", 2, "--tau", 20)
    add("simulate/paper/incline/reduced", *sim, "--surface", "incline", "--eps", 0.1, "--equations", "reduced")
    add("simulate/physical/soft/noise", *sim, *soft, "--model", "physical", "--noise", 1e-3, "--seed", 3)
    add("equilibria/paper/soft/branch+1", "equilibria", "--surface", "soft", "--branch", 1, "--json")
    add("equilibria/paper/soft/branch-1", "equilibria", "--surface", "soft", "--branch", -1, "--k3", 0, "--json")
    add("equilibria/paper/incline/range", "equilibria", "--surface", "incline", "--eps", 0.2, "--k1", 2,
        "--range", -1, 1.5, "--json")
    for metric, g in [("hurwitz", "flat"), ("hurwitz", "soft"), ("basin_area", "flat"), ("basin_area", "incline")]:
        n = 15 if metric == "hurwitz" else 5
        add(f"map/paper/{g}/{metric}", "map", "--surface", g, *GROUNDS[g], "--metric", metric, "--x",
            f"k2:0:1:{n}", "--y", f"k3:0:1:{n}", *T1, "--out", "map.csv", "--json")
    for obj in ["basin", "ise", "robust"]:
        for g in GROUNDS:
            add(f"tune/paper/{g}/{obj}", "tune", "--surface", g, *GROUNDS[g], *base["tune"][2:],
                "--objective", obj, "--json")
    add("cycle/paper/soft/noise", "cycle", "--noise", 1e-3, "--runs", 4, "--seed", 2,
        "--noise-horizon", 1500, "--cycles", 1, *T1, "--out", "cycle.csv", "--json")
    add("uneven/physical/curve/bumps0.1,1", "uneven", "--model", "physical", "--surface", "curve",
        "--curve", "bumps:0.1,1", "--tau", 50, "--beta", "-5:5", "--json")
    add("derive/all", "derive", "--all", "--states", 50, "--json")
    add("error/rho", "simulate", "--rho", -1, "--json")
    add("error/grid", "basin", "--grid", "0x5", "--json")
    add("report", "report", "--out", "rep", "--json", *T1)
    return out


def run_case(binary, root, cid, argv, timeout):
    d = os.path.join(root, cid.replace("/", "_"))
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    t0 = time.time()
    try:
        p = subprocess.run([binary] + argv, cwd=d, capture_output=True, timeout=timeout)
        rc, so, se = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        rc, so, se = "timeout", e.stdout or b"", e.stderr or b""
    with open(os.path.join(d, "_stdout"), "wb") as f:
        f.write(so)
    return d, rc, so.decode(errors="replace"), se.decode(errors="replace"), time.time() - t0


class Comparer:
    def __init__(self, causes, excludes):
        self.rows, self.excluded, self.causes, self.excludes = [], 0, causes, EXCLUDE + excludes

    def cause(self, key):
        return next((t for p, t in self.causes if re.search(p, key)), "")

    def add(self, key, a, b, rel, cls):
        if any(re.search(p, key) for p in self.excludes):
            self.excluded += 1
        else:
            cause = self.cause(key)
            if cls == "DIFFERENT" and cause.startswith("EXPLAINED: "):
                cls, cause = "explained", cause[len("EXPLAINED: "):]
            self.rows.append((key, a, b, rel, cls, cause))

    def number(self, key, a, b, ta=None, tb=None):
        """Compare two numbers (ta, tb: their printed text, if from text)."""
        da, db = (ta if ta is not None else a), (tb if tb is not None else b)
        a, b = float(a), float(b)
        if a == b or (math.isnan(a) and math.isnan(b)):
            if ta is not None and ta != tb:
                self.add(key, ta, tb, 0.0, "format")
            return
        d, s = abs(a - b), max(abs(a), abs(b))
        rel = d / s if math.isfinite(d) and s > 0 else math.inf
        if any(re.search(p, key) for p in WORK):
            cls = "work"
        elif rel <= ROOT_REL or d <= ROOT_ABS:
            cls = "<=1e-12"
        elif any(re.search(p, key) for p in INTEGRATION) and d <= INTEG_TOL * max(1.0, s):
            cls = "<=tol"
        elif ta is not None and digits(ta) == digits(tb) < 15 and d <= last_unit(ta) * 1.000001:
            cls = "<=print"
        else:
            cls = "DIFFERENT"
        self.add(key, da, db, rel, cls)

    def json(self, key, a, b):
        if isinstance(a, dict) and isinstance(b, dict):
            for k in sorted(set(a) | set(b)):
                sub = f"{key}.{k}" if not key.endswith(":") else key + k
                if k not in a or k not in b:
                    self.add(sub, a.get(k, "<missing>"), b.get(k, "<missing>"), math.inf, "DIFFERENT")
                else:
                    self.json(sub, a[k], b[k])
        elif isinstance(a, list) and isinstance(b, list):
            if len(a) != len(b):
                self.add(key + "[len]", len(a), len(b), math.inf, "DIFFERENT")
            for i, (x, y) in enumerate(zip(a, b)):
                self.json(f"{key}[{i}]", x, y)
        elif isnum(a) and isnum(b):
            if type(a) != type(b) and a == b:
                self.add(key, a, b, 0.0, "format")
            else:
                self.number(key, a, b)
        elif isinstance(a, str) and isinstance(b, str):
            self.text(key, a, b)
        elif a != b or type(a) != type(b):
            self.add(key, a, b, math.inf, "DIFFERENT")

    def text(self, key, a, b):
        """Strings/lines: the text between numbers must agree, the numbers are compared."""
        if a == b:
            return
        na, nb = NUM.findall(a), NUM.findall(b)
        if NUM.sub("#", a) != NUM.sub("#", b) or len(na) != len(nb):
            self.add(key, a, b, math.inf, "DIFFERENT")
            return
        for i, (x, y) in enumerate(zip(na, nb)):
            if x != y:
                self.number(f"{key}#{i}" if len(na) > 1 else key, x, y, x, y)

    def lines(self, key, a, b):
        """Lines aligned by their number-free text (difflib), so that an inserted line is one
        difference, not a shift of every line after it; aligned lines compared by text()."""
        la, lb = mask(a).splitlines(), mask(b).splitlines()
        shape = difflib.SequenceMatcher(None, [NUM.sub("#", l) for l in la],
                                        [NUM.sub("#", l) for l in lb], autojunk=False)
        for op, i1, i2, j1, j2 in shape.get_opcodes():
            if op == "equal" or (op == "replace" and i2 - i1 == j2 - j1):
                for i, j in zip(range(i1, i2), range(j1, j2)):
                    if la[i] != lb[j]:
                        self.text(f"{key}:L{j + 1} {NUM.sub('#', la[i])}", la[i], lb[j])
                continue
            for i in range(i1, i2):
                self.add(f"{key}:L{i + 1}- {NUM.sub('#', la[i])}", la[i], "<deleted>", math.inf,
                         "DIFFERENT")
            for j in range(j1, j2):
                self.add(f"{key}:L{j + 1}+ {NUM.sub('#', lb[j])}", "<inserted>", lb[j], math.inf,
                         "DIFFERENT")

    def csv(self, key, a, b):
        ca = [l for l in a.splitlines() if l.startswith("#")]
        cb = [l for l in b.splitlines() if l.startswith("#")]
        self.lines(key + ":comment", "\n".join(ca), "\n".join(cb))
        ra = list(csv.reader(io.StringIO("\n".join(l for l in a.splitlines() if not l.startswith("#")))))
        rb = list(csv.reader(io.StringIO("\n".join(l for l in b.splitlines() if not l.startswith("#")))))
        if not ra or not rb or ra[0] != rb[0]:
            self.add(key + ":header", ",".join(ra[0]) if ra else "", ",".join(rb[0]) if rb else "",
                     math.inf, "DIFFERENT" if ra != rb else "identical")
            return
        head = ra[0]
        if len(ra) != len(rb):
            self.add(key + ":rows", len(ra) - 1, len(rb) - 1, math.inf, "DIFFERENT")
        for i, (x, y) in enumerate(zip(ra[1:], rb[1:]), 1):
            label = x[0] if x and not NUM.fullmatch(x[0]) else str(i)
            for j in range(max(len(x), len(y))):
                u, v = (x[j] if j < len(x) else "<missing>"), (y[j] if j < len(y) else "<missing>")
                if u != v:
                    col = head[j] if j < len(head) else f"col{j}"
                    k = f"{key}:{col}[{label}]"
                    if NUM.fullmatch(u) and NUM.fullmatch(v):
                        self.number(k, u, v, u, v)
                    else:
                        self.text(k, u, v)


def isnum(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def digits(t):
    return len(re.sub(r"^[-+]?0*\.?0*", "", t.lower().split("e")[0]).replace(".", ""))


def last_unit(t):
    mant, _, exp = t.lower().partition("e")
    dec = len(mant.split(".")[1]) if "." in mant else 0
    return 10.0 ** (int(exp or 0) - dec)


def mask(s):
    for r, t in MASKS:
        s = r.sub(t, s)
    return s


def compare_case(cmp, cid, rb, ra):
    (db, cb, ob, eb, _), (da, ca, oa, ea, _) = rb, ra
    if cb != ca:
        cmp.add(f"{cid}:exit", cb, ca, math.inf, "DIFFERENT")
        cmp.lines(f"{cid}:stderr", eb, ea)
        return None
    cmp.lines(f"{cid}:stderr", eb, ea)
    if cb != 0:
        same = mask(eb) == mask(ea)
        return f"{cid}: status {cb} in both: {mask(eb).strip()[:110]}" if same else None
    try:
        n = len(cmp.rows)
        cmp.json(f"{cid}:stdout:", json.loads(ob), json.loads(oa))
        if len(cmp.rows) == n and ob != oa:
            layout(cmp, f"{cid}:stdout", ob, oa)
    except ValueError:
        cmp.lines(f"{cid}:stdout", ob, oa)
    files = lambda d: {os.path.relpath(os.path.join(p, f), d) for p, _, fs in os.walk(d) for f in fs
                       if not f.startswith("_")}
    fb, fa = files(db), files(da)
    for name in sorted(fb | fa):
        key = f"{cid}:{name}"
        if name not in fb or name not in fa:
            cmp.add(key, "present" if name in fb else "<missing>", "present" if name in fa else "<missing>",
                    math.inf, "DIFFERENT")
            continue
        tb, ta = (open(os.path.join(d, name), encoding="utf-8", errors="replace").read() for d in (db, da))
        if tb == ta:
            continue
        if name.endswith(".csv"):
            cmp.csv(key, tb, ta)
        elif name.endswith(".json"):
            cmp.json(key + ":", json.loads(tb), json.loads(ta))
        else:
            cmp.lines(key, tb, ta)
    return None


def layout(cmp, key, a, b):
    """Equal values, different bytes: a 'format' row unless only excluded keys' lines differ."""
    la, lb = a.splitlines(), b.splitlines()
    for i, (x, y) in enumerate(zip(la, lb) if len(la) == len(lb) else [(a[:60], b[:60])]):
        name = re.match(r'\s*"([^"]+)":', x)
        if x != y and not (name and any(re.search(p, "." + name.group(1)) for p in cmp.excludes)):
            cmp.add(f"{key}:<layout> L{i + 1}", x.rstrip(), y.rstrip(), 0.0, "format")
            return


def fmt(x, w):
    s = x if isinstance(x, str) else repr(x)
    return s if len(s) <= w else s[: w - 1] + "~"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before", required=True)
    ap.add_argument("--after", required=True)
    ap.add_argument("--work", help="work directory (default: a fresh temporary one)")
    ap.add_argument("--keep", action="store_true", help="keep the work directory")
    ap.add_argument("--jobs", type=int, default=2, choices=[1, 2])
    ap.add_argument("--only", help="run only the cases whose id matches this regex")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--cause", action="append", default=[], metavar="PATTERN=TEXT")
    ap.add_argument("--exclude", action="append", default=[], metavar="PATTERN")
    args = ap.parse_args()
    todo = [c for c in cases() if not args.only or re.search(args.only, c[0])]
    if args.list:
        for cid, argv in todo:
            print(cid.ljust(40), "wip", " ".join(argv))
        return 0
    causes = [tuple(c.split("=", 1)) for c in args.cause if "=" in c] + CAUSES
    bins = {s: os.path.abspath(getattr(args, s)) for s in ("before", "after")}
    work = os.path.abspath(args.work) if args.work else tempfile.mkdtemp(prefix="wip-before-after-")
    jobs = [(s, cid, argv) for cid, argv in todo for s in ("before", "after")]
    t0 = time.time()
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futs = {(s, cid): pool.submit(run_case, bins[s], os.path.join(work, s), cid, argv, args.timeout)
                for s, cid, argv in jobs}
        res = {k: f.result() for k, f in futs.items()}
    wall = time.time() - t0
    cmp, failing = Comparer(causes, args.exclude), []
    for cid, _ in todo:
        note = compare_case(cmp, cid, res[("before", cid)], res[("after", cid)])
        if note:
            failing.append(note)
    per = {s: sum(res[(s, cid)][4] for cid, _ in todo) for s in bins}
    print(f"{len(todo)} cases; run time (sum over cases): before {per['before']:.1f} s, "
          f"after {per['after']:.1f} s; wall {wall:.1f} s with {args.jobs} processes")
    print(f"before: {bins['before']}\nafter:  {bins['after']}")
    if failing:
        print(f"\n{len(failing)} cases fail in both with the same status and stderr (fine):")
        for f in failing:
            print("  " + f)
    with open(os.path.join(work, "differences.tsv"), "w") as f:
        f.write("class\tkey\tbefore\tafter\trel\tcause\n")
        for key, a, b, rel, cls, cause in cmp.rows:
            f.write(f"{cls}\t{key}\t{a}\t{b}\t{rel:.3e}\t{cause}\n")
    groups = {}   # one field per path with array/row indices as [*]: its worst value shown
    for r in cmp.rows:
        groups.setdefault((re.sub(r"\[\d+\]", "[*]", r[0]), r[4]), []).append(r)
    rows = []
    for (field, cls), rs in groups.items():
        w = max(rs, key=lambda r: r[3])
        rows.append((field if len(rs) == 1 else f"{w[0]} (+{len(rs) - 1} like it)",) + w[1:])
    rows.sort(key=lambda r: (ORDER.index(r[4]), r[0]))
    if rows:
        print(f"\n{'class':<10} {'field (case:file:path; worst of its cells)':<72} {'before':>22} "
              f"{'after':>22} {'rel.diff':>9}  cause")
        for key, a, b, rel, cls, cause in rows:
            print(f"{cls:<10} {fmt(key, 72):<72} {fmt(a, 22):>22} {fmt(b, 22):>22} "
                  f"{rel:9.2e}  {cause or '(no cause given)'}")
    counts = {c: sum(r[4] == c for r in rows) for c in ORDER}
    print(f"\nexcluded fields that differ (not compared): {cmp.excluded}; work counters that differ: "
          f"{counts['work']}")
    if args.keep:
        print(f"work directory kept: {work}")
    else:
        shutil.rmtree(work, ignore_errors=True)
    if counts["DIFFERENT"]:
        print(f"VERDICT: DIFFERENT ({counts['DIFFERENT']} fields)")
        return 1
    within = {c: n for c, n in counts.items() if n and c not in ("DIFFERENT", "work")}
    if within or counts["work"]:
        detail = ", ".join(f"{n} {c}" for c, n in within.items()) or "none"
        print(f"VERDICT: equivalent ({sum(within.values())} fields within tolerance: {detail}"
              f"; {counts['work']} work counters differ)")
    else:
        print("VERDICT: identical")
    return 0


if __name__ == "__main__":
    sys.exit(main())
