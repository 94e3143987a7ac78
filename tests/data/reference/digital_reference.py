#!/usr/bin/env python3
"""Reference values of the digital loop (lib/include/wip/digital.h), independent of wip.

The sampled, delayed PD/PID loop at the upright on flat ground, built here by hand from
docs/ERRATA.md 2.3 (not by calling wip), in mpmath at 40 digits:

  linearised reduced equation at alpha = 0 (ERRATA 2.3, a = 2 + zeta sin^2 alpha = 2 there):
    alpha'' = a21 alpha + b h,   a21 = (zeta + 2) / 2,   b = -2 f(0) / a = -(p + q)
  with (p, q) = (1/rho, rho (1 + 2/zeta)) for the paper's model P and (1, rho (1 + 2/zeta)) for the
  physical model A (ERRATA's table of models).

  Zero-order hold over a period T: Phi(t) = [[cosh wt, sinh(wt)/w], [w sinh wt, cosh wt]],
  Gamma(t) = b [(cosh wt - 1)/w^2, sinh(wt)/w], w = sqrt(a21), written out in closed form (and
  checked against mp.expm of [[Ac, Bc], [0, 0]] t). Samples t_k = kT, the command
  u_k = k1 alpha_k + k2 alpha'_k + k3 A_k (gyro derivative, no filter) takes effect at t_k + D,
  D = m T + delta, held: u_{k-m-1} on [t_k, t_k + delta), u_{k-m} on [t_k + delta, t_{k+1});
  A_{k+1} = A_k + T alpha_k. State (alpha, alpha', [A under PID], u_{k-1}, ..., u_{k-L}),
  L = m + (delta > 0). Under PD the integral is not a state (it would add the multiplier 1).

Prints, for each case, T_max for R = 0 and R = 1 (the smallest T at which max|mu| reaches 1, a scan
then bisection to 1e-30), and at T = T_max(R = 0) / 2 to two digits the spectral radius (R = 0, 1)
and D_max,
the continuous delay margin (the crossing frequencies of |p(iw)| = |q(iw)|), and at
T = T_max(R = 0) / 4 the spectral radius with the difference derivative (alpha_k - alpha_{k-1}) / T,
its backward-Euler low-pass TF = T / 2 (D_k = (TF D_{k-1} + T d_k) / (TF + T), a state, as are
alpha_{k-1}) and a delay of 1.4 T.
Run: /usr/bin/python3 tests/data/reference/digital_reference.py   (mpmath only; about a minute)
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


def hold(a21, b, t):
    w = mp.sqrt(a21)
    ch, sh = mp.cosh(w * t), mp.sinh(w * t)
    phi = mp.matrix([[ch, sh / w], [w * sh, ch]])
    gamma = mp.matrix([b * (ch - 1) / w ** 2, b * sh / w])
    return phi, gamma


def check_hold(a21, b, t):
    e = mp.expm(mp.matrix([[0, 1, 0], [a21, 0, b], [0, 0, 0]]) * t)
    phi, gamma = hold(a21, b, t)
    err = max(abs(e[i, j] - phi[i, j]) for i in range(2) for j in range(2))
    err = max(err, max(abs(e[i, 2] - gamma[i]) for i in range(2)))
    assert err < mp.mpf(10) ** -30, err


def loop(case, T, D, difference=False, tf=0):
    _, model, zeta, rho, k1, k2, k3 = case
    a21, b = plant(model, zeta, rho)
    pid = k3 != 0
    r = D / T
    m = int(mp.floor(r))
    delta = (r - m) * T
    L = m + (1 if delta > 0 else 0)
    # State: alpha, alpha', [A], [F = D_{k-1}, the filter], [P = alpha_{k-1}], u_{k-1} ... u_{k-L}.
    names = ["alpha", "alpha_dot"] + (["A"] if pid else []) + (["F"] if tf else []) + \
        (["P"] if difference else []) + [f"u{i}" for i in range(1, L + 1)]
    at = {name: i for i, name in enumerate(names)}
    n = len(names)

    def unit(name):
        row = [mp.mpf(0)] * n
        row[at[name]] = mp.mpf(1)
        return row

    def plus(*terms):  # sum of (weight, row)
        out = [mp.mpf(0)] * n
        for w, row in terms:
            out = [x + w * y for x, y in zip(out, row)]
        return out

    # The raw derivative d_k, its backward-Euler low-pass D_k = (TF D_{k-1} + T d_k) / (TF + T),
    # and the command u_k = k1 alpha_k + k2 D_k + k3 A_k.
    raw = plus((1 / T, unit("alpha")), (-1 / T, unit("P"))) if difference else unit("alpha_dot")
    est = plus((tf / (tf + T), unit("F")), (T / (tf + T), raw)) if tf else raw
    K = plus((k1, unit("alpha")), (k2, est), *([(k3, unit("A"))] if pid else []))

    def command(j):  # u_{k-j} as a row on the state
        return K if j == 0 else unit(f"u{j}")

    M = mp.zeros(n, n)
    phi, _ = hold(a21, b, T)
    late_phi, late_gamma = hold(a21, b, T - delta)
    for i in range(2):
        for j in range(2):
            M[i, j] = phi[i, j]
        row = command(m)
        for j in range(n):
            M[i, j] += late_gamma[i] * row[j]
    if delta > 0:
        _, early_gamma = hold(a21, b, delta)
        carried = late_phi * early_gamma
        row = command(m + 1)
        for i in range(2):
            for j in range(n):
                M[i, j] += carried[i] * row[j]
    rows = {}
    if pid:
        rows["A"] = plus((1, unit("A")), (T, unit("alpha")))
    if tf:
        rows["F"] = est
    if difference:
        rows["P"] = unit("alpha")
    if L > 0:
        rows["u1"] = K
        for i in range(2, L + 1):
            rows[f"u{i}"] = unit(f"u{i - 1}")
    for name, row in rows.items():
        for j in range(n):
            M[at[name], j] = row[j]
    return M


def radius(case, T, D, **options):
    ev = mp.eig(loop(case, T, D, **options), left=False, right=False)
    return max(abs(z) for z in ev)


def bisect(f, lo, hi):
    flo = f(lo)
    for _ in range(110):
        mid = (lo + hi) / 2
        fm = f(mid)
        if (fm < 0) == (flo < 0):
            lo, flo = mid, fm
        else:
            hi = mid
    return (lo + hi) / 2


def first_loss(f, grid):
    prev = grid[0]
    assert f(prev) < 0
    for x in grid[1:]:
        if f(x) >= 0:
            return bisect(f, prev, x)
        prev = x
    return None


def t_max(case, R):
    grid = [mp.mpf("0.01") * mp.mpf("1.01") ** i for i in range(700)]
    return first_loss(lambda T: radius(case, T, R * T) - 1, grid)


def d_max(case, T):
    grid = [T * i / 16 for i in range(0, 16 * 40)]
    return first_loss(lambda D: radius(case, T, D) - 1, grid)


def delay_margin(case):
    _, model, zeta, rho, k1, k2, k3 = case
    a21, b = plant(model, zeta, rho)
    # p(s) + q(s) e^{-sD}: PD p = s^2 - a21, q = -b (k1 + k2 s); PID p = s (s^2 - a21),
    # q = -b (k2 s^2 + k1 s + k3). Coefficients lowest degree first.
    if k3 == 0:
        p, q = [-a21, 0, 1], [-b * k1, -b * k2]
    else:
        p, q = [0, -a21, 0, 1], [-b * k3, -b * k1, -b * k2]

    def at(c, w):
        return sum(cj * (1j * w) ** j for j, cj in enumerate(c))

    def sq(c):  # |c(iw)|^2 as coefficients in x = w^2
        re = [0] * len(c)
        im = [0] * len(c)
        for j, cj in enumerate(c):
            sign = 1 if (j // 2) % 2 == 0 else -1
            (re if j % 2 == 0 else im)[j // 2] += sign * cj
        out = [mp.mpf(0)] * (2 * len(c))
        for i, x in enumerate(re):
            for j, y in enumerate(re):
                out[i + j] += x * y
        for i, x in enumerate(im):
            for j, y in enumerate(im):
                out[i + j + 1] += x * y
        return out

    w_poly = [x - y for x, y in zip(sq(p), sq(q) + [0] * (len(sq(p)) - len(sq(q))))]
    while w_poly and w_poly[-1] == 0:
        w_poly.pop()
    best = None
    for x in mp.polyroots(list(reversed(w_poly)), maxsteps=200, extraprec=200):
        if abs(mp.im(x)) > mp.mpf(10) ** -25 or mp.re(x) <= 0:
            continue
        w = mp.sqrt(mp.re(x))
        theta = -mp.arg(-at(p, w) / at(q, w))
        if theta < 0:
            theta += 2 * mp.pi
        if best is None or theta / w < best[0]:
            best = (theta / w, w)
    return best


def main():
    for case in CASES:
        a21, b = plant(*case[1:4])
        check_hold(a21, b, mp.mpf("0.37"))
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
