"""Parameter studies: a grid of scenario variants, each run in a process and a folder of its own.

    rows = ehmsph.sweep("examples/single_flaw.toml",
                        {"flaws.0.water_pressure": ["0.5 MPa", "1 MPa", "2 MPa"]},
                        out="out/pressure-study", processes=2)

Every combination of the values is one variant, run in folder ``out/variant_NNN``. The result is
a list of dicts, one per variant, in grid order: the parameter values, ``folder``, ``status``
(the summary's status, or ``"failed"``), ``error`` (the message of a variant that failed; the
others go on) and the summary's figures flattened to dotted keys
(``fracture.tension_breaks``, ``fracture.breakdown.0.pressure_Pa``).
The same table is written to ``out/sweep.csv``.
"""

import concurrent.futures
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

    row = {**{k: str(v) for k, v in variant.items()}, "folder": folder}
    try:
        scenario = Scenario.load(path_or_text, set={**base_set, **variant})
        summary = Simulation(scenario, out=folder, threads=threads, quiet=True, force=True).run()
        row.update(_flatten(summary))
        row["error"] = ""
    except Exception as e:  # a failed variant is reported in its row; the others go on
        row.update(status="failed", error=str(e))
    return row


def write_table(rows, path):
    """The rows as CSV: the union of their keys, parameters and status first."""
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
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
    # Fresh interpreters: a forked child would inherit the parent's OpenMP threads.
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=max(1, processes),
                                                mp_context=context) as pool:
        futures = [pool.submit(_run_variant, path_or_text, base_set, v, f, threads)
                   for v, f in zip(variants, folders)]
        rows = [f.result() for f in futures]
    write_table(rows, os.path.join(out, "sweep.csv"))
    return rows
