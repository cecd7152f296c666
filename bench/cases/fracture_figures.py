"""Crack initiation, peak and failure of a fracture run, and its figure.
Usage: fracture_figures.py times RUN_DIR          -> TOML list of the three output times
       fracture_figures.py figure RUN_DIR FRAMES_DIR FIGURE"""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def read_history(run):
    with open(f"{run}/history.csv") as f:
        rows = list(csv.DictReader(f))
    return [(int(r["step"]), float(r["time_s"]), float(r["strain"]), float(r["stress_Pa"]))
            for r in rows]


def events(run):
    """(initiation, peak, failure) as (step, time, strain, stress) rows of the history."""
    h = read_history(run)
    s = json.load(open(f"{run}/summary.json"))
    starts = [t["initiation"] for t in s["fracture"]["tips"] if t["initiation"]]
    first = min(starts, key=lambda i: i["step"])
    init = min(h, key=lambda r: abs(r[0] - first["step"]))
    k_peak = max(range(len(h)), key=lambda k: h[k][3])
    peak = h[k_peak]
    fail = next((r for r in h[k_peak:] if r[3] <= 0.5 * peak[3]), h[-1])
    return init, peak, fail, s


def main():
    if sys.argv[1] == "times":
        init, peak, fail, _ = events(sys.argv[2])
        print("[" + ", ".join(f'"{r[1]:.9g} s"' for r in (init, peak, fail)) + "]")
        return
    run, frames, figure = sys.argv[2:5]
    init, peak, fail, s = events(run)
    fr = json.load(open(f"{frames}/summary.json"))
    dt = fr["mechanics"]["dt_s"]
    fig = plt.figure(figsize=(13, 6.2))
    grid = fig.add_gridspec(1, 4, width_ratios=[1, 1, 1, 1.5])
    for k, (label, row) in enumerate((("initiation", init), ("peak", peak), ("failure", fail))):
        step = int(round(row[1] / dt - 1e-9 + 0.4999999))
        ax = fig.add_subplot(grid[0, k])
        try:
            ax.imshow(mpimg.imread(f"{frames}/images/damage_{step:06d}.png"))
        except FileNotFoundError:
            ax.text(0.5, 0.5, f"no frame {step}", ha="center")
        ax.set_title(f"{label}: step {row[0]}\n{row[3] / 1e6:.1f} MPa", fontsize=9)
        ax.axis("off")
    ax = fig.add_subplot(grid[0, 3])
    h = read_history(run)
    ax.plot([r[2] * 100 for r in h], [r[3] / 1e6 for r in h], "k-", lw=1)
    for label, row, colour in (("initiation", init, "tab:blue"), ("peak", peak, "tab:red"),
                               ("failure", fail, "tab:gray")):
        ax.axvline(row[2] * 100, color=colour, ls="--", label=label)
    ax.set_xlabel("nominal strain (%)")
    ax.set_ylabel("nominal stress (MPa)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    f = s["fracture"]
    ax.set_title(f"{s['scenario']}: {f['tension_breaks']} tensile, {f['shear_breaks']} shear "
                 "breaks", fontsize=9)
    fig.tight_layout()
    fig.savefig(figure, dpi=110)
    for t in f["tips"]:
        i = t["initiation"]
        if i:
            print(f"  flaw {t['flaw']} {t['end']}: initiation step {i['step']}, "
                  f"{i['nominal_stress_Pa'] / 1e6:.2f} MPa ({i['nominal_stress_Pa'] / s['peak_stress_Pa'] * 100:.0f} % of peak), "
                  f"strain {i['nominal_strain'] * 100:.4f} %, {i['mode']}, angle "
                  f"{t['initiation_angle_deg']:.1f} deg")
    print(f"  peak {s['peak_stress_Pa'] / 1e6:.2f} MPa at strain {s['peak_strain'] * 100:.4f} %; "
          f"breaks {f['tension_breaks']} tensile, {f['shear_breaks']} shear; "
          f"fracture scan {f['bookkeeping_seconds']:.2f} s of {s['time_loop_seconds']:.2f} s")


if __name__ == "__main__":
    main()
