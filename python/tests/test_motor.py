"""A robot file's [motor] (issue 27 item 2) from Python: wip.simulate runs the full equations with
the motor and returns the CLI's document, its model echo's "motor" included; an analysis of the
reduced flow refuses the motor as the CLI does."""
import pytest

import wip
from conftest import HAND_ROBOT, assert_same, run_cli

# tests/data/reference/motor_units.py: kt 0.05 N m/A, R 2 ohm, ke 0.05 V s/rad, G 30, V_s 12 V on
# the hand robot (U = 0.8 N m, T = 0.2 s): c_m = 7.03125, h_s = 11.25, stall 9 N m, no-load 8 rad/s.
MOTOR = """[motor]
torque_constant_N_m_per_A = 0.05
resistance_ohm = 2
back_emf_V_s_per_rad = 0.05
gear_ratio = 30
supply_voltage_V = 12
"""


def test_simulate_with_a_motor_equals_the_cli_and_echoes_the_motor(tmp_path):
    robot = tmp_path / "motor.toml"
    robot.write_text(HAND_ROBOT + MOTOR)
    cli = run_cli("simulate", "--params", str(robot), "--alpha0", "0.1", "--tau", "2")
    result = wip.simulate(params=str(robot), alpha0=0.1, tau=2.0).to_dict()
    model = cli.pop("model")  # the Python result carries no model echo (test_cli_equivalence.py)
    cli.pop("wip_version", None)
    assert_same(cli, result)
    assert model["motor"]["c_m"] == pytest.approx(7.03125, rel=1e-12)
    assert model["motor"]["h_s"] == pytest.approx(11.25, rel=1e-12)
    assert result["si"]["motor"]["stall_torque_N_m"] == pytest.approx(9.0, rel=1e-12)
    assert result["si"]["motor"]["no_load_speed_rad_per_s"] == pytest.approx(8.0, rel=1e-12)


@pytest.mark.parametrize("function", ["separatrix", "rh", "basin"])
def test_analyses_of_the_reduced_flow_refuse_the_motor(tmp_path, function):
    robot = tmp_path / "motor.toml"
    robot.write_text(HAND_ROBOT + MOTOR)
    kwargs = dict(grid=(4, 4)) if function == "basin" else {}
    with pytest.raises(wip.InvalidArgument) as e:
        getattr(wip, function)(params=str(robot), **kwargs)
    assert "motor" in str(e.value)
