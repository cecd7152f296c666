"""Crack initiation, peak and failure of a fracture run, and its figure.
Usage: fracture_figures.py times RUN_DIR          -> TOML list of the three output times
       fracture_figures.py figure RUN_DIR FRAMES_DIR FIGURE
The figure's crack-mode maps are drawn from FRAMES_DIR's field frames, its curve from
RUN_DIR's history, with the functions of ehmsph.figures."""
import importlib
import sys
import types
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def import_figures():
    """ehmsph.figures from the repository, without running the package's __init__: that
    loads the compiled module, which the figures do not need (they read output folders)."""
    if "ehmsph" not in sys.modules:
        package = types.ModuleType("ehmsph")
        package.__path__ = [str(ROOT / "python" / "ehmsph")]
        sys.modules["ehmsph"] = package
    return importlib.import_module("ehmsph.figures")


figures = import_figures()
outputs = figures.outputs
plt = figures.plt


def history_rows(history):
    """The history as (step, time, strain, stress) rows."""
    return list(zip(history["step"].astype(int), history["time_s"], history["strain"],
                    history["stress_Pa"]))


def events(run):
    """(initiation, peak, failure) as (step, time, strain, stress) rows of the history."""
    h = history_rows(outputs.read_history(run))
    s = outputs.read_summary(run)
    first, _ = outputs.first_initiation(s)
    init = min(h, key=lambda r: abs(r[0] - first["step"]))
    k_peak = max(range(len(h)), key=lambda k: h[k][3])
    peak = h[k_peak]
    fail = next((r for r in h[k_peak:] if r[3] <= 0.5 * peak[3]), h[-1])
    return init, peak, fail, s


def draw_mode_panel(fig, ax, frames_dir, step, with_colour_bar):
    """The crack-mode map of the frame at this step, or a note that there is none."""
    try:
        _, arrays = outputs.read_frame(frames_dir, step=step)
    except outputs.OutputError:
        ax.text(0.5, 0.5, f"no frame {step}", ha="center")
        ax.axis("off")
        return None
    mappable = figures.draw_particles(ax, arrays, figures.scenario_spacing(frames_dir),
                                      "crack_mode")
    if with_colour_bar:
        figures.add_colour_bar(fig, ax, mappable, "crack_mode")
    return figures.length_factor(arrays, figures.scenario_spacing(frames_dir))[0]


def main():
    if sys.argv[1] == "times":
        init, peak, fail, s = events(sys.argv[2])
        # Just after the step before: a frame is written at the first step at or after its
        # time, and a run to end_time ends up to a step past it, where output.times may not go.
        dt = s["mechanics"]["dt_s"]
        print("[" + ", ".join(f'"{(r[0] - 0.99) * dt:.9g} s"' for r in (init, peak, fail)) + "]")
        return
    run, frames, figure = Path(sys.argv[2]), Path(sys.argv[3]), Path(sys.argv[4])
    init, peak, fail, s = events(run)
    dt = outputs.read_summary(frames)["mechanics"]["dt_s"]
    fig = plt.figure(figsize=(14, 6.2))
    grid = fig.add_gridspec(1, 4, width_ratios=[1, 1, 1.25, 1.6])
    map_axes, factor = [], None
    for k, (label, row) in enumerate((("initiation", init), ("peak", peak), ("failure", fail))):
        step = int(round(row[1] / dt - 1e-9 + 0.4999999))
        ax = fig.add_subplot(grid[0, k])
        factor = draw_mode_panel(fig, ax, frames, step, with_colour_bar=k == 2) or factor
        ax.set_title(f"{label}: step {row[0]}\n{row[3] / 1e6:.1f} MPa", fontsize=9)
        map_axes.append(ax)
    ax = fig.add_subplot(grid[0, 3])
    figures.draw_stress_strain(ax, outputs.read_history(run), color="k", lw=1)
    for label, row, colour in (("initiation", init, "tab:blue"), ("peak", peak, "tab:red"),
                               ("failure", fail, "tab:gray")):
        ax.axvline(row[2] * 100, color=colour, ls="--", label=label)
    ax.legend(fontsize=8)
    f = s["fracture"]
    ax.set_title(f"{s['scenario']}: {f['tension_breaks']} tensile, {f['shear_breaks']} shear "
                 "breaks", fontsize=9)
    fig.subplots_adjust(left=0.05, right=0.98, bottom=0.1, top=0.9, wspace=0.35)
    drawn = [a for a in map_axes if a.collections]
    if drawn:
        figures.fit_particle_squares(fig, drawn, figures.scenario_spacing(frames), factor)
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
