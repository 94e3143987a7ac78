"""The example (examples/phase_plane_and_pid.py) runs headless and writes its figures."""
import os
import subprocess
import sys

EXAMPLE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "phase_plane_and_pid.py")


def test_the_example_writes_its_figures(tmp_path):
    out = os.environ.get("WIP_EXAMPLE_OUT") or str(tmp_path)
    env = dict(os.environ, MPLBACKEND="Agg")
    subprocess.run([sys.executable, EXAMPLE, out], check=True, env=env, timeout=500)
    for name in ["basin.png", "stability_map.png", "tuning.png"]:
        path = os.path.join(out, name)
        assert os.path.getsize(path) > 5000, path
        with open(path, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_the_robot_log_of_the_worked_example_is_what_its_script_writes(tmp_path):
    """examples/robot_log.csv (the README's identification example) comes from a command:
    make_robot_log.py writes it again, byte for byte."""
    here = os.path.join(os.path.dirname(__file__), "..", "..", "examples")
    out = tmp_path / "robot_log.csv"
    subprocess.run([sys.executable, os.path.join(here, "make_robot_log.py"), str(out)], check=True,
                   timeout=120)
    with open(os.path.join(here, "robot_log.csv"), "rb") as f:
        assert out.read_bytes() == f.read()
