"""Table and figure of the 4.2 calibration runs of calibrate_4_2.sh (folders t<sigma_t>-phi<phi>).
Usage: calibration_figure.py WORK_DIR FIGURE   (prints a markdown table)"""
import glob
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PEAK, WING = 40.26e6, 2800  # Table 3's sigma_c; the paper's first wing crack at 0.5 MPa


def main():
    work, figure = sys.argv[1:3]
    runs = []
    for path in glob.glob(f"{work}/t*-phi*/summary.json"):
        m = re.search(r"t([\d.]+)-phi([\d.]+)", path)
        with open(path) as f:
            s = json.load(f)
        tips = [t["initiation"]["step"] for t in s["fracture"]["tips"] if t["initiation"]]
        wall = open(path.replace("/summary.json", ".time")).read().strip() \
            if os.path.exists(path.replace("/summary.json", ".time")) else "-"
        runs.append((float(m.group(2)), float(m.group(1)), s["peak_stress_Pa"],
                     s["peak_strain"], min(tips) if tips else None, max(tips) if tips else None,
                     s["fracture"]["tension_breaks"], s["fracture"]["shear_breaks"], wall))
    runs.sort()
    print("| phi (deg) | sigma_t (MPa) | peak (MPa) | vs 40.26 MPa | peak strain (%) | first crack "
          "initiation at a tip: step (vs 2800), other tip | tensile / shear breaks | wall (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for phi, t, peak, strain, first, other, nt, ns, wall in runs:
        wing = f"{first} ({100 * (first / WING - 1):+.0f} %), {other}" if first else "-"
        print(f"| {phi:.0f} | {t:.0f} | {1e-6 * peak:.2f} | {100 * (peak / PEAK - 1):+.1f} % | "
              f"{100 * strain:.4f} | {wing} | {nt} / {ns} | {wall} |")
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
    for phi in sorted({r[0] for r in runs}):
        sel = [r for r in runs if r[0] == phi]
        a.plot([r[1] for r in sel], [1e-6 * r[2] for r in sel], "o-", label=f"phi = {phi:.0f} deg")
        b.plot([r[1] for r in sel], [r[4] or 0 for r in sel], "o-", label=f"phi = {phi:.0f} deg")
    a.axhline(1e-6 * PEAK, color="k", ls="--", label="Table 3: 40.26 MPa")
    b.axhline(WING, color="k", ls="--", label="paper: step 2800")
    a.set_xlabel("tensile strength (MPa)")
    a.set_ylabel("peak nominal stress (MPa)")
    b.set_xlabel("tensile strength (MPa)")
    b.set_ylabel("first crack initiation at a tip (step)")
    a.legend(fontsize=8)
    b.legend(fontsize=8)
    fig.suptitle("4.2 sample at 0.5 MPa: calibration of the strengths Table 3 omits")
    fig.tight_layout()
    fig.savefig(figure, dpi=110)


if __name__ == "__main__":
    main()
