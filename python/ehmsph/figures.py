"""Figures from the output folders of `ehmsph run`.

Usage:

    python3 -m ehmsph.figures DIR... [--figure NAME]... [--out OUT]
                              [--frame STEP | --time T] [--fields NAME...]
                              [--column NAME] [--reference FILE] [--parameter KEY]

Each DIR is a folder that `ehmsph run` wrote. The figures are PNG files written into OUT
(default: the images/ folder of the first DIR); the command prints the path of each one it
writes. Without --figure it draws every figure the folders hold the data for; with --figure
(repeatable) only those, and a figure whose data is missing is an error. The figures:

  stress-strain   Nominal stress against nominal strain (history.csv columns strain and
                  stress_Pa) of every solid run among the DIRs on one plot, each curve
                  labelled by its scenario name (and the --parameter value when given).
                  File: stress_strain.png.

  maps            Maps of the particles of one field frame (fields/frame_*.vtu) of each
                  DIR: pore pressure (MPa), damage and the crack mode of each particle
                  (intact, tension, shear; platens in grey), whichever the frame holds, or
                  the point arrays named by --fields (vectors are drawn as their magnitude,
                  or as one component with NAME:x, NAME:y or NAME:z, centred on zero).
                  Axes in mm, one colour bar per map, each particle a square of the
                  scenario's particle spacing. The latest frame unless --frame STEP (the
                  step of the frame file, frame_STEP.vtu) or --time T (the frame nearest T;
                  T in s, or with a unit: "2 ms", "1 d"). A 3-D run is drawn in its middle
                  x-z layer. File: DIRNAME_maps_STEP.png.

  lines           The line samples of each DIR (lines/NAME.csv, written by
                  [[output.lines]]) against the distance along the line, one curve per
                  output time (only the one nearest --time T when given). The column is
                  --column NAME (default: the first value column, usually pressure_Pa).
                  --reference FILE adds a reference curve: a CSV or whitespace-separated
                  file of two columns, the distance in m and the value in the column's
                  unit (a header line is skipped). File: DIRNAME_line_NAME.png.

  initiation      The first crack initiation of each DIR (summary.json fracture.tips:
                  the tip whose crack started first) against a swept scenario value:
                  the nominal stress at initiation and the initiation angle, measured from
                  the flaw's outward direction. Needs --parameter KEY, a dotted key of the
                  resolved scenario such as flaws.0.water_pressure (numbers index arrays;
                  the value is read from each DIR's scenario.resolved.toml). Runs without
                  an initiation are listed and left out. File: initiation.png.

Pressures, stresses and strengths are drawn in MPa, strains in %, lengths in mm (in m for
samples longer than a metre). Only numpy, matplotlib and the standard library are needed.

Examples:

    python3 -m ehmsph.figures out/single-flaw
    python3 -m ehmsph.figures out/p05 out/p10 out/p20 --parameter flaws.0.water_pressure
    python3 -m ehmsph.figures out/five-spot --figure lines --reference finite_volumes.csv
"""

import argparse
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import outputs  # noqa: E402
from .outputs import OutputError  # noqa: E402

FIGURES = ("stress-strain", "maps", "lines", "initiation")
DEFAULT_MAP_FIELDS = ("pressure_Pa", "damage", "crack_mode")
# The colours of the simulator's own mode maps (images/damage_*.png), so both read alike.
CRACK_MODES = (("intact", "#ece4cc"), ("tension", "#1e5ad2"), ("shear", "#d22828"))
PLATEN_COLOUR = "#5a5a5a"
DPI = 130
# Squares a little wider than the spacing, so rounding leaves no hairline gaps between them.
SQUARE_OVERLAP = 1.06

_TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "min": 60.0, "h": 3600.0, "d": 86400.0}


# ---- units ---------------------------------------------------------------------------------

def parse_time(text):
    """Seconds from "2e-4", "2e-4 s", "0.2 ms" or "1 d" (the units the scenario files use)."""
    match = re.fullmatch(r"\s*([-+0-9.eE]+)\s*([a-z]*)\s*", text)
    if not match or match.group(2) not in ("", *_TIME_UNITS):
        raise argparse.ArgumentTypeError(f"not a time: '{text}' (units: s, ms, us, min, h, d)")
    try:
        value = float(match.group(1))
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a time: '{text}'") from None
    return value * _TIME_UNITS.get(match.group(2) or "s")


def value_scale(name):
    """(factor, label suffix) that turns an SI quantity named like a column into plot units."""
    if name.endswith("_Pa") or any(w in name for w in ("pressure", "strength", "cohesion",
                                                      "modulus", "stress")):
        return 1e-6, "MPa"
    if name.endswith("_m"):
        return 1.0, "m"
    return 1.0, ""


def quantity_label(name):
    """An axis label from a column or array name: "pressure_Pa" -> "pressure (MPa)",
    "osmotic_force_N_per_m3:x" -> "osmotic force x (N/m3)"."""
    name, component = split_component(name)
    factor, unit = value_scale(name)
    base = re.sub(r"_(Pa|m|m_per_s|N_per_m3|m3|J|s)$", "", name).replace("_", " ")
    if component is not None:
        base += " " + "xyz"[component]
    suffix = re.search(r"_(m_per_s|N_per_m3|m3|J|s)$", name)
    unit = unit or (suffix.group(1).replace("_per_", "/") if suffix else "")
    return f"{base} ({unit})" if unit else base


def split_component(name):
    """(array name, component index or None) of "NAME:x", "NAME:y", "NAME:z" or "NAME".

    A signed component (the horizontal seepage force, say) shows what the magnitude hides:
    which way the force points on each side of a flaw."""
    match = re.fullmatch(r"(.+):([xyz])", name)
    if not match:
        return name, None
    return match.group(1), "xyz".index(match.group(2))


def time_scale(extent_s):
    """(factor, unit) for times: us, ms or s, whichever keeps the numbers of a run readable."""
    if extent_s < 1e-3:
        return 1e6, "us"
    if extent_s < 1.0:
        return 1e3, "ms"
    return 1.0, "s"


def length_scale(extent_m):
    """(factor, unit) for lengths: mm for laboratory samples, m for field-scale ones."""
    return (1e3, "mm") if extent_m < 1.0 else (1.0, "m")


def folder_value(folder, key):
    """A value of the folder's resolved scenario; the error names the folder."""
    try:
        return outputs.scenario_value(outputs.read_scenario(folder), key)
    except OutputError as e:
        raise OutputError(f"{folder}: {e}") from None


# ---- stress-strain -------------------------------------------------------------------------

def is_solid_history(history):
    """Whether a history has the nominal strain and stress of a solid run."""
    return "strain" in history and "stress_Pa" in history and len(history["strain"]) > 0


def draw_stress_strain(ax, history, label=None, **style):
    """One nominal stress-strain curve (strain in %, stress in MPa) on ax."""
    ax.plot(history["strain"] * 100, history["stress_Pa"] * 1e-6, label=label, **style)
    ax.set_xlabel("nominal strain (%)")
    ax.set_ylabel("nominal stress (MPa)")
    ax.grid(alpha=0.3)


def run_labels(folders, summaries, parameter=None):
    """A legend label per run: the scenario name, with the parameter value or, where two
    runs share a name and no parameter tells them apart, the folder name."""
    names = [s.get("scenario", f.name) for f, s in zip(folders, summaries)]
    labels = []
    for folder, name in zip(folders, names):
        if parameter:
            value = folder_value(folder, parameter)
            labels.append(f"{name}, {parameter} = {format_parameter(parameter, value)}")
        elif names.count(name) > 1:
            labels.append(f"{name} ({folder.name})")
        else:
            labels.append(name)
    return labels


def stress_strain_figure(folders, out, parameter=None):
    """stress_strain.png: the curves of every solid run among the folders."""
    runs = [(f, outputs.read_summary(f), outputs.read_history(f)) for f in folders]
    solid = [r for r in runs if is_solid_history(r[2])]
    if not solid:
        raise OutputError("stress-strain: no solid run among the folders (history.csv has "
                          "no strain and stress_Pa columns)")
    labels = run_labels([r[0] for r in solid], [r[1] for r in solid], parameter)
    fig, ax = plt.subplots(figsize=(7, 5))
    for (_, _, history), label in zip(solid, labels):
        draw_stress_strain(ax, history, label=label, lw=1.2)
    ax.legend(fontsize=8)
    ax.set_title("nominal stress-strain curves")
    return [save(fig, out / "stress_strain.png")]


# ---- maps ----------------------------------------------------------------------------------

def scenario_spacing(folder):
    """The particle spacing (m) of the run, from its resolved scenario."""
    return float(folder_value(folder, "domain.spacing"))


def map_layer(arrays, spacing):
    """(point mask, horizontal column, vertical column) of the layer a map draws.

    2-D runs are drawn whole in x-y; 3-D runs in the x-z layer nearest their middle y, as the
    simulator's own images are."""
    points = arrays["Points"]
    if np.ptp(points[:, 2]) == 0.0:
        return np.ones(len(points), bool), 0, 1
    y = points[:, 1]
    middle = y[np.argmin(np.abs(y - 0.5 * (y.min() + y.max())))]
    return np.abs(y - middle) < 0.5 * spacing, 0, 2


def length_factor(arrays, spacing):
    """The factor from m to the map's length unit (length_scale of the layer's extent)."""
    _, h, v = map_layer(arrays, spacing)
    return length_scale(np.ptp(arrays["Points"][:, [h, v]]))


def map_values(arrays, name):
    """A scalar per point: the array itself, one component of a vector array (NAME:x, :y,
    :z), or the magnitude of a vector array."""
    name, component = split_component(name)
    if name not in arrays or name == "Points":
        have = ", ".join(k for k in arrays if k != "Points")
        raise OutputError(f"maps: the frame has no array '{name}' (it has {have})")
    values = arrays[name]
    if component is not None:
        if values.ndim != 2 or values.shape[1] != 3:
            raise OutputError(f"maps: '{name}' is not a vector; it has no component "
                              f"{'xyz'[component]}")
        return values[:, component]
    if values.ndim == 2:
        if values.shape[1] == 9:
            raise OutputError(f"maps: '{name}' is a tensor; choose a scalar or vector array")
        values = np.linalg.norm(values, axis=1)
    return values


def square_size(ax, spacing):
    """The scatter marker size (points^2) of a square one spacing wide on ax's data scale.

    Called after the layout is fixed and drawn, so the axes' data-to-display scale is final."""
    (x0, _), (x1, _) = ax.transData.transform([(0.0, 0.0), (spacing, 0.0)])
    side_points = abs(x1 - x0) * 72.0 / ax.figure.dpi
    return (SQUARE_OVERLAP * side_points) ** 2


def draw_particles(ax, arrays, spacing, name, mask=None):
    """A scatter of one point array on ax (platen particles in grey); returns the mappable
    for a colour bar. Lengths in the units of length_scale, crack mode categorical."""
    layer, h, v = map_layer(arrays, spacing)
    if mask is not None:
        layer &= mask
    points = arrays["Points"]
    factor, unit = length_factor(arrays, spacing)
    platen = arrays.get("platen", np.zeros(len(points))) > 0
    rock = layer & ~platen
    xy = points * factor
    if np.any(layer & platen):
        # One colour per square: a collection of one colour is stamped at whole pixels, which
        # leaves gaps between squares a pixel or two wide.
        count = int(np.sum(layer & platen))
        ax.scatter(xy[layer & platen, h], xy[layer & platen, v], s=1, marker="s",
                   c=[PLATEN_COLOUR] * count, linewidths=0)
    values = map_values(arrays, name)[rock]
    if name == "crack_mode":
        cmap = mcolors.ListedColormap([c for _, c in CRACK_MODES])
        norm = mcolors.BoundaryNorm([-0.5, 0.5, 1.5, 2.5], cmap.N)
        mappable = ax.scatter(xy[rock, h], xy[rock, v], c=values, cmap=cmap, norm=norm, s=1,
                              marker="s", linewidths=0)
    else:
        scale, _ = value_scale(split_component(name)[0])
        cmap, limits = map_colours(name, values * scale)
        mappable = ax.scatter(xy[rock, h], xy[rock, v], c=values * scale, cmap=cmap, s=1,
                              marker="s", linewidths=0, vmin=limits[0], vmax=limits[1])
    ax.set_aspect("equal")
    ax.set_xlabel(f"{'xyz'[h]} ({unit})")
    ax.set_ylabel(f"{'xyz'[v]} ({unit})")
    ax.set_title(quantity_label(name) if name != "crack_mode" else "crack mode", fontsize=9)
    ax.margins(0.02)
    return mappable


def map_colours(name, values):
    """(colour map, (low, high) limits) of a map: damage on its fixed 0-1 scale, a vector
    component on a diverging scale centred on zero (so the sign reads at a glance), anything
    else on viridis over its range."""
    if name == "damage":
        return "inferno_r", (0.0, 1.0)
    if split_component(name)[1] is not None:
        largest = float(np.max(np.abs(values), initial=0.0)) or 1.0
        return "RdBu_r", (-largest, largest)
    return "viridis", (None, None)


def add_colour_bar(fig, ax, mappable, name):
    """A colour bar beside ax; the crack mode's names its categories."""
    if name == "crack_mode":
        bar = fig.colorbar(mappable, ax=ax, ticks=[0, 1, 2], shrink=0.8)
        bar.ax.set_yticklabels([n for n, _ in CRACK_MODES])
    else:
        bar = fig.colorbar(mappable, ax=ax, shrink=0.8)
        bar.set_label(quantity_label(name))
    return bar


def fit_particle_squares(fig, axes, spacing, scale_factor):
    """Sets every scatter's markers to squares one particle spacing wide on its axes.

    The squares are drawn without antialiasing: slightly wider than the spacing, they cover
    every pixel, while antialiased edges of squares a few pixels wide blend with the
    background between them into a grid of faint lines."""
    fig.canvas.draw()
    for ax in axes:
        size = square_size(ax, spacing * scale_factor)
        for collection in ax.collections:
            collection.set_sizes([size])
            collection.set_snap(False)  # snapped squares round to whole pixels and leave gaps
            collection.set_antialiased(False)


def map_fields(arrays, requested):
    """The arrays to map: those requested, or the default ones the frame holds."""
    if requested:
        return list(requested)
    names = [n for n in DEFAULT_MAP_FIELDS if n in arrays]
    if not names:
        raise OutputError("maps: the frame has none of " + ", ".join(DEFAULT_MAP_FIELDS)
                          + "; name arrays with --fields")
    return names


def maps_figure(folder, out, step=None, time=None, fields=None):
    """DIRNAME_maps_STEP.png: the maps of one frame of one run."""
    frame, arrays = outputs.read_frame(folder, step, time)
    spacing = scenario_spacing(folder)
    names = map_fields(arrays, fields)
    for name in names:
        map_values(arrays, name)  # fail before drawing anything
    points = arrays["Points"]
    _, h, v = map_layer(arrays, spacing)
    width, height = np.ptp(points[:, h]), np.ptp(points[:, v])
    panel_height = 5.0
    panel_width = min(max(panel_height * width / max(height, 1e-30), 1.5), 8.0) + 1.6
    fig, axes = plt.subplots(1, len(names), figsize=(panel_width * len(names), panel_height + 0.9),
                             squeeze=False)
    axes = list(axes[0])
    for ax, name in zip(axes, names):
        add_colour_bar(fig, ax, draw_particles(ax, arrays, spacing, name), name)
    label = f"step {frame.step}" if frame.step is not None else frame.path.stem
    steady = " (steady)" if frame.steady else ""
    fig.suptitle(f"{folder.name}: {label}, t = {frame.time:.6g} s{steady}", fontsize=10)
    fig.subplots_adjust(left=0.08, right=0.95, bottom=0.1, top=0.88, wspace=0.45)
    fit_particle_squares(fig, axes, spacing, length_factor(arrays, spacing)[0])
    stem = f"{folder.name}_maps_{frame.step:06d}" if frame.step is not None else \
        f"{folder.name}_maps_{frame.path.stem}"
    return [save(fig, out / f"{stem}.png")]


# ---- lines ---------------------------------------------------------------------------------

POSITION_COLUMNS = {"time_s", "distance_m", "x_m", "y_m", "z_m", "steady"}


def line_value_column(columns, requested):
    """The column a line figure draws: the requested one, or the first value column."""
    if requested:
        if requested not in columns:
            raise OutputError(f"lines: no column '{requested}' (the columns are "
                              + ", ".join(columns) + ")")
        return requested
    for name in columns:
        if name not in POSITION_COLUMNS:
            return name
    raise OutputError("lines: the line has no value columns")


def read_reference(path):
    """A reference curve: (distance, value) arrays from a two-column text file."""
    rows = []
    try:
        with open(path) as f:
            for number, text in enumerate(f, 1):
                parts = [p for p in re.split(r"[,\s;]+", text.strip()) if p]
                if not parts or parts[0].startswith("#"):
                    continue
                try:
                    rows.append((float(parts[0]), float(parts[1])))
                except (ValueError, IndexError):
                    if rows or number > 1:
                        raise OutputError(f"{path}: line {number} is not two numbers") from None
    except OSError as e:
        raise OutputError(f"{path}: {e}") from e
    if not rows:
        raise OutputError(f"{path}: no rows of two numbers")
    data = np.array(rows)
    return data[:, 0], data[:, 1]


def block_label(time, steady):
    """The legend label of one output time of a line."""
    if steady:
        return "steady"
    return f"t = {time:.4g} s"


def draw_line_samples(ax, blocks, column, time=None):
    """The samples of one line (one curve per output time, or the one nearest time)."""
    if time is not None:
        blocks = [min(blocks, key=lambda b: abs(b[0] - time))]
    extent = max(float(np.max(b[2]["distance_m"], initial=0.0)) for b in blocks)
    factor, unit = length_scale(extent)
    scale, _ = value_scale(column)
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(blocks)))
    for (t, steady, columns), colour in zip(blocks, colours):
        ax.plot(columns["distance_m"] * factor, columns[column] * scale, color=colour, lw=1.2,
                label=block_label(t, steady))
    ax.set_xlabel(f"distance along the line ({unit})")
    ax.set_ylabel(quantity_label(column))
    ax.grid(alpha=0.3)
    return factor, scale


def draw_histories(ax, series, column):
    """One curve of a column against time per (label, columns) pair, such as the probes of a
    run (probes/NAME.csv read with outputs.read_csv_columns): time in us, ms or s by the
    longest series, the value in plot units, colours along viridis in the given order."""
    extent = max((float(np.max(c["time_s"], initial=0.0)) for _, c in series), default=0.0)
    factor, unit = time_scale(extent)
    scale, _ = value_scale(column)
    colours = plt.cm.viridis(np.linspace(0.0, 1.0, max(len(series), 1)))
    for (label, columns), colour in zip(series, colours):
        if column not in columns:
            raise OutputError(f"histories: '{label}' has no column '{column}'")
        ax.plot(columns["time_s"] * factor, columns[column] * scale, color=colour, lw=0.8,
                label=label)
    ax.set_xlabel(f"time ({unit})")
    ax.set_ylabel(quantity_label(column))
    ax.grid(alpha=0.3)


def lines_figure(folder, out, column=None, reference=None, time=None):
    """DIRNAME_line_NAME.png for each line of one run."""
    files = outputs.line_files(folder)
    if not files:
        raise OutputError(f"{folder}: no line samples (lines/*.csv; the scenario has no "
                          "[[output.lines]])")
    ref = read_reference(reference) if reference else None
    written = []
    for path in files:
        blocks = outputs.read_line(path)
        if not blocks:
            raise OutputError(f"{path}: no samples")
        name = line_value_column(blocks[0][2], column)
        fig, ax = plt.subplots(figsize=(7, 4.5))
        factor, scale = draw_line_samples(ax, blocks, name, time)
        if ref is not None:
            ax.plot(ref[0] * factor, ref[1] * scale, "k--", lw=1.2,
                    label=f"reference ({Path(reference).name})")
        ax.legend(fontsize=8)
        ax.set_title(f"{folder.name}: line {path.stem}", fontsize=10)
        written.append(save(fig, out / f"{folder.name}_line_{path.stem}.png"))
    return written


# ---- initiation against a parameter --------------------------------------------------------

def format_parameter(key, value):
    """A swept value as the plots show it (pressures in MPa)."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        factor, unit = value_scale(key.split(".")[-1])
        return f"{value * factor:g} {unit}".strip()
    return str(value)


def initiation_table(folders, parameter):
    """(parameter value, stress Pa, angle deg, folder) of each run with an initiation, and the
    folders without one."""
    rows, missing = [], []
    for folder in folders:
        value = folder_value(folder, parameter)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise OutputError(f"initiation: {parameter} = {value!r} in {folder} is not a number")
        first = outputs.first_initiation(outputs.read_summary(folder))
        if first is None:
            missing.append(folder)
            continue
        initiation, tip = first
        angle = tip.get("initiation_angle_deg")
        rows.append((float(value), initiation["nominal_stress_Pa"],
                     np.nan if angle is None else angle, folder))
    return sorted(rows, key=lambda r: r[0]), missing


def draw_initiation(axes, rows, parameter):
    """Initiation stress (MPa) and angle (deg) against the parameter on two axes."""
    factor, unit = value_scale(parameter.split(".")[-1])
    x = np.array([r[0] for r in rows]) * factor
    axes[0].plot(x, [r[1] * 1e-6 for r in rows], "o-", color="tab:blue")
    axes[0].set_ylabel("nominal stress at initiation (MPa)")
    axes[1].plot(x, [r[2] for r in rows], "s-", color="tab:red")
    axes[1].set_ylabel("initiation angle (deg)")
    axes[1].set_xlabel(f"{parameter} ({unit})" if unit else parameter)
    for ax in axes:
        ax.grid(alpha=0.3)


def initiation_figure(folders, out, parameter):
    """initiation.png: first crack initiation stress and angle against the parameter."""
    if not parameter:
        raise OutputError("initiation: give the swept scenario key with --parameter KEY")
    rows, missing = initiation_table(folders, parameter)
    for folder in missing:
        print(f"{folder}: no crack initiation, left out", file=sys.stderr)
    if not rows:
        raise OutputError("initiation: no run among the folders has a crack initiation")
    fig, axes = plt.subplots(2, 1, figsize=(6.5, 6.5), sharex=True)
    draw_initiation(axes, rows, parameter)
    axes[0].set_title("first crack initiation (the tip whose crack started first)", fontsize=10)
    fig.tight_layout()
    return [save(fig, out / "initiation.png")]


# ---- command line --------------------------------------------------------------------------

def save(fig, path):
    """Writes the figure as a PNG, closes it and returns the path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def available_figures(folders, args):
    """The figures the folders hold data for (the default when no --figure is given)."""
    names = []
    if any(is_solid_history(outputs.read_history(f)) for f in folders
           if (f / "history.csv").is_file()):
        names.append("stress-strain")
    if any((f / "fields.pvd").is_file() for f in folders):
        names.append("maps")
    if any(outputs.line_files(f) for f in folders):
        names.append("lines")
    if args.parameter:
        names.append("initiation")
    return names


def draw(name, folders, out, args):
    """Draws one figure kind; returns the paths written."""
    if name == "stress-strain":
        return stress_strain_figure(folders, out, args.parameter)
    if name == "initiation":
        return initiation_figure(folders, out, args.parameter)
    explicit = name in (args.figure or ())
    written = []
    for folder in folders:
        if name == "maps" and (explicit or (folder / "fields.pvd").is_file()):
            written += maps_figure(folder, out, args.frame, args.time, args.fields)
        if name == "lines" and (explicit or outputs.line_files(folder)):
            written += lines_figure(folder, out, args.column, args.reference, args.time)
    return written


def parser():
    p = argparse.ArgumentParser(
        prog="python3 -m ehmsph.figures",
        description="Figures (PNG) from the output folders of `ehmsph run`.")
    p.add_argument("folders", nargs="+", metavar="DIR", help="output folders of ehmsph run")
    p.add_argument("--figure", action="append", choices=FIGURES,
                   help="draw this figure (repeatable; default: all the folders hold data for)")
    p.add_argument("--out", type=Path, help="folder for the PNGs (default: DIR/images of the "
                   "first DIR)")
    when = p.add_mutually_exclusive_group()
    when.add_argument("--frame", type=int, metavar="STEP",
                      help="maps: the frame of this step (fields/frame_STEP.vtu)")
    when.add_argument("--time", type=parse_time, metavar="T",
                      help="maps and lines: the output time nearest T (s, or with a unit)")
    p.add_argument("--fields", nargs="+", metavar="NAME",
                   help="maps: these point arrays (default: pressure_Pa damage crack_mode)")
    p.add_argument("--column", help="lines: the column to draw (default: the first value "
                   "column)")
    p.add_argument("--reference", type=Path, metavar="FILE",
                   help="lines: a reference curve (two columns: distance m, value)")
    p.add_argument("--parameter", metavar="KEY",
                   help="a swept scenario key (flaws.0.water_pressure): the initiation "
                   "figure's abscissa and the stress-strain legend")
    return p


def main(argv=None):
    """Draws the figures; returns the exit status (0, or 1 with a message on stderr)."""
    args = parser().parse_args(argv)
    try:
        folders = [outputs.output_folder(f) for f in args.folders]
        out = args.out or folders[0] / "images"
        names = args.figure or available_figures(folders, args)
        if not names:
            raise OutputError("nothing to draw: the folders have no solid history, field "
                              "frames or line samples")
        for name in dict.fromkeys(names):
            for path in draw(name, folders, out, args):
                print(path)
    except OutputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
