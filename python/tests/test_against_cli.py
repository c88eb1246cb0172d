"""The package gives the command line's numbers to the bit: a run's summary.json, a sweep's
table, the bearing calculator and an analysed record."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import motordyn
from conftest import SHORT, read_csv, run_cli, sets, without_wall_time


def bits(summary):
    """A summary as text with every float in its shortest round-trip form: two summaries give
    the same text exactly when every number has the same bits."""
    return json.dumps(without_wall_time(summary), sort_keys=True)


# Each case: the Python call and the command line's flags for the same run.
RUNS = {
    "default": (dict(), []),
    "nbb-only, 2695 rpm, balanced, from a config file": (
        dict(
            cfg=motordyn.Config().with_({"bearing.radial_clearance_um": 14, "solver.samples": 16384}),
            case="nbb-only",
            speed_rpm=2695,
            set={"rotor.unbalance_eccentricity_um": 10},
        ),
        ["--case", "nbb-only", "--speed-rpm", "2695", "--set", "rotor.unbalance_eccentricity_um=10"],
    ),
    "ump-only from the supply, 45 °C": (
        dict(supply_hz=40, slip=0.004, temperature_c=45, case="ump-only", set=SHORT),
        ["--supply-hz", "40", "--slip", "0.004", "--temperature-c", "45", "--case", "ump-only", *sets(SHORT)],
    ),
}


@pytest.mark.parametrize("name", list(RUNS))
def test_a_run_equals_the_command_lines_summary_json_bit_for_bit(cli, tmp_path, name):
    call, flags = RUNS[name]
    if "cfg" in call:
        config = tmp_path / "motor.toml"
        config.write_text(call["cfg"].to_toml(), encoding="utf-8")
        flags = ["--config", str(config), *flags]
    run_cli(cli, "run", *flags, "--out", str(tmp_path / "out"))
    expected = json.loads((tmp_path / "out" / "summary.json").read_text(encoding="utf-8"))
    got = motordyn.run(**call).summary
    assert without_wall_time(got) == without_wall_time(expected)
    assert bits(got) == bits(expected)
    # The grouped views are the summary's own groups.
    r = motordyn.run(**call)
    assert r.components == got["components"]
    assert r.operating_point == got["operating_point"]
    assert r.thermal == got["thermal"]
    assert r.lines == got["lines"]


def test_the_record_and_the_spectra_are_those_of_the_command_lines_files(cli, tmp_path):
    run_cli(cli, "run", *sets(SHORT), "--out", str(tmp_path / "rect"))
    run_cli(cli, "run", *sets(SHORT), "--window", "hann", "--out", str(tmp_path / "hann"))
    r = motordyn.run(set=SHORT)
    # response.csv and spectrum.csv hold ten significant digits.
    close = dict(rtol=6e-10, atol=0)
    response = read_csv(tmp_path / "rect" / "response.csv")
    column = lambda rows, name: np.array([float(row[name]) for row in rows])  # noqa: E731
    np.testing.assert_allclose(r.t_s, column(response, "t_s"), **close)
    np.testing.assert_allclose(r.x_um, column(response, "x_um"), **close)
    np.testing.assert_allclose(r.y_um, column(response, "y_um"), **close)
    forces = r.record_forces()
    for name in ("fbx_n", "fby_n", "fux_n", "fuy_n"):
        np.testing.assert_allclose(forces[name], column(response, name), **close)
    for window, folder in (("rect", "rect"), ("hann", "hann")):
        spectrum = read_csv(tmp_path / folder / "spectrum.csv")
        f, x, y = r.spectrum(window=window)
        np.testing.assert_allclose(f, column(spectrum, "f_hz"), **close)
        np.testing.assert_allclose(x, column(spectrum, "x_um"), **close)
        np.testing.assert_allclose(y, column(spectrum, "y_um"), **close)


def _assert_same_table(table, csv_path: Path):
    rows = read_csv(csv_path)
    assert list(table) == list(rows[0]), "columns or their order differ from sweep.csv"
    assert table.rows == len(rows)
    for name, values in table.items():
        if name == "wall_s":
            continue
        for i, row in enumerate(rows):
            text, value = row[name], values[i]
            if text == "":
                assert value is None or value == "" or (isinstance(value, float) and math.isnan(value)), (name, i)
            elif text in ("true", "false"):
                assert bool(value) is (text == "true"), (name, i)
            elif isinstance(value, (float, np.floating)):
                assert float(text) == float(value), (name, i, text, value)
            elif isinstance(value, (int, np.integer)):
                assert int(text) == int(value), (name, i)
            else:
                assert str(value) == text, (name, i)


def test_a_speed_sweep_equals_the_command_lines_sweep_csv(cli, tmp_path):
    # A tight rub limit fails the coupled point at 2695 rpm: its row and error are compared too.
    overrides = {**SHORT, "motor.max_eccentricity_ratio": 0.0235}
    run_cli(
        cli, "sweep", "speed", "--speeds-rpm", "597,2695", "--cases", "nbb-only,coupled",
        *sets(overrides), "--threads", "2", "--out", str(tmp_path / "cli"), expect=3,
    )
    table = motordyn.sweep(
        "speed", speeds_rpm=[597, 2695], cases=["nbb-only", "coupled"], set=overrides, threads=2, progress=False
    )
    _assert_same_table(table, tmp_path / "cli" / "sweep.csv")
    errors = [e for e in table["error"] if e]
    assert table.failed == len(errors) >= 1
    assert all("rub" in e for e in errors)
    assert table["error"][0] == "", "597 rpm runs inside the limit"


def test_a_temperature_sweep_equals_the_command_lines_sweep_csv(cli, tmp_path):
    run_cli(
        cli, "sweep", "temperature", "--from-c", "30", "--to-c", "34", "--step-c", "2", "--which", "bearing",
        "--speed-rpm", "1196,2096", "--cases", "coupled", *sets(SHORT), "--out", str(tmp_path / "cli"),
    )
    table = motordyn.sweep(
        "temperature", temperatures_c=[30, 32, 34], which="bearing", speeds_rpm=[1196, 2096],
        cases="coupled", set=SHORT, progress=False,
    )
    _assert_same_table(table, tmp_path / "cli" / "sweep.csv")
    assert list(table["bearing_temperature_c"]) == [30.0, 32.0, 34.0] * 2


@pytest.mark.parametrize("load_n", [None, 250.0])
def test_the_bearing_calculator_equals_the_command_line(cli, tmp_path, load_n):
    cfg = motordyn.Config().with_({"bearing.radial_clearance_um": 20})
    (tmp_path / "b.toml").write_text(cfg.to_toml(), encoding="utf-8")
    flags = ["--config", str(tmp_path / "b.toml"), "--json"] + ([] if load_n is None else ["--load-n", str(load_n)])
    expected = json.loads(run_cli(cli, "bearing", *flags).stdout)
    assert motordyn.bearing(load_n=load_n, cfg=cfg) == expected
    assert json.dumps(motordyn.bearing(load_n=load_n, cfg=cfg)) == json.dumps(expected)


def test_an_analysed_file_and_array_equal_the_command_lines_analysis(cli, tmp_path):
    r = motordyn.run(set=SHORT)
    record = tmp_path / "rig.csv"
    with open(record, "w", encoding="utf-8") as f:
        f.write("y_um,x_um\n")
        for y, x in zip(r.y_um, r.x_um):
            f.write(f"{float(y)!r},{float(x)!r}\n")
    expected = json.loads(
        run_cli(cli, "analyze", str(record), "--sample-rate-hz", "2049", "--speed-rpm", "1196", "--json").stdout
    )
    from_file = motordyn.analyze(record, sample_rate_hz=2049, speed_rpm=1196)
    from_array = motordyn.analyze(r.y_um, sample_rate_hz=2049, speed_rpm=1196, x=r.x_um)
    assert from_file.report == expected
    assert json.dumps(from_array.report) == json.dumps(expected)
    assert from_array.speed_rpm == expected["speed_rpm"]


def test_a_rub_raises_solve_error_with_the_command_lines_message(cli):
    p = run_cli(cli, "run", "--set", "motor.max_eccentricity_ratio=0.021", expect=4)
    with pytest.raises(motordyn.SolveError) as e:
        motordyn.run(set={"motor.max_eccentricity_ratio": 0.021})
    assert isinstance(e.value, RuntimeError)
    assert str(e.value) in p.stderr
    assert e.value.kind == "rub"
    assert 0 < e.value.time_s < 3.0
    assert set(e.value.state) == {"x_um", "y_um", "vx_mm_s", "vy_mm_s"}
    assert f"t = {e.value.time_s:.6f} s" in str(e.value)
    assert f"x = {e.value.state['x_um']:.4f} µm" in str(e.value)
