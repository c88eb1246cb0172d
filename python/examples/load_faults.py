"""Load a fault dataset of `motordyn sweep faults` with numpy alone, as a classifier takes it.

    motordyn sweep faults --out faults/               # the default grid: 240 records
    python python/examples/load_faults.py faults/

dataset.npz holds signals_um, float32 [records, 2, samples] (x then y, in µm), forces_n (the
forces on the bearing, fbx then fby, in N: the housing's signal, which shows a defect best),
sample_rate_hz, and one array per column of labels.csv (kind, width_mm, speed_rpm, slip,
bpfo_hz, …).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np


def main(folder: str) -> None:
    ds = np.load(Path(folder) / "dataset.npz")
    signals = ds["signals_um"]                     # [records, 2, samples]: x then y, µm
    forces = ds["forces_n"]                        # [records, 2, samples]: fbx then fby, N
    rate = float(ds["sample_rate_hz"])
    records, _, samples = signals.shape
    print(f"{records} records of {samples} samples at {rate:g} Hz ({samples / rate:.1f} s), "
          f"noise {float(ds['noise_um']):g} µm and {float(ds['noise_n']):g} N, "
          f"seed {int(ds['seed'])}")
    names = ds["kind_names"]                       # kind_code indexes these
    counts = np.bincount(ds["kind_code"], minlength=len(names))
    print("records per kind: " + ", ".join(f"{n} {c}" for n, c in zip(names, counts)))

    # A classifier's inputs and targets: the vertical force on the bearing, mean removed, and the
    # kind.
    x = forces[:, 1, :] - forces[:, 1, :].mean(axis=1, keepdims=True)
    y = ds["kind_code"]
    print(f"X {x.shape} {x.dtype}, y {y.shape} {y.dtype}")

    # Each record's fault frequencies are labels too: the amplitude of fby at its own BPFO.
    spectrum = 2 * np.abs(np.fft.rfft(x, axis=1)) / samples
    bins = np.rint(ds["bpfo_hz"] * samples / rate).astype(int)
    at_bpfo = spectrum[np.arange(records), bins]
    for kind in names:
        chosen = ds["kind"] == kind
        if chosen.any():
            print(f"{kind:<10} fby at BPFO: median {np.median(at_bpfo[chosen]):.4f} N")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "sweep-faults")
