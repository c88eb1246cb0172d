"""Bad input raises ConfigError (a ValueError) naming the key, the value and the allowed range;
a failed solve raises SolveError; nothing raises a Rust panic."""

from __future__ import annotations

import math

import numpy as np
import pytest

import motordyn
from conftest import SHORT


def test_an_unknown_key_names_itself_and_the_known_ones():
    with pytest.raises(motordyn.ConfigError) as e:
        motordyn.Config().set("rotor.mass_lb", 11)
    assert isinstance(e.value, ValueError)
    assert "rotor.mass_lb" in str(e.value)
    assert "mass_kg" in str(e.value)
    assert e.value.key == "rotor.mass_lb"
    with pytest.raises(motordyn.ConfigError, match="rotr"):
        motordyn.Config().set("rotr.mass_kg", 5)


def test_a_value_out_of_range_names_the_key_the_value_and_the_range():
    with pytest.raises(motordyn.ConfigError) as e:
        motordyn.Config().set("rotor.mass_kg", -1)
    message = str(e.value)
    assert "rotor.mass_kg" in message and "-1" in message and "(0, 10000]" in message
    assert (e.value.key, e.value.value, e.value.allowed) == ("rotor.mass_kg", "-1", "(0, 10000]")


@pytest.mark.parametrize(
    "key, value",
    [
        ("rotor.mass_kg", "heavy"),
        ("bearing.balls", 8.5),
        ("thermal.mode", "lukewarm"),
        ("rotor.mass_kg", None),
        ("rotor.mass_kg", [5.0]),
        ("rotor.mass_kg", math.nan),
        ("solver.samples", 2**70),
    ],
)
def test_a_value_of_the_wrong_kind_names_the_key(key, value):
    with pytest.raises(motordyn.ConfigError) as e:
        motordyn.Config().set(key, value)
    assert key in str(e.value)
    assert e.value.key == key


def test_run_refuses_bad_overrides_cases_and_operating_points():
    with pytest.raises(motordyn.ConfigError, match="bearing.radial_clearence_um"):
        motordyn.run(set={"bearing.radial_clearence_um": 20})
    with pytest.raises(motordyn.ConfigError, match="operating.case") as e:
        motordyn.run(case="sideways")
    assert "nbb-only" in str(e.value)
    with pytest.raises(motordyn.ConfigError, match="operating.speed_rpm"):
        motordyn.run(speed_rpm=-5)
    with pytest.raises(motordyn.ConfigError, match="operating.speed_rpm.*not a finite number"):
        motordyn.run(speed_rpm=math.nan)
    # An operating key set one by one is not silently replaced by a speed given as a whole.
    with pytest.raises(motordyn.ConfigError, match="operating.speed_rpm"):
        motordyn.run(speed_rpm=1000, set={"operating.speed_rpm": 900})
    with pytest.raises(TypeError):
        motordyn.run(set=[("rotor.mass_kg", 5)])


def test_toml_errors_name_the_file_or_the_key(tmp_path):
    with pytest.raises(motordyn.ConfigError, match="rotor.mass_kg"):
        motordyn.Config.from_toml('[rotor]\nmass_kg = "x"\n')
    bad = tmp_path / "bad.toml"
    bad.write_text("[rotor\n", encoding="utf-8")
    with pytest.raises(motordyn.ConfigError, match="bad.toml"):
        motordyn.Config.from_toml(bad)
    with pytest.raises(FileNotFoundError):
        motordyn.Config.from_toml(tmp_path / "missing.toml")


def test_bearing_refuses_a_load_outside_its_range():
    for load in (0.0, -3.0, 1e9):
        with pytest.raises(motordyn.ConfigError) as e:
            motordyn.bearing(load_n=load)
        assert "load_n" in str(e.value) and "(0, 1e8]" in str(e.value)
    with pytest.raises(motordyn.ConfigError, match="load_n.*not a finite number"):
        motordyn.bearing(load_n=math.inf)


def test_spectrum_refuses_an_unknown_window_and_a_bad_band():
    r = motordyn.run(set=SHORT)
    with pytest.raises(motordyn.ConfigError, match="hamming"):
        r.spectrum(window="hamming")
    with pytest.raises(motordyn.ConfigError, match="max_hz"):
        r.spectrum(max_hz=-1.0)


def test_sweep_refuses_bad_arguments_by_name(tmp_path):
    with pytest.raises(motordyn.ConfigError, match="kind"):
        motordyn.sweep("pressure", progress=False)
    with pytest.raises(motordyn.ConfigError, match="which"):
        motordyn.sweep("temperature", which="stator", progress=False)
    with pytest.raises(motordyn.ConfigError, match="threads"):
        motordyn.sweep(threads=0, progress=False)
    with pytest.raises(motordyn.ConfigError, match="operating.case"):
        motordyn.sweep(cases=["coupled", "magnetic"], progress=False)
    with pytest.raises(motordyn.ConfigError, match="speeds_rpm, supply_hz"):
        motordyn.sweep(speeds_rpm=[1196], supply_hz=[20.0], progress=False)
    # A sweep none of whose points is valid is refused with the first point's error.
    with pytest.raises(motordyn.ConfigError, match="operating.speed_rpm"):
        motordyn.sweep(speeds_rpm=[-1.0], cases="coupled", progress=False)


def test_a_bad_record_raises_record_error_naming_the_setting():
    fs, fr = 2049.0, 1196.0 / 60.0
    t = np.arange(4096) / fs
    y = np.cos(2 * np.pi * fr * t)
    with pytest.raises(motordyn.RecordError) as e:
        motordyn.analyze(y, sample_rate_hz=fs)
    assert e.value.setting == "speed_rpm or supply_frequency_hz"
    with pytest.raises(motordyn.RecordError, match="sample_rate_hz"):
        motordyn.analyze(y, speed_rpm=1196)
    holed = y.copy()
    holed[100] = np.nan
    with pytest.raises(motordyn.RecordError, match="row 102.*not a finite number"):
        motordyn.analyze(holed, sample_rate_hz=fs, speed_rpm=1196)
    with pytest.raises(motordyn.RecordError, match="at least 64"):
        motordyn.analyze(y[:10], sample_rate_hz=fs, speed_rpm=1196)
    with pytest.raises(motordyn.RecordError, match="equally long"):
        motordyn.analyze(y, x=y[:-1], sample_rate_hz=fs, speed_rpm=1196)
    with pytest.raises(motordyn.RecordError, match="1-D"):
        motordyn.analyze(np.stack([y, y]), sample_rate_hz=fs, speed_rpm=1196)
    with pytest.raises(motordyn.RecordError, match="furlong"):
        motordyn.analyze(y, sample_rate_hz=fs, speed_rpm=1196, unit="furlong")
    with pytest.raises(FileNotFoundError):
        motordyn.analyze("no-such-record.csv", speed_rpm=1196)


def test_every_key_at_an_extreme_value_is_refused_by_name_or_accepted_never_a_panic():
    """Each key of the configuration, set to values inside and far outside any range, either
    takes the value or raises ConfigError naming the key: never InternalError (a panic) or any
    other exception."""
    keys = motordyn.Config().to_dict(flat=True)
    extremes = [0, -1, 1e-300, 1e300, -1e300, math.inf, -math.inf, math.nan, 2**62, "x", True]
    for key in keys:
        for value in extremes:
            c = motordyn.Config()
            try:
                c.set(key, value)
            except motordyn.ConfigError as e:
                assert key in str(e) and e.key == key, (key, value, str(e))
                continue
            try:
                c.validate()
            except motordyn.ConfigError as e:
                assert e.key and key.split(".")[1] in str(e), (key, value, str(e))


def test_a_string_or_a_bool_is_no_number():
    # "1196" is iterable, but not the speeds 1, 1, 9, 6.
    with pytest.raises(motordyn.ConfigError, match="speeds_rpm"):
        motordyn.sweep("speed", speeds_rpm="1196", progress=False)
    with pytest.raises(motordyn.ConfigError, match="speed_rpm"):
        motordyn.run(speed_rpm=True)
    with pytest.raises(motordyn.ConfigError, match="load_n"):
        motordyn.bearing("5")


def test_threads_beyond_the_cap_are_a_config_error():
    for threads in (0, 1025, 2**64):
        with pytest.raises(motordyn.ConfigError, match="threads"):
            motordyn.sweep("speed", speeds_rpm=[1196], threads=threads, progress=False)


def test_an_empty_output_folder_name_is_refused(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "points").mkdir()
    (tmp_path / "points" / "mine.txt").write_text("keep me")
    with pytest.raises(OSError):
        motordyn.sweep("speed", speeds_rpm=[1196], out="", progress=False)
    assert (tmp_path / "points" / "mine.txt").read_text() == "keep me"


def test_a_complex_array_is_refused_by_analyze():
    t = np.arange(4096) / 2048.0
    y = np.cos(2 * np.pi * 20 * t) + 1j * np.sin(2 * np.pi * 20 * t)
    with pytest.raises(motordyn.RecordError, match="real"):
        motordyn.analyze(y, sample_rate_hz=2048.0, speed_rpm=1200.0)
