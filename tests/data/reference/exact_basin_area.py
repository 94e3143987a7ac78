#!/usr/bin/env python3
"""The exact basin area of the damped PD flow in a window, independently of the toolkit.

Run:  /usr/bin/python3 tests/data/reference/exact_basin_area.py > exact_basin_area.json  (Debian's
      python3-scipy 1.10, numpy 1.24)

The reduced equation on a straight path z = eps is written here from docs/ERRATA.md section 2.3
(generic form), not from the C++:
    theta = alpha - sigma eps,  a = 2 + zeta sin^2 theta,  N = (zeta+2) sin alpha + gamma sin eps cos theta,
    f = p cos theta + q,  h = h0 + k1 alpha + k2 alpha',
    a alpha'' = N - (zeta/2) alpha'^2 sin 2 theta - 2 f h,
with (sigma, gamma, p, q) = P: (+1, 1, 1/rho, rho(1+2/zeta)); A: (-1, 1+zeta, 1, rho(1+2/zeta));
B: (-1, 1+zeta, 1/rho, 1+2/zeta).

The basin of the upright (the equilibrium nearest alpha = 0) is bounded by the stable manifolds of
the saddles beside it whose unstable branch towards it is caught. Each manifold is integrated
backward in time (solve_ivp, DOP853) from the saddle plus a small offset along the stable
eigenvector, with the Green integral G = 1/2 int (alpha dalpha' - alpha' dalpha) carried as a third
state (dG/dtau = 1/2 (alpha alpha'' - alpha'^2)); the window's edges are events, located on the
dense output with G there. The closed region is the manifold arcs inside the window (basin on their
left) joined counter-clockwise along the window's edge; its area is the sum of the arcs' G
differences and the edge segments' exact shoelace terms.

Checks: each area at (rtol, atol) = (1e-12, 1e-14) against (1e-13, 1e-15) and offsets 1e-7 / 1e-8
(the printed spread); and, with k2 = 0, the incline's homoclinic loop area of golden_smooth.json
(inclined_PD.P, eps = 0.2, smaller loop: 0.7804679903829641) by the same Green state.
"""
import json
import math
import sys

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

ZETA, RHO = 10.0, 0.2
FALL = math.pi / 2


def preset(name, zeta=ZETA, rho=RHO):
    return {
        "paper": (+1.0, 1.0, 1.0 / rho, rho * (1 + 2 / zeta)),
        "physical": (-1.0, 1.0 + zeta, 1.0, rho * (1 + 2 / zeta)),
        "physical-l": (-1.0, 1.0 + zeta, 1.0 / rho, 1 + 2 / zeta),
    }[name]


class Flow:
    def __init__(self, model, eps, k1, k2, h0=0.0, zeta=ZETA, rho=RHO):
        self.sigma, self.gamma, self.p, self.q = preset(model, zeta, rho)
        self.zeta, self.eps, self.k1, self.k2, self.h0 = zeta, eps, k1, k2, h0

    def accel(self, a, v):
        th = a - self.sigma * self.eps
        st, ct = math.sin(th), math.cos(th)
        big_a = 2 + self.zeta * st * st
        n = (self.zeta + 2) * math.sin(a) + self.gamma * math.sin(self.eps) * ct
        f = self.p * ct + self.q
        h = self.h0 + self.k1 * a + self.k2 * v
        return (n - 0.5 * self.zeta * v * v * math.sin(2 * th) - 2 * f * h) / big_a

    def rhs(self, _t, y):
        a, v = y[0], y[1]
        acc = self.accel(a, v)
        return [v, acc, 0.5 * (a * acc - v * v)]

    def g(self, a):  # G(alpha) = N - 2 f (h0 + k1 alpha): the equilibria's function
        th = a - self.sigma * self.eps
        n = (self.zeta + 2) * math.sin(a) + self.gamma * math.sin(self.eps) * math.cos(th)
        return n - 2 * (self.p * math.cos(th) + self.q) * (self.h0 + self.k1 * a)

    def jacobian(self, a, d=1e-6):
        # [[0, 1], [G'/a, -2 k2 f / a]] by central differences of the acceleration (5 digits are
        # plenty for the eigenvectors' role: the offset start only)
        j21 = (self.accel(a + d, 0) - self.accel(a - d, 0)) / (2 * d)
        j22 = (self.accel(a, d) - self.accel(a, -d)) / (2 * d)
        return np.array([[0.0, 1.0], [j21, j22]])

    def equilibria(self, lo=-FALL, hi=FALL, n=20000):
        xs = np.linspace(lo, hi, n + 1)
        gs = [self.g(x) for x in xs]
        roots = []
        for i in range(n):
            if gs[i] == 0.0:
                roots.append(xs[i])
            elif gs[i] * gs[i + 1] < 0:
                roots.append(brentq(self.g, xs[i], xs[i + 1], xtol=1e-16, rtol=1e-15))
        return roots


def eig_saddle(flow, s):
    w, vecs = np.linalg.eig(flow.jacobian(s))
    order = np.argsort(w.real)
    ls, lu = w[order[0]].real, w[order[1]].real
    vs, vu = vecs[:, order[0]].real, vecs[:, order[1]].real
    return ls, lu, vs / np.linalg.norm(vs), vu / np.linalg.norm(vu)


def inward_caught(flow, s, target, offset=1e-6):
    """Whether the saddle's unstable branch towards the target ends at the target."""
    _, _, _, vu = eig_saddle(flow, s)
    if (vu[0] > 0) != (target > s):
        vu = -vu
    y0 = [s + offset * vu[0], offset * vu[1], 0.0]
    fall = lambda t, y: abs(y[0]) - FALL
    fall.terminal = True
    r = solve_ivp(flow.rhs, (0, 400), y0, method="DOP853", rtol=1e-10, atol=1e-12, events=fall)
    a, v = r.y[0, -1], r.y[1, -1]
    return r.status == 0 and abs(a - target) < 1e-3 and abs(v) < 1e-3


def branch(flow, s, direction, window, offset, rtol, atol, tmax=400.0):
    """One branch of the stable manifold of saddle s, outward (backward in time): the crossings
    of the window's edge as (outward G from the saddle, point), in order along the branch."""
    (alo, ahi), (vlo, vhi) = window
    y0 = [s + offset * direction[0], offset * direction[1], 0.0]
    g0 = 0.5 * (s * y0[1] - y0[0] * 0.0)  # the chord from the saddle (s, 0) to the start
    edges = []
    for k, value, other in ((0, alo, 1), (0, ahi, 1), (1, vlo, 0), (1, vhi, 0)):
        ev = (lambda kk, val: (lambda t, y: y[kk] - val))(k, value)
        edges.append((ev, k, value, other))
    stop = lambda t, y: max(abs(y[0]) - FALL, abs(y[1]) - 20.0)
    stop.terminal = True
    r = solve_ivp(flow.rhs, (0, -tmax), y0, method="DOP853", rtol=rtol, atol=atol,
                  events=[e[0] for e in edges] + [stop])
    if r.status != 1:
        raise RuntimeError(f"branch of saddle {s} did not leave in tau = {tmax}")
    crossings = []
    box = ((alo, ahi), (vlo, vhi))
    for (ev, k, value, other), ts, ys in zip(edges, r.t_events[:4], r.y_events[:4]):
        for t, y in zip(ts, ys):
            lo, hi = box[other]
            if lo <= y[other] <= hi:
                p = [y[0], y[1]]
                p[k] = value
                crossings.append((-t, g0 + y[2], tuple(p)))
    crossings.sort()
    return [(g, p) for _, g, p in crossings]


def edge_position(p, window):
    (alo, ahi), (vlo, vhi) = window
    a, v = p
    u = (a - alo) / (ahi - alo)
    w = (v - vlo) / (vhi - vlo)
    gaps = [abs(v - vlo), abs(a - ahi), abs(v - vhi), abs(a - alo)]
    e = gaps.index(min(gaps))
    return [u, 1 + w, 3 - u, 4 - w][e] % 4.0


def corner(k, window):
    (alo, ahi), (vlo, vhi) = window
    return [(alo, vlo), (ahi, vlo), (ahi, vhi), (alo, vhi)][k % 4]


def shoelace(points):
    return 0.5 * sum(p[0] * q[1] - q[0] * p[1] for p, q in zip(points, points[1:]))


def exact_area(flow, window, offset=1e-7, rtol=1e-12, atol=1e-14):
    eqs = flow.equilibria()
    target = min(eqs, key=abs)
    i = eqs.index(target)
    saddles = []
    for j in (i - 1, i + 1):
        if 0 <= j < len(eqs):
            s = eqs[j]
            if np.linalg.det(flow.jacobian(s)) < 0 and inward_caught(flow, s, target):
                saddles.append(s)
    arcs = []  # (G along the arc, entering point, leaving point), basin on the left
    for s in saddles:
        ls, lu, vs, vu = eig_saddle(flow, s)
        if (vu[0] > 0) != (target > s):
            vu = -vu
        t = vs if vs[0] * vu[1] - vs[1] * vu[0] > 0 else -vs  # the target on the left of t
        ahead = branch(flow, s, t, window, offset, rtol, atol)
        behind = branch(flow, s, -t, window, offset, rtol, atol)
        # Along the curve (behind's far end -> saddle -> ahead's far end) the integral from u to v
        # is C(v) - C(u), C the outward G of the point's own branch.
        pts = [(g, p) for g, p in reversed(behind)] + ahead
        if len(pts) % 2:
            raise RuntimeError("odd number of window crossings")
        for (g1, p1), (g2, p2) in zip(pts[0::2], pts[1::2]):
            arcs.append((g2 - g1, p1, p2))
    if not arcs:
        raise RuntimeError("no arc crosses the window")
    ends = []
    area = 0.0
    for g, p_in, p_out in arcs:
        area += g
        ends.append((edge_position(p_in, window), False, p_in))
        ends.append((edge_position(p_out, window), True, p_out))
    ends.sort(key=lambda e: e[0])
    for k, (pos, leaves, p) in enumerate(ends):
        if not leaves:
            continue
        npos, nleaves, q = ends[(k + 1) % len(ends)]
        if nleaves:
            raise RuntimeError("arc ends do not alternate")
        if npos < pos:
            npos += 4.0
        path = [p] + [corner(c, window) for c in range(math.floor(pos) + 1, math.ceil(npos))
                      if c < npos] + [q]
        area += shoelace(path)
    return area, saddles


def separatrix_check():
    """k2 = 0, paper, incline eps = 0.2, k1 = 1.5: the smaller (left) homoclinic loop, twice the
    Green integral of its upper half from the left saddle's unstable manifold to alpha' = 0."""
    flow = Flow("paper", 0.2, 1.5, 0.0)
    s = [e for e in flow.equilibria() if e < -0.3][-1]
    _, _, _, vu = eig_saddle(flow, s)
    if vu[0] < 0:
        vu = -vu
    off = 1e-8
    y0 = [s + off * vu[0], off * vu[1], 0.0]
    turn = lambda t, y: y[1]
    turn.terminal, turn.direction = True, -1
    r = solve_ivp(flow.rhs, (0, 200), y0, method="DOP853", rtol=1e-13, atol=1e-15, events=turn)
    g = 0.5 * s * y0[1] + r.y_events[0][0][2]  # the chord back along alpha' = 0 adds nothing
    return abs(2 * g)  # the upper half loop runs clockwise


CASES = [
    # name, model, eps, k1, k2, window ((alpha lo, hi), (alpha' lo, hi))
    ("W1", "paper", 0.0, 1.5, 0.05, ((-1.5, 1.5), (-1.5, 1.5))),
    ("paper_k1_2.5_k2_0.3", "paper", 0.0, 2.5, 0.3, ((-1.5, 1.5), (-1.5, 1.5))),
    ("paper_incline_0.2", "paper", 0.2, 1.5, 0.05, ((-1.5, 1.5), (-1.5, 1.5))),
    ("physical-l_asym", "physical-l", 0.0, 1.5, 0.1, ((-1.2, 1.4), (-2.0, 1.0))),
]


def main():
    sep = separatrix_check()
    out = {"separatrix_check": {"area": sep, "golden": 0.7804679903829641,
                                "difference": sep - 0.7804679903829641}, "cases": []}
    for name, model, eps, k1, k2, window in CASES:
        flow = Flow(model, eps, k1, k2)
        a, saddles = exact_area(flow, window)
        spread = max(abs(a - exact_area(flow, window, rtol=1e-13, atol=1e-15)[0]),
                     abs(a - exact_area(flow, window, offset=1e-8)[0]))
        out["cases"].append({"name": name, "model": model, "eps": eps, "k1": k1, "k2": k2,
                             "window": window, "saddles": saddles, "area": a, "spread": spread})
        print(f"{name}: area {a!r} (spread {spread:.1e}), saddles {saddles}", file=sys.stderr)
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
