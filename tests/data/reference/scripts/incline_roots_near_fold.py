#!/usr/bin/env python3
"""Equilibria of the paper preset on the incline eps = 0.2 just above its fold, for
tests/cli_test.cc's CliEquilibria.JsonListsEachEnclosureAndTheCertificate (never run at test time):
    python3 tests/data/reference/scripts/incline_roots_near_fold.py

G(alpha) = N - 2 f(alpha) k1 alpha (docs/ERRATA.md 2.4, h0 = 0), re-implemented from the generic
form of ERRATA 2.3: theta = alpha - sigma eps, N = (zeta + 2) sin alpha + gamma sin eps cos theta,
f = p cos theta + q, paper preset (sigma, gamma, p, q) = (+1, 1, 1/rho, rho (1 + 2/zeta)),
zeta = 10, rho = 0.2. mpmath at 40 digits. The script first reproduces golden_smooth.json's
inclined_PD.P roots at k1 = 1.5, then prints the three roots at k1 = 1.1826397143 (2.7e-11 above
inclined_PD.P.k1_saddle_node.k1 = 1.1826397142731022, whose double root is at 0.4415560493036573).
"""
import mpmath as mp

mp.mp.dps = 40
zeta, rho, eps = mp.mpf(10), mp.mpf("0.2"), mp.mpf("0.2")
sigma, gamma, p, q = 1, 1, 1 / rho, rho * (1 + 2 / zeta)


def G(alpha, k1):
    theta = alpha - sigma * eps
    return (zeta + 2) * mp.sin(alpha) + gamma * mp.sin(eps) * mp.cos(theta) - 2 * (p * mp.cos(theta) + q) * k1 * alpha


def roots(k1, guesses):
    return [mp.findroot(lambda a: G(a, k1), g) for g in guesses]


golden = [mp.mpf("-0.6119197792233297"), mp.mpf("0.055084273729660946"), mp.mpf("1.1271871753941585")]
for r, g in zip(roots(mp.mpf("1.5"), golden), golden):
    assert abs(r - g) < 1e-14, (r, g)

k1 = mp.mpf("1.1826397143")
fold = mp.mpf("0.4415560493036573")
# The pair near the fold: G(fold +- d) changes sign; bracket each root on its side of the fold.
left = mp.findroot(lambda a: G(a, k1), (mp.mpf(-0.3), mp.mpf(0.3)), solver="anderson")
pair = [mp.findroot(lambda a: G(a, k1), (fold - mp.mpf("1e-3"), fold), solver="anderson"),
        mp.findroot(lambda a: G(a, k1), (fold, fold + mp.mpf("1e-3")), solver="anderson")]
for r in [left] + pair:
    assert abs(G(r, k1)) < mp.mpf(10) ** -35
    print(mp.nstr(r, 20))
