"""Plots the five-spot diagonal at 100 d for both schemes against the FD reference and prints
the differences (docs/validation.md)."""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main(work, figure):
    fd = read(f"{work}/fd_1m.csv")
    fd_at = {round(float(r["x_m"]), 6): float(r["pressure_Pa"]) for r in fd}
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot([float(r["distance_m"]) for r in fd], [float(r["pressure_Pa"]) / 1e6 for r in fd],
            "k-", lw=2, label="finite differences, 1 m (independent)")
    for scheme, style in (("paper", "r."), ("brookshaw", "b+")):
        rows = [r for r in read(f"{work}/{scheme}/lines/diagonal.csv")]
        end = max(float(r["time_s"]) for r in rows)
        rows = [r for r in rows if float(r["time_s"]) == end]
        xs = [float(r["distance_m"]) for r in rows]
        ps = [float(r["pressure_Pa"]) / 1e6 for r in rows]
        worst = worst_far = 0.0
        for r in rows:
            x = round(float(r["x_m"]), 6)
            if x not in fd_at:
                continue
            diff = abs(float(r["pressure_Pa"]) - fd_at[x]) / 8e6
            worst = max(worst, diff)
            d_well = min(abs(x - 0) * 2**0.5, abs(x - 200) * 2**0.5, abs(x - 400) * 2**0.5)
            if d_well > 40:
                worst_far = max(worst_far, diff)
        summary = json.load(open(f"{work}/{scheme}/summary.json"))
        wall = open(f"{work}/{scheme}.time").read().strip()
        print(f"{scheme}: t = {end / 86400:.0f} d, max |p - p_FD| on the diagonal {worst * 8:.3f} MPa "
              f"({worst:.4f} of 8 MPa), beyond 40 m of the wells {worst_far * 8:.3f} MPa; "
              f"steps {summary['steps']}, linear iterations {summary['seepage']['linear_iterations']}, "
              f"wall {wall} s")
        ax.plot(xs, ps, style, ms=4, label=f"SPH {scheme} scheme, 2 m, t = 100 d")
    ax.set_xlabel("distance along y = x (m)")
    ax.set_ylabel("pore pressure (MPa)")
    ax.set_title("Five-spot diagonal at 100 d")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(figure, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
