#!/usr/bin/env python3
"""First Lyapunov coefficient l1 at the Hopf point of the reduced PID loop on flat ground.

An independent reference for tests/continuation_test.cc (never run at test time):
    python3 tests/data/reference/scripts/hopf_l1.py

The flow is re-implemented here from docs/ERRATA.md 2.3 (generic form, eps = 0) and 2.5, not
from the C++: state x = (alpha, alpha', A), A' = alpha,
    (2 + zeta sin^2 a) a'' = (zeta + 2) sin a - (zeta/2) a'^2 sin 2a - 2 (p cos a + q) h,
    h = k1 a + k2 a' + k3 A,
with (p, q) per preset (ERRATA 2.3): paper (1/rho, rho (1 + 2/zeta)), physical A (1,
rho (1 + 2/zeta)), physical B "physical-l" (1/rho, 1 + 2/zeta). The Hopf point is exact (ERRATA
2.5): k3_H = k2 (k1 s - zeta/2 - 1), s = p + q, omega^2 = k1 s - zeta/2 - 1.

l1 in Kuznetsov's (Elements of Applied Bifurcation Theory, 3rd ed., eq. 3.20) and MATCONT's
normalisation: A q = i omega q, A^T p = -i omega p, <q, q> = 1, <p, q> = 1 (<u, v> = conj(u)^T v),
    l1 = Re(<p, C(q,q,qbar)> - 2 <p, B(q, A^-1 B(q,qbar))> + <p, B(qbar, (2 i omega - A)^-1 B(q,q))>)
         / (2 omega).
B and C are the exact second and third derivative tensors of the flow (sympy), evaluated with
mpmath at 50 digits.
"""
import mpmath as mp
import sympy as sp

mp.mp.dps = 50
ZETA, RHO = sp.Rational(10), sp.Rational(1, 5)


def coefficients(preset, zeta, rho):
    if preset == "paper":
        return 1 / rho, rho * (1 + 2 / zeta)
    if preset == "physical":
        return sp.Integer(1), rho * (1 + 2 / zeta)
    if preset == "physical-l":
        return 1 / rho, 1 + 2 / zeta
    raise ValueError(preset)


def l1_at_hopf(preset, k1, k2):
    p, q = coefficients(preset, ZETA, RHO)
    s = p + q
    omega2 = k1 * s - ZETA / 2 - 1
    k3 = k2 * omega2
    a, ad, A = sp.symbols("a ad A")
    x = [a, ad, A]
    h = k1 * a + k2 * ad + k3 * A
    add = ((ZETA + 2) * sp.sin(a) - ZETA / 2 * ad**2 * sp.sin(2 * a) - 2 * (p * sp.cos(a) + q) * h) / (
        2 + ZETA * sp.sin(a) ** 2)
    F = [ad, add, a]
    at = {a: 0, ad: 0, A: 0}
    n = 3

    def num(e):
        return mp.mpf(sp.N(e.subs(at), 60)) if e.subs(at) != 0 else mp.mpf(0)

    J = mp.matrix(n, n)
    Bt = [[[mp.mpf(0)] * n for _ in range(n)] for _ in range(n)]
    Ct = [[[[mp.mpf(0)] * n for _ in range(n)] for _ in range(n)] for _ in range(n)]
    for i in range(n):
        for j in range(n):
            dj = sp.diff(F[i], x[j])
            J[i, j] = num(dj)
            for k in range(n):
                djk = sp.diff(dj, x[k])
                Bt[i][j][k] = num(djk)
                for l in range(n):
                    Ct[i][j][k][l] = num(sp.diff(djk, x[l]))

    def B(u, v):
        return mp.matrix([sum(Bt[i][j][k] * u[j] * v[k] for j in range(n) for k in range(n)) for i in range(n)])

    def C(u, v, w):
        return mp.matrix([sum(Ct[i][j][k][l] * u[j] * v[k] * w[l]
                              for j in range(n) for k in range(n) for l in range(n)) for i in range(n)])

    def dot(u, v):  # <u, v> = conj(u)^T v
        return sum(mp.conj(u[i]) * v[i] for i in range(n))

    omega = mp.sqrt(num(omega2))
    I = mp.eye(n)
    # q spans the kernel of A - i omega: solve with q[0] = 1 from the first two rows.
    M = J - 1j * omega * I
    qv = mp.matrix([1, 0, 0])
    sub = mp.matrix([[M[0, 1], M[0, 2]], [M[1, 1], M[1, 2]]])
    rest = mp.lu_solve(sub, mp.matrix([-M[0, 0], -M[1, 0]]))
    qv[1], qv[2] = rest[0], rest[1]
    assert mp.norm(M * qv) < mp.mpf(10) ** -40
    qv = qv / mp.sqrt(dot(qv, qv).real)
    Mt = J.T + 1j * omega * I
    pv = mp.matrix([1, 0, 0])
    sub = mp.matrix([[Mt[0, 1], Mt[0, 2]], [Mt[1, 1], Mt[1, 2]]])
    rest = mp.lu_solve(sub, mp.matrix([-Mt[0, 0], -Mt[1, 0]]))
    pv[1], pv[2] = rest[0], rest[1]
    assert mp.norm(Mt * pv) < mp.mpf(10) ** -40
    pv = pv / mp.conj(dot(pv, qv))
    qb = mp.matrix([mp.conj(c) for c in qv])
    s1 = mp.lu_solve(J, B(qv, qb))
    r = mp.lu_solve(2j * omega * I - J, B(qv, qv))
    total = dot(pv, C(qv, qv, qb)) - 2 * dot(pv, B(qv, s1)) + dot(pv, B(qb, r))
    return num(k3), omega, total.real / (2 * omega)


if __name__ == "__main__":
    # The cases of continuation_test.cc's HopfPointsOfThePidLoopWithTheirLyapunovCoefficients.
    for preset, k1, k2 in [("paper", sp.Rational(3, 2), sp.Rational(1, 5)),
                           ("physical-l", sp.Rational(3, 2), sp.Rational(1, 5)),
                           ("physical", sp.Integer(6), sp.Rational(1, 5))]:
        k3, omega, l1 = l1_at_hopf(preset, k1, k2)
        print(f"{preset}: k1 = {k1} k2 = {k2} k3_H = {mp.nstr(k3, 17)} omega = {mp.nstr(omega, 17)} "
              f"l1 = {mp.nstr(l1, 17)}")
