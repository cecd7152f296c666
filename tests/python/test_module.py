"""Tests of the Python module (ehmsph): the same engine as the command line.

The command line binary is EHMSPH_CLI (default build/release/ehmsph under the repository root);
the module is found on PYTHONPATH (<build dir>/python). The scenario is the consolidation
example (160 rock particles, coupled), cut short with --set so a run takes about a second.
Run with: PYTHONPATH=build/release/python python3 -m pytest tests/python
"""

import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import ehmsph

ROOT = Path(__file__).resolve().parents[2]
CLI = Path(os.environ.get("EHMSPH_CLI", ROOT / "build" / "release" / "ehmsph"))
EXAMPLE = str(ROOT / "examples" / "consolidation.toml")
SHORT = {"time.end_time": "4e-4 s", "output.every": "1e-4 s"}
TIMINGS = {"wall_seconds", "setup_seconds", "time_loop_seconds", "particle_steps_per_second",
           "seconds"}


def cli(*args, check=True):
    if not (CLI.is_file() and os.access(CLI, os.X_OK)):
        pytest.fail(f"no ehmsph CLI at {CLI} (set EHMSPH_CLI)")
    return subprocess.run([str(CLI), *args], capture_output=True, text=True, check=check,
                          timeout=300)


def cli_sets(sets):
    return [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]


def without_timings(summary):
    """The summary less the clock's figures, at every level."""
    if not isinstance(summary, dict):
        return summary
    return {k: without_timings(v) for k, v in summary.items() if k not in TIMINGS}


def test_module_and_cli_write_the_same_summary_and_history(tmp_path):
    cli("run", EXAMPLE, "--out", str(tmp_path / "cli"), "--quiet", "--threads", "1",
        *cli_sets(SHORT))
    sc = ehmsph.Scenario.load(EXAMPLE, set=SHORT)
    sim = ehmsph.Simulation(sc, out=tmp_path / "py", threads=1, quiet=True)
    returned = sim.run()
    written = json.loads((tmp_path / "py" / "summary.json").read_text())
    by_cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert returned == written == sim.summary()
    assert without_timings(written) == without_timings(by_cli)
    assert written["status"] == "completed" and written["steps"] > 4000
    for name in ("history.csv", "scenario.resolved.toml", "fields.pvd"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    files = lambda d: sorted(p.relative_to(d).as_posix() for p in d.rglob("*") if p.is_file())
    assert files(tmp_path / "py") == files(tmp_path / "cli")
    h = sim.history()
    assert len(h["step"]) == len((tmp_path / "cli" / "history.csv").read_text().splitlines()) - 1


def test_step_by_step_takes_the_steps_of_a_whole_run(tmp_path):
    sc = ehmsph.Scenario.load(EXAMPLE, set=SHORT)
    whole = ehmsph.Simulation(sc, out=tmp_path / "whole", threads=1, quiet=True)
    whole.run()
    steps = ehmsph.Simulation(sc, out=tmp_path / "steps", threads=1, quiet=True)
    taken = 0
    while not steps.finished:
        taken += steps.step(1)
        if taken % 1000 == 0:
            steps.field("stress")  # reading a field between frames changes nothing
    assert taken == whole.steps
    assert ((tmp_path / "steps" / "history.csv").read_bytes()
            == (tmp_path / "whole" / "history.csv").read_bytes())
    assert np.array_equal(steps.positions(), whole.positions())


def test_fields_have_one_row_per_rock_particle_in_si_units():
    """After the load's ramp the column carries q = 1 MPa and its base is still undrained:
    the pore pressure there is p0 = q / 2 (S chosen so, examples/consolidation.toml) and the
    vertical total stress is -q, whatever the units the file was written in."""
    sc = ehmsph.Scenario.load(EXAMPLE)
    sim = ehmsph.Simulation(sc, threads=1, quiet=True)  # a temporary folder
    sim.run(until=1e-4)
    assert sim.time == pytest.approx(1e-4, rel=1e-3)
    n = sim.summary()["rock_particles"]
    x, p, s = sim.positions(), sim.field("pressure"), sim.field("stress")
    assert x.shape == (n, 3) and p.shape == (n,) and s.shape == (n, 3, 3)
    assert sim.field("displacement").shape == (n, 3) and sim.field("damage").shape == (n,)
    assert np.allclose(sim.field("pressure_Pa"), p)
    assert x[:, 1].max() == pytest.approx(0.02, abs=5e-4) and np.all(x[:, 2] == 0)
    base = x[:, 1] < 2e-3
    assert p[base].mean() == pytest.approx(0.5e6, rel=0.03)
    inner = (x[:, 1] > 2e-3) & (x[:, 1] < 18e-3)
    assert s[inner, 1, 1].mean() == pytest.approx(-1e6, rel=0.03)
    pairs, factor = sim.links()
    assert pairs.shape[1] == 2 and pairs.shape[0] == factor.shape[0] > n
    assert pairs.min() >= 0 and pairs.max() < n and np.all(pairs[:, 0] < pairs[:, 1])
    with pytest.raises(ValueError, match="no field 'porosity'"):
        sim.field("porosity")


BAD_FILE = textwrap.dedent("""\
    name = "bad"
    dimension = 2
    [domain]
    box = [["0 mm", "0 mm"], ["2 mm", "20 mm"]]
    spacing = "half a millimetre"
    """)


def test_a_bad_scenario_gives_the_command_lines_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(BAD_FILE)
    with pytest.raises(ehmsph.InputError) as e:
        ehmsph.Scenario.load(str(bad))
    by_cli = cli("check", str(bad), check=False)
    assert by_cli.returncode == 2
    assert by_cli.stderr.strip() == f"error: {e.value}"
    assert (e.value.file, e.value.line) == (str(bad), 5) and e.value.column > 0
    assert isinstance(e.value, ValueError)
    # The same mistake as an override: a dict entry and --set give one message, and the
    # message of the same mistake in the file (which names its line instead).
    with pytest.raises(ehmsph.InputError) as e:
        ehmsph.Scenario.load(EXAMPLE, set={"mechanics.damping": "fast"})
    by_cli = cli("check", EXAMPLE, "--set", "mechanics.damping=fast", check=False)
    assert by_cli.returncode == 2 and by_cli.stderr.strip() == f"error: {e.value}"
    assert e.value.file == "--set mechanics.damping=fast"
    in_file = tmp_path / "bad_damping.toml"
    text = Path(EXAMPLE).read_text()
    assert 'damping = "2.4e5 1/s"' in text
    in_file.write_text(text.replace('damping = "2.4e5 1/s"', 'damping = "fast"'))
    with pytest.raises(ehmsph.InputError) as f:
        ehmsph.Scenario.load(str(in_file))
    assert f.value.message == e.value.message and "mechanics.damping" in f.value.message
    assert f.value.line > 0 and str(f.value).startswith(f"{in_file}:{f.value.line}:")
    # Numbers, booleans and lists are read as --set reads their TOML.
    sc = ehmsph.Scenario.load(EXAMPLE, set={"mechanics.damping": 1.2e5, "output.images": True,
                                            "output.fields": ["pressure", "stress"]})
    assert "damping = 120000.0" in sc.resolved and "fields = [ 'pressure', 'stress' ]" in sc.resolved
    assert "images = true" in sc.resolved


def test_a_sweep_of_three_variants_survives_a_bad_one(tmp_path):
    rows = ehmsph.sweep(ehmsph.Scenario.load(EXAMPLE, set=SHORT),
                        {"mechanics.damping": ["2.4e5 1/s", "bogus", "1.2e5 1/s"]},
                        out=tmp_path, processes=2)
    assert len(rows) == 3
    assert [r["status"] for r in rows] == ["completed", "failed", "completed"]
    assert "mechanics.damping" in rows[1]["error"]
    assert rows[0]["steps"] > 4000 and rows[2]["steps"] > 4000
    # Less damping, another path to the settlement: the variants really differ.
    assert rows[0]["external_work_J"] != rows[2]["external_work_J"]
    table = (tmp_path / "sweep.csv").read_text().splitlines()
    assert len(table) == 4 and table[0].startswith("mechanics.damping,folder,status,error,")
    for r in (rows[0], rows[2]):
        assert json.loads(Path(r["folder"], "summary.json").read_text())["status"] == "completed"


INTERRUPTED = textwrap.dedent("""\
    import os, signal, sys
    import ehmsph
    sc = ehmsph.Scenario.load(sys.argv[1], set={"time.end_time": "4e-4 s",
                                                "output.checkpoint.every": 2000})
    sim = ehmsph.Simulation(sc, out=sys.argv[2], threads=1, quiet=True)
    def press_ctrl_c(s):
        if s.steps == 1500:
            os.kill(os.getpid(), signal.SIGINT)
    sim.run(every=500, callback=press_ctrl_c)
    """)


def test_ctrl_c_in_run_leaves_a_resumable_run(tmp_path):
    script = tmp_path / "interrupted.py"
    script.write_text(INTERRUPTED)
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, str(script), EXAMPLE, str(out)], capture_output=True,
                       text=True, timeout=300, env=os.environ)
    assert r.returncode != 0 and "KeyboardInterrupt" in r.stderr, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["steps"] == 1501
    resumed = ehmsph.Simulation.resume(str(out), threads=1, quiet=True)
    assert resumed.steps == 1501
    final = resumed.run()
    assert final["status"] == "completed" and final["resumed_from_step"] == 1501
    straight = tmp_path / "straight"
    cli("run", EXAMPLE, "--out", str(straight), "--quiet", "--threads", "1",
        "--set", "time.end_time=4e-4 s", "--set", "output.checkpoint.every=2000")
    assert (out / "history.csv").read_bytes() == (straight / "history.csv").read_bytes()


def test_checkpoint_then_resume_continues_where_it_stopped(tmp_path):
    sc = ehmsph.Scenario.load(EXAMPLE, set=SHORT)
    sim = ehmsph.Simulation(sc, out=tmp_path / "split", threads=1, quiet=True)
    sim.step(1234)
    sim.checkpoint()
    x = sim.positions()
    del sim
    again = ehmsph.Simulation.resume(str(tmp_path / "split"), quiet=True)
    assert again.steps == 1234 and np.array_equal(again.positions(), x)
    resumed = again.run()
    straight = ehmsph.Simulation(sc, out=tmp_path / "straight", threads=1, quiet=True).run()
    assert resumed.pop("resumed_from_step") == 1234
    assert without_timings(resumed) == without_timings(straight)
    assert ((tmp_path / "split" / "history.csv").read_bytes()
            == (tmp_path / "straight" / "history.csv").read_bytes())
    # Extended from the same checkpoint: only [time] may change, as with --resume --set.
    longer = ehmsph.Simulation.resume(str(tmp_path / "split"), set={"time.end_time": "5e-4 s"},
                                      quiet=True)
    assert longer.steps == 1234
    assert longer.run()["steps"] > resumed["steps"]
    with pytest.raises(ehmsph.InputError, match="only \\[time\\] may change"):
        ehmsph.Simulation.resume(str(tmp_path / "split"), set={"mechanics.damping": "1e5 1/s"})


def test_each_simulation_keeps_its_own_thread_count():
    sc = ehmsph.Scenario.load(EXAMPLE, set=SHORT)
    default = ehmsph.Simulation(sc, quiet=True)
    all_cores = default.summary()["threads"]
    one = ehmsph.Simulation(sc, threads=1, quiet=True)
    assert one.summary()["threads"] == 1
    assert default.summary()["threads"] == all_cores  # not the last one set
    assert ehmsph.Simulation(sc, quiet=True).summary()["threads"] == all_cores


SIGNAL_AFTER_THE_LAST_STEP = textwrap.dedent("""\
    import os, signal, sys
    import ehmsph
    sc = ehmsph.Scenario.load(sys.argv[1], set={"time.end_time": "4e-4 s"})
    sim = ehmsph.Simulation(sc, out=sys.argv[2], threads=1, quiet=True)
    dt = sim.summary()["mechanics"]["dt_s"]
    def press_ctrl_c(s):  # the last callback before `until`: no step follows in this call
        if s.steps == 40:
            os.kill(os.getpid(), signal.SIGINT)
    sim.run(until=40 * dt, every=20, callback=press_ctrl_c)
    print("not interrupted")
    """)


def test_a_signal_after_the_last_step_of_a_call_is_not_lost(tmp_path):
    script = tmp_path / "late.py"
    script.write_text(SIGNAL_AFTER_THE_LAST_STEP)
    r = subprocess.run([sys.executable, str(script), EXAMPLE, str(tmp_path / "run")],
                       capture_output=True, text=True, timeout=300, env=os.environ)
    assert "KeyboardInterrupt" in r.stderr and "not interrupted" not in r.stdout, r.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["steps"] == 40


def test_python_keeps_its_ctrl_c_handler_after_a_step():
    """The engine's watch restores Python's SIGINT handler with its flags (no SA_RESTART
    left behind), so Ctrl-C still interrupts a blocking call afterwards."""
    before = signal.getsignal(signal.SIGINT)
    sim = ehmsph.Simulation(ehmsph.Scenario.load(EXAMPLE, set=SHORT), threads=1, quiet=True)
    sim.step(1)
    assert signal.getsignal(signal.SIGINT) is before
    r, w = os.pipe()

    def press_ctrl_c():  # to the main thread, blocked in its read
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        time.sleep(0.2)
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(2.0)
        os.write(w, b"x")  # ends the read if the signal did not

    threading.Thread(target=press_ctrl_c, daemon=True).start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        os.read(r, 1)
    assert time.monotonic() - start < 1.5  # the signal ended the read, not the write


def test_run_in_one_call_returns_the_summary(tmp_path):
    s = ehmsph.run(EXAMPLE, out=tmp_path, set=SHORT)
    assert s["status"] == "completed"
    assert json.loads((tmp_path / "summary.json").read_text()) == s
