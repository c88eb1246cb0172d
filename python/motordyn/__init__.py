"""motordyn: the vibration of an induction motor's rotor on two deep-groove ball bearings, with
Hertz ball contacts and clearance, the unbalanced magnetic pull of the eccentric air gap, mass
unbalance, gravity and the thermal state, simulated and analysed by the motordyn Rust core.

Quick start::

    import motordyn

    r = motordyn.run(speed_rpm=2096)                    # the embedded default motor
    r.components["fr"]["y_um"]                          # the 1x line's amplitude in y, µm
    f_hz, x_um, y_um = r.spectrum(window="hann")        # numpy arrays
    table = motordyn.sweep("speed", speeds_rpm=[897, 1196, 1497], cases=["coupled"])
    a = motordyn.analyze(y_um_array, sample_rate_hz=2049, speed_rpm=1196)

- :class:`Config`: the input, key by key, units in every key's name.
- :func:`run`: one operating point (GIL released) → :class:`Result`: the record as numpy
  arrays, ``summary.json`` as dicts, spectra, pandas and matplotlib helpers.
- :func:`sweep`: speed and temperature sweeps in parallel in Rust → :class:`Table`; Ctrl-C stops
  them cleanly.
- :func:`fault_dataset`: a labelled fault dataset in parallel in Rust, as ``motordyn sweep
  faults`` → :class:`Dataset`, the arrays of its ``dataset.npz``.
- :func:`runup` and :func:`warmup`: a VFD run-up or coast-down, and a cold-start warm-up, as
  ``motordyn runup`` and ``motordyn warmup`` → :class:`Transient`: the tracked orders, the
  thermal steps and the record as numpy arrays.
- :func:`bearing`: the bearing calculator.
- :func:`analyze`: a measured record (a file or an array) analysed as a simulated one →
  :class:`Analysis`.
- :func:`diagnose`: the bearing's ranked verdicts (healthy, outer race, inner race, ball) from a
  record's envelope spectrum, as ``motordyn diagnose``.
- Errors: :class:`ConfigError` (a ``ValueError``: the key, the value and the allowed range),
  :class:`SolveError` (a ``RuntimeError``: the time and the state), :class:`RecordError`.

Every number equals what the ``motordyn`` command line gives for the same settings.
"""

from . import _core
from ._config import Config
from ._errors import ConfigError, InternalError, MotordynError, RecordError, SolveError
from ._measured import Analysis, analyze, diagnose
from ._run import Result, bearing, run
from ._sweep import Dataset, Table, fault_dataset, sweep
from ._transient import Transient, runup, warmup

__version__: str = _core.__version__

__all__ = [
    "Config",
    "run",
    "Result",
    "sweep",
    "Table",
    "fault_dataset",
    "Dataset",
    "bearing",
    "analyze",
    "diagnose",
    "Analysis",
    "runup",
    "warmup",
    "Transient",
    "MotordynError",
    "ConfigError",
    "SolveError",
    "RecordError",
    "InternalError",
    "__version__",
]
