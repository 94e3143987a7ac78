"""wip.digital (issue 27): its to_dict() equals `wip digital --json` less the model echo and the
version, the controller keywords are the CLI's options, and a bad value is refused naming it."""
import pytest

import wip

from conftest import HAND_ROBOT, assert_same, run_cli

CASES = [
    (["digital", "--sample-period", "0.1"], dict(sample_period=0.1)),
    (["digital", "--model", "physical", "--zeta", "8", "--k1", "8.21", "--k2", "3", "--k3", "0",
      "--sample-period", "0.31", "--delay-fraction", "1"],
     dict(model="physical", zeta=8.0, k1=8.21, k2=3.0, k3=0.0, sample_period=0.31,
          delay_fraction=1.0)),
    (["digital", "--sample-period", "0.05", "--delay", "0.07", "--derivative", "difference",
      "--derivative-filter", "0.02", "--anti-windup", "clamp"],
     dict(sample_period=0.05, delay=0.07, derivative="difference", derivative_filter=0.02,
          anti_windup="clamp")),
    (["digital"], {}),  # continuous: no multipliers, the delay margin
]


@pytest.mark.parametrize("args, kwargs", CASES, ids=[" ".join(c[0]) for c in CASES])
def test_digital_equals_the_cli(args, kwargs):
    cli = run_cli(*args)
    controller = cli["model"].pop("controller")
    cli.pop("model")
    cli.pop("wip_version")
    result = wip.digital(**kwargs)
    assert_same(cli, result.to_dict())
    assert set(result.to_dict()) == set(cli)  # nothing more, nothing less
    assert controller["sample_period"] == kwargs.get("sample_period", 0.0)
    assert controller["derivative"] == kwargs.get("derivative", "gyro")


def test_digital_gives_milliseconds_with_a_robot_file(tmp_path):
    robot = tmp_path / "robot.toml"
    robot.write_text(HAND_ROBOT)
    result = wip.digital(params=str(robot), k1=8.21, k2=3.0, k3=0.0, sample_period=0.31)
    assert result.si.sample_period_ms == pytest.approx(62.0)  # T = 0.2 s
    assert result.si.sample_period_max_ms == pytest.approx(
        200.0 * result.sample_period_max.value)


@pytest.mark.parametrize("kwargs, field", [
    (dict(sample_period=-0.1), "sample_period"),
    (dict(sample_period=float("nan")), "sample_period"),
    (dict(sample_period=0.1, delay=0.1, delay_fraction=1.0), "delay_fraction"),
    (dict(sample_period=0.1, delay=1000.0), "delay"),
    (dict(sample_period=0.1, k2=0.0, derivative_filter=0.1), "derivative_filter"),
    (dict(sample_period=0.1, derivative="imu"), "derivative"),
    (dict(sample_period="0.1"), "sample_period"),
])
def test_digital_refuses_bad_values_naming_the_keyword(kwargs, field):
    with pytest.raises(wip.InvalidArgument) as e:
        wip.digital(**kwargs)
    assert e.value.field == field


DIGITAL_KEYS = """[controller]
kp = 6.4
kd = 0.32
sample_period_s = 0.01
delay_s = 0.005
derivative = "difference"
"""


def test_digital_reads_a_robot_files_controller_as_the_cli(tmp_path):
    """The file's digital keys (T = 0.2 s: 10 ms = 0.05 tau), and a keyword given over them."""
    robot = tmp_path / "robot.toml"
    robot.write_text(HAND_ROBOT + DIGITAL_KEYS)
    for args, kwargs in [([], {}), (["--delay-fraction", "0.5"], dict(delay_fraction=0.5))]:
        cli = run_cli("digital", "--params", str(robot), *args)
        controller = cli["model"].pop("controller")
        cli.pop("model")
        cli.pop("wip_version")
        result = wip.digital(params=str(robot), **kwargs)
        assert_same(cli, result.to_dict())
        assert controller["sample_period"] == pytest.approx(0.05, rel=1e-12)
        assert controller["derivative"] == "difference"
    assert result.si.sample_period_ms == pytest.approx(10.0, rel=1e-12)
    assert result.si.delay_ms == pytest.approx(5.0, rel=1e-12)  # 0.5 T
