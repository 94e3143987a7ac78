"""The Python API's contract (issue 17): documented shapes and dtypes, ValueError naming the field,
the library's defaults, enums from the library's names tables, stubs and docstrings."""
import ast
import inspect
import math
import os

import numpy as np
import pytest

import wip
from wip import _wip

PUBLIC = ["simulate", "equilibria", "separatrix", "basin", "sweep", "rh", "stability_map", "tune",
          "cycle", "continue_branch"]


def test_simulate_arrays_have_the_documented_shapes_and_dtypes():
    s = wip.simulate(tau=2.0, dt_out=0.01)
    assert s.tau.dtype == np.float64 and s.states.dtype == np.float64
    assert s.tau.shape == (len(s.tau),) and s.states.shape == (len(s.tau), 5)
    assert len(s.tau) >= 200 and s.tau[0] == 0.0
    assert s.states[0].tolist() == [0.5, 0.0, 0.0, 0.0, 0.0]
    assert s.final.alpha == s.states[-1, 0] and s.termination == "reached_end"
    assert wip.simulate(tau=2.0).tau.shape == (0,)  # dt_out = 0, the library's default: none
    soft = wip.simulate(surface="soft", tau=50.0, dt_out=0.5)
    assert soft.modes.dtype == np.int32 and soft.modes.shape == soft.tau.shape
    assert all(isinstance(e.kind, str) for e in soft.events)


def test_basin_fates_are_a_2d_int8_grid_rows_alpha_dot():
    b = wip.basin(grid=(7, 5), tau=20.0)
    assert b.fates.shape == (5, 7) and b.fates.dtype == np.int8
    assert b.alphas.shape == (7,) and b.alpha_dots.shape == (5,)
    assert int((b.fates == int(wip.Fate.caught)).sum()) == b.caught
    assert int((b.fates == int(wip.Fate.fell)).sum()) == b.fell


def test_map_and_separatrix_arrays():
    m = wip.stability_map(x="k2:0:1:6", y="k3:0:1:4")
    assert m.spectral_abscissa.shape == (4, 6) and m.spectral_abscissa.dtype == np.float64
    assert m.hurwitz.shape == (4, 6) and m.hurwitz.dtype == np.bool_
    assert m.xs.shape == (6,) and m.ys.shape == (4,) and m.basin_area is None
    assert m.boundary.ndim == 2 and m.boundary.shape[1] == 2
    s = wip.separatrix()
    assert s.curve.shape[1] == 2 and s.curve.dtype == np.float64 and s.trajectory.shape[1] == 2
    assert wip.rh().coefficients.shape == (4,)
    assert wip.sweep(steps=4).values.shape == (4,)


def test_summaries_have_attributes_and_to_dict():
    e = wip.equilibria(surface="incline", eps=0.2)
    d = e.to_dict()
    assert set(d) >= {"equilibria", "k1_threshold", "folds", "certified"}
    assert d["equilibria"][0]["alpha"] == e.equilibria[0].alpha
    assert isinstance(d["equilibria"][0], dict)
    assert "EquilibriaSummary(" in repr(e)
    with pytest.raises(AttributeError):
        e.no_such_field
    with pytest.raises(AttributeError):
        e.certified = False


@pytest.mark.parametrize("call, field, text", [
    (lambda: wip.equilibria(zeta=-1), "zeta", "zeta"),
    (lambda: wip.simulate(rtol=2.0), "rtol", "rtol"),
    (lambda: wip.basin(grid=(0, 10)), "grid", "grid = 0"),
    (lambda: wip.basin(alpha="x:1"), "alpha", "alpha"),
    (lambda: wip.rh(model="nonsense"), "model", "allowed paper, physical, physical-l"),
    (lambda: wip.equilibria(eps=0.1), "eps", "surface='flat' does not use it"),
    (lambda: wip.simulate(method="euler"), "method", "allowed dopri5, rk4, rk78"),
    (lambda: wip.sweep(param="mass"), "param", "mass"),
    (lambda: wip.stability_map(x="k2:0:1:1"), "x", "x"),
    (lambda: wip.tune(bound=["k9:0:1"]), "bound", "k9"),
    (lambda: wip.simulate(surface="soft", threshold="alpha:0"), "threshold", "soft"),
    (lambda: wip.simulate(noise=0.1), "noise", "soft"),
    (lambda: wip.basin(threads=-1), "threads", "threads"),
    (lambda: wip.Controller(k1=math.inf), "k1", "k1"),
    (lambda: wip.equilibria(model=wip.Model(), zeta=3.0), "zeta", "wip.Model"),
    (lambda: wip.continue_branch(param="k3", from_=0.05, to=1.0, max_step=2.0), "max_step",
     "max_step"),
    (lambda: wip.continue_branch(param="nu", from_=0.05, to=1.0), "param", "stick-slip"),
    (lambda: wip.continue_branch(param="k3", from_=0.05, to=1.0, start="cycle", rtol=1e-3), "rtol",
     "rtol"),
    (lambda: wip.continue_branch(param="k3", from_=0.05, to=1.0, from2=0.1), "from2", "param2"),
    (lambda: wip.continue_branch(param="mass", from_=0.05, to=1.0), "param", "mass"),
    (lambda: wip.tune(bound=["k2:0:1"], seed=-1), "seed", "[0, 4294967295]"),
    (lambda: wip.tune(bound=["k2:0:1"], seed=2**33), "seed", "whole number"),
    (lambda: wip.basin(threads=1.5), "threads", "whole number"),
    (lambda: wip.cycle(seed=3), "seed", "noise > 0"),
    (lambda: wip.basin(grid=(10.5, 10)), "grid", "whole number"),
    (lambda: wip.sweep(steps="x"), "steps", "whole number"),
    (lambda: wip.stability_map(basin_grid="24x24x2"), "basin_grid", "basin_grid"),
])
def test_bad_values_raise_value_error_naming_the_field(call, field, text):
    with pytest.raises(ValueError) as info:
        call()
    assert isinstance(info.value, wip.InvalidArgument)
    assert info.value.field == field, str(info.value)
    assert text in str(info.value) and "\n" not in str(info.value)


def test_the_keywords_default_to_the_librarys_options():
    sig = {f: inspect.signature(getattr(wip, f)).parameters for f in PUBLIC}
    lib = _wip.SimulationRequest()  # the one request of either ground (simulation.h)
    for name, field in [("tau", "tau_end"), ("rtol", "rtol"), ("atol", "atol"), ("step", "step"),
                        ("fall_angle", "fall_angle"), ("detect_fall", "detect_fall")]:
        assert sig["simulate"][name].default == getattr(lib, field), name
    assert sig["simulate"]["dt_out"].default == lib.rigid.dt_out == lib.soft.dt_out
    assert lib.tau_end == _wip.SimulateOptions().tau_end and lib.step == _wip.SimulateOptions().step
    b = _wip.BasinOptions()
    assert sig["basin"]["grid"].default == (b.alpha_points, b.alpha_dot_points)
    assert sig["basin"]["alpha"].default == (b.alpha_lo, b.alpha_hi)
    assert sig["basin"]["alpha_dot"].default == (b.alpha_dot_lo, b.alpha_dot_hi)
    for name, field in [("tau", "tau_end"), ("rtol", "rtol"), ("atol", "atol"),
                        ("caught_radius", "caught_radius"), ("fall_angle", "fall_angle")]:
        assert sig["basin"][name].default == getattr(b.fate, field), name
    for f, opts, names in [
        ("equilibria", _wip.EquilibriaOptions(), ["initial_grid", "min_cell", "max_cells", "phi"]),
        ("separatrix", _wip.SeparatrixOptions(), ["rtol", "atol", "search_limit", "curve_points",
                                                   "manifold_offset", "sample_spacing"]),
        ("sweep", _wip.SweepOptions(), ["from_", "to", "steps", "threads"]),
        ("tune", _wip.TuneOptions(), ["seed", "global_evaluations", "local_evaluations",
                                      "damping_floor", "hurwitz_margin", "ise_tau", "zeta_spread",
                                      "rho_spread", "eps_max", "robust_ise"]),
        ("cycle", _wip.CycleOptions(), ["cycles", "noise", "seed", "noise_start",
                                        "noise_horizon", "threads"]),
    ]:
        for name in names:
            assert sig[f][name].default == getattr(opts, name), (f, name)
    assert tuple(sig["tune"]["initial_tilts"].default) == tuple(_wip.TuneOptions().initial_tilts)
    assert sig["cycle"]["runs"].default == _wip.CycleOptions().noise_runs
    assert sig["equilibria"]["range"].default == (_wip.EquilibriaOptions().lo,
                                                  _wip.EquilibriaOptions().hi)
    assert sig["sweep"]["param"].default == _wip.SweepOptions().parameter.cli_name
    assert sig["sweep"]["quantity"].default == _wip.SweepOptions().quantity.cli_name
    assert sig["tune"]["objective"].default == _wip.TuneOptions().objective.cli_name
    # None: the CLI's rule, the library's default metric, or spectral_radius on a digital map.
    assert sig["stability_map"]["metric"].default is None
    assert wip.stability_map(x="k2:0:1:2", y="k3:0:1:2").to_dict()["metric"] == \
        _wip.MapOptions().metric.cli_name
    assert wip.stability_map(x="k2:0:1:2", y="sample_period:0.01:0.1:2").to_dict()["metric"] == \
        "spectral_radius"
    mo = _wip.MapOptions()
    for name, axis in (("x", mo.x), ("y", mo.y)):
        text = sig["stability_map"][name].default
        parsed = _wip.MapAxis.parse(name, text)
        assert (parsed.parameter, parsed.lo, parsed.hi, parsed.points) == \
            (axis.parameter, axis.lo, axis.hi, axis.points), name
    assert sig["stability_map"]["basin_grid"].default == (mo.basin.alpha_points,
                                                          mo.basin.alpha_dot_points)
    assert sig["stability_map"]["basin_tau"].default == mo.basin.fate.tau_end


def test_enums_carry_the_librarys_names():
    assert wip.Preset.names() == ["paper", "physical", "physical-l"]
    assert wip.Preset.physical_l.cli_name == "physical-l"
    assert wip.Preset.from_name("physical-l") == wip.Preset.physical_l
    assert wip.SoftMethod.names() == ["filippov", "naive-sign", "tanh", "moreau-jean"]
    assert [s.value for s in wip.Surface] == ["flat", "incline", "soft", "curve"]
    # A preset as an enum, a string or a Model gives the same result.
    by_name = wip.rh(model="physical", k1=6.0).to_dict()
    assert wip.rh(model=wip.Preset.physical, k1=6.0).to_dict() == by_name
    assert wip.rh(model=wip.Model(preset="physical"), k1=6.0).to_dict() == by_name
    assert wip.rh(model="physical", controller=wip.Controller(k1=6.0, k2=0.2, k3=0.05)).to_dict() == by_name


def test_every_call_is_documented_and_the_stubs_name_every_extension_member():
    for f in PUBLIC:
        doc = getattr(wip, f).__doc__
        command = {"stability_map": "map", "continue_branch": "continue"}.get(f, f)
        assert doc and f"wip {command}" in doc, f
    for name in wip.__all__:
        assert getattr(wip, name).__doc__, name
    stub = os.path.join(os.path.dirname(wip.__file__), "_wip.pyi")
    tree = ast.parse(open(stub).read())
    declared = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    declared |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    members = {n for n in dir(_wip) if not n.startswith("_")}
    assert members <= declared, f"not in _wip.pyi: {sorted(members - declared)}"
    assert os.path.exists(os.path.join(os.path.dirname(wip.__file__), "py.typed"))


def test_a_model_passed_in_is_used_as_it_is_not_rebuilt_from_its_properties():
    from wip._kwargs import resolve
    curve = wip.Model(surface="curve", curve="bumps:0.1234567,2")
    m, c, _ = resolve(dict(model=curve, k1=6.0), "pid")
    assert m is curve  # the description's 6 digits would round the amplitude to 0.123457
    assert (c.k1, c.k2, c.k3) == (6.0, 0.2, 0.05)  # the PID case's k2 and k3 on a curve
    soft = wip.Model(surface="soft", nu=0.3)
    m, c, _ = resolve(dict(model=soft), "phase_plane")
    assert m is soft and (c.k1, c.k2, c.k3) == (1.5, 0.2, 0.05)  # soft ground: the PID gains
