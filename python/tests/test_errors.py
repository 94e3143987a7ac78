"""The keyword API's errors (issue 30, the second fuzz campaign): a keyword of the wrong type is
refused in one line naming the keyword, an error names the keyword the user typed (not the
library's field), counts are bounded as the CLI bounds them, paths may be os.PathLike."""
import pathlib
import time

import numpy as np
import pytest

import wip

from conftest import HAND_ROBOT

# (function, keywords, the keyword named): each keyword of the wrong type.
WRONG_TYPES = [
    ("simulate", dict(tau="5"), "tau"),
    ("simulate", dict(alpha0=True), "alpha0"),
    ("simulate", dict(alpha_dot0=None), "alpha_dot0"),
    ("simulate", dict(dt_out=[0.1]), "dt_out"),
    ("simulate", dict(method=3), "method"),
    ("simulate", dict(equations=1.0), "equations"),
    ("simulate", dict(max_steps=1.5), "max_steps"),
    ("simulate", dict(detect_fall="yes"), "detect_fall"),
    ("simulate", dict(stop_when_caught=1), "stop_when_caught"),
    ("simulate", dict(threshold=0.2), "threshold"),
    ("simulate", dict(surface="soft", seed=1.0, noise=0.1), "seed"),
    ("simulate", dict(surface="soft", zeno_switches="50"), "zeno_switches"),
    ("simulate", dict(zeta="10"), "zeta"),
    ("simulate", dict(k1="1.5"), "k1"),
    ("simulate", dict(h0=None), "h0"),
    ("simulate", dict(surface=3), "surface"),
    ("simulate", dict(model=3), "model"),
    ("simulate", dict(controller="pd"), "controller"),
    ("simulate", dict(params=5), "params"),
    ("simulate", dict(curve=1), "curve"),
    ("equilibria", dict(max_cells="many"), "max_cells"),
    ("equilibria", dict(initial_grid=64.0), "initial_grid"),
    ("equilibria", dict(min_cell="0"), "min_cell"),
    ("equilibria", dict(range=("a", 1.0)), "range"),
    ("separatrix", dict(curve_points=400.0), "curve_points"),
    ("separatrix", dict(sample_spacing="0.01"), "sample_spacing"),
    ("basin", dict(grid=(8.0, 8)), "grid"),
    ("basin", dict(engine=1), "engine"),
    ("basin", dict(tau=None), "tau"),
    ("basin", dict(grid=(4, 4), progress=1), "progress"),
    ("sweep", dict(param=3), "param"),
    ("sweep", dict(from_="0"), "from_"),
    ("sweep", dict(steps=5.0), "steps"),
    ("sweep", dict(quantity=0), "quantity"),
    ("stability_map", dict(metric=0), "metric"),
    ("stability_map", dict(x=("k2", 0.0, 1.0, 4.5)), "x"),
    ("stability_map", dict(trace_boundary="no"), "trace_boundary"),
    ("stability_map", dict(basin_tau="100"), "basin_tau"),
    ("tune", dict(bound=["k1:0.5:5"], initial_tilts=0.1), "initial_tilts"),
    ("tune", dict(bound=["k1:0.5:5"], robust_ise=1), "robust_ise"),
    ("tune", dict(bound=[("k1", "0.5", 5.0)]), "bound"),
    ("tune", dict(bound=["k1:0.5:5"], objective=1), "objective"),
    ("cycle", dict(noise=0.1, runs=2.0), "runs"),
    ("cycle", dict(noise="0.1"), "noise"),
    ("cycle", dict(cycles=None), "cycles"),
    ("continue_branch", dict(param="k3", from_="0.05", to=1.0), "from_"),
    ("continue_branch", dict(param="k3", from_=0.05, to=1.0, max_step="0.1"), "max_step"),
    ("continue_branch", dict(param="k3", from_=0.05, to=1.0, start=2), "start"),
    ("continue_branch", dict(param=None, from_=0.05, to=1.0), "param"),
    ("identify", dict(data="log.csv", fit="zeta", step="0.02"), "step"),
    ("identify", dict(data="log.csv", fit=[1], ), "fit"),
    ("identify", dict(data=5, fit="zeta"), "data"),
]


@pytest.mark.parametrize("function, kwargs, field", WRONG_TYPES,
                         ids=[f"{f} {k}" for f, k, _ in WRONG_TYPES])
def test_a_wrong_type_is_refused_in_one_line_naming_the_keyword(function, kwargs, field):
    with pytest.raises(wip.InvalidArgument) as e:
        getattr(wip, function)(**kwargs)
    assert e.value.field == field
    assert field in str(e.value)
    assert "\n" not in str(e.value) and "incompatible" not in str(e.value)


def test_numpy_scalars_are_numbers_and_counts():
    s = wip.simulate(tau=np.float64(2.0), alpha0=np.float32(0.25), max_steps=np.int64(10**6),
                     k1=np.int64(2))
    assert s.final.tau == pytest.approx(2.0)
    b = wip.basin(grid=(np.int64(4), np.int32(3)), tau=np.float64(10.0), threads=np.int8(1))
    assert b.trajectories == 12


# (function, keywords, the keyword named): the library's field is named otherwise.
RENAMED = [
    ("separatrix", dict(sample_spacing=1e-300), "sample_spacing"),
    ("cycle", dict(noise=0.1, runs=0), "runs"),
    ("cycle", dict(noise=0.1, runs=10**6), "runs"),
    ("continue_branch", dict(param="k3", from_=0.05, to=1.0, max_step=1e-12), "max_step"),
    ("sweep", dict(param="k1", from_=1e9, to=2.0), "from_"),
    ("stability_map", dict(metric="basin_area", basin_tau=-1.0), "basin_tau"),
    ("stability_map", dict(metric="basin_area", basin_grid=(0, 5)), "basin_grid"),
    ("continue_branch", dict(param="k1", from_=1e9, to=2.0), "from_"),
]


@pytest.mark.parametrize("function, kwargs, field", RENAMED, ids=[f"{f} {k}" for f, k, _ in RENAMED])
def test_an_error_names_the_keyword_not_the_library_field(function, kwargs, field):
    with pytest.raises(wip.InvalidArgument) as e:
        getattr(wip, function)(**kwargs)
    assert e.value.field == field
    message = str(e.value)
    for library in ("dt_out", "noise_runs", "min_step"):
        assert library not in message, message
    assert message.startswith(field), message


# Counts and sizes bounded as the CLI bounds them, refused at once with the field and the range.
BOUNDED = [
    ("equilibria", dict(max_cells=10**12), "max_cells"),
    ("separatrix", dict(curve_points=10**9), "curve_points"),
    ("separatrix", dict(search_limit=1e12), "search_limit"),
    ("simulate", dict(surface="soft", zeno_switches=10**9), "zeno_switches"),
    ("basin", dict(grid=(10**5, 2)), "grid"),
    ("sweep", dict(steps=10**7), "steps"),
    ("cycle", dict(cycles=10**6), "cycles"),
    ("tune", dict(bound=["k1:0.5:5"], global_evaluations=10**8), "global_evaluations"),
    ("stability_map", dict(x="k2:0:1:100000"), "x"),
]


@pytest.mark.parametrize("function, kwargs, field", BOUNDED, ids=[f"{f} {k}" for f, k, _ in BOUNDED])
def test_counts_are_bounded_and_refused_at_once(function, kwargs, field):
    start = time.monotonic()
    with pytest.raises(wip.InvalidArgument) as e:
        getattr(wip, function)(**kwargs)
    assert time.monotonic() - start < 5.0
    assert e.value.field == field
    assert "allowed" in str(e.value) and "\n" not in str(e.value)


ROBOT = HAND_ROBOT


def test_a_path_keyword_takes_a_pathlib_path(tmp_path):
    robot = tmp_path / "robot.toml"
    robot.write_text(ROBOT)
    by_name = wip.rh(params=str(robot)).to_dict()
    by_path = wip.rh(params=pathlib.Path(robot)).to_dict()
    assert by_path == by_name
    assert "si" in by_path
    assert wip.simulate(params=robot, tau=1.0).to_dict()["si"] == \
        wip.simulate(params=str(robot), tau=1.0).to_dict()["si"]


def test_a_single_bound_may_be_given_alone():
    a = wip.tune(bound="k1:0.5:5", global_evaluations=20, local_evaluations=10)
    b = wip.tune(bound=("k1", 0.5, 5.0), global_evaluations=20, local_evaluations=10)
    c = wip.tune(bound=["k1:0.5:5"], global_evaluations=20, local_evaluations=10)
    assert a.to_dict() == b.to_dict() == c.to_dict()


def test_initial_tilts_are_bounded():
    for tilts in ([], [0.1] * 65):
        with pytest.raises(wip.InvalidArgument) as e:
            wip.tune(bound=["k1:0.5:5"], objective="ise", initial_tilts=tilts)
        assert e.value.field == "initial_tilts"
