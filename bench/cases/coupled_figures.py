"""Tables and figures of the wet section-4 runs of coupled_validation.sh.
Usage: coupled_figures.py WORK_DIR FIGURE [DOC]   (prints markdown tables; with DOC, also
writes them between the document's coupled-4.1, -4.2 and -4.3 markers, see doc_tables.py)"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import doc_tables  # noqa: E402


def summary(work, name):
    with open(f"{work}/{name}/summary.json") as f:
        return json.load(f)


def wall(work, name):
    with open(f"{work}/{name}.time") as f:
        return float(f.read())


def seepage_table(work):
    lines = ["| case | largest (N/m^3) | where (mm) | within 2 spacings of the flaw water (N/m^3) "
             "| wall (s) |",
             "|---|---|---|---|---|"]
    seepage = [("kappa = 1e-9 m/s, p = 0.5 MPa", "seepage-kappa-1e-9"),
               ("kappa = 1e-8 m/s, p = 0.5 MPa", "seepage-kappa-1e-8"),
               ("kappa = 1e-7 m/s, p = 0.5 MPa", "seepage-kappa-1e-7"),
               ("kappa = 1e-8 m/s, p = 1.0 MPa", "seepage-p-1.0"),
               ("kappa = 1e-8 m/s, p = 1.5 MPa", "seepage-p-1.5")]
    for label, name in seepage:
        s = summary(work, name)
        at = ", ".join(f"{1e3 * x:.1f}" for x in s["osmotic_force_max_at_m"])
        lines.append(f"| {label} | {s['osmotic_force_max_N_per_m3']:.4g} | ({at}) | "
                     f"{s['osmotic_force_peak_N_per_m3']:.4g} | {wall(work, name):.1f} |")
    return "\n".join(lines)


PAPER_4_2 = {"0.5": ("", "", 2800), "1.0": ("-5.52 %", "-6.18 %", 2600),
             "2.0": ("-9.36 %", "-7.90 %", 2200)}


def single_flaw_table(work, figure, prefix="single-flaw"):
    """The 4.2 table of the runs PREFIX-p-0.5/1.0/2.0 beside the paper's numbers; with FIGURE,
    their stress-strain curves."""
    lines = ["| flaw pressure | peak (MPa) | vs 0.5 MPa (paper) | peak strain (%) | vs 0.5 MPa "
             "(paper) | first initiation: step (paper), stress (MPa), angle (deg), mode | "
             "other tip | shear initiation (first tip) | wall (s) |",
             "|---|---|---|---|---|---|---|---|---|"]
    base = summary(work, f"{prefix}-p-0.5")
    if figure:
        plt.figure(figsize=(6, 4))
    for p in ("0.5", "1.0", "2.0"):
        name = f"{prefix}-p-{p}"
        s = summary(work, name)
        tips = sorted((t for t in s["fracture"]["tips"] if t["initiation"]),
                      key=lambda t: t["initiation"]["step"])
        paper_dp, paper_de, paper_step = PAPER_4_2[p]

        def tip(t, paper=None):
            i = t["initiation"]
            step = f"{i['step']} ({paper})" if paper else f"{i['step']}"
            angle = (f"{t['initiation_angle_deg']:.0f}"
                     if t.get("initiation_angle_deg") is not None else "-")
            return (f"{step}, {1e-6 * i['nominal_stress_Pa']:.2f}, {angle}, "
                    f"{i.get('mode', '-')}")
        first = tip(tips[0], paper_step) if tips else "-"
        other = tip(tips[1]) if len(tips) > 1 else "-"
        shear = (tips[0].get("shear_initiation") or {}).get("step", "-") if tips else "-"
        dp = 100 * (s["peak_stress_Pa"] / base["peak_stress_Pa"] - 1)
        de = 100 * (s["peak_strain"] / base["peak_strain"] - 1)
        lines.append(f"| {p} MPa | {1e-6 * s['peak_stress_Pa']:.2f} | {dp:+.2f} % "
                     f"{'(' + paper_dp + ')' if paper_dp else ''} | "
                     f"{100 * s['peak_strain']:.4f} | {de:+.2f} % "
                     f"{'(' + paper_de + ')' if paper_de else ''} | {first} | {other} | "
                     f"{shear} | {wall(work, name):.1f} |")
        if figure:
            with open(f"{work}/{name}/history.csv") as f:
                rows = list(csv.DictReader(f))
            plt.plot([100 * float(r["strain"]) for r in rows],
                     [1e-6 * float(r["stress_Pa"]) for r in rows], label=f"p = {p} MPa")
    if figure:
        plt.xlabel("nominal strain (%)")
        plt.ylabel("nominal stress (MPa)")
        plt.title("single flaw, uniaxial compression and flaw water (paper Fig 18)")
        plt.legend()
        plt.tight_layout()
        plt.savefig(figure, dpi=110)
    return "\n".join(lines)


def probe_peaks(run):
    """Largest s1 over time at each of the 14 points: (name, peak Pa, time s)."""
    import glob
    out = []
    for path in sorted(glob.glob(f"{run}/probes/tip2-*.csv")):
        with open(path) as f:
            rows = list(csv.DictReader(f))
        best = max(rows, key=lambda r: float(r["s1_effective_Pa"]))
        out.append((os.path.basename(path)[:-4], float(best["s1_effective_Pa"]),
                    float(best["time_s"])))
    return out


def two_flaws_table(work, figure):
    lines = ["| flaw pressure | peak (MPa) | peak strain (%) | largest effective s1 at the 14 "
             "points over the frames (MPa), point, time (ms) | effective s1 there at 30 % of the "
             "dry peak load (MPa) | first initiation: step, stress (MPa) | wall (s) |",
             "|---|---|---|---|---|---|---|"]
    dry_peak = summary(work, "two-flaws-p-0")["peak_stress_Pa"]
    plt.figure(figsize=(6, 4))
    for p in ("0", "4", "8"):
        name = f"two-flaws-p-{p}"
        run = f"{work}/{name}"
        if not os.path.exists(f"{run}/summary.json"):
            # The work folder's name stays out of the row: the row may go into docs/.
            lines.append(f"| {p} MPa | did not finish (no {name}/summary.json) | | | | | |")
            continue
        s = summary(work, name)
        peaks = probe_peaks(run)
        top = max(peaks, key=lambda x: x[1])
        with open(f"{run}/history.csv") as f:
            hist = list(csv.DictReader(f))
        t30 = next(float(r["time_s"]) for r in hist if float(r["stress_Pa"]) >= 0.3 * dry_peak)
        with open(f"{run}/probes/{top[0]}.csv") as f:
            rows = list(csv.DictReader(f))
        at30 = min(rows, key=lambda r: abs(float(r["time_s"]) - t30))
        tips = sorted((t for t in s["fracture"]["tips"] if t["initiation"]),
                      key=lambda t: t["initiation"]["step"])
        first = (f"{tips[0]['initiation']['step']}, "
                 f"{1e-6 * tips[0]['initiation']['nominal_stress_Pa']:.2f}" if tips else "-")
        lines.append(f"| {p} MPa | {1e-6 * s['peak_stress_Pa']:.2f} | "
                     f"{100 * s['peak_strain']:.4f} | "
                     f"{1e-6 * top[1]:.2f}, {top[0]}, {1e3 * top[2]:.3f} | "
                     f"{1e-6 * float(at30['s1_effective_Pa']):.2f} | {first} | "
                     f"{wall(work, name):.1f} |")
        plt.plot([100 * float(r["strain"]) for r in hist],
                 [1e-6 * float(r["stress_Pa"]) for r in hist], label=f"p = {p} MPa")
    plt.xlabel("nominal strain (%)")
    plt.ylabel("nominal stress (MPa)")
    plt.title("two flaws, uniaxial compression and flaw water (paper Fig 25)")
    plt.legend()
    plt.tight_layout()
    plt.savefig(figure, dpi=110)
    return "\n".join(lines)


def permeable_line(work):
    if not os.path.exists(f"{work}/two-flaws-permeable/summary.json"):
        return "Two flaws, permeable (Table 5): did not finish"
    s = summary(work, "two-flaws-permeable")
    return (f"Two flaws, permeable (Table 5): peak {1e-6 * s['peak_stress_Pa']:.2f} MPa at "
            f"strain {100 * s['peak_strain']:.4f} %, {s['fracture']['tension_breaks']} tensile "
            f"and {s['fracture']['shear_breaks']} shear breaks, wall "
            f"{wall(work, 'two-flaws-permeable'):.1f} s")


def main():
    work, figure = sys.argv[1:3]
    doc = sys.argv[3] if len(sys.argv) > 3 else None
    tables = {"coupled-4.2": single_flaw_table(work, figure)}
    if os.path.exists(f"{work}/seepage-kappa-1e-9/summary.json"):
        tables["coupled-4.1"] = seepage_table(work)
        print("4.1 flaw seepage at 1 ms: largest seepage force (Eq 16) on the rock\n")
        print(tables["coupled-4.1"])
    elif doc:
        print(f"{doc}: no seepage-kappa-1e-9 run, the coupled-4.1 table is left as it was",
              file=sys.stderr)
    print("\n4.2 single flaw under compression\n")
    print(tables["coupled-4.2"])
    if os.path.exists(f"{work}/single-flaw-traction-p-0.5/summary.json"):
        tables["coupled-4.2-traction"] = single_flaw_table(work, None, "single-flaw-traction")
        print("\n4.2 with coupling.flaw_water = traction\n")
        print(tables["coupled-4.2-traction"])
    if os.path.exists(f"{work}/two-flaws-p-0/summary.json"):
        figure2 = figure.replace("single_flaw_wet_curves", "two_flaws_wet_curves")
        tables["coupled-4.3"] = two_flaws_table(work, figure2)
        print("\n4.3 two flaws under compression (paper Fig 21, 25)\n")
        print(tables["coupled-4.3"])
        print("\n" + permeable_line(work))
    elif doc:
        print(f"{doc}: no two-flaws-p-0 run, the coupled-4.3 table is left as it was",
              file=sys.stderr)
    # The tables are printed first, so that a document without its markers still leaves them.
    sys.stdout.flush()
    if doc:
        doc_tables.replace_blocks(doc, tables)


if __name__ == "__main__":
    main()
