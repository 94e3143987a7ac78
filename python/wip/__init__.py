"""wip: the wheeled inverted pendulum under PD/PID control (the C++ library, from Python).

Every analysis is one function named as the CLI's subcommand (``simulate``, ``equilibria``,
``separatrix``, ``basin``, ``sweep``, ``rh``, ``digital``, ``stability_map`` for ``wip map``, ``tune``,
``cycle``, ``continue_branch`` for ``wip continue``, ``continue`` being a Python keyword). Each
takes the CLI's options as keywords, ``-`` spelled ``_`` (``--alpha-dot0`` is
``alpha_dot0``, ``--from`` is ``from_``), with the library's defaults, and returns a summary
object whose attributes are the fields of ``wip <cmd> --json`` (plus NumPy arrays for
trajectories and grids) and whose ``to_dict()`` gives the plain data.

The model options are those of every subcommand: ``zeta``, ``rho``, ``model`` (a preset name,
a :class:`Preset` or a :class:`Model`), ``surface`` (flat, incline, soft, curve), ``eps``,
``nu``, ``curve``, ``params`` (a robot TOML file), ``k1``, ``k2``, ``k3``, ``h0``,
``torque_limit``, ``wheel_speed_limit`` (or ``controller``, a :class:`Controller`). Gains not
given start where the CLI's do: the paper's PD case (1.5, 0.05) for the phase-plane analyses,
its PID case (1.5, 0.2, 0.05) for rh, stability_map, tune, cycle and on soft ground.

A bad value raises :class:`InvalidArgument` (a ``ValueError``) with the library's one-line
message; its ``field`` names the keyword, as the message does (where the library's option is
named otherwise, the keyword you typed: ``runs``, not ``noise_runs``), and the options it points
to as keywords with their values (``allowed surface='flat' or 'incline'``), never the CLI's flags.
A keyword of the wrong type
(a str for a number, a float for a count, a bool for a number, ...) raises the same
:class:`InvalidArgument`, one line naming the keyword and what it allows, before any work:
numbers are int, float or NumPy scalars (not bool), counts whole numbers (NumPy integers too),
paths str or ``os.PathLike`` (``pathlib.Path``). Counts and sizes are bounded as the CLI bounds
them (the library's limits). The long computations (basin, sweep, stability_map,
tune, cycle) release the GIL, report ``progress(done, total)`` to a callable about ten times a
second, and stop cleanly on Ctrl-C (``KeyboardInterrupt``) or when the callable raises.
For a tqdm bar::

    with tqdm.tqdm() as bar:
        def progress(done, total):
            bar.total = total
            bar.update(done - bar.n)
        wip.basin(grid=(200, 200), progress=progress)
"""
from __future__ import annotations

import enum
import math
import os
from typing import Any, Callable, Optional, Sequence, Tuple, Union

from . import _wip
from ._kwargs import (LONG_RANGE, SEED_RANGE, Record, _resolve, digital_keywords, each, enum_of, flag,
                      optional_whole, pair, path, real, reals, refuse, renamed, text,
                      whole)
from ._summaries import (BasinSummary, BranchSummary, CycleSummary, EquilibriaSummary, MapSummary,
                         IdentifySummary, RhSummary, DigitalSummary, MarginsSummary, SeparatrixSummary, SimulateSummary, Surface,
                         SweepSummary, TuneSummary)
from ._wip import (ContinuationStart, Controller, Equations, EquilibriumType, EventKind, Fate,
                   InvalidArgument,
                   MapMetric, Method, Model, Parameter, Preset, SeparatrixKind, SoftMethod,
                   SweepQuantity, Termination, TuneObjective)

__version__ = _wip.__version__
__all__ = [
    "simulate", "equilibria", "separatrix", "basin", "sweep", "rh", "digital", "stability_map", "tune",
    "cycle", "continue_branch", "identify", "margins", "ContinuationStart", "Model", "Controller", "Surface", "Preset", "Method", "SoftMethod", "Equations",
    "EventKind", "Termination", "Fate", "EquilibriumType", "SeparatrixKind", "SweepQuantity",
    "MapMetric", "TuneObjective", "Parameter", "InvalidArgument", "Record",
]

Progress = Optional[Callable[[int, int], Any]]
ModelArg = Union[str, Preset, Model]
PathArg = Union[str, "os.PathLike[str]"]  # a file name: str or pathlib.Path


# ---- simulate -----------------------------------------------------------------------------
def simulate(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
             surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
             nu: Optional[float] = None, curve: Optional[str] = None,
             k1: Optional[float] = None, k2: Optional[float] = None, k3: Optional[float] = None,
             h0: float = 0.0, params: Optional[PathArg] = None, torque_limit: Optional[float] = None,
             wheel_speed_limit: Optional[float] = None, controller: Optional[Controller] = None,
             alpha0: float = 0.5, alpha_dot0: float = 0.0, beta0: float = 0.0,
             beta_dot0: float = 0.0, A0: float = 0.0, tau: float = 20.0, dt_out: float = 0.0,
             method: Union[str, Method, SoftMethod, None] = None,
             rtol: float = 1e-10, atol: float = 1e-12, step: float = 1e-3,
             fall_angle: float = math.pi / 2, detect_fall: bool = True,
             max_steps: Optional[int] = None,
             equations: Union[str, Equations, None] = None, fixed_step: Optional[bool] = None,
             caught_radius: Optional[float] = None, target_alpha: Optional[float] = None,
             stop_when_caught: Optional[bool] = None, threshold: Optional[str] = None,
             delta: Optional[float] = None, noise: Optional[float] = None,
             seed: Optional[int] = None, hysteresis: Optional[float] = None,
             zeno_switches: Optional[int] = None,
             zeno_window: Optional[float] = None,
             sample_period: Optional[float] = None, delay: Optional[float] = None,
             delay_fraction: Optional[float] = None, derivative: Optional[str] = None,
             derivative_filter: Optional[float] = None,
             anti_windup: Optional[str] = None) -> SimulateSummary:
    """One trajectory, its events and its cost (``wip simulate``).

    The library chooses the integrator from the model's ground (``wip::RunSimulation``): off
    soft ground ``wip::Simulate``; method dopri5 (default), rk4, rk78, rosenbrock4 (stiff flows); ``equations``
    (full, reduced), ``fixed_step``, ``caught_radius``, ``target_alpha`` (default: the
    equilibrium nearest 0), ``stop_when_caught``, ``threshold`` ('NAME:VALUE[:up|down]') apply
    there. On soft ground ``wip::SimulateSoft``; method filippov (default), naive-sign, tanh,
    moreau-jean; ``delta`` (tanh), ``noise`` and ``seed`` (kicks on alpha' and beta' every 0.1),
    ``hysteresis``, ``zeno_switches``, ``zeno_window`` apply there. An option of the other
    ground is refused; None means the library's default. ``tau`` is the end time, ``dt_out``
    the spacing of the recorded trajectory (0: none, the library's default), ``step`` the fixed
    step (rk4, naive-sign, moreau-jean) or the first step of the adaptive methods.
    ``sample_period`` > 0 runs the hybrid loop (the controller sampled every T, its command
    landing a delay later and held; ``delay``, ``delay_fraction``, ``derivative``,
    ``derivative_filter``, ``anti_windup`` as in ``wip.digital``, None: the robot file's
    [controller], else the continuous law); ``commands`` (n,) is then the held command at each
    trajectory sample.
    """
    digital_kw = digital_keywords(sample_period, delay, delay_fraction, derivative,
                                  derivative_filter, anti_windup)
    m, c, si = _resolve(locals(), "phase_plane")
    initial = each(real, alpha0=alpha0, alpha_dot0=alpha_dot0, beta0=beta0, beta_dot0=beta_dot0,
                   A0=A0)
    tau, dt_out, rtol, atol, step, fall_angle = each(real, tau=tau, dt_out=dt_out, rtol=rtol,
                                                     atol=atol, step=step, fall_angle=fall_angle)
    caught_radius, target_alpha, delta, noise, hysteresis, zeno_window = each(
        real, optional=True, caught_radius=caught_radius, target_alpha=target_alpha, delta=delta,
        noise=noise, hysteresis=hysteresis, zeno_window=zeno_window)
    detect_fall = flag("detect_fall", detect_fall)
    fixed_step, stop_when_caught = each(flag, optional=True, fixed_step=fixed_step,
                                        stop_when_caught=stop_when_caught)
    max_steps = optional_whole("max_steps", max_steps, LONG_RANGE)
    zeno_switches = optional_whole("zeno_switches", zeno_switches)
    threshold = text("threshold", threshold, optional=True)
    seed = optional_whole("seed", seed, SEED_RANGE)
    if not (method is None or isinstance(method, (str, Method, SoftMethod))):
        raise refuse("method", f"method = {method!r} is not a method: allowed a wip.Method, a "
                               f"wip.SoftMethod or one of {', '.join(Method.names())}, "
                               f"{', '.join(SoftMethod.names())}")
    if equations is not None and not isinstance(equations, str):
        equations = enum_of(Equations, equations, "equations").cli_name
    # The library's request (simulation.h): it chooses the integrator and the method from the
    # model's ground and refuses an option of one ground or method given elsewhere.
    q = _wip.SimulationRequest()
    q.method = method
    q.tau_end, q.rtol, q.atol, q.step, q.fall_angle = tau, rtol, atol, step, fall_angle
    q.detect_fall, q.max_steps = detect_fall, max_steps
    q.rigid.dt_out = q.soft.dt_out = dt_out
    for f, v in (("fixed_step", fixed_step), ("caught_radius", caught_radius),
                 ("target_alpha", target_alpha), ("stop_when_caught", stop_when_caught)):
        if v is not None:
            setattr(q.rigid, f, v)
    for f, v in (("delta", delta), ("hysteresis", hysteresis), ("zeno_switches", zeno_switches),
                 ("zeno_window", zeno_window)):
        if v is not None:
            setattr(q.soft, f, v)
    q.equations = "" if equations is None else equations
    q.threshold = "" if threshold is None else threshold
    q.noise, q.seed = noise, 0 if seed is None else seed
    ground_bound = dict(delta=delta, seed=seed, hysteresis=hysteresis, zeno_switches=zeno_switches,
                        zeno_window=zeno_window, equations=equations, fixed_step=fixed_step,
                        caught_radius=caught_radius, target_alpha=target_alpha,
                        stop_when_caught=stop_when_caught, threshold=threshold)
    q.given = [f for f, v in ground_bound.items() if v is not None]
    return SimulateSummary(_wip.simulate(m, c, initial, q, si=si, digital=digital_kw,
                                         params=None if params is None else os.fspath(params)))


# ---- the phase plane: equilibria, separatrix, basin, sweep ----------------------------------
def equilibria(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
               surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
               nu: Optional[float] = None, curve: Optional[str] = None,
               k1: Optional[float] = None, k2: Optional[float] = None,
               k3: Optional[float] = None, h0: float = 0.0, params: Optional[PathArg] = None,
               torque_limit: Optional[float] = None, wheel_speed_limit: Optional[float] = None,
               controller: Optional[Controller] = None,
               range: Tuple[float, float] = (-math.pi, math.pi), branch: Optional[int] = None,
               initial_grid: int = 64, min_cell: float = 1e-12, max_cells: int = 2000000,
               phi: float = 0.0) -> EquilibriaSummary:
    """All equilibria of the reduced flow in ``range``, certified, their types, and the folds
    that bound the thresholds (``wip equilibria``). On soft ground: the slip branches' equilibria
    (``branch`` +1 or -1, default both), the blocked wheel and the branch fixed point."""
    m, c, si = _resolve(locals(), "phase_plane")
    o = _wip.EquilibriaOptions()
    o.lo, o.hi = _range("range", range)
    o.initial_grid, o.min_cell = whole("initial_grid", initial_grid), real("min_cell", min_cell)
    o.max_cells, o.phi = whole("max_cells", max_cells, LONG_RANGE), real("phi", phi)
    return EquilibriaSummary(_wip.equilibria(m, c, o, 0 if branch is None else whole("branch", branch),
                                             si=si))


def separatrix(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
               surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
               nu: Optional[float] = None, curve: Optional[str] = None,
               k1: Optional[float] = None, k2: Optional[float] = None,
               k3: Optional[float] = None, h0: float = 0.0, params: Optional[PathArg] = None,
               torque_limit: Optional[float] = None, wheel_speed_limit: Optional[float] = None,
               controller: Optional[Controller] = None,
               rtol: float = 1e-12, atol: float = 1e-14,
               range: Tuple[float, float] = (-math.pi, math.pi),
               search_limit: float = 4 * math.pi, curve_points: int = 400,
               manifold_offset: float = 1e-7, sample_spacing: float = 2e-3) -> SeparatrixSummary:
    """The separatrices of the conservative flow (k2 = 0; the gains' k2 is ignored) that bound
    the caught region (``wip separatrix``): the level-set curve and the traced manifold."""
    m, c, si = _resolve(locals(), "phase_plane")
    o = _wip.SeparatrixOptions()
    o.lo, o.hi = _range("range", range)
    o.rtol, o.atol, o.search_limit, o.manifold_offset, o.sample_spacing = each(
        real, rtol=rtol, atol=atol, search_limit=search_limit, manifold_offset=manifold_offset,
        sample_spacing=sample_spacing)
    o.curve_points = whole("curve_points", curve_points)
    # The traced manifold is a run whose dt_out is sample_spacing.
    return SeparatrixSummary(renamed({"dt_out": "sample_spacing"}, _wip.separatrix, m, c, o,
                                     si=si))


def basin(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
          surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
          nu: Optional[float] = None, curve: Optional[str] = None,
          k1: Optional[float] = None, k2: Optional[float] = None, k3: Optional[float] = None,
          h0: float = 0.0, params: Optional[PathArg] = None, torque_limit: Optional[float] = None,
          wheel_speed_limit: Optional[float] = None, controller: Optional[Controller] = None,
          grid: Union[str, Tuple[int, int]] = (100, 100),
          alpha: Union[str, Tuple[float, float]] = (-1.5, 1.5),
          alpha_dot: Union[str, Tuple[float, float]] = (-1.5, 1.5),
          tau: float = 200.0, rtol: float = 1e-8, atol: float = 1e-10,
          caught_radius: float = 1e-3, fall_angle: float = math.pi / 2, threads: int = 0,
          engine: str = "ensemble", progress: Progress = None,
          sample_period: Optional[float] = None, delay: Optional[float] = None,
          delay_fraction: Optional[float] = None, derivative: Optional[str] = None,
          derivative_filter: Optional[float] = None,
          anti_windup: Optional[str] = None) -> BasinSummary:
    """Caught / fell / undecided on a grid of initial states (alpha, alpha') (``wip basin``):
    ``grid`` (alpha points, alpha' points) or 'NxM', ``alpha`` and ``alpha_dot`` (lo, hi) or
    'LO:HI', ``tau`` the integration time per state, ``threads`` 0 for all cores, ``engine``
    'ensemble' (or 'simd': one trajectory per SIMD lane) or 'scalar' (the reference on libm).
    The controller keywords (``wip.digital``'s) classify the grid under the sampled loop."""
    m, c, si = _resolve(locals(), "phase_plane")
    keywords = _digital_keywords(locals())
    o = _wip.BasinOptions()
    o.alpha_points, o.alpha_dot_points = _grid("grid", grid)
    o.alpha_lo, o.alpha_hi = _range("alpha", alpha)
    o.alpha_dot_lo, o.alpha_dot_hi = _range("alpha_dot", alpha_dot)
    f = o.fate
    f.tau_end, f.rtol, f.atol, f.caught_radius, f.fall_angle = each(
        real, tau=tau, rtol=rtol, atol=atol, caught_radius=caught_radius, fall_angle=fall_angle)
    o.threads = whole("threads", threads)
    o.engine = enum_of(_wip.Engine, engine, "engine")
    _progress(progress)
    return BasinSummary(_wip.basin(m, c, o, progress, *keywords,
                                   None if params is None else os.fspath(params), si=si))


def sweep(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
          surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
          nu: Optional[float] = None, curve: Optional[str] = None,
          k1: Optional[float] = None, k2: Optional[float] = None, k3: Optional[float] = None,
          h0: float = 0.0, params: Optional[PathArg] = None, torque_limit: Optional[float] = None,
          wheel_speed_limit: Optional[float] = None, controller: Optional[Controller] = None,
          param: Union[str, Parameter] = "k1", from_: float = 0.5, to: float = 3.0,
          steps: int = 50, quantity: Union[str, SweepQuantity] = "equilibria",
          threads: int = 0, progress: Progress = None,
          sample_period: Optional[float] = None, delay: Optional[float] = None,
          delay_fraction: Optional[float] = None, derivative: Optional[str] = None,
          derivative_filter: Optional[float] = None,
          anti_windup: Optional[str] = None) -> SweepSummary:
    """One-parameter continuation (``wip sweep``): ``param`` from ``from_`` to ``to`` in
    ``steps`` values, ``quantity`` equilibria, area, threshold or spectral_radius (the digital
    loop's, with the controller keywords of ``digital``; sample_period, delay and
    delay_fraction are parameters then), with the exact folds."""
    m, c, si = _resolve(locals(), "phase_plane")
    keywords = _digital_keywords(locals())
    o = _wip.SweepOptions()
    o.parameter = _parameter("param", param)
    o.quantity = enum_of(SweepQuantity, quantity, "quantity")
    o.from_, o.to = real("from_", from_), real("to", to)
    o.steps, o.threads = whole("steps", steps), whole("threads", threads)
    _progress(progress)
    return SweepSummary(renamed({"from": "from_"}, _wip.sweep, m, c, o, progress, *keywords,
                                None if params is None else os.fspath(params), si=si))


# ---- PID: rh, stability_map, tune; soft ground: cycle ---------------------------------------
def rh(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
       surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
       nu: Optional[float] = None, curve: Optional[str] = None,
       k1: Optional[float] = None, k2: Optional[float] = None, k3: Optional[float] = None,
       h0: float = 0.0, params: Optional[PathArg] = None, torque_limit: Optional[float] = None,
       wheel_speed_limit: Optional[float] = None,
       controller: Optional[Controller] = None) -> RhSummary:
    """The linearization about the equilibrium, its characteristic polynomial, the Routh-Hurwitz
    test, and the exact and the paper's PID conditions (``wip rh``)."""
    m, c, si = _resolve(locals(), "pid")
    return RhSummary(_wip.rh(m, c, si=si))


def digital(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
            surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
            nu: Optional[float] = None, curve: Optional[str] = None,
            k1: Optional[float] = None, k2: Optional[float] = None, k3: Optional[float] = None,
            h0: float = 0.0, params: Optional[PathArg] = None, torque_limit: Optional[float] = None,
            wheel_speed_limit: Optional[float] = None, controller: Optional[Controller] = None,
            sample_period: Optional[float] = None, delay: Optional[float] = None,
            delay_fraction: Optional[float] = None, derivative: Optional[str] = None,
            derivative_filter: Optional[float] = None,
            anti_windup: Optional[str] = None) -> DigitalSummary:
    """The sampled, delayed loop at the equilibrium near upright (``wip digital``): its
    multipliers, spectral radius and verdict, the Jury test, the longest sample period and the
    largest delay, and the continuous loop's delay margin. A controller keyword not given (None)
    is the robot file's (``params``, its [controller] in SI), else the default: sample_period 0
    (continuous), no delay, derivative 'gyro', derivative_filter 0, anti_windup 'none'; a delay
    or delay_fraction given replaces the file's delay, as on the command line."""
    m, c, si = _resolve(locals(), "pid")
    return DigitalSummary(_wip.digital(m, c, *_digital_keywords(locals()),
                                       params=None if params is None else os.fspath(params),
                                       si=si))


def margins(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
            surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
            nu: Optional[float] = None, curve: Optional[str] = None,
            k1: Optional[float] = None, k2: Optional[float] = None, k3: Optional[float] = None,
            h0: float = 0.0, params: Optional[PathArg] = None, torque_limit: Optional[float] = None,
            wheel_speed_limit: Optional[float] = None, controller: Optional[Controller] = None,
            sample_period: Optional[float] = None, delay: Optional[float] = None,
            delay_fraction: Optional[float] = None, derivative: Optional[str] = None,
            derivative_filter: Optional[float] = None,
            anti_windup: Optional[str] = None) -> MarginsSummary:
    """The margins of the loop broken at the torque (``wip margins``), continuous or digital as
    the controller keywords say (those of ``digital``): every gain margin (factor, dB, frequency,
    direction 'lower' or 'upper'), every phase margin with its delay margin, the delay margin,
    the peaks Ms and Mt, the Nyquist count; and ``response``, the frequency response of the CLI's
    --out as NumPy arrays (omega, magnitude, magnitude_db, phase_deg, re, im)."""
    m, c, si = _resolve(locals(), "pid")
    return MarginsSummary(_wip.margins(m, c, *_digital_keywords(locals()),
                                       params=None if params is None else os.fspath(params),
                                       si=si))


def _digital_keywords(values: dict) -> tuple:
    """The controller keywords of ``values`` (a call's locals) checked, in the order the module's
    digital functions take them: sample_period, delay, delay_fraction, derivative,
    derivative_filter, anti_windup (None: not given)."""
    T, D, R, TF = each(real, True, sample_period=values["sample_period"], delay=values["delay"],
                       delay_fraction=values["delay_fraction"],
                       derivative_filter=values["derivative_filter"])
    return (T, D, R, text("derivative", values["derivative"], optional=True), TF,
            text("anti_windup", values["anti_windup"], optional=True))


def _parameter(field: str, value: Any) -> Any:
    if isinstance(value, Parameter):
        return value
    if not isinstance(value, str):
        raise refuse(field, f"{field} = {value!r} is not a parameter: allowed a wip.Parameter or "
                            f"one of {', '.join(Parameter.names())}")
    return _wip.parse_parameter(field, value)


def _range(field: str, value: Any) -> Tuple[float, float]:
    lo, hi = pair(field, value, _wip.parse_range)
    return real(field, lo), real(field, hi)


def _progress(value: Any) -> None:
    if value is not None and not callable(value):
        raise refuse("progress", f"progress = {value!r} is not callable: allowed a callable "
                                 "(done, total) or None")


def _tuple(field: str, value: Any, n: int, form: str) -> tuple:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != n:
        raise refuse(field, f"{field} = {value!r} is malformed: allowed {form}")
    return tuple(value)


def _axis(field: str, value: Any) -> Any:
    if isinstance(value, str):
        return _wip.MapAxis.parse(field, value)
    name, lo, hi, points = _tuple(field, value, 4, "'NAME:LO:HI:N' or (name, lo, hi, n)")
    return _wip.MapAxis(_parameter(field, name), real(field, lo), real(field, hi),
                        whole(field, points))


_MAP = _wip.MapOptions()  # the library's defaults of a map (stability_map.h)


def _axis_text(axis: Any) -> str:
    return f"{axis.parameter.cli_name}:{axis.lo:g}:{axis.hi:g}:{axis.points}"


def _grid(field: str, value: Any) -> Tuple[int, int]:
    if isinstance(value, str):
        return _wip.parse_grid(field, value, 10000)
    n, m = pair(field, value, _wip.parse_range)
    return whole(field, n), whole(field, m)


def stability_map(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
                  surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
                  nu: Optional[float] = None, curve: Optional[str] = None,
                  k1: Optional[float] = None, k2: Optional[float] = None,
                  k3: Optional[float] = None, h0: float = 0.0, params: Optional[PathArg] = None,
                  torque_limit: Optional[float] = None,
                  wheel_speed_limit: Optional[float] = None,
                  controller: Optional[Controller] = None,
                  x: Union[str, Tuple[Any, float, float, int]] = _axis_text(_MAP.x),
                  y: Union[str, Tuple[Any, float, float, int]] = _axis_text(_MAP.y),
                  metric: Optional[Union[str, MapMetric]] = None,
                  threads: int = _MAP.threads, trace_boundary: bool = _MAP.trace_boundary,
                  basin_grid: Tuple[int, int] = (_MAP.basin.alpha_points,
                                                 _MAP.basin.alpha_dot_points),
                  basin_tau: float = _MAP.basin.fate.tau_end,
                  progress: Progress = None,
                  sample_period: Optional[float] = None, delay: Optional[float] = None,
                  delay_fraction: Optional[float] = None, derivative: Optional[str] = None,
                  derivative_filter: Optional[float] = None,
                  anti_windup: Optional[str] = None) -> MapSummary:
    """A stability map over two parameters (``wip map``): ``x`` and ``y`` 'NAME:LO:HI:N' or
    (name, lo, hi, n), ``metric`` spectral_abscissa (the default), hurwitz, spectral_radius (the
    default of a digital loop's map: an axis sample_period, delay or delay_fraction, or the
    controller keywords of ``digital`` sampling) or basin_area (a basin of
    ``basin_grid`` states over ``basin_tau`` at every point, the CLI's 24 x 24 and 100), and the
    boundary where the spectral abscissa is 0. The CLI's default axes k2:0:1:100, k3:0:1:100."""
    m, c, si = _resolve(locals(), "pid")
    keywords = _digital_keywords(locals())
    o = _wip.MapOptions()
    o.x, o.y = _axis("x", x), _axis("y", y)
    if metric is not None:
        o.metric = enum_of(MapMetric, metric, "metric")
    o.threads, o.trace_boundary = whole("threads", threads), flag("trace_boundary", trace_boundary)
    o.basin.alpha_points, o.basin.alpha_dot_points = _grid("basin_grid", basin_grid)
    o.basin.fate.tau_end = real("basin_tau", basin_tau)
    _progress(progress)
    # The basin at every point is a BasinOptions: its tau and grid are basin_tau and basin_grid.
    return MapSummary(renamed({"tau": "basin_tau", "grid": "basin_grid"}, _wip.stability_map, m, c,
                              o, progress, metric is not None, *keywords,
                              None if params is None else os.fspath(params), si=si))


def _bound(value: Any) -> Any:
    if isinstance(value, str):
        return _wip.GainBound.parse(value)
    name, lo, hi = _tuple("bound", value, 3, "'NAME:LO:HI' or (name, lo, hi)")
    return _wip.GainBound(_parameter("bound", name), real("bound", lo), real("bound", hi))


def tune(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
         surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
         nu: Optional[float] = None, curve: Optional[str] = None,
         k1: Optional[float] = None, k2: Optional[float] = None, k3: Optional[float] = None,
         h0: float = 0.0, params: Optional[PathArg] = None, torque_limit: Optional[float] = None,
         wheel_speed_limit: Optional[float] = None, controller: Optional[Controller] = None,
         objective: Union[str, TuneObjective] = "decay",
         bound: Sequence[Union[str, Tuple[Any, float, float]]] = (), seed: int = 1,
         global_evaluations: int = 0, local_evaluations: int = 0, damping_floor: float = 0.2,
         hurwitz_margin: float = 1e-3, initial_tilts: Sequence[float] = (0.1, 0.2, 0.3),
         ise_tau: float = 30.0, zeta_spread: float = 0.1, rho_spread: float = 0.1,
         eps_max: float = 0.05, robust_ise: bool = False,
         progress: Progress = None) -> TuneSummary:
    """Optimise the gains with NLopt, ISRES then COBYLA (``wip tune``): ``bound`` the free gains,
    each 'NAME:LO:HI' or (name, lo, hi) (the CLI's repeated --bound); the evaluation budgets 0
    for the objective's default; ``history`` in the result instead of --history's CSV."""
    m, c, si = _resolve(locals(), "pid")
    o = _wip.TuneOptions()
    o.objective = enum_of(TuneObjective, objective, "objective")
    if isinstance(bound, str) or (isinstance(bound, tuple) and len(bound) == 3 and
                                  not isinstance(bound[1], (str, tuple, list))):
        bound = [bound]  # one bound given alone
    if not hasattr(bound, "__iter__"):
        raise refuse("bound", f"bound = {bound!r} is malformed: allowed a sequence of 'NAME:LO:HI' "
                              "or (name, lo, hi)")
    o.bounds = [_bound(b) for b in bound]
    o.seed = whole("seed", seed, SEED_RANGE)
    o.global_evaluations = whole("global_evaluations", global_evaluations)
    o.local_evaluations = whole("local_evaluations", local_evaluations)
    o.damping_floor, o.hurwitz_margin, o.ise_tau, o.zeta_spread, o.rho_spread, o.eps_max = each(
        real, damping_floor=damping_floor, hurwitz_margin=hurwitz_margin, ise_tau=ise_tau,
        zeta_spread=zeta_spread, rho_spread=rho_spread, eps_max=eps_max)
    o.initial_tilts = reals("initial_tilts", initial_tilts)
    o.robust_ise = flag("robust_ise", robust_ise)
    _progress(progress)
    return TuneSummary(_wip.tune(m, c, o, progress, si=si))


def cycle(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
          nu: Optional[float] = None, k1: Optional[float] = None, k2: Optional[float] = None,
          k3: Optional[float] = None, h0: float = 0.0, params: Optional[PathArg] = None,
          torque_limit: Optional[float] = None, wheel_speed_limit: Optional[float] = None,
          controller: Optional[Controller] = None,
          alpha0: float = -0.1, alpha_dot0: float = -0.1, beta0: float = 0.0,
          beta_dot0: float = 0.0, A0: float = 0.0, noise: float = 0.0, seed: int = 0,
          cycles: int = 3, runs: int = 24, noise_start: float = 700.0,
          noise_horizon: float = 4000.0, threads: int = 0, rtol: float = 1e-10,
          atol: float = 1e-12, progress: Progress = None) -> CycleSummary:
    """The PID stick-slip limit cycle on soft ground and, with ``noise`` > 0, its statistics over
    ``runs`` noisy runs (``wip cycle``; the ground is always soft, of size ``nu``)."""
    kw = dict(locals(), surface="soft")
    if isinstance(model, Model):
        kw["surface"] = "flat"  # the Model's own ground, which must be soft
        if model.surface != "soft":
            raise refuse("surface", f"cycle needs soft ground: the Model's surface is "
                                    f"'{model.surface}'")
    m, c, si = _resolve(kw, "pid")
    initial = each(real, alpha0=alpha0, alpha_dot0=alpha_dot0, beta0=beta0, beta_dot0=beta_dot0,
                   A0=A0)
    noise, noise_start, noise_horizon, rtol, atol = each(
        real, noise=noise, noise_start=noise_start, noise_horizon=noise_horizon, rtol=rtol,
        atol=atol)
    seed, runs = whole("seed", seed, SEED_RANGE), whole("runs", runs)
    _progress(progress)
    o = _wip.CycleOptions()
    if noise == 0.0:  # the noisy runs' options, as the CLI refuses them without --noise
        for f, v, default in (("seed", seed, o.seed), ("runs", runs, o.noise_runs),
                              ("noise_start", noise_start, o.noise_start),
                              ("noise_horizon", noise_horizon, o.noise_horizon)):
            if v != default:
                raise refuse(f, f"{f} is given but has no effect: allowed only with noise > 0 "
                                "(the noisy runs)")
    o.soft.rtol, o.soft.atol = rtol, atol
    o.cycles, o.noise, o.noise_runs = whole("cycles", cycles), noise, runs
    o.seed, o.threads = seed, whole("threads", threads)
    o.noise_start, o.noise_horizon = noise_start, noise_horizon
    return CycleSummary(renamed(_CYCLE_FIELDS, _wip.cycle, m, c, initial, o, progress,
                                si=si))


# cycle's library fields (CycleOptions, its SoftOptions) spelled otherwise as keywords.
_CYCLE_FIELDS = {"noise_runs": "runs"}


# ---- continuation ----------------------------------------------------------------------------
def continue_branch(*, zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
                    surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
                    nu: Optional[float] = None,
                    k1: Optional[float] = None, k2: Optional[float] = None,
                    k3: Optional[float] = None, h0: float = 0.0, params: Optional[PathArg] = None,
                    controller: Optional[Controller] = None,
                    param: Union[str, Parameter], from_: float, to: float,
                    param2: Union[None, str, Parameter] = None, from2: Optional[float] = None,
                    to2: Optional[float] = None,
                    start: Union[str, ContinuationStart] = "equilibrium",
                    alpha: Optional[float] = None, max_step: Optional[float] = None,
                    rtol: Optional[float] = None) -> BranchSummary:
    """Pseudo-arclength continuation (``wip continue``): the branch of equilibria in ``param``
    from ``from_`` towards ``to`` (start ``equilibrium``, nearest ``alpha``), or with ``param2``
    the fold or Hopf curve (start ``fold`` | ``hopf``) through the first such point, inside the
    box of the two ranges; start ``cycle``: the cycles born at the branch's first Hopf point;
    start ``stick-slip`` (soft ground): the stick-slip cycle at ``from_``, continued in ``param``
    (``nu`` or a gain). Special points with their first Lyapunov coefficient. ``alpha``,
    ``max_step`` and ``rtol`` (the cycles' integration tolerance) default to the library's
    (None). The control law is continued unsaturated: the controller's limits do not enter."""
    m, c, si = _resolve(locals(), "pid")
    o = _wip.ContinuationOptions()
    o.parameter = _parameter("param", param)
    o.from_, o.to = real("from_", from_), real("to", to)
    o.start = enum_of(ContinuationStart, start, "start")
    from2, to2 = each(real, optional=True, from2=from2, to2=to2)
    alpha, max_step, rtol = each(real, optional=True, alpha=alpha, max_step=max_step, rtol=rtol)
    if param2 is not None:
        o.parameter2 = _parameter("param2", param2)
        for field, value in (("from2", from2), ("to2", to2)):
            if value is None:
                raise refuse(field, f"{field} is missing: allowed a value of param2 with param2")
        o.from2, o.to2 = from2, to2
    elif from2 is not None or to2 is not None:
        field = "from2" if from2 is not None else "to2"
        raise refuse(field, "from2 and to2 are given without param2: allowed only with param2")
    if alpha is not None:
        o.alpha = alpha
    if max_step is not None:
        if 0.0 < max_step < o.min_step:  # the library names its min_step, not a keyword
            raise refuse("max_step", f"max_step = {max_step:g} is out of range: allowed "
                                     f"[{o.min_step:g}, 1] (the smallest step is {o.min_step:g})")
        o.max_step = max_step
    if rtol is not None:
        o.rtol = rtol
    return BranchSummary(renamed({"from": "from_"}, _wip.continue_branch, m, c, o,
                                 si=si))


# ---- identification ---------------------------------------------------------------------------
def identify(*, data: Union[PathArg, Sequence[PathArg]], fit: Union[str, Sequence[str]],
             zeta: float = 10.0, rho: float = 0.2, model: Optional[ModelArg] = None,
             surface: Union[str, Surface] = "flat", eps: Optional[float] = None,
             nu: Optional[float] = None, k1: Optional[float] = None, k2: Optional[float] = None,
             k3: Optional[float] = None, h0: float = 0.0, params: Optional[PathArg] = None,
             torque_limit: Optional[float] = None, wheel_speed_limit: Optional[float] = None,
             controller: Optional[Controller] = None, loss: str = "squared", segments: int = 0,
             step: float = 0.02, max_iterations: int = 200, significance: float = 0.01,
             lags: int = 20) -> IdentifySummary:
    """Fit the model to logged runs (``wip identify``): ``data`` one CSV log or several (t in s
    with ``params``, or tau), ``fit`` 'zeta,rho,...' or a list of names; the known values and the
    starting point are the model options. Ceres multiple shooting, the covariance of the
    estimates and a Ljung-Box whiteness test of the residuals."""
    curve = None  # a curved path is not identifiable; the keyword set is the CLI's
    m, c, si = _resolve(locals(), "phase_plane")
    single = isinstance(data, (str, os.PathLike)) or not hasattr(data, "__iter__")
    logs = [data] if single else list(data)
    logs = [path("data", p, optional=False) for p in logs]
    names = fit if isinstance(fit, str) else ",".join(
        text("fit", f) for f in (fit if hasattr(fit, "__iter__") else [fit]))
    return IdentifySummary(_wip.identify(m, c, logs, names, text("loss", loss),
                                         whole("segments", segments), real("step", step),
                                         whole("max_iterations", max_iterations),
                                         real("significance", significance), whole("lags", lags),
                                         si=si))
