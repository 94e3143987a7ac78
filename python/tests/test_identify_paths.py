"""Issue 30.8: wip.identify(data=pathlib.Path(...)) raised "'PosixPath' object is not iterable";
data= takes a str, an os.PathLike, or a sequence of them."""
import pathlib
import subprocess

import wip

from conftest import cli_path


def _log(tmp_path):
    log = tmp_path / "run.csv"
    subprocess.run([cli_path(), "simulate", "--model", "physical", "--k1", "8", "--k2", "2",
                    "--alpha0", "0.3", "--tau", "10", "--dt-out", "0.05", "--out", str(log)],
                   check=True, capture_output=True)
    return log


def test_identify_takes_a_path_and_a_list_of_paths(tmp_path):
    log = _log(tmp_path)
    assert isinstance(log, pathlib.Path)
    kwargs = dict(model="physical", k1=8.0, k2=2.0, zeta=9.0, fit="zeta")
    one = wip.identify(data=log, **kwargs).to_dict()
    many = wip.identify(data=[log, str(log)], **kwargs).to_dict()
    by_name = wip.identify(data=str(log), **kwargs).to_dict()
    assert one["estimates"]["zeta"]["value"] == by_name["estimates"]["zeta"]["value"]
    assert abs(many["estimates"]["zeta"]["value"] - 10.0) < 1e-5
    assert one["converged"] and one["termination"] == "CONVERGENCE"
