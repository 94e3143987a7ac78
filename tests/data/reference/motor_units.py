#!/usr/bin/env python3
"""The DC motor's hand values for tests/motor_test.cc and tests/cli_motor_test.cc, in exact
rational arithmetic (fractions), independent of the library.

Motor: kt = 0.05 N m/A, R = 2 ohm, ke = 0.05 V s/rad, G = 30, V_s = 12 V.
Robot (si_test.cc's, worked by hand): m = 5 kg, M = 0.5 kg, r = 0.08 m, l = 0.4 m, g = 10 m/s^2:
T_s = sqrt(l/g) = 0.2 s, U = 2 M r g = 0.8 N m (physical), 2 M l g = 4 N m (physical-l).

  stall torque   G kt V_s / R          (the torque at omega = 0, full voltage)
  no-load speed  V_s / (G ke)          (the speed at which the full-voltage torque is 0)
  slope          G^2 kt ke / R         (N m s/rad: the back-EMF's damping)
  c_m = slope / (U T_s), h_s = stall / U, no-load speed in tau units = h_s / c_m = omega_0 T_s.
"""
from fractions import Fraction as F

kt, R, ke, G, V = F(5, 100), F(2), F(5, 100), F(30), F(12)
M, r, l, g = F(1, 2), F(8, 100), F(4, 10), F(10)
T = F(2, 10)  # sqrt(0.4 / 10) = 0.2 exactly
assert T * T == l / g

stall = G * kt * V / R
no_load = V / (G * ke)
slope = G * G * kt * ke / R
print(f"stall torque      {float(stall)!r} N m")
print(f"no-load speed     {float(no_load)!r} rad/s")
print(f"slope             {float(slope)!r} N m s/rad")
for name, U in (("physical", 2 * M * r * g), ("physical-l", 2 * M * l * g)):
    c_m, h_s = slope / (U * T), stall / U
    print(f"{name:10s} U = {float(U)!r} N m: c_m = {float(c_m)!r}, h_s = {float(h_s)!r}, "
          f"no-load speed (tau) = {float(h_s / c_m)!r} = omega_0 T_s = {float(no_load * T)!r}")

# examples/robot_motor.toml's motor (the README robot, G = 20, R = 0.5 ohm):
kt2, R2, ke2, G2, V2 = F(5, 100), F(1, 2), F(5, 100), F(20), F(12)
U = 2 * M * r * g
print(f"robot_motor.toml: stall {float(G2 * kt2 * V2 / R2)!r} N m, no-load "
      f"{float(V2 / (G2 * ke2))!r} rad/s, c_m = {float(G2 * G2 * kt2 * ke2 / R2 / (U * T))!r}, "
      f"h_s = {float(G2 * kt2 * V2 / R2 / U)!r}")
