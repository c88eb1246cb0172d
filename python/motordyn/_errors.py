"""The exceptions motordyn raises. The native core raises them by name from this module."""

from __future__ import annotations

from typing import Any, Dict, Optional

__all__ = ["MotordynError", "ConfigError", "SolveError", "RecordError", "InternalError"]


class MotordynError(Exception):
    """Base class of every exception that motordyn itself raises."""


class ConfigError(MotordynError, ValueError):
    """Bad input: an unknown key, a value of the wrong type or outside its range, keys that do
    not fit together, or an argument that is not one of its choices.

    The message names the key, the value and the allowed range or choices. The same are
    attributes, ``None`` where the error has none:

    Attributes:
        key: the key as ``group.key`` (or the argument's name, or the keys that conflict).
        value: the offending value as text.
        allowed: the allowed range (``[0, 10000]``), the type or the choices.
    """

    def __init__(
        self,
        message: str,
        *,
        key: Optional[str] = None,
        value: Optional[str] = None,
        allowed: Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.key = key
        self.value = value
        self.allowed = allowed


class SolveError(MotordynError, RuntimeError):
    """A solve that failed: a rotor-stator rub, a diverged or non-converged integration, the
    step cap, or a static solve.

    The message gives the time and the rotor's state; so do the attributes:

    Attributes:
        kind: ``"rub"``, ``"diverged"``, ``"not-converged"``, ``"step-size-underflow"``,
            ``"too-many-steps"``, ``"static"``, ``"hertz"`` or ``"calibration"``.
        time_s: the time of the failure in s (``None`` for a static solve).
        state: ``{"x_um", "y_um", "vx_mm_s", "vy_mm_s"}`` at the failure, or ``None``.
    """

    def __init__(
        self,
        message: str,
        *,
        kind: Optional[str] = None,
        time_s: Optional[float] = None,
        state: Optional[Dict[str, float]] = None,
    ) -> None:
        super().__init__(message)
        self.kind = kind
        self.time_s = time_s
        self.state = state


class RecordError(MotordynError, ValueError):
    """A measured record that cannot be read or analysed: a missing column, a cell that is not a
    finite number, uneven time, an unknown unit, a record too short or without a line at the
    running speed.

    Attributes:
        path: the record (``"<array>"`` for samples given as arrays).
        setting: the setting that would fix it (``"sample_rate_hz"``, ``"unit"``,
            ``"speed_rpm or supply_frequency_hz"``, ``"resolution_hz"``), or ``None``.
    """

    def __init__(
        self, message: str, *, path: Optional[str] = None, setting: Optional[str] = None
    ) -> None:
        super().__init__(message)
        self.path = path
        self.setting = setting


class InternalError(MotordynError, RuntimeError):
    """A bug in motordyn (a panic of the Rust core, caught at the boundary)."""

    def __init__(self, message: str, **_: Any) -> None:
        super().__init__(message)
