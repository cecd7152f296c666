"""The map and history figures of the section-4 reproductions (docs/validation.md), drawn from
the runs of coupled_validation.sh: the colour maps each run writes (images/<field>_<step>.png),
its summary.json, history.csv and probes.
Usage: coupled_maps.py WORK_DIR FIGURE_DIR"""
import csv
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def frames(run, field):
    """{step: path} of a run's maps of one field."""
    out = {}
    for path in glob.glob(f"{run}/images/{field}_*.png"):
        tail = os.path.basename(path)[len(field) + 1:-4]
        if tail.isdigit():
            out[int(tail)] = path
    return out


def pick(run, field, step, side):
    """The map at or after (side = +1) or at or before (side = -1) a step, else the nearest."""
    found = frames(run, field)
    if not found:
        return None, None
    on_side = [s for s in found if (s - step) * side >= 0]
    best = (min(on_side, key=lambda s: abs(s - step)) if on_side
            else min(found, key=lambda s: (abs(s - step), s)))
    return best, found[best]


def show(ax, path, title):
    if path:
        ax.imshow(mpimg.imread(path))
    else:
        ax.text(0.5, 0.5, "no map", ha="center", transform=ax.transAxes)
    ax.set_title(title, fontsize=8)
    ax.axis("off")


def finished(run):
    return os.path.exists(f"{run}/summary.json") and os.path.exists(f"{run}/history.csv")


def first_initiation(summary):
    """(step, stress in MPa, angle in deg or nan) of the first tip to initiate, or None."""
    tips = [t for t in summary.get("fracture", {}).get("tips", []) if t.get("initiation")]
    if not tips:
        return None
    t = min(tips, key=lambda t: t["initiation"]["step"])
    angle = t.get("initiation_angle_deg")
    return (t["initiation"]["step"], t["initiation"]["nominal_stress_Pa"] / 1e6,
            float("nan") if angle is None else angle)


def history(run):
    with open(f"{run}/history.csv") as f:
        return [(int(r["step"]), float(r["strain"]), float(r["stress_Pa"]))
                for r in csv.DictReader(f)]


def seepage_maps(work, figure):
    """Paper Figs 15-16: pressure, Darcy speed and osmotic force at 1 ms."""
    cases = [("seepage-kappa-1e-9", "kappa 1e-9 m/s, p 0.5 MPa"),
             ("seepage-kappa-1e-8", "kappa 1e-8 m/s, p 0.5 MPa"),
             ("seepage-kappa-1e-7", "kappa 1e-7 m/s, p 0.5 MPa"),
             ("seepage-p-1.0", "kappa 1e-8 m/s, p 1.0 MPa"),
             ("seepage-p-1.5", "kappa 1e-8 m/s, p 1.5 MPa")]
    fields = [("pressure", "pressure"), ("darcy_speed", "Darcy speed"),
              ("osmotic_horizontal", "osmotic force x"), ("osmotic_vertical", "osmotic force y")]
    fig, axes = plt.subplots(len(cases), len(fields), figsize=(12, 3.1 * len(cases)))
    for r, (name, label) in enumerate(cases):
        for c, (field, title) in enumerate(fields):
            found = frames(f"{work}/{name}", field)
            path = found[max(found)] if found else None
            show(axes[r][c], path, f"{label}: {title}")
    fig.tight_layout()
    fig.savefig(figure, dpi=90)
    plt.close(fig)


def single_flaw_cracks(work, figure, initiation_figure):
    """Paper Fig 17 (cracks at three stages) and Fig 19 (initiation stress and angle)."""
    pressures = [0.5, 1.0, 2.0]
    fig, axes = plt.subplots(len(pressures), 3, figsize=(10, 4.4 * len(pressures)))
    stress, angle = [], []
    for r, p in enumerate(pressures):
        run = f"{work}/single-flaw-p-{p}"
        if not finished(run):
            stress.append(float("nan")), angle.append(float("nan"))
            for c in range(3):
                show(axes[r][c], None, f"p = {p} MPa: no run")
            continue
        first = first_initiation(json.load(open(f"{run}/summary.json")))
        stress.append(first[1] if first else float("nan"))
        angle.append(first[2] if first else float("nan"))
        h = history(run)
        peak = max(h, key=lambda row: row[2])
        # Initiation and the end: the first map at or after; the peak: the last at or before.
        stages = [("initiation" if first else "no initiation", first[0] if first else 0, +1),
                  ("peak", peak[0], -1), ("end", h[-1][0], +1)]
        for c, (label, step, side) in enumerate(stages):
            at, path = pick(run, "damage", step, side)
            show(axes[r][c], path, f"p = {p} MPa, {label}: step {step}\n(map of step {at})")
    fig.tight_layout()
    fig.savefig(figure, dpi=90)
    plt.close(fig)

    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
    a.plot(pressures, stress, "o-")
    a.set_xlabel("flaw water pressure (MPa)")
    a.set_ylabel("initiation stress (MPa)")
    a.grid(alpha=0.3)
    b.plot(pressures, angle, "s-", color="tab:red")
    b.set_xlabel("flaw water pressure (MPa)")
    b.set_ylabel("initiation angle (deg)")
    b.grid(alpha=0.3)
    fig.suptitle("single flaw: first crack initiation against flaw pressure (paper Fig 19)")
    fig.tight_layout()
    fig.savefig(initiation_figure, dpi=110)
    plt.close(fig)
    return stress, angle


def tip_stress(work, figure):
    """Paper Fig 21: effective s1 at the 14 points around the inner tip of flaw 2."""
    fig, axes = plt.subplots(1, 3, figsize=(14, 4), sharey=True)
    for ax, p in zip(axes, [0, 4, 8]):
        run = f"{work}/two-flaws-p-{p}"
        paths = sorted(glob.glob(f"{run}/probes/tip2-*.csv"))
        colours = plt.cm.viridis([k / max(1, len(paths) - 1) for k in range(len(paths))])
        for path, colour in zip(paths, colours):
            with open(path) as f:
                rows = list(csv.DictReader(f))
            ax.plot([float(r["time_s"]) * 1e3 for r in rows],
                    [float(r["s1_effective_Pa"]) / 1e6 for r in rows], lw=0.8, color=colour,
                    label=os.path.basename(path)[:-4])
        ax.set_title(f"p = {p} MPa", fontsize=9)
        ax.set_xlabel("time (ms)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("effective s1 (MPa, tension positive)")
    axes[-1].legend(fontsize=6, ncol=2)
    fig.suptitle("two flaws: effective maximum principal stress around the inner tip of flaw 2 "
                 "(paper Fig 21)")
    fig.tight_layout()
    fig.savefig(figure, dpi=100)
    plt.close(fig)


def two_flaws_cracks(work, figure):
    """Paper Fig 24: the cracks at the peak and after it, p = 0, 4, 8 MPa."""
    fig, axes = plt.subplots(2, 3, figsize=(10, 9))
    for c, p in enumerate([0, 4, 8]):
        run = f"{work}/two-flaws-p-{p}"
        if not finished(run):
            for r in range(2):
                show(axes[r][c], None, f"p = {p} MPa: no run")
            continue
        h = history(run)
        k = max(range(len(h)), key=lambda i: h[i][2])
        after = next((row for row in h[k:] if row[2] <= 0.5 * h[k][2]), None)
        stages = (("peak", h[k][0], -1),
                  ("failure" if after else "end", (after or h[-1])[0], +1))
        maps = []
        for r, (label, step, side) in enumerate(stages):
            at, path = pick(run, "damage", step, side)
            shared = " (the same map)" if at in maps else ""
            maps.append(at)
            show(axes[r][c], path,
                 f"p = {p} MPa, {label}: step {step}\n(map of step {at}){shared}")
    fig.tight_layout()
    fig.savefig(figure, dpi=90)
    plt.close(fig)


def permeable_darcy(work, figure):
    """Paper Fig 26: Darcy speed of the permeable sample at steps 5200, 7800, 8800, 10000."""
    run = f"{work}/two-flaws-permeable"
    fig, axes = plt.subplots(1, 4, figsize=(14, 5))
    for ax, step in zip(axes, [5200, 7800, 8800, 10000]):
        at, path = pick(run, "darcy_speed", step, +1)
        show(ax, path, f"step {step} (map of step {at})")
    fig.tight_layout()
    fig.savefig(figure, dpi=90)
    plt.close(fig)


def main():
    work, figures = sys.argv[1:3]
    os.makedirs(figures, exist_ok=True)
    seepage_maps(work, f"{figures}/flaw_seepage_maps.png")
    stress, angle = single_flaw_cracks(work, f"{figures}/single_flaw_wet_cracks.png",
                                       f"{figures}/single_flaw_wet_initiation.png")
    for p, s, a in zip([0.5, 1.0, 2.0], stress, angle):
        print(f"single flaw, p = {p} MPa: initiation at {s:.2f} MPa, angle {a:.1f} deg")
    tip_stress(work, f"{figures}/two_flaws_wet_tip_stress.png")
    two_flaws_cracks(work, f"{figures}/two_flaws_wet_cracks.png")
    permeable_darcy(work, f"{figures}/two_flaws_permeable_darcy.png")


if __name__ == "__main__":
    main()
