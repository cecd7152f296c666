"""Readers of an output folder that `ehmsph run` writes.

They need numpy and the standard library only, so figures and checks can be made from a
folder alone, on a machine without the simulator. The folder holds:

    summary.json              counts, strengths, the crack analysis (fracture.tips)
    history.csv               one row per logged step
    scenario.resolved.toml    every scenario value after defaults and overrides, in SI units
    fields.pvd                the frame list (ParaView collection) of fields/frame_*.vtu
                              (a distributed run: fields/frame_*.pvtu, one piece per rank)
    lines/NAME.csv            line samples, one block of rows per output time
    probes/NAME.csv           stress histories at points

Every reader raises OutputError with a message that names the file, so a command-line tool
can print it as it is.
"""

import csv
import json
import math
import re
import tomllib
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np


class OutputError(Exception):
    """A folder or file that is not what `ehmsph run` writes."""


@dataclass(frozen=True)
class FrameEntry:
    """One frame of fields.pvd: its time, its VTU file and whether it is a steady result."""

    time: float
    path: Path
    steady: bool

    @property
    def step(self):
        """The step in the file name (frame_003000.vtu or .pvtu: 3000); None for other names."""
        match = re.search(r"(\d+)\.p?vtu$", self.path.name)
        return int(match.group(1)) if match else None


def output_folder(path):
    """The folder as a Path, checked to be an output folder (it has summary.json).

    A run writes summary.json when it ends, failed or not, so its absence means the path is
    not a finished run's folder, the mistake a user makes most often."""
    folder = Path(path)
    if not folder.is_dir():
        raise OutputError(f"{folder}: no such folder")
    if not (folder / "summary.json").is_file():
        raise OutputError(f"{folder}: not an ehmsph output folder (it has no summary.json)")
    return folder


def read_summary(folder):
    """summary.json as a dict."""
    path = Path(folder) / "summary.json"
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        raise OutputError(f"{path}: {e}") from e


def read_scenario(folder):
    """scenario.resolved.toml as a dict (every value in SI units)."""
    path = Path(folder) / "scenario.resolved.toml"
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise OutputError(f"{path}: {e}") from e


def scenario_value(scenario, key):
    """The value at a dotted key such as "flaws.0.water_pressure" (numbers index arrays)."""
    value = scenario
    for part in key.split("."):
        if isinstance(value, list) and part.isdigit() and int(part) < len(value):
            value = value[int(part)]
        elif isinstance(value, dict) and part in value:
            value = value[part]
        else:
            raise OutputError(f"scenario key '{key}': no '{part}' in the resolved scenario")
    return value


def read_csv_columns(path):
    """A CSV file with a header row as a dict of float arrays keyed by column name.

    Text columns (the mode of cracks.csv) become NaN, so every column has the same length."""
    path = Path(path)
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise OutputError(f"{path}: {e}") from e
    if not rows:
        raise OutputError(f"{path}: empty file (no header row)")
    header, body = rows[0], [r for r in rows[1:] if r]
    for k, row in enumerate(body):
        if len(row) != len(header):
            raise OutputError(f"{path}: row {k + 2} has {len(row)} values, the header "
                              f"{len(header)}")
    return {name: np.array([_number(r[c]) for r in body], dtype=float)
            for c, name in enumerate(header)}


def _number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_history(folder):
    """history.csv as a dict of float arrays keyed by column (strain, stress_Pa, ...)."""
    return read_csv_columns(Path(folder) / "history.csv")


def read_frame_list(folder):
    """The frames of fields.pvd in the order written (time increasing)."""
    folder = Path(folder)
    path = folder / "fields.pvd"
    if not path.is_file():
        raise OutputError(f"{folder}: no field frames (no fields.pvd; output.fields empty?)")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise OutputError(f"{path}: {e}") from e
    return [FrameEntry(float(d.get("timestep")), folder / d.get("file"), d.get("name") == "steady")
            for d in root.iter("DataSet")]


def choose_frame(frames, step=None, time=None):
    """The frame with this step, else the one nearest this time, else the latest."""
    if not frames:
        raise OutputError("the run wrote no field frames")
    if step is not None:
        for frame in frames:
            if frame.step == step:
                return frame
        steps = ", ".join(str(f.step) for f in frames)
        raise OutputError(f"no frame at step {step}; the frames are at steps {steps}")
    if time is not None:
        return min(frames, key=lambda f: abs(f.time - time))
    return frames[-1]


_VTK_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4",
              "UInt64": "<u8", "UInt8": "u1"}
_APPENDED_TAG = b"<AppendedData"


def read_vtu(path):
    """The point arrays of a frame: a dict name -> array, "Points" the (n, 3) positions.

    Reads the one layout the simulator writes (VTK XML UnstructuredGrid, little-endian, every
    array in one raw appended block, each preceded by a UInt64 byte count): a general VTK
    reader is not needed and is not installed everywhere. Arrays of one component are 1-D,
    others (n, components). Cell arrays (one vertex per point) are left out. A distributed
    run's frame (.pvtu) is read as its pieces joined in the one-rank order (read_pvtu)."""
    path = Path(path)
    if path.suffix == ".pvtu":
        return read_pvtu(path)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise OutputError(f"{path}: {e}") from e
    header, block = _split_appended(path, data)
    piece = header.find("UnstructuredGrid/Piece")
    if piece is None:
        raise OutputError(f"{path}: no UnstructuredGrid Piece")
    n = int(piece.get("NumberOfPoints"))
    arrays = {}
    for section in ("PointData", "Points"):
        for element in piece.iterfind(f"{section}/DataArray"):
            arrays[element.get("Name")] = _appended_array(path, element, block, n)
    if "Points" not in arrays:
        raise OutputError(f"{path}: no Points")
    return arrays


def read_pvtu(path):
    """A distributed run's frame: the arrays of its pieces (one per rank) joined and put in
    the one-rank order by their "particle_id", which is then left out, so the result is the
    one-rank frame's read_vtu. Raises OutputError unless the ids are 0..n-1, once each."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise OutputError(f"{path}: {e}") from e
    sources = [piece.get("Source") for piece in root.iter("Piece")]
    if not sources or None in sources:
        raise OutputError(f"{path}: no pieces (Piece elements with a Source)")
    pieces = [read_vtu(path.parent / source) for source in sources]
    names = [name for name in pieces[0] if name != "particle_id"]
    for source, piece in zip(sources, pieces):
        if "particle_id" not in piece or set(piece) - {"particle_id"} != set(names):
            raise OutputError(f"{path}: piece {source} does not have the first piece's arrays "
                              "and a particle_id")
    ids = np.concatenate([piece["particle_id"] for piece in pieces])
    order = np.argsort(ids, kind="stable")
    if not np.array_equal(ids[order], np.arange(ids.size)):
        raise OutputError(f"{path}: the pieces' particle_id are not 0..{ids.size - 1} once each")
    return {name: np.concatenate([piece[name] for piece in pieces])[order] for name in names}


def _split_appended(path, data):
    """The XML header (parsed, closed where the binary block starts) and the raw block."""
    tag = data.find(_APPENDED_TAG)
    start = data.find(b"_", tag) + 1 if tag >= 0 else 0
    if tag < 0 or start == 0:
        raise OutputError(f"{path}: no raw AppendedData block")
    if b'encoding="raw"' not in data[tag:start]:
        raise OutputError(f"{path}: the appended data is not raw")
    text = data[:tag].decode("utf-8") + "</VTKFile>"
    try:
        header = ET.fromstring(text)
    except ET.ParseError as e:
        raise OutputError(f"{path}: {e}") from e
    if header.get("byte_order") != "LittleEndian" or header.get("header_type") != "UInt64":
        raise OutputError(f"{path}: expected little-endian data with UInt64 headers")
    return header, memoryview(data)[start:]


def _appended_array(path, element, block, n):
    name, kind = element.get("Name"), element.get("type")
    if kind not in _VTK_TYPES:
        raise OutputError(f"{path}: array '{name}' has unsupported type {kind}")
    offset = int(element.get("offset"))
    components = int(element.get("NumberOfComponents", "1"))
    if offset + 8 > len(block):
        raise OutputError(f"{path}: array '{name}' lies past the end of the file")
    size = int(np.frombuffer(block, "<u8", 1, offset)[0])
    dtype = np.dtype(_VTK_TYPES[kind])
    if size != n * components * dtype.itemsize or offset + 8 + size > len(block):
        raise OutputError(f"{path}: array '{name}' has {size} bytes, expected {n} points x "
                          f"{components} components")
    values = np.frombuffer(block, dtype, n * components, offset + 8).astype(dtype.newbyteorder("="))
    return values if components == 1 else values.reshape(n, components)


def read_frame(folder, step=None, time=None):
    """(the chosen FrameEntry, its arrays): the latest frame unless a step or time is given."""
    frame = choose_frame(read_frame_list(folder), step, time)
    return frame, read_vtu(frame.path)


def line_files(folder):
    """The line CSV files of a run (lines/*.csv), by name."""
    return sorted((Path(folder) / "lines").glob("*.csv"))


def read_line(path):
    """A line CSV as a list of (time, steady, columns) blocks, one per output time.

    A run appends one block of rows per output time to the same file; a steady run writes
    both its blocks at t = 0 and tells them apart by its last column, steady."""
    columns = read_csv_columns(path)
    if "time_s" not in columns:
        raise OutputError(f"{path}: no time_s column")
    times = columns["time_s"]
    steady = columns.get("steady", np.zeros_like(times))
    keys = np.stack([times, steady], axis=1)
    blocks = []
    start = 0
    for k in range(1, len(times) + 1):
        if k == len(times) or not np.array_equal(keys[k], keys[start]):
            blocks.append((float(times[start]), bool(steady[start]),
                           {c: v[start:k] for c, v in columns.items()}))
            start = k
    return blocks


def first_initiation(summary):
    """(initiation record, tip record) of the tip whose crack started first, or None.

    The crack analysis (summary.json fracture.tips) records per flaw tip the first break
    that grows from it (initiation: step, nominal_stress_Pa, mode, ...) and the angle of that
    crack from the flaw's outward direction (initiation_angle_deg)."""
    tips = summary.get("fracture", {}).get("tips", [])
    started = [t for t in tips if t.get("initiation")]
    if not started:
        return None
    tip = min(started, key=lambda t: (t["initiation"]["step"], t["flaw"], t["end"]))
    return tip["initiation"], tip
