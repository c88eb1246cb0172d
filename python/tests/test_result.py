"""A Result's arrays (shapes, dtypes, units), its views of the summary, its spectra and its
pandas and matplotlib helpers."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import motordyn
from conftest import SHORT


@pytest.fixture(scope="module")
def result():
    return motordyn.run(set=SHORT)


def test_the_record_is_three_float64_arrays_of_the_configured_length(result):
    n = SHORT["solver.samples"]
    for a in (result.t_s, result.x_um, result.y_um):
        assert isinstance(a, np.ndarray)
        assert a.dtype == np.float64
        assert a.shape == (n,)
        assert not a.flags.writeable
        assert np.all(np.isfinite(a))
    with pytest.raises(ValueError):
        result.x_um[0] = 1.0
    assert result.t_s is result.t_s, "the arrays are built once"


def test_times_are_in_seconds_at_the_sample_rate(result):
    s = result.solver
    assert result.sample_rate_hz == 2049.0
    assert result.t_s[0] == s["first_sample_s"] == 2.0
    steps = np.diff(result.t_s)
    np.testing.assert_allclose(steps, 1.0 / 2049.0, rtol=1e-9)
    assert s["samples"] == len(result.t_s)


def test_displacements_are_in_micrometres_as_the_summary_reports_them(result):
    r = result.response
    np.testing.assert_allclose(result.y_um.mean(), r["y_mean_um"], rtol=1e-12)
    np.testing.assert_allclose(result.x_um.mean(), r["x_mean_um"], rtol=1e-12)
    np.testing.assert_allclose(np.ptp(result.y_um), r["y_pp_um"], rtol=1e-12)
    np.testing.assert_allclose(np.abs(result.y_um).max(), r["y_max_abs_um"], rtol=1e-12)
    # The rotor sags under its weight by µm, not m or mm.
    assert -20.0 < result.y_um.mean() < 0.0


def test_the_groups_and_components_are_views_of_the_summary(result):
    s = result.summary
    assert list(s) == [
        "case", "operating_point", "thermal", "bearing", "ump", "static", "response",
        "components", "lines", "unidentified", "forces", "fit", "envelope", "solver",
    ]
    assert result.case == "coupled"
    assert result.operating_point["speed_rpm"] == 1196.0
    fr = result.components["fr"]
    assert set(fr) >= {"hz", "x_um", "y_um", "x_phase_deg", "y_phase_deg"}
    assert fr["hz"] == pytest.approx(1196.0 / 60.0)
    assert all({"name", "hz", "combination", "x_um", "y_um"} <= set(line) for line in result.lines)
    for group in ("thermal", "solver", "response", "forces", "bearing", "ump", "static", "fit", "unidentified", "envelope"):
        assert getattr(result, group) == s[group]
    # Each access is a fresh dict: changing one leaves the result as it was.
    result.components["fr"]["y_um"] = -1.0
    assert result.components["fr"]["y_um"] == fr["y_um"]


def test_the_spectrum_is_single_sided_in_micrometres_to_five_supply_frequencies(result):
    f, x, y = result.spectrum()
    assert f.dtype == x.dtype == y.dtype == np.float64
    assert f.shape == x.shape == y.shape
    assert f[0] == 0.0
    n = len(result.t_s)
    np.testing.assert_allclose(np.diff(f), 2049.0 / n, rtol=1e-12)
    assert f[-1] <= 5 * result.operating_point["supply_hz"] < f[-1] + 2 * 2049.0 / n
    # The largest line of y below 30 Hz is the 1x line, of the size the fit gives it.
    band = (f > 10) & (f < 30)
    peak = f[band][np.argmax(y[band])]
    assert abs(peak - result.components["fr"]["hz"]) <= 2049.0 / n
    assert y[band].max() == pytest.approx(result.components["fr"]["y_um"], rel=0.35)
    f2, _, _ = result.spectrum(window="hann", max_hz=50.0)
    assert f2[-1] <= 50.0 and len(f2) < len(f)


def test_to_pandas_has_the_columns_of_response_csv(result):
    pd = pytest.importorskip("pandas")
    df = result.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == ["t_s", "x_um", "y_um", "fbx_n", "fby_n", "fux_n", "fuy_n"]
    assert len(df) == len(result.t_s)
    np.testing.assert_array_equal(df["y_um"].to_numpy(), result.y_um)


def test_to_pandas_without_pandas_says_what_to_install(result, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="pip install pandas"):
        result.to_pandas()


def test_plot_draws_the_record_the_spectrum_and_the_orbit(result):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = result.plot()
    try:
        titles = [a.get_title() for a in fig.axes]
        assert titles == ["record", "spectrum", "orbit"]
        record, spectrum, orbit = fig.axes
        np.testing.assert_array_equal(orbit.lines[0].get_xdata(), result.x_um[-8192:])
        assert any(t.get_text() == "fr" for t in spectrum.texts)
    finally:
        plt.close(fig)


def test_plot_without_matplotlib_says_what_to_install(result, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    with pytest.raises(ImportError, match="pip install matplotlib"):
        result.plot()


def test_a_run_with_the_same_settings_gives_the_same_record():
    a = motordyn.run(speed_rpm=2096, set=SHORT)
    b = motordyn.run(motordyn.Config().with_(**{"operating.speed_rpm": 2096, **SHORT}))
    np.testing.assert_array_equal(a.y_um, b.y_um)
    assert a.components == b.components


def test_no_array_of_a_result_can_be_made_writeable(result):
    for name in ("t_s", "x_um", "y_um"):
        a = getattr(result, name)
        with pytest.raises(ValueError):
            a.flags.writeable = True
