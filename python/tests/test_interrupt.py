"""Long computations (issue 17): progress reaches a Python callback, Ctrl-C (SIGINT) interrupts a
long basin cleanly, an exception of the callback stops it, and the GIL is released meanwhile."""
import os
import signal
import threading
import time

import pytest

import wip

LONG = dict(grid=(1500, 1500), tau=200.0)  # minutes of work on two cores: it must be stopped


def test_progress_reaches_the_callback():
    calls = []
    b = wip.basin(grid=(40, 40), tau=50.0, progress=lambda done, total: calls.append((done, total)))
    assert calls and calls[-1] == (1600, 1600) and b.trajectories == 1600
    assert all(total == 1600 and 0 <= done <= total for done, total in calls)


def test_ctrl_c_interrupts_a_long_basin():
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        wip.basin(**LONG)
    assert time.monotonic() - start < 15.0
    # The module is usable at once: no cancellation is left pending.
    assert wip.basin(grid=(4, 4), tau=10.0).trajectories == 16


def test_an_exception_of_the_callback_stops_the_computation():
    class Stop(Exception):
        pass

    def progress(done, total):
        raise Stop()

    start = time.monotonic()
    with pytest.raises(Stop):
        wip.basin(**LONG, progress=progress)
    with pytest.raises(Stop):
        wip.stability_map(x="k2:0:1:2000", y="k3:0:1:2000", progress=progress)
    with pytest.raises(Stop):
        wip.tune(bound=["k1:0.5:5", "k2:0.01:2"], progress=progress)
    assert time.monotonic() - start < 30.0


def test_the_gil_is_released_while_a_basin_runs():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    done = []
    # The basin runs on a thread of its own, cancelled by its callback after a second; the main
    # thread counts meanwhile.
    def run():
        begin = time.monotonic()

        def progress(d, total):
            if time.monotonic() - begin > 1.0:
                raise TimeoutError()
        try:
            wip.basin(**LONG, progress=progress)
        except TimeoutError:
            done.append(time.monotonic() - begin)

    worker = threading.Thread(target=run)
    worker.start()
    time.sleep(0.2)
    t.start()
    time.sleep(0.6)
    stop.set()
    t.join()
    during = len(ticks)
    worker.join()
    assert done, "the basin was not stopped by its callback"
    assert during > 50, f"only {during} ticks of another thread in 0.6 s while a basin ran"


def test_ctrl_c_interrupts_a_long_identify(tmp_path):
    """Issue 30.7: Ctrl-C took 11.7 s to stop wip.identify (the fit ran with the GIL released and
    no signal check); it stops within one integration segment."""
    import subprocess

    from conftest import cli_path

    log = tmp_path / "run.csv"
    subprocess.run([cli_path(), "simulate", "--model", "physical", "--k1", "8", "--k2", "2",
                    "--alpha0", "0.3", "--tau", "40", "--dt-out", "0.025", "--out", str(log)],
                   check=True, capture_output=True)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        wip.identify(model="physical", k1=8.0, k2=2.0, zeta=8.0, rho=0.25, data=log,
                     fit="zeta,rho,motor_gain", step=0.005, segments=1)
    # A generous guard against the regression (11.7 s), not a timing: it stops within a segment,
    # measured 1.8 ms after issue 30's fix, and a slow or busy machine must not fail it.
    assert time.monotonic() - start < 6.0
