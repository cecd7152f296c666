"""Tables and figures of the wet section-4 runs of coupled_validation.sh.
Usage: coupled_figures.py WORK_DIR FIGURE [DOC]   (prints markdown tables; with DOC, also
writes them between the document's coupled-4.1, -4.2 and -4.3 markers, see doc_tables.py)
The runs are read with ehmsph.outputs, the stress-strain curves drawn with ehmsph.figures."""
import glob
import os
import sys
from pathlib import Path

import doc_tables
from fracture_figures import import_figures

figures = import_figures()
outputs = figures.outputs
plt = figures.plt


def summary(work, name):
    return outputs.read_summary(f"{work}/{name}")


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
        fig, ax = plt.subplots(figsize=(6, 4))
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
            figures.draw_stress_strain(ax, outputs.read_history(f"{work}/{name}"),
                                       label=f"p = {p} MPa")
    if figure:
        save_curves(fig, ax, "single flaw, uniaxial compression and flaw water (paper Fig 18)",
                    figure)
    return "\n".join(lines)


def save_curves(fig, ax, title, figure):
    """Titles and writes a figure of stress-strain curves, one labelled curve per pressure."""
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    figures.save(fig, Path(figure))


def probe(run, name):
    """One probe's history (probes/NAME.csv) as a dict of arrays by column."""
    return outputs.read_csv_columns(f"{run}/probes/{name}.csv")


def probe_peaks(run):
    """Largest s1 over time at each of the 14 points: (name, peak Pa, time s)."""
    out = []
    for path in sorted(glob.glob(f"{run}/probes/tip2-*.csv")):
        name = os.path.basename(path)[:-4]
        columns = probe(run, name)
        k = int(columns["s1_effective_Pa"].argmax())
        out.append((name, float(columns["s1_effective_Pa"][k]), float(columns["time_s"][k])))
    return out


def time_at_load(history, stress):
    """The time of the first history row with the nominal stress at or above stress (Pa)."""
    reached = history["stress_Pa"] >= stress
    if not reached.any():
        raise ValueError(f"the nominal stress never reaches {stress:.4g} Pa")
    return float(history["time_s"][reached.argmax()])


def value_near(columns, column, time):
    """The value of a column in the row whose time is nearest time (the first of a tie)."""
    return float(columns[column][abs(columns["time_s"] - time).argmin()])


def two_flaws_table(work, figure):
    lines = ["| flaw pressure | peak (MPa) | peak strain (%) | largest effective s1 at the 14 "
             "points over the frames (MPa), point, time (ms) | effective s1 there at 30 % of the "
             "dry peak load (MPa) | first initiation: step, stress (MPa) | wall (s) |",
             "|---|---|---|---|---|---|---|"]
    dry_peak = summary(work, "two-flaws-p-0")["peak_stress_Pa"]
    fig, ax = plt.subplots(figsize=(6, 4))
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
        hist = outputs.read_history(run)
        at30 = value_near(probe(run, top[0]), "s1_effective_Pa",
                          time_at_load(hist, 0.3 * dry_peak))
        tips = sorted((t for t in s["fracture"]["tips"] if t["initiation"]),
                      key=lambda t: t["initiation"]["step"])
        first = (f"{tips[0]['initiation']['step']}, "
                 f"{1e-6 * tips[0]['initiation']['nominal_stress_Pa']:.2f}" if tips else "-")
        lines.append(f"| {p} MPa | {1e-6 * s['peak_stress_Pa']:.2f} | "
                     f"{100 * s['peak_strain']:.4f} | "
                     f"{1e-6 * top[1]:.2f}, {top[0]}, {1e3 * top[2]:.3f} | "
                     f"{1e-6 * at30:.2f} | {first} | "
                     f"{wall(work, name):.1f} |")
        figures.draw_stress_strain(ax, hist, label=f"p = {p} MPa")
    save_curves(fig, ax, "two flaws, uniaxial compression and flaw water (paper Fig 25)", figure)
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
