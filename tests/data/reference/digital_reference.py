#!/usr/bin/env python3
"""Reference values of the digital loop (lib/include/wip/digital.h), independent of wip.

Nothing here follows the C++'s construction of the loop; only the plant is shared, and that from
the closed form of docs/ERRATA.md 2.3 (not by calling wip), in mpmath at 40 digits:

  linearised reduced equation at alpha = 0 (ERRATA 2.3, a = 2 + zeta sin^2 alpha = 2 there):
    alpha'' = a21 alpha + b u,   a21 = (zeta + 2) / 2,   b = -2 f(0) / a = -(p + q)
  with (p, q) = (1/rho, rho (1 + 2/zeta)) for the paper's model P and (1, rho (1 + 2/zeta)) for the
  physical model A (ERRATA's table of models); x = (alpha, alpha'), x' = Ac x + Bc u.

The one-period map is built from absolute times, column by column. Samples at t_k = k T; the
command u_k = k1 alpha_k + k2 D_k + k3 A_k (deviations) lands at t_k + D and is held until
u_{k+1} lands: the command active at time t is u_j with j the largest such that j T + D <= t.
D_k is the gyro's alpha'_k, or the difference d_k = (alpha_k - alpha_{k-1}) / T, optionally
filtered D_k = (TF D_{k-1} + T d_k) / (TF + T); A_{k+1} = A_k + T alpha_k. The loop state at t_k
(taking k = 0) is: alpha_{-1} (difference), D_{-1} (filter), A_0, x(t_0) and every command u_j,
j <= -1, that is active at t_0 or lands after it (found by comparing the landing instants j T + D
with t_0, not from a formula in D / T). For each unit initial loop state the commands u_j and u_0
are known numbers; [t_0, t_1] is cut at every landing instant inside it, each piece is integrated
exactly by mp.expm of [[Ac, Bc], [0, 0]] times its length with the command active on it, and the
loop state at t_1 is read off (the commands u_j, j <= 0, active at t_1 or landing after it). Under
PD (k3 = 0) the integral feeds nothing back: its column is checked to be the unit vector and the
state is removed (it would add the multiplier 1). The spectral radius is max |mp.eig|.

T_max (R = 0 and R = 1) is the smallest T where the spectral radius reaches 1: a geometric scan
(ratio 1.005 from T = 0.004) for the first sign change of radius - 1, then mp.findroot's Anderson
solver on that bracket, checked to change sign within 1e-28 relative. D_max at T = T_max(R = 0) / 2
to two digits likewise, on a scan of D in steps of T / 20. The continuous delay margin of
p(s) + q(s) e^{-sD} = 0: the crossing frequencies solve p(s) p(-s) - q(s) q(-s) = 0 at s = i w (an
even polynomial, a polynomial in x = -s^2 = w^2, mp.polyroots), each with the delays
D = (theta + 2 pi k) / w, e^{-i w D} = -p(i w) / q(i w); the margin is the least over them.
At T = T_max(R = 0) / 4 to two digits: the spectral radius with the difference derivative, its
low-pass TF = T / 2 and a delay of 1.4 T.

Run: python3 tests/data/reference/digital_reference.py   (mpmath only; well under a minute)
"""
import mpmath as mp

mp.mp.dps = 40

CASES = [
    # name, model, zeta, rho, k1, k2, k3
    ("paper_pd", "P", 10, mp.mpf("0.2"), mp.mpf("1.5"), mp.mpf("0.05"), 0),
    ("paper_pid", "P", 10, mp.mpf("0.2"), mp.mpf("1.5"), mp.mpf("0.2"), mp.mpf("0.05")),
    ("readme_robot", "A", 8, mp.mpf("0.2"), mp.mpf("8.21"), mp.mpf(3), 0),
]


def plant(model, zeta, rho):
    zeta = mp.mpf(zeta)
    p = 1 / rho if model == "P" else mp.mpf(1)
    q = rho * (1 + 2 / zeta)
    return (zeta + 2) / 2, -(p + q)


def lands(j, T, D):
    """The instant u_j takes effect, relative to t_0 = 0."""
    return j * T + D


def live_commands(k, T, D):
    """Indices j < k of the commands the loop must remember at t_k: the one active at t_k and
    those issued before t_k that land after it (ascending)."""
    t = k * T
    out = []
    j = k - 1
    while True:
        out.append(j)
        if lands(j, T, D) <= t:  # active at t_k (the latest landed): older ones are gone
            break
        j -= 1
    if lands(k, T, D) <= t:  # D = 0: u_k itself is active at t_k, nothing older is needed
        return []
    return sorted(out)


def one_period_map(case, T, D, difference=False, tf=0):
    _, model, zeta, rho, k1, k2, k3 = case
    a21, b = plant(model, zeta, rho)
    T, D, tf = mp.mpf(T), mp.mpf(D), mp.mpf(tf)
    before = live_commands(0, T, D)  # at t_0
    after = live_commands(1, T, D)  # at t_1 (indices j <= 0)
    names = (["alpha_prev"] if difference else []) + (["filter"] if tf > 0 else []) + \
        ["integral", "alpha", "alpha_dot"] + [f"u[{j}]" for j in before]
    n = len(names)
    at = {s: i for i, s in enumerate(names)}
    big = mp.matrix([[0, 1, 0], [a21, 0, b], [0, 0, 0]])
    # The pieces of [0, T] between landing instants and the command active on each.
    cuts = sorted({mp.mpf(0), T} | {lands(j, T, D) for j in range(min(before + [0]), 1)
                                    if 0 < lands(j, T, D) < T})
    pieces = []
    for a, c in zip(cuts[:-1], cuts[1:]):
        active = max(j for j in range(min(before + [0]) - 1, 1) if lands(j, T, D) <= a)
        pieces.append((active, mp.expm(big * (c - a))))
    M = mp.zeros(n, n)
    for col in range(n):
        z = [mp.mpf(0)] * n
        z[col] = mp.mpf(1)
        alpha, alpha_dot, integral = z[at["alpha"]], z[at["alpha_dot"]], z[at["integral"]]
        if difference:
            d = (alpha - z[at["alpha_prev"]]) / T
        else:
            d = alpha_dot
        est = (tf * z[at["filter"]] + T * d) / (tf + T) if tf > 0 else d
        u = {j: z[at[f"u[{j}]"]] for j in before}
        u[0] = k1 * alpha + k2 * est + k3 * integral
        x = mp.matrix([alpha, alpha_dot, 0])
        for active, e in pieces:
            assert active in u, (active, before)
            x[2] = u[active]
            x = e * x
        new = {"alpha": x[0], "alpha_dot": x[1], "integral": integral + T * alpha}
        if difference:
            new["alpha_prev"] = alpha
        if tf > 0:
            new["filter"] = est
        # at t_1 the remembered commands are u_j, j in `after`; in the state at t_0 the same
        # slots hold j - 1 (time invariance: shift by one period).
        for j in after:
            new[f"u[{j - 1}]"] = u[j]
        assert set(new) == set(names), (sorted(new), names)
        for s, v in new.items():
            M[at[s], col] = v
    if k3 == 0:  # the integral feeds nothing back: its column is e_integral
        i = at["integral"]
        assert all(M[r, i] == (1 if r == i else 0) for r in range(n))
        keep = [r for r in range(n) if r != i]
        M = mp.matrix([[M[r, c] for c in keep] for r in keep])
    return M


def radius(case, T, D, **options):
    ev = mp.eig(one_period_map(case, T, D, **options), left=False, right=False)
    return max(abs(z) for z in ev)


def first_root(f, grid):
    """The first zero of f on the grid's first sign change (f < 0 at grid[0])."""
    lo, flo = grid[0], f(grid[0])
    assert flo < 0
    for hi in grid[1:]:
        fhi = f(hi)
        if fhi >= 0:
            break
        lo, flo = hi, fhi
    else:
        return None
    x = mp.findroot(f, (lo, hi), solver="anderson", tol=mp.mpf(10) ** -70, maxsteps=200,
                    verify=False)
    assert lo <= x <= hi, (lo, x, hi)
    h = abs(x) * mp.mpf(10) ** -28
    assert f(x - h) < 0 <= f(x + h), (x, f(x - h), f(x + h))
    return x


def t_max(case, R):
    grid = [mp.mpf("0.004") * mp.mpf("1.005") ** i for i in range(1200)]
    return first_root(lambda T: radius(case, T, R * T) - 1, grid)


def d_max(case, T):
    grid = [T * i / 20 for i in range(0, 20 * 40)]
    return first_root(lambda D: radius(case, T, D) - 1, grid)


def pmul(a, b):  # polynomials, lowest degree first
    out = [mp.mpf(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def peval(c, s):
    return sum(cj * s ** j for j, cj in enumerate(c))


def delay_margin(case):
    _, model, zeta, rho, k1, k2, k3 = case
    a21, b = plant(model, zeta, rho)
    # s^2 alpha = a21 alpha + b e^{-sD} (k1 + k2 s + k3 / s) alpha, times s under PID.
    p, q = [-a21, 0, 1], [-b * k1, -b * k2]
    if k3 != 0:
        p, q = pmul([0, 1], p), [-b * k3, -b * k1, -b * k2]
    # stable without delay: every root of p + q in Re < 0
    pq = [x + (q[i] if i < len(q) else 0) for i, x in enumerate(p)]
    assert all(mp.re(r) < 0 for r in mp.polyroots(pq[::-1], maxsteps=200, extraprec=200))

    def mirror(c):  # c(-s)
        return [cj * (-1) ** j for j, cj in enumerate(c)]

    e = pmul(p, mirror(p))
    f = pmul(q, mirror(q))
    e = [x - (f[i] if i < len(f) else 0) for i, x in enumerate(e)]  # even in s
    assert all(abs(x) < mp.mpf(10) ** -35 for x in e[1::2])
    # s^{2j} = (-x)^j with x = w^2
    poly_x = [cj * (-1) ** j for j, cj in enumerate(e[0::2])]
    while poly_x[-1] == 0:
        poly_x.pop()
    best = None
    for x in mp.polyroots(poly_x[::-1], maxsteps=400, extraprec=300):
        if abs(mp.im(x)) > mp.mpf(10) ** -25 or mp.re(x) <= 0:
            continue
        w = mp.sqrt(mp.re(x))
        s = mp.mpc(0, w)
        ratio = -peval(p, s) / peval(q, s)  # = e^{-i w D}
        assert abs(abs(ratio) - 1) < mp.mpf(10) ** -30
        theta = mp.fmod(-mp.arg(ratio), 2 * mp.pi)
        if theta < 0:
            theta += 2 * mp.pi
        delay = theta / w  # k = 0: the least of (theta + 2 pi k) / w
        assert abs(peval(p, s) + peval(q, s) * mp.exp(-s * delay)) < mp.mpf(10) ** -30
        if best is None or delay < best[0]:
            best = (delay, w)
    return best


def main():
    for case in CASES:
        a21, b = plant(*case[1:4])
        print(case[0])
        print("  a21 =", mp.nstr(a21, 20), " b =", mp.nstr(b, 20))
        tmax = [t_max(case, R) for R in (0, 1)]
        for R in (0, 1):
            print(f"  T_max(R={R}) =", mp.nstr(tmax[R], 25))
        # The period of the other values: T_max(R = 0) / 2 to two digits.
        T = mp.mpf("%.2g" % float(tmax[0] / 2))
        for R in (0, 1):
            print(f"  spectral_radius(T={mp.nstr(T, 5)}, R={R}) =",
                  mp.nstr(radius(case, T, R * T), 25))
        print(f"  D_max(T={mp.nstr(T, 5)}) =", mp.nstr(d_max(case, T), 25))
        margin = delay_margin(case)
        print("  continuous_delay_margin =", mp.nstr(margin[0], 25), " frequency =",
              mp.nstr(margin[1], 25))
        # The other derivative and the filter, with a delay of 1.4 periods.
        T = mp.mpf("%.2g" % float(tmax[0] / 4))
        print(f"  spectral_radius(T={mp.nstr(T, 5)}, R=1.4, difference, TF=T/2) =",
              mp.nstr(radius(case, T, mp.mpf("1.4") * T, difference=True, tf=T / 2), 25))


if __name__ == "__main__":
    main()
