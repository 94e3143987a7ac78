"""The summary objects of the analyses and the grounds. A summary's fields are those of the CLI's
``--json`` document (less the model echo), nested objects as :class:`Record`, plus NumPy arrays
for trajectories and grids; the annotations below are what an editor completes."""
from __future__ import annotations

import enum
from typing import Any, List, Optional

import numpy as np

from . import _wip
from ._kwargs import Record


# The grounds (--surface), named from the library's table (model.h kSurfaceKindNames); a member
# compares equal to its name.
Surface = enum.Enum("Surface", [(name, name) for name in _wip.SurfaceKind.names()], type=str,
                    module=__name__)
Surface.__doc__ = "The grounds (--surface); a member compares equal to its name."


class SimulateSummary(Record):
    """One trajectory: ``tau`` (n,) and ``states`` (n, 5) float64, columns alpha, alpha', beta,
    beta', A (empty unless dt_out > 0); on soft ground ``modes`` (n,) int32, ``switches``,
    ``zeno_fallbacks``. ``final`` has alpha, alpha_dot, beta, beta_dot, A, tau, mode; each event
    tau, kind, mode_after, state."""
    final: Record
    events: List[Record]
    steps: int
    rejected: int
    rhs_evaluations: int
    termination: str
    method: str
    equations: str
    message: str
    tau: np.ndarray
    states: np.ndarray
    modes: np.ndarray
    switches: List[Record]
    zeno_fallbacks: int
    commands: np.ndarray  # the held command at each sample, where sample_period > 0


class EquilibriaSummary(Record):
    """Each equilibrium has alpha, type, eigenvalues ({re, im}), energy, beta_ddot,
    stationary_slope, enclosure [lo, hi], certified, tangent (A with PID; branch and virtual on
    soft ground); each fold parameter, value, alpha. On soft ground blocked_wheel and
    branch_fixed_point replace the cell counts."""
    equilibria: List[Record]
    k1_threshold: float
    folds: List[Record]
    certified: bool
    undecided: List[List[float]]
    cells: int
    root_free_cells: int
    function_evaluations: int
    range: List[float]    # [lo, hi] searched
    message: str
    blocked_wheel: List[Record]
    branch_fixed_point: Record


class SeparatrixSummary(Record):
    """The bounding separatrix of the k2 = 0 flow; ``curve`` (n, 2) and ``trajectory`` (m, 2)
    float64 arrays of (alpha, alpha') points: the level set and the traced manifold."""
    kind: str
    saddles: List[float]
    center: float
    level: float
    area: float
    area_trajectory: float
    alpha_dot_max: float
    alpha_range: List[float]
    agreement: float
    level_drift: float
    loops: List[Record]
    note: str
    message: str
    curve: np.ndarray
    trajectory: np.ndarray


class BasinSummary(Record):
    """A basin grid: ``alphas`` (nx,), ``alpha_dots`` (ny,) float64 and ``fates`` (ny, nx) int8,
    fates[i, j] the fate of (alphas[j], alpha_dots[i]) as int(wip.Fate.x): caught 0, fell 1,
    undecided 2."""
    trajectories: int
    caught: int
    fell: int
    undecided: int
    caught_fraction: float
    caught_area: float
    separatrix_area: float
    exact: bool               # the exact basin (stable manifolds, Green's theorem) applies
    exact_area: Optional[float]        # None where it does not (exact_message says why)
    exact_area_error: Optional[float]  # estimate of |exact_area - true area|; None where not exact
    boundary_length: Optional[float]   # L inside the window; None where not exact
    grid_error_bound: Optional[float]  # L h, h the cell diagonal: bounds |caught_area -
                                       # exact_area|; None where not exact
    exact_message: str
    target_alpha: float
    rhs_evaluations: int
    engine: str               # "ensemble" (one trajectory per SIMD lane) or "scalar" (libm)
    simd_target: Optional[str]  # the instruction set the lanes ran on ("AVX3", "AVX2", ...); None
    lanes: int                # trajectories advanced at once (1 for the scalar engine)
    message: str
    alphas: np.ndarray
    alpha_dots: np.ndarray
    fates: np.ndarray


class SweepSummary(Record):
    """Each row has value and the quantity's fields (equilibria; kind, area, level,
    alpha_dot_max, n_equilibria; k1_threshold, k1_fold, eps_max, None where there is none);
    ``values`` (steps,) float64."""
    param: str
    quantity: str
    rows: List[Record]
    folds: List[Record]
    values: np.ndarray
    message: str


class DigitalSummary(Record):
    """What ``wip digital`` reports: the multipliers ({re, im}, largest modulus first), the
    spectral radius and max|mu| - 1 without cancellation, spectral_radius_excess (None for a
    continuous loop), the verdict, the Jury test, the bounds
    sample_period_max and delay_max ({value, crossing, argument?, frequency?}) and the continuous
    delay margin."""
    multipliers: List[Record]
    spectral_radius: Optional[float]
    spectral_radius_excess: Optional[float]
    stable: bool
    jury: Optional[Record]
    jury_agrees: bool
    sample_period_max: Record
    delay_max: Record
    continuous_delay_margin: Record
    equilibrium: Record
    plant: Record
    states: List[str]
    excluded_multipliers: List[Record]
    characteristic_polynomial: List[float]
    saturated_at_equilibrium: bool
    message: str


class RhSummary(Record):
    """What ``wip rh`` reports: ``coefficients`` (n + 1,) float64, monic, highest degree first."""
    s: float
    equilibrium: Record
    coefficients: np.ndarray
    roots: List[Record]
    spectral_abscissa: float
    damping_ratio: float
    jacobian: List[List[float]]
    hurwitz: bool
    routh_array: List[List[float]]
    sign_changes: int
    exceptional: Record
    conditions: Record
    k1_min: float
    k3_max: float
    paper_condition: Record
    wheel_holding: Record


class MapSummary(Record):
    """A stability map: ``xs`` (nx,), ``ys`` (ny,) float64; ``spectral_abscissa`` (ny, nx)
    float64, ``hurwitz`` (ny, nx) bool, ``basin_area`` (ny, nx) float64 or None; ``boundary``
    (k, 2) float64, the points where the spectral abscissa is 0. A digital loop's map
    (``digital`` true) has instead ``spectral_radius``, ``radius_excess``, ``growth_rate`` (ny, nx)
    float64 and ``schur`` (ny, nx) bool (spectral_abscissa and hurwitz None), its boundary where
    the largest multiplier's modulus is 1."""
    points: int
    stable_fraction: float
    rhs_evaluations: int
    basin_exact_points: int   # basin_area points that are the exact basin's (the rest the grid's)
    x: Record
    y: Record
    metric: str
    boundary: np.ndarray
    message: str
    xs: np.ndarray
    ys: np.ndarray
    spectral_abscissa: Optional[np.ndarray]
    hurwitz: Optional[np.ndarray]
    basin_area: Optional[np.ndarray]


class TuneSummary(Record):
    """The tuned gains (k1, k2, k3, h0); ``objective`` None when infeasible (null in the CLI's JSON); each history entry
    index, phase, gains, objective, constraint, feasible, failed, note."""
    objective_name: str
    gains: Record
    objective: float
    paper_objective: float
    paper_feasible: bool
    feasible: bool
    status: str
    evaluations: int
    termination: str
    seed: int
    basin_caught_area: float
    message: str
    history: List[Record]


class CycleSummary(Record):
    """The stick-slip cycle: ``switch_times``, ``stick_entries`` float64 arrays; amplitude has
    alpha, alpha_dot, A, beta_dot, beta as [lo, hi]; noise amplitude, runs, switch_time_mean,
    switch_time_std, period_mean, period_std, wrong_way_fraction, switching_runs, half_periods,
    status (None for the statistics status says were not measured)."""
    periodic: bool
    period: float
    half_period: float
    stick_dwell: float
    first_stick_entry: float
    first_switch: float
    switch_times: np.ndarray
    stick_entries: np.ndarray
    amplitude: Record
    contraction: float
    noise: Record
    message: str


__all__: List[Any] = []


class BranchSummary(Record):
    """A continued branch (``wip continue``): ``curve`` (equilibria, fold, hopf); ``branch``, each
    point the parameter(s) under their names, alpha, A, type, eigenvalues and, along Hopf curves,
    lyapunov_coefficient; ``special_points``, each kind, the point, note and for Hopf points
    lyapunov_coefficient and frequency; ``parameter_values``, ``parameter2_values`` (curves in
    two parameters) and ``alpha_values`` (n,) float64 for plotting."""
    curve: str
    branch: List[Record]
    special_points: List[Record]
    lyapunov_normalisation: str
    rejected_neutral_saddles: int
    message: str
    parameter_values: np.ndarray
    alpha_values: np.ndarray


class IdentifySummary(Record):
    """The model fitted to logged runs (``wip identify``): ``estimates`` {name: {value, std}} (std
    None where the covariance is rank-deficient), ``correlation`` in the estimates' order,
    ``residual_rms`` per signal, ``whiteness`` (passed, statistic, p_value, lags, worst), and
    ``residuals`` {log, time, alpha, beta, weight} (n,) float64 arrays (the CLI's --out table; time
    in the logs' own units, t in s or tau)."""
    estimates: Record
    correlation: List[List[float]]
    residual_rms: Record
    whiteness: Record
    iterations: int
    termination: str
    converged: bool
    segments: int
    seconds: float
    warnings: List[str]
    fit: str
    loss: str
    residuals: Record


class MarginsSummary(Record):
    """What ``wip margins`` reports: the loop ('continuous' or 'digital'), the open-loop unstable
    poles, gain_margins ({factor, db, frequency, direction}), phase_margins ({degrees, frequency,
    delay_margin}), delay_margin (None: no gain crossover), its note and, digital, the exact
    D_max - D, the peaks ({value, frequency}), the Nyquist count, and ``response``: the frequency
    response as NumPy arrays (omega, magnitude, magnitude_db, phase_deg, re, im)."""
    loop: str
    open_loop_unstable_poles: int
    gain_margins: List[Record]
    phase_margins: List[Record]
    delay_margin: Optional[float]
    delay_margin_note: str
    exact_delay_margin: Optional[float]
    sensitivity_peak: Record
    complementary_peak: Record
    nyquist: Record
    equilibrium: Record
    plant: Record
    transfer_function: Record
    response: Record
