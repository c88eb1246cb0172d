"""motordyn.sweep and its Table."""

from __future__ import annotations

import contextlib
import json
import numbers
import os
import sys
import tempfile
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _core
from ._config import Config, native
from ._errors import ConfigError
from ._run import _set_items, optional

__all__ = ["Table", "sweep"]

Progress = Union[bool, Callable[[int, int], Any], None]


def _column(values: List[Any]) -> np.ndarray:
    """A column as the numpy array it reads as: bool, int64, float64 (missing values NaN), or
    str (object where some are missing)."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return np.array(values, dtype=bool if len(present) == len(values) else object)
    if all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in present):
        if present and len(present) == len(values) and all(isinstance(v, int) for v in present):
            return np.array(values, dtype=np.int64)
        return np.array([np.nan if v is None else float(v) for v in values], dtype=np.float64)
    if len(present) == len(values):
        return np.array(values, dtype=str)
    return np.array(values, dtype=object)


class Table(Dict[str, np.ndarray]):
    """A sweep's table: a dict of numpy columns, one row per (case, point), in the order and
    with the names of the command line's ``sweep.csv`` (``index``, ``part``, ``case``,
    ``speed_rpm``, ``supply_hz``, …, ``fr_y_um``, ``fr_x_um``, …, ``wall_s``, ``error``).

    Numbers are float64 (a value a point does not have is NaN), counts int64, flags bool, names
    str. A point that failed keeps its row, with its error in the ``error`` column (empty for
    the points that ran).

    Attributes:
        failed: points that ended in an error.
        resumed: points found finished in ``out`` and not run again.
        wall_s: the sweep's wall time, s.
    """

    failed: int
    resumed: int
    wall_s: float

    @classmethod
    def from_rows(cls, rows: Sequence[Mapping[str, Any]]) -> "Table":
        """The table of the rows of ``sweep.json``, its columns in ``sweep.csv``'s order: first
        as they appear in the rows of points that ran, then in the others, ``error`` last."""
        names: List[str] = []
        for row in [r for r in rows if r.get("error") == ""] + list(rows):
            for name in row:
                if name not in names:
                    names.append(name)
        if "error" in names:
            names.remove("error")
        names.append("error")
        table = cls({name: _column([row.get(name) for row in rows]) for name in names})
        table.failed = sum(1 for r in rows if r.get("error"))
        table.resumed = 0
        table.wall_s = 0.0
        return table

    @property
    def rows(self) -> int:
        """The number of rows."""
        return len(next(iter(self.values()))) if self else 0

    def to_pandas(self) -> Any:
        """The table as a pandas DataFrame. Needs pandas."""
        pd = optional("pandas", "Table.to_pandas()")
        return pd.DataFrame(dict(self))

    def __repr__(self) -> str:
        shown = ", ".join(list(self)[:8])
        more = ", …" if len(self) > 8 else ""
        return f"<motordyn.Table {self.rows} rows × {len(self)} columns: {shown}{more}>"


class _TextProgress:
    """``sweep: 5/24 points`` on one line of stderr, updated in place."""

    def __init__(self) -> None:
        self.open = False

    def __call__(self, done: int, total: int) -> None:
        sys.stderr.write(f"\rmotordyn sweep: {done}/{total} points")
        self.open = done < total
        if not self.open:
            sys.stderr.write("\n")
        sys.stderr.flush()

    def close(self) -> None:
        if self.open:
            sys.stderr.write("\n")
            sys.stderr.flush()
            self.open = False


def _floats(name: str, values: Union[None, float, Iterable[float]]) -> Optional[List[float]]:
    if values is None:
        return None
    if isinstance(values, numbers.Real) and not isinstance(values, bool):
        return [float(values)]
    # A string is iterable too, but never a list of numbers ("1196" is not 1, 1, 9, 6).
    if isinstance(values, (str, bytes, bool)) or any(
        isinstance(v, (str, bytes, bool)) for v in values  # type: ignore[union-attr]
    ):
        raise ConfigError(
            f"`{name}` = {values!r} must be a number or a sequence of numbers", key=name, value=repr(values)
        )
    try:
        return [float(v) for v in values]  # type: ignore[union-attr]
    except (TypeError, ValueError) as e:
        raise ConfigError(
            f"`{name}` = {values!r} must be a number or a sequence of numbers", key=name, value=repr(values)
        ) from e


def sweep(
    kind: str = "speed",
    *,
    speeds_rpm: Union[None, float, Iterable[float]] = None,
    supply_hz: Union[None, float, Iterable[float]] = None,
    temperatures_c: Union[None, float, Iterable[float]] = None,
    which: str = "both",
    cases: Union[str, Iterable[str]] = ("ump-only", "nbb-only", "coupled"),
    cfg: Optional[Config] = None,
    set: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
    progress: Progress = True,
    out: Union[None, str, "os.PathLike[str]"] = None,
    resume: bool = False,
) -> Table:
    """Run many operating points in parallel (in Rust, without the GIL), as
    ``motordyn sweep speed`` or ``motordyn sweep temperature`` runs them: each point's numbers
    equal those of :func:`run` (and of ``motordyn run``) with the same settings, whatever the
    thread count.

    Args:
        kind: ``"speed"`` or ``"temperature"``.
        speeds_rpm: the speeds, rpm. A speed sweep defaults to the study's eight speeds with
            their measured supply frequencies; a temperature sweep runs at each of these speeds
            (default 1196 rpm). A speed of the study's table also takes its supply frequency.
        supply_hz: for a speed sweep, supply frequencies in Hz instead of speeds (the speed
            then follows from the slip).
        temperatures_c: for a temperature sweep, the prescribed temperatures, °C (default 30
            to 50 in steps of 2).
        which: for a temperature sweep, what is heated: ``"both"`` (balls and core),
            ``"bearing"`` or ``"core"``.
        cases: the study cases to run at every point.
        cfg: the base configuration; ``None`` is ``Config()``.
        set: ``{"group.key": value}`` overrides of the base, as ``--set``.
        threads: worker threads (``None``: one per core).
        progress: ``True`` shows ``motordyn sweep: done/total points`` on stderr; ``False``
            shows nothing; a callable is called as ``progress(done, total)`` from the calling
            thread as points finish (an exception from it stops the sweep).
        out: a folder to keep the sweep's files in (``points/``, ``sweep.csv``,
            ``sweep.json``); ``None`` uses a temporary folder, removed afterwards.
        resume: with ``out``, keep the points already finished there and run only the rest
            (after Ctrl-C, for example).

    Returns:
        The :class:`Table` (a dict of numpy columns; ``.to_pandas()`` gives a DataFrame).

    Raises:
        KeyboardInterrupt: Ctrl-C (or a notebook's interrupt). No further point starts, the
            running ones finish (in ``out``, where ``resume=True`` continues them), and every
            thread has stopped when it is raised.
        ConfigError: a refused key, value, case or argument, or a sweep whose every point is
            refused.
        OSError: ``out`` cannot be used (it holds other files, or another sweep writes there).
    """
    if threads is None:
        threads = 0
    elif (
        isinstance(threads, bool)
        or not isinstance(threads, numbers.Integral)
        or not 1 <= threads <= 1024
    ):
        raise ConfigError(
            f"`threads` = {threads!r} must be a whole number in [1, 1024] (or None: one per core)",
            key="threads",
            value=repr(threads),
            allowed="[1, 1024] or None",
        )
    case_names = [cases] if isinstance(cases, str) else [str(c) for c in cases]
    printer = _TextProgress() if progress is True else None
    callback: Optional[Callable[[int, int], Any]]
    if progress is True:
        callback = printer
    elif progress is False or progress is None:
        callback = None
    elif callable(progress):
        callback = progress
    else:
        raise TypeError(f"progress must be True, False or a callable(done, total), not {progress!r}")
    folder: Any = (
        tempfile.TemporaryDirectory(prefix="motordyn-sweep-")
        if out is None
        else contextlib.nullcontext(os.fspath(out))
    )
    try:
        with folder as path:
            points, failed, resumed, wall_s = _core.sweep(
                kind,
                path,
                native(cfg),
                _set_items(set),
                case_names,
                _floats("speeds_rpm", speeds_rpm),
                _floats("supply_hz", supply_hz),
                _floats("temperatures_c", temperatures_c),
                which,
                int(threads),
                bool(resume),
                callback,
            )
            rows = json.loads(Path(path, "sweep.json").read_text(encoding="utf-8"))
    finally:
        if printer is not None:
            printer.close()
    table = Table.from_rows(rows)
    if table.rows != points:
        raise RuntimeError(f"sweep.json has {table.rows} rows for {points} points")
    table.failed, table.resumed, table.wall_s = failed, resumed, wall_s
    return table
