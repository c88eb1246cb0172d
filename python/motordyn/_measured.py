"""motordyn.analyze: measured records analysed as simulated ones are."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from . import _core
from ._config import Config, native
from ._errors import ConfigError, RecordError
from ._run import optional

__all__ = ["Analysis", "analyze", "diagnose"]


class Analysis:
    """A measured record analysed as a simulated one, as :func:`analyze` returns it.

    :attr:`report` is the document ``motordyn analyze --json`` prints (and ``analysis.json``):
    the running speed found in the record, the named lines with their noise floors, the
    identified lines, the unidentified peaks, the warnings and the envelope analysis. Its fields
    are also attributes.
    """

    __slots__ = ("_native",)

    def __init__(self, native_analysis: _core.NativeAnalysis) -> None:
        self._native = native_analysis

    @property
    def report(self) -> Dict[str, Any]:
        """The whole analysis as ``motordyn analyze --json`` prints it."""
        return json.loads(self._native.report_json())

    @property
    def components(self) -> Dict[str, Dict[str, Any]]:
        """The named lines by name: ``hz``, ``y_um`` and ``x_um`` on the axes the record has (a
        horizontal column gives ``x_um``, with ``y_um`` None), ``noise_floor_um``,
        ``above_noise`` (and ``merged_into``)."""
        return self.report["components"]

    @property
    def lines(self) -> List[Dict[str, Any]]:
        """The identified lines beyond the named set: ``name``, ``hz``, ``y_um`` and ``x_um``
        on the axes the record has."""
        return self.report["lines"]

    @property
    def unidentified(self) -> List[Dict[str, Any]]:
        """Peaks above the threshold that no combination names."""
        return self.report["unidentified"]

    @property
    def warnings(self) -> List[str]:
        """What limits this record's analysis (lines beyond Nyquist, aliasing, lines barely
        separated)."""
        return self.report["warnings"]

    @property
    def envelope(self) -> Optional[Dict[str, Any]]:
        """The envelope analysis of the record at the bearing's fault frequencies (docs/model.md
        §7.6), as in ``motordyn analyze --json``; ``None`` when no band of the record holds
        them."""
        return self.report.get("envelope")

    @property
    def speed_rpm(self) -> float:
        """The running speed found in the record, rpm (the largest y peak within ±3 % of the
        nominal f_r, refined by the fit)."""
        return self.report["speed_rpm"]

    @property
    def nominal_speed_rpm(self) -> float:
        """The speed the record's settings give, rpm."""
        return self.report["nominal_speed_rpm"]

    @property
    def rotor_hz(self) -> float:
        """The running rotor frequency f_r, Hz."""
        return self.report["rotor_hz"]

    @property
    def supply_hz(self) -> float:
        """The supply frequency f_s, Hz."""
        return self.report["supply_hz"]

    @property
    def sample_rate_hz(self) -> float:
        """The record's sample rate, Hz."""
        return self.report["sample_rate_hz"]

    @property
    def samples(self) -> int:
        """Samples analysed."""
        return self.report["samples"]

    @property
    def noise_floor_um(self) -> float:
        """Median amplitude of the y spectrum up to 5 f_s, µm."""
        return self.report["noise_floor_um"]

    def spectrum(self) -> Tuple[np.ndarray, np.ndarray, Optional[np.ndarray]]:
        """The amplitude spectrum the analysis used: ``(f_hz, analysed_um, x_um)``: the analysed
        column (whatever its axis), and x beside a vertical one (else ``None``)."""
        return self._native.spectrum()

    def to_pandas(self) -> Any:
        """The named lines as a pandas DataFrame indexed by name. Needs pandas."""
        pd = optional("pandas", "Analysis.to_pandas()")
        return pd.DataFrame.from_dict(self.components, orient="index")

    def __repr__(self) -> str:
        fr = self.components.get("fr", {})
        axis = self.report.get("axis", "y")
        return (
            f"<motordyn.Analysis {self.samples} samples at {self.sample_rate_hz:g} Hz: running "
            f"speed {self.speed_rpm:.3f} rpm, fr {axis} {fr.get(axis + '_um')} µm>"
        )


def _samples(name: str, values: Any) -> np.ndarray:
    raw = np.asarray(values)
    if np.iscomplexobj(raw) or raw.dtype.kind not in "biuf":
        raise RecordError(
            f"<array>: {name} must be real numbers, not {raw.dtype}", path="<array>"
        )
    if raw.ndim != 1:
        raise RecordError(
            f"<array>: {name} must be a 1-D array of samples, not of shape {raw.shape}", path="<array>"
        )
    a = np.ascontiguousarray(raw, dtype=np.float64)
    if a.ndim != 1:
        raise RecordError(
            f"<array>: {name} must be a 1-D array of samples, not of shape {a.shape}", path="<array>"
        )
    return a


def analyze(
    record: Union[str, "os.PathLike[str]", Any],
    sample_rate_hz: Optional[float] = None,
    speed_rpm: Optional[float] = None,
    *,
    supply_hz: Optional[float] = None,
    x: Any = None,
    unit: Optional[str] = None,
    column: Optional[str] = None,
    resolution_hz: Optional[float] = None,
    cfg: Optional[Config] = None,
) -> Analysis:
    """Analyse a measured displacement record as a simulated one is analysed, as
    ``motordyn analyze`` does: the mean removed, the amplitude spectrum, the running speed found
    within ±3 % of the nominal one, and the joint fit of the named lines and the identified
    ones.

    Args:
        record: a file (CSV/TSV with or without a header, or MATLAB .mat; a sidecar
            ``FILE.toml`` beside it may give ``speed_rpm``, ``supply_frequency_hz``,
            ``sample_rate_hz``, ``column`` and ``unit``, which the arguments override), or the
            vertical displacement as a 1-D array of samples.
        sample_rate_hz: the sample rate, Hz (needed for an array, and for a file without a
            time column).
        speed_rpm: the nominal rotor speed, rpm (or give ``supply_hz``).
        supply_hz: the supply frequency, Hz.
        x: for an array record, the horizontal displacement, as long as ``record``.
        unit: the displacement unit, ``"um"``, ``"mm"`` or ``"m"`` (``"N"`` or ``"kN"`` for a
            force on the bearing, which only :func:`diagnose` reads) (an array's default is
            ``"um"``; a file's column name may carry it, as ``y_um``).
        column: for a file, the displacement column (default ``y``).
        resolution_hz: the line spacing the record must resolve, Hz (default 2 s f_s; 0: none).
        cfg: the configuration (its pole pairs and bearing give the named lines); ``None`` is
            ``Config()``.

    Returns:
        The :class:`Analysis`.

    Raises:
        RecordError: the record cannot be read or analysed (the message says why and which
            setting would fix it).
        OSError: the file cannot be read.
        ConfigError: a refused configuration, or an argument that does not apply.
    """
    return Analysis(
        _native(record, sample_rate_hz, speed_rpm, supply_hz, x, unit, column, resolution_hz, cfg, None)
    )


def _native(
    record: Any,
    sample_rate_hz: Optional[float],
    speed_rpm: Optional[float],
    supply_hz: Optional[float],
    x: Any,
    unit: Optional[str],
    column: Optional[str],
    resolution_hz: Optional[float],
    cfg: Optional[Config],
    diagnose: Optional[bool],
) -> _core.NativeAnalysis:
    if isinstance(record, (str, os.PathLike)):
        if x is not None:
            raise ConfigError("`x` is for an array record; a file's x is its x column", key="x")
        return _core.analyze_file(
            os.fspath(record), native(cfg), sample_rate_hz, speed_rpm, supply_hz, column, unit, resolution_hz, diagnose
        )
    if column is not None:
        raise ConfigError("`column` is for a file; an array is the displacement itself", key="column")
    y = _samples("the record", record)
    xs = None if x is None else _samples("x", x)
    return _core.analyze_samples(
        y, xs, "um" if unit is None else unit, native(cfg), sample_rate_hz, speed_rpm, supply_hz, resolution_hz, diagnose
    )


def diagnose(
    record: Union[str, "os.PathLike[str]", Any],
    sample_rate_hz: Optional[float] = None,
    speed_rpm: Optional[float] = None,
    *,
    supply_hz: Optional[float] = None,
    x: Any = None,
    unit: Optional[str] = None,
    column: Optional[str] = None,
    resolution_hz: Optional[float] = None,
    cfg: Optional[Config] = None,
    baseline: bool = True,
) -> Dict[str, Any]:
    """Diagnose the bearing from a record, as ``motordyn diagnose --json`` does (docs/model.md
    §7.7): ranked verdicts on ``healthy``, ``outer_race``, ``inner_race`` and ``ball`` from the
    squared-envelope spectrum at the fault frequencies of ``cfg``'s bearing.

    The record and its arguments are those of :func:`analyze`, and the record may also be the
    force on a bearing, the housing's signal (``column="fby_n"``, or samples with ``unit="N"``),
    which shows a defect better than the shaft's displacement does; :func:`analyze` refuses
    one. With ``baseline`` (the default)
    every line is also measured against the healthy model's record at the same operating point,
    ``cfg`` with its ``[fault]`` ignored; ``baseline=False`` judges by SNR alone. The envelope
    band is ``cfg``'s ``analysis.envelope_band_lo_hz``/``_hi_hz``, or else chosen by spectral
    kurtosis.

    Returns:
        The diagnosis: ``verdicts`` (``kind``, ``score`` in [0, 1], ``evidence``), most likely
        first; ``evidence`` per defect site; ``against_baseline``; ``envelope``; and the
        record's ``speed_rpm``, ``rotor_hz``, ``bpfo_hz``, ``bpfi_hz``, ``bsf_hz``, ``ftf_hz``.

    Raises:
        RecordError, OSError, ConfigError: as :func:`analyze`.
        SolveError: the healthy model's run failed.
    """
    if not isinstance(baseline, bool):
        raise ConfigError(f"baseline must be True or False, not {baseline!r}", key="baseline")
    n = _native(record, sample_rate_hz, speed_rpm, supply_hz, x, unit, column, resolution_hz, cfg, baseline)
    text = n.diagnosis_json()
    assert text is not None
    return json.loads(text)
