"""motordyn.runup and motordyn.warmup, and their Transient."""

from __future__ import annotations

import json
from typing import Any, Dict, Mapping, Optional

import numpy as np

from . import _core
from ._config import Config, native
from ._run import _refuse_bool, _set_items

__all__ = ["Transient", "runup", "warmup"]


def _frozen(columns: Dict[str, np.ndarray]) -> Dict[str, np.ndarray]:
    for a in columns.values():
        a.flags.writeable = False
    return columns


class Transient:
    """A finished run-up or warm-up (docs/model.md §11).

    Attributes:
        summary: ``transient.json``'s summary: the kind, case, duration, speeds, slip, thermal
            coupling, ``final_state``, ``peak_1x`` and the solver's statistics.
        orders: ``{column: array}`` with the columns of ``orders.csv`` (``t_s``, ``speed_rpm``,
            ``supply_hz``, ``x_1x_um``, ``x_1x_phase_deg``, … for ``1x``, ``2x`` and ``fvc``), one
            entry per tracking block.
        thermal: the columns of ``thermal.csv``, one entry per thermal step (empty for a
            run-up, whose temperatures are held); a line is NaN before the first tracking block.
        record: the columns of ``response.csv`` (``t_s``, ``speed_rpm``, ``supply_hz``,
            ``shaft_angle_rad``, ``x_um``, ``y_um``, ``fbx_n``, …), or ``None`` unless
            ``record=True`` was asked for.
    """

    def __init__(self, native_result: Any) -> None:
        self._native = native_result
        self.summary: Dict[str, Any] = json.loads(native_result.summary_json())
        self.orders: Dict[str, np.ndarray] = _frozen(native_result.orders())
        self.thermal: Dict[str, np.ndarray] = _frozen(native_result.thermal())
        record = native_result.record()
        self.record: Optional[Dict[str, np.ndarray]] = None if record is None else _frozen(record)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"<motordyn.Transient {s['kind']}: {s['start_speed_rpm']:.1f} → {s['end_speed_rpm']:.1f} rpm "
            f"over {s['duration_s']} s, {s['order_blocks']} tracking blocks>"
        )


def runup(
    cfg: Optional[Config] = None,
    *,
    from_hz: Optional[float] = None,
    to_hz: Optional[float] = None,
    duration_s: Optional[float] = None,
    coast_down: bool = False,
    case: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    record: bool = True,
) -> Transient:
    """A run-up on the inverter's frequency ramp, as ``motordyn runup`` with the same flags: the
    supply from ``from_hz`` (10) to ``to_hz`` (45) over ``duration_s`` (60 s), or ``cfg``'s
    ``[transient]`` table; ``coast_down`` ramps it back down. The GIL is released meanwhile.

    Args:
        cfg: the configuration; ``None`` is ``Config()``.
        from_hz, to_hz, duration_s: the ramp, over ``cfg``'s ``[transient]`` group.
        coast_down: ramp from ``to_hz`` down to ``from_hz``.
        case: ``"coupled"``, ``"ump-only"``, ``"nbb-only"`` or ``"linear"``.
        set: ``{"group.key": value}`` overrides.
        record: keep the record (``Transient.record``); 60 s at 2049 Hz is 10 MB.

    Raises:
        ConfigError: a key, a value or the profile is refused (named), or the rotor, the
            integrator or a bearing defect is one a transient does not model.
        SolveError: the solve failed (a rub, …), with the time and the state.
    """
    for name, value in (("from_hz", from_hz), ("to_hz", to_hz), ("duration_s", duration_s)):
        _refuse_bool(name, value)
    return Transient(
        _core.transient(
            "runup",
            native(cfg),
            _set_items(set),
            case,
            None,
            None,
            from_hz,
            to_hz,
            duration_s,
            bool(coast_down),
            None,
            True,
            bool(record),
        )
    )


def warmup(
    cfg: Optional[Config] = None,
    *,
    duration_s: Optional[float] = None,
    thermal_step_s: Optional[float] = None,
    dynamics: bool = True,
    speed_rpm: Optional[float] = None,
    supply_hz: Optional[float] = None,
    case: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    record: bool = False,
) -> Transient:
    """A cold-start warm-up, as ``motordyn warmup`` with the same flags: the thermal network
    integrated with the dynamics over ``duration_s`` (3600 s) on thermal steps of
    ``thermal_step_s`` (10 s), at ``speed_rpm`` or ``supply_hz`` (default ``cfg``'s). The GIL is
    released meanwhile.

    Args:
        dynamics: ``False`` runs the network alone at the static bearing load, without a record.
        record: keep the record in memory (an hour at 2049 Hz is 590 MB: off by default).

    Raises:
        ConfigError, SolveError: as :func:`runup`.
    """
    for name, value in (
        ("duration_s", duration_s),
        ("thermal_step_s", thermal_step_s),
        ("speed_rpm", speed_rpm),
        ("supply_hz", supply_hz),
    ):
        _refuse_bool(name, value)
    return Transient(
        _core.transient(
            "warmup",
            native(cfg),
            _set_items(set),
            case,
            speed_rpm,
            supply_hz,
            None,
            None,
            duration_s,
            False,
            thermal_step_s,
            bool(dynamics),
            bool(record),
        )
    )
