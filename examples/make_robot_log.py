"""Writes examples/robot_log.csv, the README's worked example log: the robot of robot.toml as it
really is (the body lighter than measured, m = 4 kg, so zeta = 8; a motor that gives 85% of the
commanded torque), caught from a push to alpha = 0.25 rad under the firmware's gains, logged at
100 Hz for 8 s with Gaussian noise (IMU tilt 2e-3 rad, wheel encoder 1e-3 rad).

    PYTHONPATH=build/python python3 examples/make_robot_log.py examples/robot_log.csv
"""
import sys

import numpy as np

import wip

T = 0.2                    # s, sqrt(l / g) of robot.toml
U = 2 * 0.5 * 0.08 * 10.0  # N m, the torque unit 2 M r g of robot.toml
MOTOR = 0.85
kp, kd = 6.4, 0.32         # the firmware's gains (robot.toml [controller])
# The applied torque MOTOR * (kp alpha + kd d alpha/dt), dimensionless: k1 = MOTOR kp / U, ...
k1, k2 = MOTOR * kp / U, MOTOR * kd / (U * T)

run = wip.simulate(model="physical", zeta=8.0, rho=0.2, k1=k1, k2=k2, alpha0=0.25, tau=40.0,
                   dt_out=0.05, rtol=1e-12, atol=1e-14)
rng = np.random.default_rng(2026)
t = T * run.tau
alpha = run.states[:, 0] + rng.normal(0.0, 2e-3, t.size)
beta = run.states[:, 2] + rng.normal(0.0, 1e-3, t.size)
with open(sys.argv[1], "w") as f:
    f.write("# robot_log.csv: examples/make_robot_log.py (synthetic: m = 4 kg, motor at 85%)\n")
    f.write("t,alpha,beta\n")
    for row in zip(t, alpha, beta):
        f.write("%.4f,%.6f,%.6f\n" % row)
