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
