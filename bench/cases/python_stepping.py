"""The cost of stepping from Python: sim.step(1) in a Python loop against sim.run() on the
same scenario, in the same process, best of three rounds each.
Usage: PYTHONPATH=build/release/python python3 bench/cases/python_stepping.py [THREADS]"""
import sys
import tempfile
import time

import ehmsph

CASES = [  # (example, overrides): a tiny coupled column and a 4,000-particle flaw sample
    ("examples/consolidation.toml", {"time.end_time": "1e-3 s"}),
    ("examples/single_flaw_dry.toml", {"domain.spacing": "1.5 mm", "time.steps": 3000,
                                       "output.every": 3000, "output.images": False}),
]


def timed(scenario, threads, by_steps):
    with tempfile.TemporaryDirectory() as out:
        sim = ehmsph.Simulation(scenario, out=out, threads=threads, quiet=True, force=True)
        start = time.perf_counter()
        if by_steps:
            while not sim.finished:
                sim.step(1)
        else:
            sim.run()
        return time.perf_counter() - start, sim.steps, sim.summary()["particles"]


def main():
    threads = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    print(f"threads {threads}")
    print("| case | particles | steps | sim.run() s | step(1) loop s | extra per step (us) |")
    print("|---|---|---|---|---|---|")
    for path, sets in CASES:
        sc = ehmsph.Scenario.load(path, set=sets)
        whole = min(timed(sc, threads, False) for _ in range(3))
        steps = min(timed(sc, threads, True) for _ in range(3))
        extra = (steps[0] - whole[0]) / whole[1] * 1e6
        print(f"| {sc.name} | {whole[2]} | {whole[1]} | {whole[0]:.3f} | {steps[0]:.3f} | "
              f"{extra:.1f} |")


if __name__ == "__main__":
    main()
