"""The frames of a distributed run against those of the one-rank run of the same scenario.

    python3 frames_match.py SOURCE ONE DIST PIECES [RTOL]

ONE and DIST are output folders; PIECES the piece counts a frame of DIST may have ("2", or
"2,3" for a run killed on 2 ranks and resumed on 3; "1": DIST is a one-rank run too; "2,1"
resumed on one). Checks that both fields.pvd list the same times in the same order, that
each frame of DIST is a .pvtu of an allowed number of non-empty pieces (or, where 1 is
allowed, a .vtu) named like the one-rank .vtu, and that its
pieces, joined in the one-rank order by their particle_id, hold the one-rank frame's arrays
bit for bit; with RTOL (implicit seepage, whose parallel multigrid is not invariant to the
rank count), floating-point arrays within RTOL times the array's largest magnitude instead.
The frames are read with the readers users have (python/ehmsph/outputs.py, which needs numpy
only). Prints what differs and exits 1, or exits 0 silently.
"""

import importlib.util
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

source, one, dist, pieces = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]), sys.argv[4]
spec = importlib.util.spec_from_file_location("outputs", source / "python/ehmsph/outputs.py")
outputs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(outputs)
allowed = {int(n) for n in pieces.split(",")}
rtol = float(sys.argv[5]) if len(sys.argv) > 5 else None


def differ(x, y):
    if x.dtype != y.dtype or x.shape != y.shape:
        return True
    if rtol is None or x.dtype.kind != "f":
        return x.tobytes() != y.tobytes()
    if not x.size:
        return False
    # Written as "not within", so that a NaN on either side is a difference.
    return not bool((np.abs(x - y) <= rtol * np.abs(x).max()).all())


if not (one / "fields.pvd").exists() and not (dist / "fields.pvd").exists():
    sys.exit(0)  # neither run wrote frames
problems = []
frames_one = outputs.read_frame_list(one)
frames_dist = outputs.read_frame_list(dist)
if [(f.time, f.steady) for f in frames_one] != [(f.time, f.steady) for f in frames_dist]:
    problems.append(f"fields.pvd: times {[f.time for f in frames_one]} against "
                    f"{[f.time for f in frames_dist]}")
for a, b in zip(frames_one, frames_dist):
    # A frame of one rank is a .vtu (a run resumed on one rank: "2,1"), of more a .pvtu.
    one_rank = allowed == {1} or (b.path.suffix == ".vtu" and 1 in allowed)
    if a.path.suffix != ".vtu" or b.path.suffix != (".vtu" if one_rank else ".pvtu") or \
            a.path.stem != b.path.stem:
        problems.append(f"{b.path.name}: not the {'.vtu' if allowed == {1} else '.pvtu'} of "
                        f"{a.path.name}")
        continue
    sizes = [len(outputs.read_vtu(b.path.parent / piece.get("Source"))["Points"])
             for piece in ET.parse(b.path).getroot().iter("Piece")] if not one_rank else [1]
    if len(sizes) not in allowed or min(sizes) == 0:
        problems.append(f"{b.path.name}: pieces of {sizes} particles, expected {pieces} "
                        "non-empty ones")
    x, y = outputs.read_vtu(a.path), outputs.read_vtu(b.path)
    if x.keys() != y.keys():
        problems.append(f"{b.path.name}: arrays {sorted(y)} against {sorted(x)}")
        continue
    bad = [k for k in x if differ(x[k], y[k])]
    if bad:
        problems.append(f"{b.path.name}: {', '.join(bad)} differ from {a.path.name}")
if problems:
    print("; ".join(problems[:5]))
    sys.exit(1)
