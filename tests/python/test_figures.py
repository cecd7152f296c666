"""Tests of the output readers (ehmsph.outputs) and the figures command (ehmsph.figures).

Small runs of the examples are made with the CLI (EHMSPH_CLI, default build/release/ehmsph
under the repository root), coarse and short so each takes a few seconds, and shared by
the tests of this module. Run with: python3 -m pytest tests/python
"""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
# After any entries of PYTHONPATH, so an installed or built package is found first.
sys.path.append(str(ROOT / "python"))

from ehmsph import outputs  # noqa: E402

CLI = Path(os.environ.get("EHMSPH_CLI", ROOT / "build" / "release" / "ehmsph"))
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

# Coarse flaw samples: 28 x 56 particles; the 4 MPa tensile strength of the dry example
# makes the wet one crack within a few hundred steps.
FLAW_RUN = ["--set", "domain.spacing=2.5 mm", "--set", "time.steps=800",
            "--set", "output.every=400", "--set", "material.tensile_strength=4 MPa"]
# The five-spot at 8 m (50 x 50 particles) with its diagonal line and five output times.
SEEPAGE_RUN = ["--set", "domain.spacing=8 m"]
WATER_PRESSURES = ("0.5 MPa", "3 MPa")


def run_example(example, out, *overrides):
    """Runs examples/EXAMPLE.toml into out; returns out."""
    if not (CLI.is_file() and os.access(CLI, os.X_OK)):
        pytest.fail(f"no ehmsph CLI at {CLI} (set EHMSPH_CLI)")
    command = [str(CLI), "run", str(ROOT / "examples" / f"{example}.toml"), "--out", str(out),
               "--quiet", *overrides]
    subprocess.run(command, check=True, timeout=120)
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The output folders: a dry flaw, two wet flaws (a water-pressure sweep), a seepage run."""
    base = tmp_path_factory.mktemp("runs")
    folders = {"dry": run_example("single_flaw_dry", base / "dry", *FLAW_RUN)}
    for k, p in enumerate(WATER_PRESSURES):
        folders[f"wet{k}"] = run_example("single_flaw", base / f"wet{k}", *FLAW_RUN,
                                         "--set", f"flaws.0.water_pressure={p}")
    folders["seepage"] = run_example("five_spot", base / "seepage", *SEEPAGE_RUN)
    return folders


def figures(*args):
    """Runs python3 -m ehmsph.figures ARGS; returns the completed process."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        p for p in (env.get("PYTHONPATH"), str(ROOT / "python")) if p)
    return subprocess.run([sys.executable, "-m", "ehmsph.figures", *map(str, args)],
                          capture_output=True, text=True, env=env, timeout=300)


def written_pngs(process):
    """The paths the command printed, each checked to be a nonempty PNG."""
    assert process.returncode == 0, process.stderr
    paths = [Path(line) for line in process.stdout.splitlines() if line.strip()]
    assert paths, "the command printed no paths"
    for path in paths:
        assert path.suffix == ".png"
        data = path.read_bytes()
        assert data.startswith(PNG_SIGNATURE) and len(data) > 1000, path
    return paths


# ---- readers -------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["dry", "wet0", "seepage"])
def test_every_frame_has_one_value_per_particle(runs, name):
    folder = runs[name]
    summary = outputs.read_summary(folder)
    frames = outputs.read_frame_list(folder)
    assert len(frames) == summary["output_frames"]
    for frame in frames:
        arrays = outputs.read_vtu(frame.path)
        n = summary["particles"]
        assert arrays["Points"].shape == (n, 3)
        for array in arrays.values():
            assert array.shape[0] == n and np.all(np.isfinite(array))


@pytest.mark.parametrize("name", ["dry", "wet0"])
def test_solid_frames_tell_rock_from_platens_and_hold_the_crack_arrays(runs, name):
    summary = outputs.read_summary(runs[name])
    _, arrays = outputs.read_frame(runs[name])
    assert arrays["stress_Pa"].shape == (summary["particles"], 9)
    assert arrays["displacement_m"].shape == (summary["particles"], 3)
    assert np.count_nonzero(arrays["platen"] == 0) == summary["rock_particles"]
    assert np.count_nonzero(arrays["platen"] > 0) == summary["platen_particles"]
    assert set(np.unique(arrays["crack_mode"])) <= {0.0, 1.0, 2.0}
    assert np.all((arrays["damage"] >= 0) & (arrays["damage"] <= 1))
    if name == "wet0":
        assert arrays["pressure_Pa"].shape == (summary["particles"],)


@pytest.mark.parametrize("name", ["dry", "seepage"])
def test_initial_positions_span_the_domain_box(runs, name):
    scenario = outputs.read_scenario(runs[name])
    lo, hi = (np.array(c) for c in scenario["domain"]["box"])
    spacing = scenario["domain"]["spacing"]
    arrays = outputs.read_vtu(outputs.read_frame_list(runs[name])[0].path)
    rock = arrays["Points"][arrays.get("platen", np.zeros(len(arrays["Points"]))) == 0, :2]
    # Particle centres lie half a spacing inside the box (a box that is not a whole number
    # of spacings is trimmed by less than one).
    assert np.all(rock.min(axis=0) >= lo) and np.all(rock.max(axis=0) <= hi)
    assert np.all(rock.min(axis=0) - lo <= spacing) and np.all(hi - rock.max(axis=0) <= spacing)


def test_frames_are_chosen_by_step_time_or_latest(runs):
    frames = outputs.read_frame_list(runs["dry"])
    assert [f.step for f in frames] == [0, 400, 800]
    assert outputs.choose_frame(frames).step == 800
    assert outputs.choose_frame(frames, step=400).step == 400
    assert outputs.choose_frame(frames, time=1.1e-5).step == 0
    with pytest.raises(outputs.OutputError, match="0, 400, 800"):
        outputs.choose_frame(frames, step=123)


def test_history_has_the_nominal_curve(runs):
    history = outputs.read_history(runs["dry"])
    assert len(history["step"]) > 1
    assert history["strain"].shape == history["stress_Pa"].shape == history["step"].shape
    assert history["strain"][-1] > 0


def test_line_blocks_are_the_output_times(runs):
    scenario = outputs.read_scenario(runs["seepage"])
    line = scenario["output"]["lines"][0]
    blocks = outputs.read_line(runs["seepage"] / "lines" / f"{line['name']}.csv")
    times = [b[0] for b in blocks]
    assert times == sorted(times) and len(set(times)) == len(times) > 1
    for _, steady, columns in blocks:
        assert not steady
        assert len(columns["distance_m"]) == line["points"]
        assert "pressure_Pa" in columns


def test_scenario_keys_index_arrays(runs):
    scenario = outputs.read_scenario(runs["wet1"])
    assert outputs.scenario_value(scenario, "flaws.0.water_pressure") == 3e6
    with pytest.raises(outputs.OutputError, match="flaws.1.length"):
        outputs.scenario_value(scenario, "flaws.1.length")


def test_first_initiation_is_the_earliest_tip(runs):
    summary = outputs.read_summary(runs["wet1"])
    initiation, tip = outputs.first_initiation(summary)
    steps = [t["initiation"]["step"] for t in summary["fracture"]["tips"] if t["initiation"]]
    assert initiation["step"] == min(steps)
    assert "initiation_angle_deg" in tip


# ---- figures -------------------------------------------------------------------------------

def test_stress_strain_of_several_runs(runs, tmp_path):
    paths = written_pngs(figures(runs["dry"], runs["wet0"], runs["wet1"], "--figure",
                                 "stress-strain", "--out", tmp_path))
    assert paths == [tmp_path / "stress_strain.png"]


@pytest.mark.parametrize("choice", [[], ["--frame", "400"], ["--time", "0.05 ms"],
                                    ["--fields", "max_principal_stress_Pa", "displacement_m"]])
def test_maps_of_a_frame(runs, tmp_path, choice):
    paths = written_pngs(figures(runs["wet0"], "--figure", "maps", "--out", tmp_path, *choice))
    step = "000800" if not choice or choice[0] == "--fields" else "000400"
    assert paths == [tmp_path / f"wet0_maps_{step}.png"]


def test_lines_against_a_reference(runs, tmp_path):
    reference = tmp_path / "reference.csv"
    reference.write_text("distance_m,pressure_Pa\n0,8e6\n282.8,-8e6\n565.7,8e6\n")
    paths = written_pngs(figures(runs["seepage"], "--figure", "lines", "--reference",
                                 reference, "--out", tmp_path))
    assert paths == [tmp_path / "seepage_line_diagonal.png"]


def test_initiation_against_the_water_pressure(runs, tmp_path):
    paths = written_pngs(figures(runs["wet0"], runs["wet1"], "--parameter",
                                 "flaws.0.water_pressure", "--figure", "initiation",
                                 "--out", tmp_path))
    assert paths == [tmp_path / "initiation.png"]


def test_default_figures_go_to_the_first_runs_images(runs):
    # A seepage run has no stress-strain curve, so the default is its maps and its lines.
    paths = written_pngs(figures(runs["seepage"]))
    last_step = outputs.read_frame_list(runs["seepage"])[-1].step
    assert paths == [runs["seepage"] / "images" / f"seepage_maps_{last_step:06d}.png",
                     runs["seepage"] / "images" / "seepage_line_diagonal.png"]


@pytest.mark.parametrize("case", ["missing", "not_a_run", "no_lines", "bad_step", "bad_key"])
def test_bad_input_gives_a_message_and_a_failure(runs, tmp_path, case):
    args = {
        "missing": [tmp_path / "nowhere"],
        "not_a_run": [tmp_path],
        "no_lines": [runs["dry"], "--figure", "lines"],
        "bad_step": [runs["dry"], "--figure", "maps", "--frame", "123"],
        "bad_key": [runs["wet0"], "--figure", "initiation", "--parameter", "flaws.0.nothing"],
    }[case]
    expected = {"missing": "no such folder", "not_a_run": "not an ehmsph output folder",
                "no_lines": "no line samples", "bad_step": "no frame at step 123",
                "bad_key": "no 'nothing'"}[case]
    process = figures(*args, "--out", tmp_path / "images")
    assert process.returncode != 0
    assert expected in process.stderr and "Traceback" not in process.stderr
    assert not (tmp_path / "images").exists()
