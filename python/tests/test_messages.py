"""Issue 26: the library's messages name the fields (and analyses) they point to, and Python spells
each mention in its own dialect: a keyword as typed, assigned its value (surface='soft',
from2=X2), an analysis as the module's call. No CLI flag (--surface) or subcommand advice reaches
a Python user; tests/cli_test.cc asserts the same messages in the CLI's dialect."""
import pathlib

import pytest

import wip

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"

# (call, field, the exact message): a representative set of the library's mentions.
MESSAGES = [
    (lambda: wip.simulate(eps=0.1), "eps",
     "eps is given but surface='flat' does not use it: allowed only with surface='incline'"),
    (lambda: wip.simulate(surface="curve"), "curve",
     "curve is missing: surface='curve' needs curve='bumps:AMP,WAVENUMBER'"),
    (lambda: wip.equilibria(surface="curve", curve="bumps:0.05,0.3"), "surface",
     "equilibria of the reduced flow need a straight path: allowed surface='flat', 'incline' or "
     "'soft' (on a curve: the CLI's wip uneven, the rest points of a bumpy path)"),
    (lambda: wip.separatrix(surface="curve", curve="bumps:0.05,0.3"), "surface",
     "separatrices need a straight path: allowed surface='flat' or 'incline'"),
    (lambda: wip.simulate(surface="soft", delta=1e-3), "delta",
     "delta is given but has no effect here: allowed only with surface='soft', method='tanh'"),
    (lambda: wip.simulate(surface="soft", seed=1), "seed",
     "seed is given but has no effect here: allowed only with surface='soft' and noise > 0"),
    (lambda: wip.simulate(surface="soft", equations="reduced"), "equations",
     "equations is given but has no effect on soft ground: allowed only off surface='soft'"),
    (lambda: wip.simulate(noise=0.1), "noise",
     "noise is given but surface='flat' does not use it: allowed only with surface='soft'"),
    (lambda: wip.continue_branch(param="k3", from_=0.05, to=1.0, start="fold"), "param2",
     "start = fold continues a curve in two parameters: allowed param2='NAME2', from2=X2, to2=Y2"),
    (lambda: wip.continue_branch(param="k3", from_=0.05, to=1.0, param2="eps", from2=0.0,
                                 to2=0.1), "param2",
     "param2 is given with start = equilibrium: allowed only with start='fold' or 'hopf'"),
    (lambda: wip.tune(bound=[]), "bound",
     "bound is missing: allowed one or more bound='NAME:LO:HI', NAME in k1, k2, k3, h0"),
    (lambda: wip.identify(data=str(EXAMPLES / "robot_log.csv"), fit="nu",
                          params=str(EXAMPLES / "robot.toml")), "fit",
     "fit names nu but surface is not 'soft': allowed nu only with surface='soft'"),
    (lambda: wip.basin(surface="soft", k3=0.0, grid=(2, 2), tau=1.0), "surface",
     "the soft surface is a differential inclusion: allowed surface='flat', 'incline' or 'curve' "
     "here (soft ground: wip.simulate() with surface='soft', its stick-slip events located "
     "exactly, or wip.cycle())"),
    (lambda: wip.continue_branch(param="nu", from_=0.1, to=0.5), "param",
     "param = nu with start = equilibrium: nu enters only the soft ground's stick-slip: allowed "
     "start='stick-slip', or param one of k1, k2, k3, h0, eps, zeta, rho"),
    (lambda: wip.simulate(surface="curve", curve="bumps:0.05,0.3", equations="reduced"),
     "equations", "the reduced equation needs a straight path (flat or incline): allowed "
                  "equations='full' on a curve"),
]


@pytest.mark.parametrize("call, field, text", MESSAGES, ids=[m[2][:40] for m in MESSAGES])
def test_a_mention_reads_as_python(call, field, text):
    with pytest.raises(wip.InvalidArgument) as e:
        call()
    assert e.value.field == field
    assert str(e.value) == text
    assert "--" not in str(e.value) and "wip " not in str(e.value).replace("CLI's wip ", "")

