# Type stubs of the C++ extension wip._wip (python/src/*.cc). The public API is the package `wip`
# (python/wip/__init__.py, annotated in place); these are its building blocks: the model, the
# controller, the library's enums and its Options structs with their fields.
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

__version__: str

class InvalidArgument(ValueError):
    """A bad value: the library's one-line message; `field` names the option."""
    field: str

class _Enum:
    name: str
    value: int
    @property
    def cli_name(self) -> str: ...
    @classmethod
    def names(cls) -> List[str]: ...
    def __int__(self) -> int: ...
    def __index__(self) -> int: ...

class Preset(_Enum):
    paper: Preset
    physical: Preset
    physical_l: Preset
    @staticmethod
    def from_name(name: str) -> Preset: ...

class Method(_Enum):
    dopri5: Method
    rk4: Method
    rk78: Method
    rosenbrock4: Method
    @staticmethod
    def from_name(name: str) -> Method: ...

class SoftMethod(_Enum):
    filippov: SoftMethod
    naive_sign: SoftMethod
    tanh: SoftMethod
    moreau_jean: SoftMethod
    @staticmethod
    def from_name(name: str) -> SoftMethod: ...

class Equations(_Enum):
    full: Equations
    reduced: Equations
    @staticmethod
    def from_name(name: str) -> Equations: ...

class EventKind(_Enum):
    fall: EventKind
    caught: EventKind
    motor_limit: EventKind
    threshold: EventKind
    stick: EventKind
    slip: EventKind
    cross: EventKind
    @staticmethod
    def from_name(name: str) -> EventKind: ...

class Termination(_Enum):
    reached_end: Termination
    fell: Termination
    caught: Termination
    motor_limit: Termination
    threshold: Termination
    step_size_underflow: Termination
    max_steps: Termination
    non_finite: Termination
    @staticmethod
    def from_name(name: str) -> Termination: ...

class Fate(_Enum):
    caught: Fate
    fell: Fate
    undecided: Fate
    @staticmethod
    def from_name(name: str) -> Fate: ...

class Engine(_Enum):
    ensemble: Engine
    scalar: Engine
    simd: Engine  # round 2's name, an alias of ensemble
    @staticmethod
    def from_name(name: str) -> Engine: ...

class EquilibriumType(_Enum):
    saddle: EquilibriumType
    stable_focus: EquilibriumType
    stable_node: EquilibriumType
    unstable_focus: EquilibriumType
    unstable_node: EquilibriumType
    center: EquilibriumType
    non_hyperbolic: EquilibriumType
    undetermined: EquilibriumType
    @staticmethod
    def from_name(name: str) -> EquilibriumType: ...

class SeparatrixKind(_Enum):
    heteroclinic: SeparatrixKind
    homoclinic: SeparatrixKind
    none: SeparatrixKind
    @staticmethod
    def from_name(name: str) -> SeparatrixKind: ...

class SweepQuantity(_Enum):
    equilibria: SweepQuantity
    area: SweepQuantity
    threshold: SweepQuantity
    spectral_radius: SweepQuantity
    @staticmethod
    def from_name(name: str) -> SweepQuantity: ...

class MapMetric(_Enum):
    spectral_abscissa: MapMetric
    hurwitz: MapMetric
    basin_area: MapMetric
    spectral_radius: MapMetric
    @staticmethod
    def from_name(name: str) -> MapMetric: ...

class TuneObjective(_Enum):
    decay: TuneObjective
    basin: TuneObjective
    ise: TuneObjective
    robust: TuneObjective
    @staticmethod
    def from_name(name: str) -> TuneObjective: ...

class Parameter(_Enum):
    k1: Parameter
    k2: Parameter
    k3: Parameter
    h0: Parameter
    eps: Parameter
    zeta: Parameter
    rho: Parameter
    nu: Parameter
    sample_period: Parameter
    delay: Parameter
    delay_fraction: Parameter
    @staticmethod
    def from_name(name: str) -> Parameter: ...

class SurfaceKind(_Enum):
    flat: SurfaceKind
    incline: SurfaceKind
    soft: SurfaceKind
    curve: SurfaceKind
    @staticmethod
    def from_name(name: str) -> SurfaceKind: ...

class ContinuationStart(_Enum):
    equilibrium: ContinuationStart
    fold: ContinuationStart
    hopf: ContinuationStart
    cycle: ContinuationStart
    stick_slip: ContinuationStart
    @staticmethod
    def from_name(name: str) -> ContinuationStart: ...

class Model:
    """The model: a preset on a ground with zeta = m/M and rho = r/l."""
    def __init__(self, *, zeta: Optional[float] = None, rho: Optional[float] = None, preset: Any = "paper",
                 surface: str = "flat", eps: Optional[float] = None, nu: Optional[float] = None,
                 curve: Optional[str] = None, params: Optional[str] = None) -> None: ...
    @property
    def zeta(self) -> float: ...
    @property
    def rho(self) -> float: ...
    @property
    def preset(self) -> Preset: ...
    @property
    def surface(self) -> str: ...
    @property
    def eps(self) -> float: ...
    @property
    def nu(self) -> float: ...
    @property
    def curve(self) -> Optional[str]: ...
    @property
    def k1_threshold(self) -> float: ...
    def to_dict(self) -> Dict[str, Any]: ...

class Controller:
    """h = h0 + k1 alpha + k2 alpha' + k3 A, with an optional torque and wheel-speed limit."""
    def __init__(self, *, k1: float = 1.5, k2: float = 0.05, k3: float = 0.0, h0: float = 0.0,
                 torque_limit: Optional[float] = None,
                 wheel_speed_limit: Optional[float] = None) -> None: ...
    @property
    def k1(self) -> float: ...
    @property
    def k2(self) -> float: ...
    @property
    def k3(self) -> float: ...
    @property
    def h0(self) -> float: ...
    torque_limit: Optional[float]
    wheel_speed_limit: Optional[float]
    @property
    def is_pid(self) -> bool: ...
    def to_dict(self) -> Dict[str, Any]: ...

class SimulateOptions:
    method: Method
    equations: Equations
    tau_end: float
    rtol: float
    atol: float
    step: float
    fixed_step: bool
    dt_out: float
    fall_angle: float
    detect_fall: bool
    caught_radius: float
    target_alpha: Optional[float]
    stop_when_caught: bool
    max_steps: int

class Kicks:
    amplitude: float
    interval: float
    start: float
    on_alpha_dot: bool
    on_beta_dot: bool
    seed: int

class SoftOptions:
    method: SoftMethod
    tau_end: float
    rtol: float
    atol: float
    step: float
    delta: float
    dt_out: float
    fall_angle: float
    detect_fall: bool
    hysteresis: float
    zeno_switches: int
    zeno_window: float
    kicks: Optional[Kicks]
    max_steps: int

class SimulationRequest:
    method: Union[None, str, Method, SoftMethod]
    tau_end: float
    rtol: float
    atol: float
    step: float
    fall_angle: float
    detect_fall: bool
    max_steps: Optional[int]
    rigid: SimulateOptions
    soft: SoftOptions
    equations: str
    threshold: str
    noise: Optional[float]
    seed: int
    given: List[str]

class CycleOptions:
    soft: SoftOptions
    cycles: int
    noise: float
    noise_runs: int
    seed: int
    noise_start: float
    noise_horizon: float
    threads: int

class EquilibriaOptions:
    lo: float
    hi: float
    initial_grid: int
    min_cell: float
    max_cells: int
    phi: float

class SeparatrixOptions:
    lo: float
    hi: float
    search_limit: float
    curve_points: int
    manifold_offset: float
    rtol: float
    atol: float
    sample_spacing: float

class FateOptions:
    tau_end: float
    rtol: float
    atol: float
    fall_angle: float
    caught_radius: float
    target_alpha: float

class BasinOptions:
    alpha_points: int
    alpha_dot_points: int
    alpha_lo: float
    alpha_hi: float
    alpha_dot_lo: float
    alpha_dot_hi: float
    fate: FateOptions
    threads: int
    exact: bool
    engine: Engine

class SweepOptions:
    parameter: Parameter
    from_: float
    to: float
    steps: int
    quantity: SweepQuantity
    threads: int

class ContinuationOptions:
    parameter: Parameter
    from_: float
    to: float
    parameter2: Optional[Parameter]
    from2: float
    to2: float
    start: ContinuationStart
    alpha: float
    max_step: float
    min_step: float
    max_points: int
    rtol: float

class MapAxis:
    parameter: Parameter
    lo: float
    hi: float
    points: int
    def __init__(self, parameter: Parameter, lo: float, hi: float, points: int) -> None: ...
    @staticmethod
    def parse(field: str, spec: str) -> MapAxis: ...

class MapOptions:
    x: MapAxis
    y: MapAxis
    metric: MapMetric
    threads: int
    basin: BasinOptions
    trace_boundary: bool

class GainBound:
    gain: Parameter
    lo: float
    hi: float
    def __init__(self, gain: Parameter, lo: float, hi: float) -> None: ...
    @staticmethod
    def parse(spec: str) -> GainBound: ...

class TuneOptions:
    objective: TuneObjective
    bounds: List[GainBound]
    seed: int
    global_evaluations: int
    local_evaluations: int
    damping_floor: float
    hurwitz_margin: float
    initial_tilts: List[float]
    ise_tau: float
    zeta_spread: float
    rho_spread: float
    eps_max: float
    robust_ise: bool

_Progress = Optional[Callable[[int, int], Any]]
_State = Tuple[float, float, float, float, float]

class SiUnits:
    """The SI units of a robot file under a preset (si.h)."""
    @property
    def time_scale(self) -> float: ...
    @property
    def torque_unit(self) -> float: ...
    @property
    def physical(self) -> bool: ...
def resolve(*, zeta: Optional[float], rho: Optional[float], model: Any, surface: str, eps: Optional[float],
            nu: Optional[float], curve: Optional[str], k1: Optional[float], k2: Optional[float],
            k3: Optional[float], h0: float, params: Optional[str], torque_limit: Optional[float],
            wheel_speed_limit: Optional[float], gain_case: str) -> Tuple[Model, Controller, Optional[SiUnits]]: ...
def resolve_controller(*, model: Model, k1: Optional[float], k2: Optional[float],
                       k3: Optional[float], h0: float, torque_limit: Optional[float],
                       wheel_speed_limit: Optional[float], gain_case: str) -> Controller: ...
def simulate(model: Model, controller: Controller, initial: _State, request: SimulationRequest,
             si: Optional[SiUnits] = ..., digital: Dict[str, Any] = ...,
             params: Optional[str] = ...) -> Dict[str, Any]: ...
def cycle(model: Model, controller: Controller, initial: _State, options: CycleOptions,
          progress: _Progress, si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def equilibria(model: Model, controller: Controller, options: EquilibriaOptions,
               branch: int, si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def separatrix(model: Model, controller: Controller, options: SeparatrixOptions, si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def basin(model: Model, controller: Controller, options: BasinOptions,
          progress: _Progress, sample_period: Optional[float] = ..., delay: Optional[float] = ...,
          delay_fraction: Optional[float] = ..., derivative: Optional[str] = ...,
          derivative_filter: Optional[float] = ..., anti_windup: Optional[str] = ...,
          params: Optional[str] = ..., si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def sweep(model: Model, controller: Controller, options: SweepOptions,
          progress: _Progress, sample_period: Optional[float] = ..., delay: Optional[float] = ...,
          delay_fraction: Optional[float] = ..., derivative: Optional[str] = ...,
          derivative_filter: Optional[float] = ..., anti_windup: Optional[str] = ...,
          params: Optional[str] = ..., si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def rh(model: Model, controller: Controller, si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def digital(model: Model, controller: Controller, sample_period: Optional[float],
            delay: Optional[float], delay_fraction: Optional[float], derivative: Optional[str],
            derivative_filter: Optional[float], anti_windup: Optional[str],
            params: Optional[str] = ..., si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def margins(model: Model, controller: Controller, sample_period: Optional[float],
            delay: Optional[float], delay_fraction: Optional[float], derivative: Optional[str],
            derivative_filter: Optional[float], anti_windup: Optional[str],
            params: Optional[str] = ..., si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def stability_map(model: Model, controller: Controller, options: MapOptions,
                  progress: _Progress, metric_given: bool = ..., sample_period: Optional[float] = ..., delay: Optional[float] = ...,
          delay_fraction: Optional[float] = ..., derivative: Optional[str] = ...,
          derivative_filter: Optional[float] = ..., anti_windup: Optional[str] = ...,
          params: Optional[str] = ..., si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def tune(model: Model, controller: Controller, options: TuneOptions,
         progress: _Progress, si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def continue_branch(model: Model, controller: Controller,
                    options: ContinuationOptions, si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def identify(model: Model, controller: Controller, data: List[str], fit: str, loss: str,
             segments: int, step: float, max_iterations: int, significance: float, lags: int,
             si: Optional[SiUnits] = ...) -> Dict[str, Any]: ...
def parse_parameter(field: str, name: str) -> Parameter: ...
def parse_range(field: str, text: str) -> Tuple[float, float]: ...
def parse_grid(field: str, text: str, max_side: int) -> Tuple[int, int]: ...
