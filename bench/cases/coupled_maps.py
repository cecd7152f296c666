"""The map and history figures of the section-4 reproductions (docs/validation.md), drawn from
the runs of coupled_validation.sh: the field frames of each run (fields/frame_*.vtu), its
summary.json, history.csv and probes, read with ehmsph.outputs and drawn with ehmsph.figures
(maps with axes in mm and colour bars, each particle a square of the particle spacing).
A figure none of whose runs is in WORK_DIR is left as it was (a note on stderr says so).
Usage: coupled_maps.py WORK_DIR FIGURE_DIR"""
import glob
import math
import os
import sys
from pathlib import Path

from fracture_figures import import_figures

figures = import_figures()
outputs = figures.outputs
plt = figures.plt

SEEPAGE_CASES = [("seepage-kappa-1e-9", "kappa 1e-9 m/s, p 0.5 MPa"),
                 ("seepage-kappa-1e-8", "kappa 1e-8 m/s, p 0.5 MPa"),
                 ("seepage-kappa-1e-7", "kappa 1e-7 m/s, p 0.5 MPa"),
                 ("seepage-p-1.0", "kappa 1e-8 m/s, p 1.0 MPa"),
                 ("seepage-p-1.5", "kappa 1e-8 m/s, p 1.5 MPa")]
SEEPAGE_FIELDS = [("pressure_Pa", "pressure"), ("darcy_velocity_m_per_s", "Darcy speed"),
                  ("osmotic_force_N_per_m3:x", "osmotic force x"),
                  ("osmotic_force_N_per_m3:y", "osmotic force y")]
SINGLE_FLAW_PRESSURES = [0.5, 1.0, 2.0]
TWO_FLAW_PRESSURES = [0, 4, 8]
PERMEABLE_STEPS = [5200, 7800, 8800, 10000]  # the steps of paper Fig 26


def finished(run):
    """Whether the run ended (a run that stopped early has no summary to draw from)."""
    return os.path.exists(f"{run}/summary.json") and os.path.exists(f"{run}/history.csv")


def any_finished(runs, figure):
    """Whether any of the runs finished; if none did, says on stderr that figure is kept, so
    a work folder that holds only some of the cases does not blank the others' figures."""
    if any(finished(r) for r in runs):
        return True
    print(f"coupled_maps.py: none of the runs of {os.path.basename(figure)} is there "
          "(no summary.json); the figure is left as it was", file=sys.stderr)
    return False


def frames(run):
    """The run's field frames that carry a step, in time order; none without fields.pvd."""
    try:
        return [f for f in outputs.read_frame_list(run) if f.step is not None]
    except outputs.OutputError:
        return []


def pick(run, step, side):
    """The frame at or after (side = +1) or at or before (side = -1) a step, else the nearest
    one; None for a run without frames."""
    found = frames(run)
    if not found:
        return None
    on_side = [f for f in found if (f.step - step) * side >= 0]
    return (min(on_side, key=lambda f: abs(f.step - step)) if on_side
            else min(found, key=lambda f: (abs(f.step - step), f.step)))


def note(ax, title, text):
    """An empty panel that says why it is empty."""
    ax.text(0.5, 0.5, text, ha="center", transform=ax.transAxes)
    ax.set_title(title, fontsize=8)
    ax.axis("off")


def draw_map(ax, run, frame, name, title):
    """One point array of a frame on ax (ehmsph.figures.draw_particles), titled.

    Returns (mappable, (spacing, length factor)) for the colour bar and the squares, or None
    after noting "no map" where the run has no such frame."""
    if frame is None:
        note(ax, title, "no map")
        return None
    arrays = outputs.read_vtu(frame.path)
    spacing = figures.scenario_spacing(run)
    mappable = figures.draw_particles(ax, arrays, spacing, name)
    ax.set_title(title, fontsize=8)
    ax.tick_params(labelsize=7)
    ax.xaxis.label.set_size(8)
    ax.yaxis.label.set_size(8)
    return mappable, (spacing, figures.length_factor(arrays, spacing)[0])


def fit_squares(fig, drawn):
    """Sets the particle squares of every drawn panel, once the layout is fixed.

    drawn holds (ax, (spacing, length factor)); panels that share a scale are fitted together,
    since each fit redraws the figure."""
    scales = {}
    for ax, scale in drawn:
        scales.setdefault(scale, []).append(ax)
    for (spacing, factor), axes in scales.items():
        figures.fit_particle_squares(fig, axes, spacing, factor)


def field_colour_bar(fig, ax, mappable, field):
    """The colour bar of one field map, in the small type of the panels; the Darcy velocity's
    magnitude is labelled a speed, as the paper calls it."""
    bar = figures.add_colour_bar(fig, ax, mappable, field)
    bar.set_label(figures.quantity_label(field).replace("darcy velocity", "Darcy speed"),
                  fontsize=7)
    bar.ax.tick_params(labelsize=7)
    return bar


def crack_mode_row(fig, axes, panels):
    """Crack-mode maps of one run along a row of axes, with one colour bar for the row.

    panels holds (run, frame, title) per axis; returns the drawn (ax, scale) pairs."""
    drawn, mappable = [], None
    for ax, (run, frame, title) in zip(axes, panels):
        result = draw_map(ax, run, frame, "crack_mode", title)
        if result:
            mappable = result[0]
            drawn.append((ax, result[1]))
    if mappable is not None:
        figures.add_colour_bar(fig, list(axes), mappable, "crack_mode")
    return drawn


def seepage_maps(work, figure):
    """Paper Figs 15-16: pressure, Darcy speed and osmotic force (x and y) at 1 ms."""
    if not any_finished([f"{work}/{name}" for name, _ in SEEPAGE_CASES], figure):
        return
    fig, axes = plt.subplots(len(SEEPAGE_CASES), len(SEEPAGE_FIELDS),
                             figsize=(13, 3.4 * len(SEEPAGE_CASES)))
    fig.subplots_adjust(left=0.05, right=0.93, bottom=0.04, top=0.97, wspace=0.6, hspace=0.3)
    drawn = []
    for r, (name, label) in enumerate(SEEPAGE_CASES):
        run = f"{work}/{name}"
        found = frames(run)
        for c, (field, title) in enumerate(SEEPAGE_FIELDS):
            ax = axes[r][c]
            result = draw_map(ax, run, found[-1] if found else None, field,
                              f"{label}: {title}")
            if result:
                field_colour_bar(fig, ax, result[0], field)
                drawn.append((ax, result[1]))
    fit_squares(fig, drawn)
    figures.save(fig, Path(figure))


def first_initiation(run):
    """(step, stress in MPa, angle in deg or nan) of the first tip to initiate, or None."""
    first = outputs.first_initiation(outputs.read_summary(run))
    if first is None:
        return None
    initiation, tip = first
    angle = tip.get("initiation_angle_deg")
    return (initiation["step"], initiation["nominal_stress_Pa"] / 1e6,
            math.nan if angle is None else angle)


def peak_row(history):
    """The index of the history row with the largest nominal stress (the first of a tie)."""
    return int(history["stress_Pa"].argmax())


def single_flaw_stages(run, first):
    """(label, step, side) of Fig 17's three stages: initiation and the end (the first frame
    at or after them), the peak (the last frame at or before it)."""
    history = outputs.read_history(run)
    steps = history["step"].astype(int)
    return [("initiation" if first else "no initiation", first[0] if first else 0, +1),
            ("peak", int(steps[peak_row(history)]), -1), ("end", int(steps[-1]), +1)]


def single_flaw_cracks(work, figure, initiation_figure):
    """Paper Fig 17 (cracks at three stages) and Fig 19 (initiation stress and angle).

    Returns the initiation stress (MPa) and angle (deg) per pressure, nan where none."""
    runs = [f"{work}/single-flaw-p-{p}" for p in SINGLE_FLAW_PRESSURES]
    if not any_finished(runs, figure):
        return [math.nan] * len(runs), [math.nan] * len(runs)
    fig, axes = plt.subplots(len(runs), 3, figsize=(10, 4.6 * len(runs)))
    fig.subplots_adjust(left=0.07, right=0.97, bottom=0.04, top=0.96, wspace=0.35, hspace=0.25)
    drawn, stress, angle = [], [], []
    for r, (p, run) in enumerate(zip(SINGLE_FLAW_PRESSURES, runs)):
        if not finished(run):
            stress.append(math.nan), angle.append(math.nan)
            for c in range(3):
                note(axes[r][c], f"p = {p} MPa: no run", "no map")
            continue
        first = first_initiation(run)
        stress.append(first[1] if first else math.nan)
        angle.append(first[2] if first else math.nan)
        panels = []
        for label, step, side in single_flaw_stages(run, first):
            frame = pick(run, step, side)
            at = frame.step if frame else None
            panels.append((run, frame, f"p = {p} MPa, {label}: step {step}\n(map of step {at})"))
        drawn += crack_mode_row(fig, axes[r], panels)
    fit_squares(fig, drawn)
    figures.save(fig, Path(figure))
    initiation_against_pressure(stress, angle, initiation_figure)
    return stress, angle


def initiation_against_pressure(stress, angle, figure):
    """Paper Fig 19: first initiation stress and angle against the flaw water pressure, drawn
    with ehmsph.figures.draw_initiation (side by side, each with its pressure axis)."""
    rows = [(p * 1e6, s * 1e6, a, None) for p, s, a in zip(SINGLE_FLAW_PRESSURES, stress, angle)]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    figures.draw_initiation(axes, rows, "flaws.0.water_pressure")
    for ax in axes:
        ax.set_xlabel("flaw water pressure (MPa)")
    fig.suptitle("single flaw: first crack initiation against flaw pressure (paper Fig 19)")
    fig.tight_layout()
    figures.save(fig, Path(figure))


def tip_probes(run):
    """(name, columns) of the 14 probes around the inner tip of flaw 2, by name."""
    return [(os.path.basename(path)[:-4], outputs.read_csv_columns(path))
            for path in sorted(glob.glob(f"{run}/probes/tip2-*.csv"))]


def tip_stress(work, figure):
    """Paper Fig 21: effective s1 at the 14 points around the inner tip of flaw 2."""
    runs = [f"{work}/two-flaws-p-{p}" for p in TWO_FLAW_PRESSURES]
    if not any_finished(runs, figure):
        return
    fig, axes = plt.subplots(1, 3, figsize=(14, 4), sharey=True)
    for ax, p, run in zip(axes, TWO_FLAW_PRESSURES, runs):
        probes = tip_probes(run)
        if probes:
            figures.draw_histories(ax, probes, "s1_effective_Pa")
            ax.set_ylabel("")
            ax.set_title(f"p = {p} MPa", fontsize=9)
        else:
            note(ax, f"p = {p} MPa", "no probes")
    axes[0].set_ylabel("effective s1 (MPa, tension positive)")
    if axes[-1].lines:
        axes[-1].legend(fontsize=6, ncol=2)
    fig.suptitle("two flaws: effective maximum principal stress around the inner tip of flaw 2 "
                 "(paper Fig 21)")
    fig.tight_layout()
    figures.save(fig, Path(figure))


def two_flaws_stages(run):
    """(label, step, side) of Fig 24's two stages: the peak (the last frame at or before it)
    and failure, the first step after it with the stress back to half of it, or the end (the
    first frame at or after it)."""
    history = outputs.read_history(run)
    steps, stress = history["step"].astype(int), history["stress_Pa"]
    k = peak_row(history)
    after = [j for j in range(k, len(steps)) if stress[j] <= 0.5 * stress[k]]
    return (("peak", int(steps[k]), -1),
            ("failure" if after else "end", int(steps[after[0] if after else -1]), +1))


def two_flaws_cracks(work, figure):
    """Paper Fig 24: the cracks at the peak and after it, p = 0, 4, 8 MPa (a column each)."""
    runs = [f"{work}/two-flaws-p-{p}" for p in TWO_FLAW_PRESSURES]
    if not any_finished(runs, figure):
        return
    fig, axes = plt.subplots(2, 3, figsize=(10, 9.4))
    fig.subplots_adjust(left=0.07, right=0.97, bottom=0.05, top=0.95, wspace=0.35, hspace=0.25)
    rows = [[], []]
    for c, (p, run) in enumerate(zip(TWO_FLAW_PRESSURES, runs)):
        if not finished(run):
            for r in range(2):
                rows[r].append((run, None, f"p = {p} MPa: no run"))
            continue
        shown = []
        for r, (label, step, side) in enumerate(two_flaws_stages(run)):
            frame = pick(run, step, side)
            at = frame.step if frame else None
            shared = " (the same map)" if at in shown else ""
            shown.append(at)
            rows[r].append((run, frame,
                            f"p = {p} MPa, {label}: step {step}\n(map of step {at}){shared}"))
    drawn = []
    for r in range(2):
        drawn += crack_mode_row(fig, axes[r], rows[r])
    fit_squares(fig, drawn)
    figures.save(fig, Path(figure))


def permeable_darcy(work, figure):
    """Paper Fig 26: Darcy speed of the permeable sample at steps 5200, 7800, 8800, 10000."""
    run = f"{work}/two-flaws-permeable"
    if not any_finished([run], figure):
        return
    fig, axes = plt.subplots(1, len(PERMEABLE_STEPS), figsize=(15, 5.2))
    fig.subplots_adjust(left=0.05, right=0.97, bottom=0.1, top=0.93, wspace=0.45)
    field = "darcy_velocity_m_per_s"
    drawn = []
    for ax, step in zip(axes, PERMEABLE_STEPS):
        frame = pick(run, step, +1)
        at = frame.step if frame else None
        result = draw_map(ax, run, frame, field, f"step {step} (map of step {at})")
        if result:
            field_colour_bar(fig, ax, result[0], field)
            drawn.append((ax, result[1]))
    fit_squares(fig, drawn)
    figures.save(fig, Path(figure))


def main():
    work, figure_dir = sys.argv[1:3]
    os.makedirs(figure_dir, exist_ok=True)
    seepage_maps(work, f"{figure_dir}/flaw_seepage_maps.png")
    stress, angle = single_flaw_cracks(work, f"{figure_dir}/single_flaw_wet_cracks.png",
                                       f"{figure_dir}/single_flaw_wet_initiation.png")
    for p, s, a in zip(SINGLE_FLAW_PRESSURES, stress, angle):
        print(f"single flaw, p = {p} MPa: initiation at {s:.2f} MPa, angle {a:.1f} deg")
    tip_stress(work, f"{figure_dir}/two_flaws_wet_tip_stress.png")
    two_flaws_cracks(work, f"{figure_dir}/two_flaws_wet_cracks.png")
    permeable_darcy(work, f"{figure_dir}/two_flaws_permeable_darcy.png")


if __name__ == "__main__":
    main()
