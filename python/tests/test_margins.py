"""wip.margins (issue 28): its to_dict() equals `wip margins --json` less the model echo and the
version, plus "response" (the frequency response of the CLI's --out as NumPy arrays, the same
numbers), and a bad value is refused naming the keyword."""
import csv

import numpy as np
import pytest

import wip

from conftest import HAND_ROBOT, assert_same, run_cli

ROBOT = ["--model", "physical", "--zeta", "8", "--rho", "0.2", "--k1", "8.21", "--k2", "3",
         "--k3", "0"]
ROBOT_KW = dict(model="physical", zeta=8.0, rho=0.2, k1=8.21, k2=3.0, k3=0.0)
CASES = [
    (["margins", "--k1", "1.5", "--k2", "0.05", "--k3", "0"], dict(k1=1.5, k2=0.05, k3=0.0)),
    (["margins", "--k1", "1.5", "--k2", "0.2", "--k3", "0.05", "--sample-period", "0.02",
      "--delay-fraction", "1"],
     dict(k1=1.5, k2=0.2, k3=0.05, sample_period=0.02, delay_fraction=1.0)),
    (["margins", *ROBOT], ROBOT_KW),
    (["margins", *ROBOT, "--sample-period", "0.02", "--delay-fraction", "1"],
     dict(ROBOT_KW, sample_period=0.02, delay_fraction=1.0)),
    (["margins", "--surface", "incline", "--eps", "0.1", "--sample-period", "0.05", "--delay",
      "0.03", "--derivative", "difference", "--derivative-filter", "0.02"],
     dict(surface="incline", eps=0.1, sample_period=0.05, delay=0.03, derivative="difference",
          derivative_filter=0.02)),
]


@pytest.mark.parametrize("args, kwargs", CASES, ids=[" ".join(c[0]) for c in CASES])
def test_margins_equals_the_cli_apart_from_the_response(args, kwargs):
    cli = run_cli(*args)
    controller = cli["model"].pop("controller")
    cli.pop("model")
    cli.pop("wip_version")
    result = wip.margins(**kwargs)
    d = result.to_dict()
    response = d.pop("response")
    assert_same(cli, d)
    assert set(d) == set(cli)  # nothing more, nothing less, apart from "response"
    assert set(response) == {"omega", "magnitude", "magnitude_db", "phase_deg", "re", "im"}
    assert isinstance(result.response.omega, np.ndarray)
    assert controller["sample_period"] == kwargs.get("sample_period", 0.0)


def test_response_is_the_clis_out_file(tmp_path):
    out = tmp_path / "response.csv"
    args = [*ROBOT, "--sample-period", "0.02", "--delay-fraction", "1"]
    run_cli("margins", *args, "--out", str(out))
    with open(out) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header, rows = rows[0], np.array(rows[1:], dtype=float)
    result = wip.margins(**ROBOT_KW, sample_period=0.02, delay_fraction=1.0)
    for i, name in enumerate(header):
        np.testing.assert_array_equal(getattr(result.response, name), rows[:, i])


def test_margins_lower_gain_margin_of_pd_is_the_k1_threshold():
    result = wip.margins(k1=1.5, k2=0.05, k3=0.0)
    a21, b = result.plant.a21, result.plant.b
    lower = [g for g in result.gain_margins if g.direction == "lower"]
    assert lower[0].factor == pytest.approx((-a21 / b) / 1.5, rel=1e-12)
    assert result.nyquist.consistent


def test_margins_accepts_a_robot_file_with_its_si_block(tmp_path):
    robot = tmp_path / "robot.toml"
    robot.write_text(HAND_ROBOT)
    cli = run_cli("margins", "--params", str(robot), "--k1", "8.21", "--k2", "3", "--k3", "0",
                  "--sample-period", "0.05")
    cli.pop("model")
    cli.pop("wip_version")
    d = wip.margins(params=str(robot), k1=8.21, k2=3.0, k3=0.0, sample_period=0.05).to_dict()
    d.pop("response")
    assert "si" in cli
    assert_same(cli, d)


@pytest.mark.parametrize("kwargs, field", [
    (dict(sample_period=-0.1), "sample_period"),
    (dict(surface="soft", nu=0.1), "surface"),
    (dict(sample_period=0.1, delay=0.1, delay_fraction=1.0), "delay_fraction"),
    (dict(sample_period=0.1, derivative="imu"), "derivative"),
])
def test_margins_refuses_bad_values_naming_the_keyword(kwargs, field):
    with pytest.raises(wip.InvalidArgument) as e:
        wip.margins(**kwargs)
    assert e.value.field == field
