"""Shared helpers of the Python tests: the CLI (its path from CTest's WIP_CLI) and a comparison of
a summary's to_dict() with the CLI's --json document."""
import json
import math
import os
import subprocess

import pytest


# The C++ tests' hand robot (T = 0.2 s, U = 0.8 N m): a robot file's [robot] section.
HAND_ROBOT = """[robot]
pendulum_mass = 5
wheel_mass = 0.5
wheel_radius = 0.08
pendulum_length = 0.4
gravity = 10
"""


def cli_path():
    path = os.environ.get("WIP_CLI", "")
    if not path or not os.access(path, os.X_OK):
        pytest.skip("WIP_CLI (the wip executable, set by CTest) is not available")
    return path


def run_cli(*args):
    """The JSON document of `wip ARGS --json`."""
    out = subprocess.run([cli_path(), *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def assert_same(cli, py, path="", tol=0.0, strict_null=True):
    """Every field of the CLI's document is in the Python result with the same value: numbers
    exactly (or to `tol`, relative), None for null, as to_dict() gives (NaN too where not
    `strict_null`: an attribute); arrays compared as lists."""
    if hasattr(py, "tolist"):
        py = py.tolist()
    if isinstance(cli, dict):
        assert isinstance(py, dict), f"{path}: {py!r} is not a dict"
        for key, value in cli.items():
            assert key in py, f"{path}.{key} is missing from the Python result"
            assert_same(value, py[key], f"{path}.{key}", tol, strict_null)
    elif isinstance(cli, list):
        assert isinstance(py, (list, tuple)), f"{path}: {py!r} is not a list"
        assert len(cli) == len(py), f"{path}: {len(cli)} items in the CLI, {len(py)} in Python"
        for i, (a, b) in enumerate(zip(cli, py)):
            assert_same(a, b, f"{path}[{i}]", tol, strict_null)
    elif cli is None:
        assert py is None or (not strict_null and isinstance(py, float) and math.isnan(py)), \
            f"{path}: {py!r} != null"
    elif strict_null:
        assert py is not None, f"{path}: None where the CLI has {cli!r}"
        assert_same(cli, py, path, tol, strict_null=False)
    elif isinstance(cli, bool) or isinstance(cli, str):
        assert cli == py, f"{path}: CLI {cli!r}, Python {py!r}"
    else:
        assert isinstance(py, (int, float)) and not isinstance(py, bool), f"{path}: {py!r}"
        assert cli == py or abs(cli - py) <= tol * max(1.0, abs(cli), abs(py)), \
            f"{path}: CLI {cli!r}, Python {py!r}"
