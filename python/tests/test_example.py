"""The example (examples/phase_plane_and_pid.py) runs headless, writes its figures, and the figures
show the right things: what each one draws is checked against references that do not come from
the toolkit (tests/data/reference/golden_smooth.json, docs/ERRATA.md's closed forms), and each
PNG has the figure's pixel size and is not blank."""
import importlib.util
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(__file__)
EXAMPLE = os.path.join(HERE, "..", "..", "examples", "phase_plane_and_pid.py")
GOLDEN = os.path.join(HERE, "..", "..", "tests", "data", "reference", "golden_smooth.json")

ZETA, RHO = 10.0, 0.2
P, Q = 1.0 / RHO, RHO * (1.0 + 2.0 / ZETA)  # ERRATA.md 2.3, paper preset: (sigma, gamma) = (+1, 1)
S = P + Q  # ERRATA.md 2.5: 5.24


def load_example():
    os.environ.setdefault("MPLBACKEND", "Agg")
    spec = importlib.util.spec_from_file_location("phase_plane_and_pid", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def energy(alpha, alpha_dot, eps, k1=1.5):
    """ERRATA.md 2.4: E = (1 + (zeta/2) sin^2 th) a'^2 + V(a), h0 = 0, th = a - eps (paper)."""
    th = alpha - eps
    v = ((ZETA + 2) * np.cos(alpha) - np.sin(eps) * np.sin(th)
         + k1 * (2 * P * (alpha * np.sin(th) + np.cos(th)) + Q * alpha**2))
    return (1 + ZETA / 2 * np.sin(th) ** 2) * alpha_dot**2 + v


def pid_abscissa(k1, k2, k3):
    """The largest real part of the roots of ERRATA.md 2.5's cubic."""
    return max(np.roots([1.0, k2 * S, k1 * S - ZETA / 2 - 1, k3 * S]).real)


def check_png(path, width, height):
    import matplotlib.image as mpimg

    with open(path, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", path
    img = mpimg.imread(path)
    assert img.shape[:2] == (height, width), (path, img.shape)
    rgb = (img[..., :3] * 255).round().astype(int)
    colours = {tuple(c) for c in rgb.reshape(-1, 3)[::7]}
    assert len(colours) > 50, (path, len(colours))  # not blank, not a single fill
    return rgb


def has_colour(rgb, hex_colour, at_least):
    c = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)])
    return int(np.all(np.abs(rgb - c) <= 2, axis=-1).sum()) >= at_least


def test_the_example_draws_what_the_references_say(tmp_path):
    out = os.environ.get("WIP_EXAMPLE_OUT") or str(tmp_path)
    drawn = load_example().main(out)
    with open(GOLDEN) as f:
        golden = json.load(f)

    # basin.png: flat and incline eps = 0.2, PD k1 = 1.5, k2 = 0.05.
    flat = golden["horizontal_PD"]["P"]["cases"][1]
    incline = golden["inclined_PD"]["P"]["cases"][1]
    assert flat["k1"] == 1.5 and incline["k1"] == 1.5 and incline["eps"] == 0.2
    for (b, s, eq), case, eps in zip(drawn["basins"], [flat, incline], [0.0, 0.2]):
        roots = [e["alpha"] for e in case["equilibria"]]
        assert [e.alpha for e in eq.equilibria] == pytest.approx(roots, abs=1e-10)
        for e in case["equilibria"]:  # the energy above is ERRATA's V: it reproduces golden's
            assert math.isclose(energy(e["alpha"], 0.0, eps), e["V"], rel_tol=1e-12)
        sep = case["separatrix"]
        assert math.isclose(s.area, sep["area_quadrature"], rel_tol=1e-8)
        assert math.isclose(s.alpha_dot_max, sep["max_abs_alphadot"], rel_tol=1e-7)
        level = sep.get("E_loop", sep.get("E_separatrix"))
        lo, hi = sep.get("loop_alpha_range", [roots[0], roots[-1]])
        # Every cell inside the k2 = 0 separatrix (below its level, between its ends) is caught:
        # with k2 > 0 the energy falls (dE/dtau = -2 k2 f a'^2), so the cell cannot leave.
        a, ad = np.meshgrid(np.asarray(b.alphas), np.asarray(b.alpha_dots))
        fates = np.asarray(b.fates)
        assert fates.shape == a.shape == (90, 90)
        inside = (energy(a, ad, eps) < level - 1e-3) & (a > lo) & (a < hi)
        assert inside.sum() > 300
        assert np.all(fates[inside] == 0), int((fates[inside] != 0).sum())
        # and the caught fraction the title prints is the fraction of caught cells.
        assert b.caught_fraction == (fates == 0).mean()
        assert fates[0, 0] == fates[0, -1] == fates[-1, 0] == fates[-1, -1] == 1  # corners fall
    rgb = check_png(os.path.join(out, "basin.png"), 720, 304)
    assert has_colour(rgb, "#9ecae1", 5000) and has_colour(rgb, "#fdd0a2", 5000)  # caught, fell

    # stability_map.png: k1 = 1.5, the spectral abscissa on k2, k3 in [0, 1] (60 x 60).
    m, r = drawn["stability_map"], drawn["closed_forms"]
    assert math.isclose(r.s, S, rel_tol=1e-12)
    assert math.isclose(r.k3_max, 1.5 * S - ZETA / 2 - 1, rel_tol=1e-12)  # 1.86
    xs, ys, sa = np.asarray(m.xs), np.asarray(m.ys), np.asarray(m.spectral_abscissa)
    assert sa.shape == (60, 60)
    stable = 0
    for j, k3 in enumerate(ys):
        for i, k2 in enumerate(xs):
            if k2 == 0.0 or k3 == 0.0:
                continue  # the degenerate edges (a zero root or no damping)
            want = pid_abscissa(1.5, k2, k3)
            assert math.isclose(sa[j, i], want, rel_tol=1e-8, abs_tol=1e-10), (k2, k3, sa[j, i], want)
            stable += k3 < k2 * (1.5 * S - ZETA / 2 - 1)  # Routh-Hurwitz, ERRATA.md 2.5
    assert stable == int(((sa[1:, 1:]) < 0).sum())
    bd = np.asarray(m.boundary)
    assert len(bd) > 10
    assert np.all(np.abs(bd[:, 1] - bd[:, 0] * 1.86) < 2.0 / 59), bd  # within a cell of the line
    check_png(os.path.join(out, "stability_map.png"), 416, 336)

    # tuning.png: the tuned decay is the cubic's at the tuned gains, better than the paper's.
    t = drawn["tuning"]
    g = t.gains
    assert 0.5 <= g.k1 <= 5 and 0.01 <= g.k2 <= 2 and 0 <= g.k3 <= 1
    assert math.isclose(t.paper_objective, pid_abscissa(1.5, 0.2, 0.05), rel_tol=1e-9)
    assert math.isclose(t.objective, pid_abscissa(g.k1, g.k2, g.k3), rel_tol=1e-8)
    assert t.objective < t.paper_objective - 0.1
    check_png(os.path.join(out, "tuning.png"), 720, 280)


def test_the_robot_log_of_the_worked_example_is_what_its_script_writes(tmp_path):
    """examples/robot_log.csv (the README's identification example) comes from a command:
    make_robot_log.py writes it again, byte for byte."""
    here = os.path.join(os.path.dirname(__file__), "..", "..", "examples")
    out = tmp_path / "robot_log.csv"
    subprocess.run([sys.executable, os.path.join(here, "make_robot_log.py"), str(out)], check=True,
                   timeout=120)
    with open(os.path.join(here, "robot_log.csv"), "rb") as f:
        assert out.read_bytes() == f.read()
