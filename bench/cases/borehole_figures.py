"""Borehole breakdown against Hubbert-Willis and Haimson-Fairhurst
(bench/cases/borehole_breakdown.sh): reads each run folder's summary.json
(fracture.breakdown), scenario.resolved.toml, cracks.csv and probes/wall-east.csv; prints
the table, writes it between docs/validation.md's "borehole" markers (doc_tables.py) and
draws the figure: the broken links of each run and the breakdown pressures.

Crack width: the broken links whose midpoints (cracks.csv) lie beyond two spacings
from the hole's wall, within 30 deg of the breakdown direction (either wing), binned by their
distance along that direction in bins of one spacing. In each bin their distances across it
fall into cracks, groups apart by more than 1.5 dx; each crack's spread W = (max - min) / dx.
A single straight crack between two particle rows gives W = 2 (links up to 3 dx long cross
it, their midpoints up to 1 dx either side), a crack k rows wide about k + 1: the width in
rows is W - 1. Reported: the median over the bins' cracks and the median number of cracks
per bin.
Kirsch: the probe wall-east (on the x axis, just outside the wall), sigma_yy at the last
frame before breakdown, beside Kirsch's hoop stress at its radius (tension positive),
-(S + s)/2 (1 + a^2/r^2) + (S - s)/2 (1 + 3 a^4/r^4) + p a^2/r^2."""
import csv
import json
import math
import os
import sys
import tomllib

import doc_tables


def load(folder):
    with open(f"{folder}/scenario.resolved.toml", "rb") as f:
        sc = tomllib.load(f)
    with open(f"{folder}/summary.json") as f:
        summary = json.load(f)
    stress = {t["edge"]: t["pressure"]["value"] for t in sc["loading"]["tractions"]}
    flaw = sc["flaws"][0]
    run = {
        "name": os.path.basename(folder),
        "dx": sc["domain"]["spacing"],
        "big": stress["left"], "small": stress["bottom"],
        "sigma_t": sc["material"]["tensile_strength"],
        "nu": sc["material"]["poisson_ratio"],
        "alpha": sc["hydraulics"].get("biot_coefficient", 1.0),
        "mode": sc["coupling"]["flaw_water"],
        "center": flaw["center"], "radius": flaw["radius"],
        "p_flaw": flaw["water_pressure"]["value"], "ramp": flaw["water_pressure"]["ramp"],
        "breakdown": summary["fracture"].get("breakdown", [None])[0],
    }
    wall = f"{folder}.time"
    run["wall_s"] = float(open(wall).read().split()[-1]) if os.path.exists(wall) else None
    with open(f"{folder}/cracks.csv") as f:
        run["breaks"] = [(int(r["step"]), float(r["x_m"]), float(r["y_m"]))
                         for r in csv.DictReader(f)]
    probe = f"{folder}/probes/wall-east.csv"
    run["probe"] = list(csv.DictReader(open(probe))) if os.path.exists(probe) else []
    at = [p["at"] for p in sc["output"].get("probes", []) if p["name"] == "wall-east"]
    run["probe_r"] = math.dist(at[0][:2], flaw["center"][:2]) if at else None
    return run


def reference(run):
    hw = 3 * run["small"] - run["big"] + run["sigma_t"]
    if run["mode"] == "traction":
        return hw, "Hubbert-Willis"
    nu, alpha = run["nu"], run["alpha"]
    return hw / (2 - alpha * (1 - 2 * nu) / (1 - nu)), "Haimson-Fairhurst"


def crack_width(run):
    bd = run["breakdown"]
    if not bd or bd["step"] is None:
        return None
    dx, a = run["dx"], run["radius"]
    phi = math.radians(bd["direction_deg"])
    along, across = (math.cos(phi), math.sin(phi)), (-math.sin(phi), math.cos(phi))
    bins = {}
    reach = 0.0
    for _, x, y in run["breaks"]:
        dxy = (x - run["center"][0], y - run["center"][1])
        r = math.hypot(*dxy)
        u = dxy[0] * along[0] + dxy[1] * along[1]
        v = dxy[0] * across[0] + dxy[1] * across[1]
        if r < a + 2 * dx or abs(v) > abs(u) * math.tan(math.radians(30)):
            continue
        reach = max(reach, abs(u) - a)
        bins.setdefault(round(u / dx), []).append(v)
    widths, counts = [], []
    for vs in bins.values():
        vs.sort()
        start = vs[0]
        cracks = 0
        for k in range(1, len(vs) + 1):
            if k == len(vs) or vs[k] - vs[k - 1] > 1.5 * dx:
                widths.append((vs[k - 1] - start) / dx - 1)
                cracks += 1
                if k < len(vs):
                    start = vs[k]
        counts.append(cracks)
    if not widths:
        return {"width": None, "cracks": 0, "reach": 0.0}
    widths.sort()
    counts.sort()
    return {"width": widths[len(widths) // 2], "cracks": counts[len(counts) // 2],
            "reach": reach / dx}


def kirsch(run):
    """The probe's sigma_yy and Kirsch's hoop stress at its radius, at the last frame before
    breakdown."""
    bd = run["breakdown"]
    if not run["probe"] or run["probe_r"] is None or not bd or bd["step"] is None:
        return None
    before = [r for r in run["probe"] if 0 < float(r["time_s"]) < bd["time_s"]]
    if not before:
        return None
    row = before[-1]
    t = float(row["time_s"])
    p = run["p_flaw"] * (0.5 * (1 - math.cos(math.pi * t / run["ramp"])) if t < run["ramp"]
                         else 1.0)
    r = run["probe_r"]
    a2 = (run["radius"] / r) ** 2
    big, small = run["big"], run["small"]
    hoop = -(big + small) / 2 * (1 + a2) + (big - small) / 2 * (1 + 3 * a2 * a2) + p * a2
    return t, p, r, float(row["syy_Pa"]), hoop


def table(runs):
    head = ("| sigma_H / sigma_h (MPa) | flaw water | dx (mm), a / dx | p_b (MPa) | reference "
            "(MPa) | difference | direction (deg), concentration | crack width (rows), reach "
            "(dx) | wall time (s) |\n|---|---|---|---|---|---|---|---|---|")
    lines = [head]
    for run in runs:
        ref, name = reference(run)
        bd = run["breakdown"]
        crack = crack_width(run)
        wall = f"{run['wall_s']:.0f}" if run["wall_s"] is not None else "-"
        water = run["mode"] + (", ramp x2" if run["name"].endswith("slow") else "")
        if bd and bd["step"] is not None:
            pb = bd["pressure_Pa"]
            crack = (f"{crack['width']:.1f} ({crack['cracks']} per side), {crack['reach']:.0f}"
                     if crack and crack["width"] is not None else "-")
            got = (f"{pb / 1e6:.2f} | {ref / 1e6:.2f} ({name}) | {100 * (pb / ref - 1):+.1f} % | "
                   f"{bd['direction_deg']:+.1f}, {bd['direction_concentration']:.2f} | {crack}")
        else:
            got = f"no breakdown | {ref / 1e6:.2f} ({name}) | - | - | -"
        lines.append(f"| {run['big'] / 1e6:g} / {run['small'] / 1e6:g} | {water} | "
                     f"{run['dx'] * 1e3:g}, {run['radius'] / run['dx']:g} | {got} | {wall} |")
    return "\n".join(lines)


def kirsch_table(runs):
    lines = ["| run | t (ms) | p (MPa) | probe r (mm), (r - a) / dx | sigma_yy (MPa) | "
             "Kirsch (MPa) | difference |", "|---|---|---|---|---|---|---|"]
    for run in runs:
        k = kirsch(run)
        if k and run["mode"] == "traction":
            t, p, r, got, hoop = k
            lines.append(f"| {run['name']} | {t * 1e3:.2f} | {p / 1e6:.2f} | {r * 1e3:.2f}, "
                         f"{(r - run['radius']) / run['dx']:.2f} | {got / 1e6:.2f} | "
                         f"{hoop / 1e6:.2f} | {100 * (got / hoop - 1):+.1f} % |")
    return "\n".join(lines)


def figure(runs, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    shown = [r for r in runs if not r["name"].endswith("slow")]
    cases = list(dict.fromkeys((r["mode"], r["big"], r["small"]) for r in shown))
    spacings = sorted({r["dx"] for r in shown}, reverse=True)
    fig, axes = plt.subplots(len(spacings), len(cases), squeeze=False,
                             figsize=(3.0 * len(cases), 3.1 * len(spacings)))
    for ax in axes.flat:
        ax.set_axis_off()
    for run in shown:
        ax = axes[spacings.index(run["dx"])][cases.index((run["mode"], run["big"], run["small"]))]
        ax.set_axis_on()
        cx, cy = run["center"]
        half = 4 * run["radius"] * 1e3
        ax.scatter([(x - cx) * 1e3 for _, x, y in run["breaks"]],
                   [(y - cy) * 1e3 for _, x, y in run["breaks"]], s=1.0, c="tab:blue", lw=0)
        ax.add_patch(plt.Circle((0, 0), run["radius"] * 1e3, fill=False, color="k"))
        ax.set_xlim(-half, half)
        ax.set_ylim(-half, half)
        ax.set_aspect("equal")
        bd = run["breakdown"]
        ref, _ = reference(run)
        pb = f"{bd['pressure_Pa'] / 1e6:.1f}" if bd and bd["step"] is not None else "-"
        ax.set_title(f"{run['big'] / 1e6:g}/{run['small'] / 1e6:g} MPa, {run['mode']}, "
                     f"dx {run['dx'] * 1e3:g} mm\np_b {pb} MPa (reference {ref / 1e6:.1f})",
                     fontsize=7)
        ax.tick_params(labelsize=6)
        ax.set_xlabel("x (mm), sigma_H along x", fontsize=6)
    fig.suptitle("broken links at the end of each run (1.4 ms)", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def main():
    work, png = sys.argv[1], sys.argv[2]
    doc = sys.argv[3] if len(sys.argv) > 3 else None
    names = sorted(n for n in os.listdir(work)
                   if os.path.exists(f"{work}/{n}/summary.json"))
    runs = [load(f"{work}/{n}") for n in names]
    # Face load first, by confinement, the coarse spacing first, the slower ramp last.
    runs.sort(key=lambda r: (r["mode"] != "traction", r["name"].endswith("slow"), -r["big"],
                             r["small"], -r["dx"]))
    tables = {"borehole": table(runs), "borehole-kirsch": kirsch_table(runs)}
    print(tables["borehole"])
    print()
    print(tables["borehole-kirsch"])
    sys.stdout.flush()
    figure(runs, png)
    if doc:
        doc_tables.replace_blocks(doc, tables)


if __name__ == "__main__":
    main()
