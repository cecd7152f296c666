"""ehmsph: hydro-mechanical fracture of rock with total-Lagrangian SPH (EHM-TLF-SPH).

A view of the same engine the ``ehmsph`` command runs: a :class:`Simulation` takes the
command's steps through the same stepper and, given an output folder, writes exactly the
files the command writes. See docs/guide.md.

    import ehmsph
    sc = ehmsph.Scenario.load("examples/single_flaw.toml", set={"flaws.0.water_pressure": "1 MPa"})
    sim = ehmsph.Simulation(sc, out="out/flaw-1MPa")
    sim.run(every=500, callback=lambda s: print(s.steps, s.field("damage").max()))
    print(sim.summary()["fracture"])

Units are SI throughout: metres, seconds, pascals, metres per second.
"""

import io
import os
import shutil
import tempfile
import weakref

import numpy as np

from . import _core
from ._core import InputError, RunError

__version__ = _core.__version__
__all__ = ["Scenario", "Simulation", "InputError", "RunError", "run", "sweep", "override_text"]


def override_text(key, value):
    """One ``--set`` assignment for a Python value, read as the command line reads it.

    Strings are passed as they are (``"1 MPa"``, ``"brookshaw"``); booleans, numbers and lists
    become TOML (lists of strings are quoted)."""
    return f"{key}={_toml_value(value)}"


def _toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_quoted(v) for v in value) + "]"
    return str(value)


def _quoted(value):
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return _toml_value(value)


class Scenario:
    """A validated scenario: a file (or TOML text) with ``--set`` overrides applied.

    Load it with :meth:`Scenario.load`; a bad scenario raises :class:`InputError` with the
    command line's message and ``.file``, ``.line``, ``.column``."""

    def __init__(self, path_or_text, set=None, source="<scenario text>"):
        self.path_or_text = str(path_or_text)
        self.set = dict(set or {})
        self.source = source  # the name of a scenario given as text, in messages
        text = self.is_text(self.path_or_text)
        overrides = [override_text(k, v) for k, v in self.set.items()]
        self._handle = _core.load(self.path_or_text, text, source, overrides)

    @classmethod
    def load(cls, path_or_text, set=None):
        """Reads a scenario file, or TOML text (a string with a newline), with overrides.

        ``set`` maps dotted keys to values: ``{"flaws.0.water_pressure": "1 MPa"}``."""
        return cls(path_or_text, set)

    @staticmethod
    def is_text(path_or_text):
        return "\n" in path_or_text

    @property
    def name(self):
        return self._handle.name

    @property
    def dimension(self):
        return self._handle.dimension

    @property
    def resolved(self):
        """Every value after defaults and overrides, in SI units (scenario.resolved.toml)."""
        return self._handle.resolved

    def check(self):
        """What ``ehmsph check`` prints: counts, stable steps, memory estimate."""
        return self._handle.check()

    def __reduce__(self):  # sweeps send scenarios to other processes
        return (Scenario, (self.path_or_text, self.set, self.source))

    def __repr__(self):
        return f"Scenario({self.name!r}, {self.dimension}D)"


class Simulation(_core.Simulation):
    """One run of a scenario, stepped from Python.

    ``out``: the output folder (the files of ``ehmsph run --out``); ``None`` runs in a
    temporary folder removed with the object. ``threads``: OpenMP threads (0: all cores).

    Fields are copies with one row per particle (rock particles in solid runs, in the order of
    :meth:`positions`): scalars ``(n,)``, vectors ``(n, 3)`` with z = 0 in 2D, tensors
    ``(n, 3, 3)``, in SI units (the array name says which: ``pressure_Pa``, ``stress_Pa``)."""

    def __init__(self, scenario, out=None, threads=0, quiet=False, force=False, _resume=False):
        if not isinstance(scenario, Scenario):
            scenario = Scenario.load(scenario)
        self.scenario = scenario
        self._temporary = out is None
        if out is None:
            out = tempfile.mkdtemp(prefix="ehmsph-")
            weakref.finalize(self, shutil.rmtree, out, True)
        super().__init__(scenario._handle, str(out), threads, quiet, force, _resume)

    @classmethod
    def resume(cls, out, threads=0, quiet=False, set=None):
        """Continues the run in folder ``out`` from its latest checkpoint (as ``--resume``),
        with the scenario the checkpoint keeps; ``set`` may change ``[time]`` to extend it
        (``{"time.steps": 20000}``), as ``--set`` with ``--resume`` does."""
        _, document, source = _core.scenario_of_run(str(out))
        scenario = Scenario(document, set=set, source=source)
        return cls(scenario, out=out, threads=threads, quiet=quiet, _resume=True)

    def step(self, n=1):
        """Takes up to ``n`` steps (fewer at the run's end); returns the steps taken."""
        return super().step(n)

    def run(self, until=None, every=1, callback=None):
        """Steps to the end (or to simulated time ``until``, s), calling ``callback(sim)``
        after every ``every`` steps while the run goes on (not after its last step: the
        summary is returned then). The GIL is released while stepping; Ctrl-C stops after
        the current step with a checkpoint and an "interrupted" summary.json and raises
        KeyboardInterrupt (SIGTERM: SystemExit(143), as the command line's exit status);
        :meth:`resume` continues. An exception raised by the callback ends the call with no
        checkpoint: call :meth:`checkpoint` first where that matters."""
        return super().run(until, every, callback)

    def field(self, name):
        """A per-particle field by output key (``"pressure"``, ``"stress"``, ``"damage"``) or
        array name (``"stress_Pa"``); ``"position"`` is :meth:`positions`. A copy, computed
        from the current state; ValueError names the fields the run has."""
        if name in ("position", "positions"):
            return self.positions()
        return super().field(name)

    def links(self):
        """``(pairs, factor)``: pairs of rows ``(m, 2)`` joined by a link, each pair once,
        and the interaction factor f_ij (1 intact, 0 cut or broken)."""
        return super().links()

    def history(self):
        """history.csv so far, as a dict of column name -> NumPy array."""
        text = self.history_text()
        if not text.strip():
            return {}
        header = text.splitlines()[0].split(",")
        data = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1, ndmin=2)
        return {name: data[:, k] for k, name in enumerate(header)}


def run(scenario, out=None, set=None, threads=0, quiet=True, force=False):
    """Loads and runs a scenario in one call; returns its summary (summary.json)."""
    if not isinstance(scenario, Scenario) or set:
        base = scenario.path_or_text if isinstance(scenario, Scenario) else scenario
        merged = dict(scenario.set) if isinstance(scenario, Scenario) else {}
        merged.update(set or {})
        scenario = Scenario.load(base, set=merged)
    sim = Simulation(scenario, out=out, threads=threads, quiet=quiet, force=force)
    return sim.run()


from .sweep import sweep  # noqa: E402  (uses run above)
