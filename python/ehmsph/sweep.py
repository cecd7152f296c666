"""Parameter studies: a grid of scenario variants, each run in a process and a folder of its own.

    if __name__ == "__main__":  # the workers are fresh interpreters that import this file
        rows = ehmsph.sweep("examples/single_flaw.toml",
                            {"flaws.0.water_pressure": ["0.5 MPa", "1 MPa", "2 MPa"]},
                            out="out/pressure-study", processes=2)

Every combination of the values is one variant, run in folder ``out/variant_NNN``. The result is
a list of dicts, one per variant, in grid order: the parameter values, ``folder``, ``status``
(the summary's status, or ``"failed"``), ``error`` (the message of a variant that failed; the
others go on) and the summary's figures flattened to dotted keys
(``fracture.tension_breaks``, ``fracture.breakdown.0.pressure_Pa``).
The same table is written to ``out/sweep.csv``, its columns in that order (the summary's
figures sorted). A worker that dies (killed, out of memory) fails its variant alone; Ctrl-C
cancels the variants not yet started.
"""

import concurrent.futures
from concurrent.futures.process import BrokenProcessPool
import csv
import itertools
import multiprocessing
import os


def _variants(parameters):
    keys = list(parameters)
    for values in itertools.product(*(parameters[k] for k in keys)):
        yield dict(zip(keys, values))


def _flatten(value, prefix=""):
    """Scalars of a nested summary as dotted keys; list items by their index
    (``fracture.breakdown.0.pressure_Pa``), as scenario keys are written."""
    if isinstance(value, (dict, list)):
        items = value.items() if isinstance(value, dict) else enumerate(value)
        out = {}
        for k, v in items:
            out.update(_flatten(v, f"{prefix}{k}."))
        return out
    return {prefix[:-1]: value}


def _run_variant(path_or_text, base_set, variant, folder, threads):
    """One variant, in a process of its own: its row of the table."""
    from . import Scenario, Simulation  # imported in the worker process

    try:
        scenario = Scenario.load(path_or_text, set={**base_set, **variant})
        summary = Simulation(scenario, out=folder, threads=threads, quiet=True, force=True).run()
    except Exception as e:  # a failed variant is reported in its row; the others go on
        return _failed(variant, folder, e)
    return {**{k: str(v) for k, v in variant.items()}, "folder": folder, **_flatten(summary),
            "error": ""}


def write_table(rows, path, parameters):
    """The rows as CSV: the parameters, folder, status and error, then the summary's figures
    (the union of the rows' keys) sorted."""
    first = list(parameters) + ["folder", "status", "error"]
    keys = first + sorted({k for r in rows for k in r} - set(first))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, restval="")
        w.writeheader()
        w.writerows(rows)


def sweep(scenario, parameters, out, processes=2, threads=1):
    """Runs every combination of ``parameters`` (key -> list of values) of ``scenario`` (a
    path, TOML text or :class:`ehmsph.Scenario`), ``processes`` at a time with ``threads``
    OpenMP threads each; returns the table (list of dicts) and writes ``out/sweep.csv``."""
    from . import Scenario

    if isinstance(scenario, Scenario):
        path_or_text, base_set = scenario.path_or_text, dict(scenario.set)
    else:
        path_or_text, base_set = str(scenario), {}
    if not Scenario.is_text(path_or_text):
        path_or_text = os.path.abspath(path_or_text)
    if not parameters or any(len(v) == 0 for v in parameters.values()):
        raise ValueError("sweep: every parameter needs at least one value")
    os.makedirs(out, exist_ok=True)
    variants = list(_variants(parameters))
    folders = [os.path.join(out, f"variant_{k:03d}") for k in range(len(variants))]
    rows = [None] * len(variants)
    pending, workers = list(range(len(variants))), max(1, processes or 1)
    while pending:
        left = _run_pool(pending, variants, folders, rows, path_or_text, base_set, workers,
                         threads)
        # A worker died: the variants it left run again, one at a time, so that the one that
        # kills its worker is known (the first unfinished) and fails alone.
        if left and workers > 1:
            workers = 1
        pending = left
    write_table(rows, os.path.join(out, "sweep.csv"), parameters)
    return rows


def _run_pool(indices, variants, folders, rows, path_or_text, base_set, processes, threads):
    """Runs the variants `indices` in one pool, filling `rows`; returns those left unrun
    because a worker died. With one process the first of them is the one that died: it is
    reported failed and not returned."""
    # Fresh interpreters: a forked child would inherit the parent's OpenMP threads.
    context = multiprocessing.get_context("spawn")
    pool = concurrent.futures.ProcessPoolExecutor(max_workers=processes, mp_context=context)
    try:
        futures = {k: pool.submit(_run_variant, path_or_text, base_set, variants[k],
                                  folders[k], threads) for k in indices}
        broken = []
        for k, f in futures.items():
            try:
                rows[k] = f.result()
            except BrokenProcessPool:
                broken.append(k)
            except Exception as e:  # the others go on
                rows[k] = _failed(variants[k], folders[k], e)
        if broken and processes == 1:
            rows[broken[0]] = _failed(variants[broken[0]], folders[broken[0]],
                                      RuntimeError("its worker process died"))
            return broken[1:]
        return broken
    except BaseException:  # Ctrl-C: no new variants
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    finally:
        pool.shutdown(wait=True)


def _failed(variant, folder, error):
    return {**{k: str(v) for k, v in variant.items()}, "folder": folder, "status": "failed",
            "error": str(error)}
