#!/usr/bin/env python3
"""Compare `motordyn modes` on the flexible default motor with ROSS's `run_modal`.

Optional, not part of CI: it needs ROSS (`pip install ross-rotordynamics`, best in a throwaway
virtualenv) and a built `motordyn` (MOTORDYN, default target/release/motordyn). The rotor is the
flexible default motor of `motordyn init --rotor fe` on linear isotropic bearings (the linear
case, so that both tools see the same springs) at one speed. ROSS 2.3 imports only with
plotly < 6 (`pip install "plotly<6"`).

    python3 scripts/compare-ross.py [--speed-rpm 3000] [--stiffness 5e7]
"""
import argparse
import json
import os
import subprocess
import sys
import tomllib

import ross as rs


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--speed-rpm", type=float, default=3000.0)
    p.add_argument("--stiffness", type=float, default=5e7, help="all bearings together, N/m")
    p.add_argument("--damping", type=float, default=400.0, help="all bearings together, N·s/m")
    args = p.parse_args()
    exe = os.environ.get("MOTORDYN", "target/release/motordyn")
    sets = [
        "--set", "rotor.model=fe",
        "--set", "operating.case=linear",
        "--set", f"bearing.linear_stiffness_n_per_m={args.stiffness}",
        "--set", f"rotor.damping_ns_per_m={args.damping}",
    ]
    fe = tomllib.loads(subprocess.run([exe, "init", "--rotor", "fe"], check=True,
                                      capture_output=True, text=True).stdout)["fe"]
    ours = json.loads(subprocess.run([exe, "modes", "--speed-rpm", str(args.speed_rpm), "--json", *sets],
                                     check=True, capture_output=True, text=True).stdout)
    steel = rs.Material(name="motordyn_steel", rho=fe["density_kg_m3"],
                        E=fe["youngs_modulus_gpa"] * 1e9, G_s=fe["shear_modulus_gpa"] * 1e9)
    shaft = [rs.ShaftElement(L=e["length_mm"] * 1e-3, idl=e.get("inner_diameter_mm", 0.0) * 1e-3,
                             odl=e["outer_diameter_mm"] * 1e-3, material=steel,
                             shear_effects=True, rotary_inertia=True, gyroscopic=True)
             for e in fe["elements"]]
    disks = [rs.DiskElement(n=d["node"], m=d["mass_kg"], Id=d["diametral_inertia_kg_m2"],
                            Ip=d["polar_inertia_kg_m2"]) for d in fe["disks"]]
    n = len(fe["bearing_nodes"])
    k, c = args.stiffness / n, args.damping / n
    bearings = [rs.BearingElement(n=b, kxx=k, kyy=k, cxx=c, cyy=c) for b in fe["bearing_nodes"]]
    rotor = rs.Rotor(shaft, disks, bearings)
    modal = rotor.run_modal(speed=args.speed_rpm * 2 * 3.141592653589793 / 60, num_modes=48)
    theirs = sorted(f / (2 * 3.141592653589793) for f in modal.wd if f > 1e-3)
    # ROSS's nodes have axial and torsional coordinates too, whose modes motordyn (lateral only)
    # does not have: each lateral mode is matched to ROSS's nearest frequency.
    print(f"{'mode':>4} {'motordyn_hz':>12} {'ross_hz':>12} {'diff_%':>8}  whirl")
    worst = 0.0
    for i, m in enumerate(ours["modes"][:12]):
        f = m["frequency_hz"]
        g = min(theirs, key=lambda t: abs(t - f))
        worst = max(worst, abs(f / g - 1) * 100)
        print(f"{i + 1:>4} {f:>12.3f} {g:>12.3f} {100 * (f / g - 1):>8.4f}  {m['whirl']}")
    print(f"largest difference over these modes: {worst:.4f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
