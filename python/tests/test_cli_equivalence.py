"""The Python results equal the CLI's JSON for the same inputs, a few cases per function (issue
17): the summary's to_dict() holds every field of `wip CMD --json`, and the model and gains the
keywords resolve to are the CLI's model echo."""
import pytest

import wip
from wip._kwargs import _resolve

from conftest import HAND_ROBOT, assert_same, run_cli

# (CLI arguments, Python function, keywords, gain case of the subcommand)
CASES = [
    (["equilibria", "--surface", "incline", "--eps", "0.2"], "equilibria",
     dict(surface="incline", eps=0.2), "phase_plane"),
    (["equilibria", "--model", "physical", "--k1", "6", "--range", "-2", "2"], "equilibria",
     dict(model="physical", k1=6.0, range=(-2.0, 2.0)), "phase_plane"),
    (["equilibria", "--k3", "0.05", "--k2", "0.2"], "equilibria", dict(k3=0.05, k2=0.2), "phase_plane"),
    (["equilibria", "--surface", "soft", "--nu", "0.05"], "equilibria",
     dict(surface="soft", nu=0.05), "phase_plane"),
    (["separatrix"], "separatrix", {}, "phase_plane"),
    (["separatrix", "--surface", "incline", "--eps", "0.2", "--model", "physical-l"], "separatrix",
     dict(surface=wip.Surface.incline, eps=0.2, model=wip.Preset.physical_l), "phase_plane"),
    (["basin", "--grid", "12x10", "--tau", "50"], "basin", dict(grid=(12, 10), tau=50.0), "phase_plane"),
    (["basin", "--grid", "10x10", "--tau", "40", "--k1", "2.5", "--k2", "0.3", "--sample-period",
      "0.05", "--delay-fraction", "0.5", "--derivative", "difference"], "basin",
     dict(grid=(10, 10), tau=40.0, k1=2.5, k2=0.3, sample_period=0.05, delay_fraction=0.5,
          derivative="difference"), "phase_plane"),
    (["basin", "--surface", "incline", "--eps", "0.1", "--grid", "8x8", "--alpha", "-1:1",
      "--threads", "1"], "basin",
     dict(surface="incline", eps=0.1, grid="8x8", alpha="-1:1", threads=1), "phase_plane"),
    (["sweep", "--param", "sample_period", "--from", "0.01", "--to", "0.1", "--steps", "4",
      "--quantity", "spectral_radius", "--delay-fraction", "1"], "sweep",
     dict(param="sample_period", from_=0.01, to=0.1, steps=4, quantity="spectral_radius",
          delay_fraction=1.0), "phase_plane"),
    (["map", "--x", "k1:1.3:3:4", "--y", "sample_period:0.01:0.2:3", "--derivative", "difference"],
     "stability_map", dict(x="k1:1.3:3:4", y="sample_period:0.01:0.2:3", derivative="difference"),
     "pid"),
    (["sweep", "--param", "eps", "--from", "0", "--to", "0.3", "--steps", "7", "--quantity", "area"],
     "sweep", dict(param="eps", from_=0.0, to=0.3, steps=7, quantity="area"), "phase_plane"),
    (["sweep", "--param", "k1", "--from", "0.5", "--to", "3", "--steps", "6"], "sweep",
     dict(param=wip.Parameter.k1, from_=0.5, to=3.0, steps=6), "phase_plane"),
    (["sweep", "--param", "zeta", "--from", "5", "--to", "15", "--steps", "3", "--quantity",
      "threshold", "--surface", "incline", "--eps", "0.1"], "sweep",
     dict(param="zeta", from_=5.0, to=15.0, steps=3, quantity="threshold", surface="incline",
          eps=0.1), "phase_plane"),
    (["rh"], "rh", {}, "pid"),
    (["rh", "--k3", "0.45"], "rh", dict(k3=0.45), "pid"),
    (["rh", "--surface", "incline", "--eps", "0.1", "--model", "physical", "--k1", "6"], "rh",
     dict(surface="incline", eps=0.1, model="physical", k1=6.0), "pid"),
    (["map", "--x", "k2:0:1:12", "--y", "k3:0:1:10"], "stability_map",
     dict(x="k2:0:1:12", y=("k3", 0.0, 1.0, 10)), "pid"),
    (["map", "--x", "k1:0.5:3:9", "--y", "k2:0:1:8", "--metric", "hurwitz"], "stability_map",
     dict(x="k1:0.5:3:9", y="k2:0:1:8", metric="hurwitz"), "pid"),
    (["tune", "--bound", "k1:0.5:5", "--bound", "k2:0.01:2", "--global-evaluations", "60",
      "--local-evaluations", "30", "--history", ""], "tune",
     dict(bound=["k1:0.5:5", ("k2", 0.01, 2.0)], global_evaluations=60, local_evaluations=30), "pid"),
    (["simulate"], "simulate", {}, "phase_plane"),
    (["simulate", "--k1", "1.2", "--k2", "0.1", "--alpha0", "0.3", "--tau", "30",
      "--stop-when-caught"], "simulate",
     dict(k1=1.2, k2=0.1, alpha0=0.3, tau=30.0, stop_when_caught=True), "phase_plane"),
    (["simulate", "--method", "rk4", "--tau", "5", "--threshold", "alpha:0.2:down"], "simulate",
     dict(method="rk4", tau=5.0, threshold="alpha:0.2:down"), "phase_plane"),
    (["simulate", "--surface", "soft", "--alpha0", "-0.1", "--alpha-dot0", "-0.1", "--tau", "200"],
     "simulate", dict(surface="soft", alpha0=-0.1, alpha_dot0=-0.1, tau=200.0), "phase_plane"),
    # The hybrid loop (issue 27): sampled, delayed, on flat and on soft ground.
    (["simulate", "--sample-period", "0.02", "--delay-fraction", "0.5", "--derivative",
      "difference", "--tau", "5"], "simulate",
     dict(sample_period=0.02, delay_fraction=0.5, derivative="difference", tau=5.0), "phase_plane"),
    (["simulate", "--surface", "soft", "--alpha0", "-0.1", "--alpha-dot0", "-0.1", "--tau", "20",
      "--sample-period", "0.05", "--delay", "0.02"], "simulate",
     dict(surface="soft", alpha0=-0.1, alpha_dot0=-0.1, tau=20.0, sample_period=0.05, delay=0.02),
     "phase_plane"),
    (["cycle", "--cycles", "1"], "cycle", dict(cycles=1), "pid"),
    (["continue", "--param", "k3", "--from", "0.05", "--to", "1"], "continue_branch",
     dict(param="k3", from_=0.05, to=1.0), "pid"),
    (["continue", "--model", "physical-l", "--k3", "0", "--k2", "0.05", "--param", "eps", "--from",
      "0", "--to", "0.4"], "continue_branch",
     dict(model="physical-l", k3=0.0, k2=0.05, param="eps", from_=0.0, to=0.4), "pid"),
    (["continue", "--param", "k3", "--from", "0.01", "--to", "2", "--start", "hopf", "--param2",
      "eps", "--from2", "0.4", "--to2", "0"], "continue_branch",
     dict(param="k3", from_=0.01, to=2.0, start="hopf", param2="eps", from2=0.4, to2=0.0), "pid"),
    (["continue", "--surface", "incline", "--eps", "0.4", "--param", "k3", "--from", "0.05", "--to",
      "0.2", "--start", "cycle"], "continue_branch",
     dict(surface="incline", eps=0.4, param="k3", from_=0.05, to=0.2, start="cycle"), "pid"),
]


def _ids(case):
    return " ".join(case[0])


@pytest.mark.parametrize("args, function, kwargs, gain_case", CASES, ids=[_ids(c) for c in CASES])
def test_python_equals_cli(args, function, kwargs, gain_case):
    cli = run_cli(*args)
    result = getattr(wip, function)(**kwargs)
    model_echo = cli.pop("model")
    cli.pop("wip_version")
    cli.pop("history_csv", None)  # tune's history file; Python returns the history itself
    assert_same(cli, result.to_dict())
    # The digital controller's echo (CLI.md's third round) is the Python result's "controller".
    controller_echo = model_echo.pop("controller", None)
    if controller_echo is not None:
        assert_same(controller_echo, result.to_dict()["controller"])
    # The keywords resolve to the model and gains the CLI used.
    resolve_kwargs = dict(kwargs, model=kwargs.get("model", "paper"))
    if function == "cycle":
        resolve_kwargs["surface"] = "soft"
    m, c, _ = _resolve({k: v for k, v in resolve_kwargs.items()
                     if k in ("zeta", "rho", "model", "surface", "eps", "nu", "curve", "k1", "k2",
                              "k3", "h0", "params", "torque_limit", "wheel_speed_limit")},
                    gain_case)
    assert_same(model_echo, dict(m.to_dict(), gains=c.to_dict(), **{
        k: v for k, v in c.to_dict().items() if k in ("torque_limit", "wheel_speed_limit")}))


def test_simulate_out_npy_is_read_by_numpy_and_equals_the_csv_and_the_python_trajectory(tmp_path):
    """`wip simulate --out traj.npy` (the format follows the extension) is a structured array that
    numpy.load reads directly; its columns equal the CSV's, bit for bit (the CSV's shortest
    round-trip numbers), and the Python trajectory."""
    import subprocess

    import numpy as np

    from conftest import cli_path

    args = ["simulate", "--alpha0", "0.3", "--tau", "20", "--dt-out", "0.05"]
    npy, csv = tmp_path / "traj.npy", tmp_path / "traj.csv"
    for out in (npy, csv):
        subprocess.run([cli_path(), *args, "--out", str(out)], check=True, capture_output=True)
    a = np.load(npy)
    assert a.dtype.names == ("tau", "alpha", "alpha_dot", "beta", "beta_dot", "A", "mode")
    assert a.shape == (401,)
    b = np.genfromtxt(csv, delimiter=",", names=True, skip_header=1)
    for name in a.dtype.names:
        assert np.array_equal(a[name], b[name]), name
    py = wip.simulate(alpha0=0.3, tau=20.0, dt_out=0.05)
    assert np.array_equal(a["tau"], py.tau)
    assert np.array_equal(a["alpha"], py.states[:, 0])


def test_simulate_sampled_commands_equal_the_cli_out_command_column(tmp_path):
    """Under the sampled loop `--out` gains a `command` column (the held command at each
    sample) and wip.simulate its `commands` array: the same values, bit for bit."""
    import subprocess

    import numpy as np

    from conftest import cli_path

    args = ["simulate", "--alpha0", "0.2", "--tau", "3", "--dt-out", "0.01", "--sample-period",
            "0.02", "--delay", "0.03", "--derivative", "difference"]
    npy = tmp_path / "sampled.npy"
    subprocess.run([cli_path(), *args, "--out", str(npy)], check=True, capture_output=True)
    a = np.load(npy)
    assert a.dtype.names[-1] == "command"
    py = wip.simulate(alpha0=0.2, tau=3.0, dt_out=0.01, sample_period=0.02, delay=0.03,
                      derivative="difference")
    assert np.array_equal(a["command"], py.commands)
    assert np.array_equal(a["alpha"], py.states[:, 0])
    assert len(set(py.commands[:6])) < 6  # held: constant between landings


# A robot file (the C++ tests' hand robot: T = 0.2 s, U = 0.8 N m) with PD firmware gains
# Kp = 6.4 N m/rad, Kd = 0.32 N m s/rad (k1 = 8, k2 = 2 under the default physical preset).
ROBOT = HAND_ROBOT + """torque_limit = 100
wheel_speed_limit = 400
[controller]
kp = 6.4
kd = 0.32
"""

SI_CASES = [
    (["rh"], "rh", {}),
    (["simulate", "--tau", "3"], "simulate", dict(tau=3.0)),
    (["simulate", "--surface", "soft", "--tau", "5"], "simulate", dict(surface="soft", tau=5.0)),
    (["equilibria"], "equilibria", {}),
    (["equilibria", "--surface", "soft"], "equilibria", dict(surface="soft")),
    (["separatrix"], "separatrix", {}),
    (["basin", "--grid", "8x8", "--tau", "30"], "basin", dict(grid=(8, 8), tau=30.0)),
    (["sweep", "--param", "k1", "--from", "6", "--to", "9", "--steps", "3"], "sweep",
     dict(param="k1", from_=6.0, to=9.0, steps=3)),
    (["map", "--x", "k2:0.5:2:4", "--y", "k3:0:1:3"], "stability_map",
     dict(x="k2:0.5:2:4", y="k3:0:1:3")),
    (["tune", "--bound", "k1:5:12", "--bound", "k2:0.5:4", "--global-evaluations", "40",
      "--local-evaluations", "20", "--history", ""], "tune",
     dict(bound=["k1:5:12", "k2:0.5:4"], global_evaluations=40, local_evaluations=20)),
    (["continue", "--param", "k3", "--from", "0.05", "--to", "1"], "continue_branch",
     dict(param="k3", from_=0.05, to=1.0)),
]


@pytest.mark.parametrize("args, function, kwargs", SI_CASES, ids=[" ".join(c[0]) for c in SI_CASES])
def test_python_equals_cli_with_a_robot_file_si_block_included(tmp_path, args, function, kwargs):
    robot = tmp_path / "robot.toml"
    robot.write_text(ROBOT)
    cli = run_cli(*args, "--params", str(robot))
    result = getattr(wip, function)(params=str(robot), **kwargs).to_dict()
    assert "si" in cli and "si" in result
    for key in ("model", "wip_version", "history_csv"):
        cli.pop(key, None)
    assert_same(cli, result)


def test_identify_equals_the_cli_and_finds_the_robot(tmp_path):
    """`wip identify` and wip.identify on the same tau log: the same estimates, covariance and
    verdicts (all but the fit's wall time)."""
    import subprocess

    from conftest import cli_path

    log = tmp_path / "run.csv"
    subprocess.run([cli_path(), "simulate", "--model", "physical", "--k1", "8", "--k2", "2",
                    "--alpha0", "0.3", "--tau", "10", "--dt-out", "0.05", "--out", str(log)],
                   check=True, capture_output=True)
    args = ["--model", "physical", "--k1", "8", "--k2", "2", "--zeta", "9", "--rho", "0.22"]
    cli = run_cli("identify", *args, "--data", str(log), "--fit", "zeta,rho")
    result = wip.identify(model="physical", k1=8.0, k2=2.0, zeta=9.0, rho=0.22, data=str(log),
                          fit=["zeta", "rho"]).to_dict()
    for doc in (cli, result):
        doc.pop("seconds")
    for key in ("model", "wip_version"):
        cli.pop(key)
    assert_same(cli, result)
    assert abs(result["estimates"]["zeta"]["value"] - 10.0) < 1e-6
    assert abs(result["estimates"]["rho"]["value"] - 0.2) < 1e-7
    # The correlation's rows are the estimates in the fit's order, which the dict keeps (JSON's
    # objects are sorted: its correlation_names say the order); a review found rho before zeta.
    assert list(result["estimates"]) == ["zeta", "rho"] == cli["correlation_names"]
    assert len(result["residuals"]["alpha"]) == 201


# Results whose CLI JSON holds null (the scalar engine's basin has no exact area; a sweep row with
# no separatrix; soft ground's fields): to_dict() holds None exactly there, not NaN (issue 30).
NULL_CASES = [
    (["basin", "--grid", "6x5", "--tau", "30", "--engine", "scalar"], "basin",
     dict(grid=(6, 5), tau=30.0, engine="scalar")),
    (["basin", "--grid", "6x5", "--tau", "30", "--surface", "incline", "--eps", "0.1"], "basin",
     dict(grid=(6, 5), tau=30.0, surface="incline", eps=0.1)),
    (["sweep", "--param", "eps", "--from", "0", "--to", "0.3", "--steps", "7", "--quantity", "area"],
     "sweep", dict(param="eps", from_=0.0, to=0.3, steps=7, quantity="area")),
    (["simulate", "--surface", "soft", "--tau", "50"], "simulate", dict(surface="soft", tau=50.0)),
    (["separatrix", "--surface", "incline", "--eps", "0.2"], "separatrix",
     dict(surface="incline", eps=0.2)),
    (["cycle", "--cycles", "1"], "cycle", dict(cycles=1)),
]


@pytest.mark.parametrize("args, function, kwargs", NULL_CASES, ids=[" ".join(c[0]) for c in NULL_CASES])
def test_to_dict_holds_none_exactly_where_the_cli_json_has_null(args, function, kwargs):
    cli = run_cli(*args)
    for key in ("model", "wip_version"):
        cli.pop(key)
    assert_same(cli, getattr(wip, function)(**kwargs).to_dict(), strict_null=True)
