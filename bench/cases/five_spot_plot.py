"""The five-spot against the continuum reference (docs/validation.md): on the diagonal y = x,
max |p - p_ref| at 10 m and more from the wells at 100 d and the relative L2 difference at
1 d, for every run of bench/cases/five_spot_validation.sh; prints the table and draws the
diagonal at 100 d and the error against the spacing."""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

RUNS = [("brookshaw_8m", 8), ("brookshaw_4m", 4), ("brookshaw_2m", 2), ("brookshaw_1m", 1),
        ("paper_2m", 2)]
DAY = 86400.0


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def reference(path):
    rows = read(path)
    return (np.array([float(r["x_m"]) for r in rows]),
            np.array([float(r["pressure_Pa"]) for r in rows]))


def to_wells(x):
    """Distance of the diagonal point (x, x) from the nearest well square."""
    d = []
    for lo in (0.0, 388.0, 194.0):
        gap = max(lo - x, 0.0, x - lo - 12.0)
        d.append(math.sqrt(2.0) * gap)
    return min(d)


def frame(rows, t):
    """The line at the output time nearest t."""
    times = sorted({float(r["time_s"]) for r in rows})
    near = min(times, key=lambda s: abs(s - t))
    sel = [r for r in rows if float(r["time_s"]) == near]
    return near, np.array([float(r["x_m"]) for r in sel]), np.array([float(r["pressure_Pa"]) for r in sel])


def main(work, figure):
    steady_x, steady_p = reference(f"{work}/fd_steady.csv")
    day_x, day_p = reference(f"{work}/fd_1d.csv")
    table = []
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    ax.plot(np.sqrt(2) * steady_x, steady_p / 1e6, "k-", lw=2,
            label="continuum reference, 0.25 m (independent)")
    for name, spacing in RUNS:
        rows = read(f"{work}/{name}/lines/diagonal.csv")
        t_end, x, p = frame(rows, 100 * DAY)
        ref = np.interp(x, steady_x, steady_p)
        far = np.array([to_wells(v) >= 10.0 for v in x])
        far_max = np.max(np.abs(p - ref)[far])
        t1, x1, p1 = frame(rows, DAY)
        ref1 = np.interp(x1, day_x, day_p)
        l2 = np.linalg.norm(p1 - ref1) / np.linalg.norm(ref1)
        wall = open(f"{work}/{name}.time").read().strip()
        table.append((name, spacing, far_max, l2, float(np.max(np.abs(p))), wall))
        if spacing == 2:
            ax.plot(np.sqrt(2) * x, p / 1e6, "b+" if name.startswith("brook") else "r.", ms=4,
                    label=f"SPH {name.split('_')[0]} scheme, 2 m, t = {t_end / DAY:.0f} d")
    print("| run | spacing (m) | max |p - p_ref|, diagonal, >= 10 m from the wells, 100 d (MPa) "
          "| relative L2 on the diagonal, 1 d | max |p| on the diagonal (MPa) | wall (s) |")
    print("|---|---|---|---|---|---|")
    for name, spacing, far_max, l2, pmax, wall in table:
        print(f"| {name} | {spacing} | {far_max / 1e6:.3f} | {100 * l2:.2f} % | {pmax / 1e6:.2f} | {wall} |")
    ax.set_xlabel("distance along y = x (m)")
    ax.set_ylabel("pore pressure (MPa)")
    ax.set_title("Five-spot diagonal at 100 d")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    b = [t for t in table if t[0].startswith("brook")]
    ax2.loglog([t[1] for t in b], [t[2] / 1e6 for t in b], "bo-", label="max, >= 10 m from wells, 100 d (MPa)")
    ax2.loglog([t[1] for t in b], [t[3] for t in b], "gs-", label="relative L2, 1 d")
    ax2.axhline(0.16, color="b", ls=":", lw=1, label="0.16 MPa")
    ax2.axhline(0.05, color="g", ls=":", lw=1, label="5 %")
    ax2.set_xlabel("spacing (m)")
    ax2.set_title("Default scheme: difference from the reference")
    ax2.grid(alpha=0.3, which="both")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(figure, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
