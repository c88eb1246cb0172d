"""motordyn from Python in four steps: one run, its spectrum, a speed sweep (as a pandas
DataFrame when pandas is installed) and an analysed record, from an array and from a CSV file.

    python python/examples/quickstart.py            # prints each step
    python python/examples/quickstart.py out.png    # also saves the run's plot (needs matplotlib)
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

import motordyn


def main(plot_to: str | None = None) -> None:
    # 1. One run: the embedded default motor (a 5 kg rotor on two 6205 bearings), coupled case.
    r = motordyn.run(speed_rpm=1196)
    fr = r.components["fr"]
    print(f"1. run: {len(r.t_s)} samples at {r.sample_rate_hz:g} Hz; "
          f"fr = {fr['hz']:.4f} Hz, y {fr['y_um']:.4f} µm, x {fr['x_um']:.4f} µm; "
          f"y peak-to-peak {r.response['y_pp_um']:.3f} µm")

    # 2. Its spectrum, Hann-windowed (amplitudes in µm), and the largest line of y.
    f_hz, x_um, y_um = r.spectrum(window="hann")
    k = int(np.argmax(y_um))
    print(f"2. spectrum: {len(f_hz)} bins to {f_hz[-1]:.1f} Hz; largest y line {y_um[k]:.4f} µm at {f_hz[k]:.3f} Hz")

    # 3. A speed sweep, in parallel in Rust (shorter records keep it quick).
    table = motordyn.sweep("speed", speeds_rpm=[897, 1196, 1497, 2096], cases=["nbb-only", "coupled"],
                           set={"solver.samples": 8192}, progress=False)
    try:
        df = table.to_pandas()
    except ImportError:
        print(f"3. sweep: {table.rows} points (pip install pandas for a DataFrame)")
        for case, n, a in zip(table["case"], table["speed_rpm"], table["fr_y_um"]):
            print(f"   {case:<9} {n:6.0f} rpm  fr y {a:8.4f} µm")
    else:
        print(f"3. sweep: {table.rows} points")
        print(df[["case", "speed_rpm", "fr_y_um", "y_pp_um"]].to_string(index=False))

    # 4. A record analysed as a measured one: the run's own displacement, as arrays and as a CSV
    #    file with a time column; both find the same running speed and lines.
    from_array = motordyn.analyze(r.y_um, sample_rate_hz=r.sample_rate_hz, speed_rpm=1196, x=r.x_um)
    with tempfile.TemporaryDirectory() as folder:
        csv = Path(folder) / "rig.csv"
        np.savetxt(csv, np.column_stack([r.t_s, r.y_um, r.x_um]), delimiter=",",
                   header="t_s,y_um,x_um", comments="", fmt="%.17g")
        from_file = motordyn.analyze(csv, speed_rpm=1196)
    for label, a in (("array", from_array), ("CSV", from_file)):
        print(f"4. analysed {label}: running speed {a.speed_rpm:.3f} rpm, "
              f"fr y {a.components['fr']['y_um']:.4f} µm (simulated {fr['y_um']:.4f} µm)")

    if plot_to:
        r.plot().savefig(plot_to, dpi=120)
        print(f"plot: {plot_to}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
