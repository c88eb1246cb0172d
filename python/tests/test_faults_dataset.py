"""A fault dataset of the command line loads with numpy alone: the shapes, dtypes and labels of
dataset.npz, equal to labels.csv, and the example that loads it."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np

from conftest import REPO, run_cli

EXAMPLE = REPO / "python" / "examples" / "load_faults.py"


def test_the_dataset_loads_with_numpy(cli, tmp_path):
    out = tmp_path / "faults"
    run_cli(cli, "sweep", "faults", "--kinds", "none,inner_race", "--widths-mm", "0.178",
            "--speeds-rpm", "1196", "--slips", "0.02", "--samples", "2048", "--out", str(out))
    ds = np.load(out / "dataset.npz")
    signals = ds["signals_um"]
    assert signals.dtype == np.float32 and signals.shape == (2, 2, 2048)
    assert np.isfinite(signals).all()
    # y sags under gravity by some µm: the unit is µm, not m.
    assert -20 < signals[:, 1].mean() < -1
    forces = ds["forces_n"]
    assert forces.dtype == np.float32 and forces.shape == (2, 2, 2048)
    # The rotor presses down on the bearings with its weight, 5 kg × 9.81 m/s² = 49 N, and the
    # pull toward the gap its sag narrows: the unit is N.
    assert -150 < forces[:, 1].mean() < -49.05, forces[:, 1].mean()
    assert float(ds["noise_n"]) == 1.0
    assert list(ds["kind"]) == ["none", "inner_race"]
    assert list(ds["kind_names"][ds["kind_code"]]) == ["none", "inner_race"]
    assert float(ds["sample_rate_hz"]) == 2049.0
    with open(out / "labels.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2
    for column in rows[0]:
        values = ds[column]
        for i, row in enumerate(rows):
            if values.dtype.kind == "U":
                assert row[column] == values[i], column
            else:
                assert float(row[column]) == float(values[i]), column
    assert ds["width_mm"].tolist() == [0.0, 0.178]
    assert ds["slip"].tolist() == [0.02, 0.02]

    shown = subprocess.run([sys.executable, str(EXAMPLE), str(out)], capture_output=True, text=True)
    assert shown.returncode == 0, shown.stderr
    assert shown.stdout.startswith("2 records of 2048 samples at 2049 Hz"), shown.stdout
    assert "records per kind: none 1, outer_race 0, inner_race 1, ball 0" in shown.stdout


def test_fault_dataset_equals_the_command_lines(cli, tmp_path):
    import motordyn

    grid = dict(kinds=["none", "inner_race"], widths_mm=0.178, speeds_rpm=[1196], slips=0.02, samples=2048)
    out = tmp_path / "cli"
    run_cli(cli, "sweep", "faults", "--kinds", "none,inner_race", "--widths-mm", "0.178",
            "--speeds-rpm", "1196", "--slips", "0.02", "--samples", "2048", "--out", str(out))
    expected = np.load(out / "dataset.npz")
    ds = motordyn.fault_dataset(**grid, progress=False)
    assert isinstance(ds, motordyn.Dataset) and ds.records == 2 and ds.failed == 0
    assert sorted(ds) == sorted(expected.files)
    for name in expected.files:
        assert np.array_equal(ds[name], expected[name]), name
    # Kept in a folder, resumed there: nothing runs again.
    kept = tmp_path / "kept"
    motordyn.fault_dataset(kept, **grid, progress=False)
    again = motordyn.fault_dataset(kept, **grid, progress=False, resume=True)
    assert again.resumed == 2 and np.array_equal(again["forces_n"], expected["forces_n"])


def test_fault_dataset_names_a_bad_grid_value():
    import pytest

    import motordyn

    for kwargs, key in (
        (dict(kinds="rust"), "kinds"),
        (dict(speeds_rpm=[-5.0]), "speeds_rpm"),
        (dict(noise_n=-1.0), "noise_n"),
        (dict(repeats=0), "repeats"),
        (dict(widths_mm="wide"), "widths_mm"),
    ):
        with pytest.raises(motordyn.ConfigError) as e:
            motordyn.fault_dataset(samples=1024, progress=False, **kwargs)
        assert e.value.key == key, (kwargs, e.value)
    for kwargs, key in (
        (dict(noise_um=float("nan")), "noise_um"),
        (dict(speeds_rpm=np.array([1196.0, np.inf])), "speeds_rpm"),
        (dict(speeds_rpm=np.array([[1196.0]])), "speeds_rpm"),
        (dict(resume="no"), "resume"),
        (dict(set={"fault.width_mm": 0.5}), "fault.width_mm"),
    ):
        with pytest.raises(motordyn.ConfigError) as e:
            motordyn.fault_dataset(kinds="ball", samples=1024, progress=False, **kwargs)
        assert e.value.key == key, (kwargs, e.value)
    # numpy scalars and 0-d arrays are values like any other.
    ds = motordyn.fault_dataset(kinds=np.array("none"), speeds_rpm=np.array(1196.0), slips=np.float64(0.02),
                                samples=np.int64(1024), progress=False)
    assert ds.records == 1
