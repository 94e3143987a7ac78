#!/usr/bin/env python3
"""Roots of the stationary function G near the flat pitchfork (issue 30 item 1), independently.

Paper preset, flat ground, PD with h0 = 0, zeta = 10, rho = 0.2 (ERRATA.md 2.4):
    G(alpha) = (zeta + 2) sin(alpha) - 2 (p cos(alpha) + q) k1 alpha,
    c_a = 2 rho / zeta, c_b = 2 / rho, p = c_b / 2, q = (zeta + 2) c_a / 2,
    k1* = (zeta + 2) / (2 (p + q)).
The coefficients are the doubles the library rounds them to (IEEE arithmetic in the same order),
and mpmath at 50 digits then finds the roots of the exact function with those coefficients, which
is the function the library's interval enclosures enclose. Also the blocked wheel's
g(alpha) = sin(alpha) - c_a k1 alpha at k1 = zeta / (2 rho) (SOFT.md D3), whose only root near 0
is 0 (sin a < a for a > 0 whenever c_a k1 >= 1).

Run: python3 pitchfork_roots.py  (prints the values copied into tests/certify_test.cc)
"""
import mpmath as mp

mp.mp.dps = 50
zeta, rho = 10.0, 0.2
c_a = 2.0 * rho / zeta
c_b = 2.0 / rho
p = c_b / 2.0
q = (zeta + 2.0) * c_a / 2.0
k1_star = (zeta + 2.0) / (2.0 * (p + q))


def G(alpha, k1):
    a = mp.mpf(alpha)
    return mp.mpf(zeta + 2.0) * mp.sin(a) - 2 * (mp.mpf(p) * mp.cos(a) + mp.mpf(q)) * mp.mpf(k1) * a


def slope_at_zero(k1):
    return mp.mpf(zeta + 2.0) - 2 * (mp.mpf(p) + mp.mpf(q)) * mp.mpf(k1)


print(f"k1_star = {k1_star!r}")
for label, k1 in (("k1*", k1_star), ("k1*(1-3e-10)", k1_star * (1 - 3e-10)),
                  ("k1*(1+3e-10)", k1_star * (1 + 3e-10))):
    d = slope_at_zero(k1)
    cubic = mp.mpf(k1) * mp.mpf(p) - mp.mpf(zeta + 2.0) / 6
    line = f"{label}: k1 = {k1!r}, G'(0) = {mp.nstr(d, 6)}, cubic coefficient {mp.nstr(cubic, 8)}"
    if d < 0:  # two more roots at about +-sqrt(-G'(0) / cubic)
        guess = mp.sqrt(-d / cubic)
        root = mp.findroot(lambda a: G(a, k1), guess)
        line += f", roots 0 and +-{mp.nstr(root, 20)}"
    else:
        line += ", the only root near 0 is 0"
    print(line)
k1_blocked = zeta / (2.0 * rho)
print(f"blocked wheel: k1 = {k1_blocked!r}, 1 - c_a k1 = {mp.nstr(1 - mp.mpf(c_a) * mp.mpf(k1_blocked), 6)}")
