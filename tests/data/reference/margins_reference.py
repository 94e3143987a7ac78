#!/usr/bin/env python3
"""Reference margins of the loop broken at the torque (lib/include/wip/margins.h), independent of wip.

The plant is the closed form of docs/ERRATA.md 2.3 at alpha = 0 on flat ground (as
digital_reference.py): alpha'' = a21 alpha + b u, a21 = (zeta + 2) / 2, b = -(p + q), with
(p, q) = (1/rho, rho (1 + 2/zeta)) for the paper's model and (1, rho (1 + 2/zeta)) for the physical
one. The law adds its command, u = +C alpha, so the loop with 1 + L = 0 as the closed loop is
L = -C P, P(s) = b / (s^2 - a21), C(s) = k1 + k2 s + k3 / s.

Continuous: every crossing as a root of a polynomial in omega itself (not omega^2), by mp.polyroots
at 40 digits: |N(i w)|^2 - |D(i w)|^2 (gain crossovers), Im(N(i w) conj D(i w)) (phase
crossovers, Re L < 0; omega = 0 where L is finite), d/dw of |D|^2 / |D + N|^2 and |N|^2 / |D + N|^2
(the peaks, with the ends omega = 0 and infinity).

Digital (T = 0.02, one period of delay, gyro derivative, no filter): the zero-order-hold plant
from the partial fractions of P(s) / s (the standard ZOH formula, not a matrix exponential):
G(z) = (1 - 1/z) Z{P(s)/s} = (1 - 1/z) sum_i r_i z / (z - e^{p_i T}) for the angle and the same
with P(s) for the rate (the gyro), a delay of one period 1/z, and the law k1 + k3 T / (z - 1) on the
angle (the rectangle integral A_{k+1} = A_k + T alpha_k) and k2 on the rate. On the unit circle the
bilinear map z = (1 + i v) / (1 - i v), v = tan(theta / 2) in (0, inf) for theta in (0, pi), turns
every crossing condition into a real polynomial in v (roots by mp.polyroots); theta = 0 and
theta = pi (z = -1) are checked as ends.

Also: the open-loop unstable poles (Re s > 0, |z| > 1, the integrator's boundary pole excluded) and
the closed loop's unstable roots of D + N.

Run: /usr/bin/python3 tests/data/reference/margins_reference.py   (mpmath only; seconds)
"""
import mpmath as mp

mp.mp.dps = 40

CASES = [
    # name, model, zeta, rho, k1, k2, k3
    ("paper_pd", "P", 10, mp.mpf("0.2"), mp.mpf("1.5"), mp.mpf("0.05"), 0),
    ("paper_pid", "P", 10, mp.mpf("0.2"), mp.mpf("1.5"), mp.mpf("0.2"), mp.mpf("0.05")),
    ("readme_robot", "A", 8, mp.mpf("0.2"), mp.mpf("8.21"), mp.mpf(3), 0),
]
T = mp.mpf("0.02")


def plant(model, zeta, rho):
    zeta = mp.mpf(zeta)
    p = 1 / rho if model == "P" else mp.mpf(1)
    q = rho * (1 + 2 / zeta)
    return (zeta + 2) / 2, -(p + q)


# Polynomials as coefficient lists, lowest degree first.
def pmul(a, b):
    c = [mp.mpf(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            c[i + j] += x * y
    return c


def padd(a, b, w=1):
    n = max(len(a), len(b))
    return [(a[i] if i < len(a) else 0) + w * (b[i] if i < len(b) else 0) for i in range(n)]


def peval(a, x):
    v = 0
    for c in reversed(a):
        v = v * x + c
    return v


def pderiv(a):
    return [i * a[i] for i in range(1, len(a))] or [mp.mpf(0)]


def real_roots(poly, lo, hi):
    """Real roots of a real polynomial (lowest first) in (lo, hi), by mp.polyroots."""
    c = [mp.re(x) for x in poly]
    while len(c) > 1 and abs(c[-1]) < mp.mpf(10) ** -35 * max(abs(x) for x in c):
        c.pop()
    if len(c) < 2:
        return []
    roots = mp.polyroots(list(reversed(c)), maxsteps=400, extraprec=400)
    out = []
    for r in roots:
        r = mp.mpc(r)
        if abs(mp.im(r)) < mp.mpf(10) ** -20 * (1 + abs(r)) and lo < mp.re(r) < hi:
            out.append(mp.re(r))
    return sorted(out)


def conj_poly(a):
    return [mp.conj(x) for x in a]


class Loop:
    """L = N / D, with a map of the axis parameter t (omega, or v) to the point s or z."""

    def __init__(self, num, den, digital):
        self.num, self.den, self.digital = num, den, digital
        # The axis polynomials in the parameter t: A(t) = N(point(t)) times a common factor.
        if digital:  # z = (1 + i v) / (1 - i v): (1 - i v)^n p(z) = sum p_k (1 + i v)^k (1 - i v)^(n-k)
            n = max(len(num), len(den)) - 1
            self.n_t = self._bilinear(num, n)
            self.d_t = self._bilinear(den, n)
        else:  # s = i w
            self.n_t = [c * mp.mpc(0, 1) ** k for k, c in enumerate(num)]
            self.d_t = [c * mp.mpc(0, 1) ** k for k, c in enumerate(den)]

    @staticmethod
    def _bilinear(p, n):
        out = [mp.mpc(0)]
        plus, minus = [mp.mpc(1), mp.mpc(0, 1)], [mp.mpc(1), mp.mpc(0, -1)]
        for k, c in enumerate(p):
            term = [mp.mpc(c)]
            for _ in range(k):
                term = pmul(term, plus)
            for _ in range(n - k):
                term = pmul(term, minus)
            out = padd(out, term)
        return out

    def omega(self, t):
        return 2 * mp.atan(t) / T if self.digital else t

    def point(self, omega):
        return mp.expj(omega * T) if self.digital else mp.mpc(0, omega)

    def at(self, omega):
        s = self.point(omega)
        return peval(self.num, s) / peval(self.den, s)

    def sq(self, a):  # |a(t)|^2 for real t, a real polynomial
        return pmul(a, conj_poly(a))

    def im_cross(self, a, b):  # Im(a(t) conj b(t))
        return [mp.im(x) for x in pmul(a, conj_poly(b))]


def gain_crossovers(loop):
    out = []
    for t in real_roots(padd(loop.sq(loop.n_t), loop.sq(loop.d_t), -1), 0, mp.inf):
        w = loop.omega(t)
        pm = mp.arg(loop.at(w)) + mp.pi
        pm = pm % (2 * mp.pi)
        if pm <= 0:
            pm += 2 * mp.pi
        out.append((pm * 180 / mp.pi, w, pm / w))
    return out


def phase_crossovers(loop, integrator):
    pts = []
    if not integrator:
        pts.append(mp.mpf(0))
    pts += [loop.omega(t) for t in real_roots(loop.im_cross(loop.n_t, loop.d_t), 0, mp.inf)]
    if loop.digital:
        pts.append(mp.pi / T)
    out = []
    for w in pts:
        l = loop.at(w)
        if mp.re(l) < 0:
            out.append((-1 / mp.re(l), w, mp.im(l)))
    return out


def peak(loop, top, bottom):
    a, b = loop.sq(top), loop.sq(bottom)
    crit = padd(pmul(pderiv(a), b), pmul(a, pderiv(b)), -1)
    cands = [loop.omega(t) for t in real_roots(crit, 0, mp.inf)] + [mp.mpf(0)]
    if loop.digital:
        cands.append(mp.pi / T)
    best = (mp.mpf(1) if (top is loop.d_t and not loop.digital) else mp.mpf(-1), mp.inf)
    for w in cands:
        s = loop.point(w)
        nv, dv = peval(loop.num, s), peval(loop.den, s)
        v = abs((dv if top is loop.d_t else nv) / (dv + nv))
        if v > best[0]:
            best = (v, w)
    return best


def continuous_loop(a21, b, k1, k2, k3):
    num_c, den_c = [k1, k2], [mp.mpf(1)]
    if k3:
        num_c, den_c = [k3, k1, k2], [mp.mpf(0), mp.mpf(1)]
    return Loop([-b * c for c in num_c], pmul([-a21, 0, 1], den_c), False), bool(k3)


def digital_loop(a21, b, k1, k2, k3):
    lam = [mp.sqrt(a21), -mp.sqrt(a21)]
    # P(s) = b / ((s - l0)(s - l1)): residues of P(s)/s at 0, l0, l1 and of P(s) at l0, l1.
    res_angle = [(mp.mpf(0), b / (lam[0] * lam[1])), (lam[0], b / (lam[0] * (lam[0] - lam[1]))),
                 (lam[1], b / (lam[1] * (lam[1] - lam[0])))]
    res_rate = [(lam[0], b / (lam[0] - lam[1])), (lam[1], b / (lam[1] - lam[0]))]

    def zoh(residues):
        """(1 - 1/z) sum r z / (z - e^{pT}) = (z - 1) sum r / (z - e^{pT}); the pole p = 0's term
        (z - 1) r / (z - 1) = r is taken exactly, so that no factor z - 1 cancels numerically."""
        num, den = [mp.mpf(0)], [mp.mpf(1)]
        r0 = mp.mpf(0)
        for p, r in residues:
            if p == 0:
                r0 += r
                continue
            q = [-mp.exp(p * T), mp.mpf(1)]
            num = padd(pmul(num, q), [r * x for x in den])
            den = pmul(den, q)
        return padd(pmul(num, [mp.mpf(-1), mp.mpf(1)]), [r0 * x for x in den]), den

    na, da = zoh(res_angle)
    nr, dr = zoh(res_rate)
    # angle: (k1 (z - 1) + k3 T) / (z - 1) under PID; the delay: 1 / z
    ca_num, ca_den = ([k1 * (-1) + k3 * T, k1], [mp.mpf(-1), mp.mpf(1)]) if k3 else ([k1], [mp.mpf(1)])
    assert da == dr  # the same poles e^{p T}: one common denominator
    num = padd(pmul(ca_num, na), pmul(pmul([k2], nr), ca_den))
    den = pmul(pmul(ca_den, da), [mp.mpf(0), mp.mpf(1)])
    return Loop([-x for x in num], den, True), bool(k3)


def unstable(poly, digital, drop_boundary):
    roots = mp.polyroots(list(reversed([mp.re(c) for c in poly])), maxsteps=400, extraprec=400)
    count = 0
    for r in roots:
        if drop_boundary and abs(r - (1 if digital else 0)) < mp.mpf(10) ** -20:
            continue
        count += (abs(r) > 1) if digital else (mp.re(r) > 0)
    return count


def main():
    for name, model, zeta, rho, k1, k2, k3 in CASES:
        a21, b = plant(model, zeta, rho)
        print(f"# {name}: a21 = {mp.nstr(a21, 20)}, b = {mp.nstr(b, 20)}, "
              f"k1* = -a21/b = {mp.nstr(-a21 / b, 20)}, k1*/k1 = {mp.nstr(-a21 / b / k1, 20)}")
        for kind, builder in (("continuous", continuous_loop), ("digital T=0.02 R=1", digital_loop)):
            loop, integ = builder(a21, b, k1, k2, k3)
            # The highest coefficients of den may be zero-padded; the roots drop them.
            den = loop.den[:]
            while len(den) > 1 and den[-1] == 0:
                den.pop()
            print(f"  {kind}: open_loop_unstable_poles {unstable(den, loop.digital, integ)}, "
                  f"closed_loop_unstable {unstable(padd(loop.den, loop.num), loop.digital, False)}")
            for f, w, _ in phase_crossovers(loop, integ):
                print(f"    gain_margin factor {mp.nstr(f, 20)} frequency {mp.nstr(w, 20)}")
            for deg, w, dm in gain_crossovers(loop):
                print(f"    phase_margin degrees {mp.nstr(deg, 20)} frequency {mp.nstr(w, 20)} "
                      f"delay_margin {mp.nstr(dm, 20)}")
            ms = peak(loop, loop.d_t, padd(loop.d_t, loop.n_t))
            mt = peak(loop, loop.n_t, padd(loop.d_t, loop.n_t))
            print(f"    Ms {mp.nstr(ms[0], 20)} at {mp.nstr(ms[1], 20)}; "
                  f"Mt {mp.nstr(mt[0], 20)} at {mp.nstr(mt[1], 20)}")


if __name__ == "__main__":
    main()
