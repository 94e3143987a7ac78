"""Helpers of the keyword API (python/wip/__init__.py): the CLI's model options resolved into a
Model and a Controller, names or enums into enums, and the summary objects around the C++ results."""
from __future__ import annotations

import math
from typing import Any, Callable, Dict, Optional, Tuple

from . import _wip

# The model options every analysis takes (the CLI's --zeta --rho --model --surface --eps --nu
# --curve --params), with the CLI's defaults, and the controller options (--k1 --k2 --k3 --h0
# --torque-limit --wheel-speed-limit): None means "the analysis' default" (DefaultGains).
MODEL_DEFAULTS: Dict[str, Any] = dict(zeta=10.0, rho=0.2, surface="flat", eps=None, nu=None,
                                      curve=None, params=None)
CONTROLLER_DEFAULTS: Dict[str, Any] = dict(k1=None, k2=None, k3=None, h0=0.0, torque_limit=None,
                                           wheel_speed_limit=None)


def refuse(field: str, message: str) -> _wip.InvalidArgument:
    error = _wip.InvalidArgument(message)
    error.field = field
    return error


INT_RANGE = (-2**31, 2**31 - 1)   # a C++ int; the library then judges the option's own range
SEED_RANGE = (0, 2**32 - 1)       # an unsigned seed, as the CLI's --seed
LONG_RANGE = (-2**63, 2**63 - 1)  # a C++ long (max_steps, max_cells)


def _number_kinds():
    import numbers
    return numbers.Integral, numbers.Real


def whole(field: str, value: Any, bounds: Tuple[int, int] = INT_RANGE) -> int:
    """`value` as a whole number within `bounds`; InvalidArgument naming `field` otherwise (not
    pybind11's TypeError). NumPy integers are whole numbers; bool is not."""
    integral, _ = _number_kinds()
    lo, hi = bounds
    if isinstance(value, bool) or not isinstance(value, integral) or not lo <= value <= hi:
        raise refuse(field, f"{field} = {value!r} is out of range: allowed a whole number in "
                            f"[{lo}, {hi}]")
    return int(value)


def real(field: str, value: Any, optional: bool = False) -> Optional[float]:
    """`value` as a float: an int, a float or a NumPy scalar (None too where `optional`);
    InvalidArgument naming `field` for bool, str or anything else. The range is the library's."""
    _, number = _number_kinds()
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, number):
        allowed = "a number or None" if optional else "a number"
        raise refuse(field, f"{field} = {value!r} is not a number: allowed {allowed}")
    return float(value)


def each(check: Callable[..., Any], optional: bool = False, **values: Any) -> tuple:
    """check(keyword, value, optional) of each keyword=value, in order: several keywords of one
    kind (real, flag) checked in one line."""
    return tuple(check(field, value, optional) for field, value in values.items())


def optional_whole(field: str, value: Any, bounds: Tuple[int, int] = INT_RANGE) -> Optional[int]:
    return None if value is None else whole(field, value, bounds)


def flag(field: str, value: Any, optional: bool = False) -> Optional[bool]:
    """`value` as a bool (True, False or a NumPy bool; None too where `optional`)."""
    if value is None and optional:
        return None
    if isinstance(value, bool) or type(value).__name__ in ("bool_", "bool"):  # NumPy 1 and 2
        return bool(value)
    allowed = "True, False or None" if optional else "True or False"
    raise refuse(field, f"{field} = {value!r} is not a bool: allowed {allowed}")


def text(field: str, value: Any, optional: bool = False) -> Optional[str]:
    """`value` as a str (None too where `optional`)."""
    if value is None and optional:
        return None
    if not isinstance(value, str):
        allowed = "a string or None" if optional else "a string"
        raise refuse(field, f"{field} = {value!r} is not a string: allowed {allowed}")
    return value


def path(field: str, value: Any, optional: bool = True) -> Optional[str]:
    """A file name: a str or an os.PathLike (pathlib.Path) as a str; None where `optional`."""
    import os
    if value is None and optional:
        return None
    if isinstance(value, (str, os.PathLike)):
        name = os.fspath(value)
        if isinstance(name, str):
            return name
    allowed = "a str or os.PathLike path" + (" or None" if optional else "")
    raise refuse(field, f"{field} = {value!r} is not a path: allowed {allowed}")


def reals(field: str, value: Any) -> list:
    """A sequence of numbers (a list, a tuple, a NumPy array) as a list of floats."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
        raise refuse(field, f"{field} = {value!r} is not a sequence: allowed a sequence of numbers")
    return [real(field, v) for v in value]


def enum_of(cls: Any, value: Any, field: Optional[str] = None) -> Any:
    """`value` as a member of the wip enum `cls`: the member itself or its CLI name;
    InvalidArgument naming `field` for anything else."""
    if isinstance(value, cls):
        return value
    if isinstance(value, str):
        return cls.from_name(value)
    field = field or cls.__name__.lower()
    raise refuse(field, f"{field} = {value!r} is not a {cls.__name__}: allowed a "
                        f"wip.{cls.__name__} or one of {', '.join(cls.names())}")


def renamed(names: Dict[str, str], call: Callable[..., Any], *args: Any, **kw: Any) -> Any:
    """call(*args, **kw), an InvalidArgument whose field is a library field named otherwise in
    Python (`names`: library field -> keyword) re-raised naming the keyword, message and field."""
    import re
    try:
        return call(*args, **kw)
    except _wip.InvalidArgument as e:
        field = getattr(e, "field", None)
        if field not in names:
            raise
        keyword = names[field]
        # An identifier-like field (dt_out) wherever it stands; a plain word (from) only where it
        # names the value ("from = ...", "equals from"), not in the prose.
        word = re.escape(field)
        pattern = (rf"\b{word}\b" if "_" in field
                   else rf"^{word}\b|\b{word}(?= =)|(?<=equals ){word}\b")
        message = re.sub(pattern, keyword, str(e))
        raise refuse(keyword, message) from None


def _given(options: Dict[str, Any], defaults: Dict[str, Any]) -> Optional[str]:
    for name, default in defaults.items():
        if options[name] != default:
            return name
    return None


def resolve(options: Dict[str, Any], gain_case: str) -> Tuple[_wip.Model, _wip.Controller, Any]:
    """(Model, Controller, SiUnits or None) from a call's keywords, as the CLI resolves its
    options: `model` is a preset (name or wip.Preset), None (physical with `params`, else paper)
    or a wip.Model (used as it is); `controller` None or a wip.Controller. The SI units are the
    robot file's (`params`), None without one."""
    model, controller = options["model"], options.get("controller")
    if model is None:  # the CLI's default: physical with a robot file (params), else paper
        model = ""
    m = {k: options.get(k, v) for k, v in MODEL_DEFAULTS.items()}
    c = {k: options.get(k, v) for k, v in CONTROLLER_DEFAULTS.items()}
    if controller is not None:
        if not isinstance(controller, _wip.Controller):
            raise refuse("controller", f"controller = {controller!r} is not a wip.Controller: "
                                       "allowed a wip.Controller or None")
        field = _given(c, CONTROLLER_DEFAULTS)
        if field is not None:
            raise refuse(field, f"{field} is given with a wip.Controller: set it in the Controller")
    if isinstance(model, _wip.Model):
        field = _given(m, MODEL_DEFAULTS)
        if field is not None:
            raise refuse(field, f"{field} is given with a wip.Model: set it in the Model")
        # The Model as it is, not rebuilt from its properties (a curve keeps every digit).
        if controller is not None:
            return model, controller, None
        return model, _wip.resolve_controller(model=model, gain_case=gain_case, **c), None
    if not isinstance(model, (str, _wip.Preset)):
        raise refuse("model", f"model = {model!r} is not a model: allowed a preset name, a "
                              "wip.Preset, a wip.Model or None")
    # zeta and rho at their defaults are not given (the library refuses them beside a robot file).
    for field in ("zeta", "rho"):
        if m[field] == MODEL_DEFAULTS[field]:
            m[field] = None
    resolved = _wip.resolve(model=model, gain_case=gain_case, **m, **c)
    return resolved if controller is None else (resolved[0], controller, resolved[2])


# The model and controller keywords' types (the library judges their ranges).
_REALS = ("zeta", "rho", "h0")
_OPTIONAL_REALS = ("eps", "nu", "k1", "k2", "k3", "torque_limit", "wheel_speed_limit")


def _typed(kw: dict) -> dict:
    kw = dict(kw)
    for f in _REALS:
        if f in kw:
            kw[f] = real(f, kw[f])
    for f in _OPTIONAL_REALS:
        if f in kw:
            kw[f] = real(f, kw[f], optional=True)
    if "curve" in kw:
        kw["curve"] = text("curve", kw["curve"], optional=True)
    if "params" in kw:
        kw["params"] = path("params", kw["params"])
    surface = kw.get("surface", "flat")
    if not isinstance(surface, str):  # wip.Surface is a str enum
        raise refuse("surface", f"surface = {surface!r} is not a surface: allowed a wip.Surface or "
                                f"one of {', '.join(_wip.SurfaceKind.names())}")
    return kw


def digital_keywords(sample_period: Any, delay: Any, delay_fraction: Any, derivative: Any,
                     derivative_filter: Any, anti_windup: Any) -> Dict[str, Any]:
    """The digital controller's keywords typed (None: not given, the robot file's or the
    library's default), as the CLI's --sample-period ... --anti-windup."""
    kw = dict(zip(("sample_period", "delay", "delay_fraction", "derivative_filter"),
                  each(real, True, sample_period=sample_period, delay=delay,
                       delay_fraction=delay_fraction, derivative_filter=derivative_filter)))
    kw["derivative"] = text("derivative", derivative, optional=True)
    kw["anti_windup"] = text("anti_windup", anti_windup, optional=True)
    return kw


def _resolve(kw: dict, gain_case: str):
    kw = _typed(kw)
    surface = kw.get("surface", "flat")
    kw = dict(kw, surface=getattr(surface, "value", surface))
    return resolve(kw, gain_case)


def pair(field: str, value: Any, parse: Callable[[str, str], Tuple[float, float]]) -> Tuple[Any, Any]:
    """A (lo, hi) or (n, m) pair given as a tuple or in the CLI's text form."""
    if isinstance(value, str):
        return parse(field, value)
    try:
        a, b = value
    except (TypeError, ValueError):
        raise refuse(field, f"{field} = {value!r} is malformed: allowed a pair") from None
    return a, b


def _finite_or_none(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, list):
        return [_finite_or_none(v) for v in value]
    return value


def _plain(value: Any) -> Any:
    # NaN and infinities as None: the CLI's JSON writes them null.
    if isinstance(value, Record):
        return value.to_dict()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist"):  # NumPy arrays and scalars
        import numpy as np
        plain = value.tolist()
        if np.issubdtype(getattr(value, "dtype", np.dtype(object)), np.floating) and \
                not np.isfinite(value).all():
            plain = _finite_or_none(plain)
        return plain
    return _finite_or_none(value)


def _wrap(value: Any) -> Any:
    if isinstance(value, dict):
        return Record(value)
    if isinstance(value, list):
        return [_wrap(v) for v in value]
    return value


class Record:
    """A result: its fields as attributes (the CLI's JSON names), `to_dict()` for the plain data
    (NumPy arrays as lists, nested records as dicts, NaN and infinities as None where the CLI's
    JSON has null: JSON-ready)."""

    def __init__(self, data: Dict[str, Any]) -> None:
        object.__setattr__(self, "_fields", {k: _wrap(v) for k, v in data.items()})

    def __getattr__(self, name: str) -> Any:
        try:
            return self.__dict__["_fields"][name]
        except KeyError:
            raise AttributeError(f"{type(self).__name__} has no field {name!r}") from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only")

    def __getitem__(self, name: str) -> Any:
        return self._fields[name]

    def __contains__(self, name: str) -> bool:
        return name in self._fields

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self._fields))

    def keys(self):
        return self._fields.keys()

    def to_dict(self) -> Dict[str, Any]:
        return {k: _plain(v) for k, v in self._fields.items()}

    def __repr__(self) -> str:
        shown = []
        for k, v in self._fields.items():
            if isinstance(v, (bool, int, str)) or (isinstance(v, float) and not math.isnan(v)):
                shown.append(f"{k}={v!r}")
            elif isinstance(v, list):
                shown.append(f"{k}=[{len(v)} items]")
            elif hasattr(v, "shape"):
                shown.append(f"{k}=array{tuple(v.shape)}")
        return f"{type(self).__name__}({', '.join(shown)})"
