"""Max difference of two runs' line samples at their common output times.
Usage: compare_lines.py RUN_A/lines/NAME.csv RUN_B/lines/NAME.csv [column]"""
import csv
import sys
from collections import defaultdict


def load(path, column):
    by_time = defaultdict(dict)
    with open(path) as f:
        for r in csv.DictReader(f):
            by_time[round(float(r["time_s"]), 3)][round(float(r["distance_m"]), 6)] = float(r[column])
    return by_time


def main(a_path, b_path, column="pressure_Pa"):
    a, b = load(a_path, column), load(b_path, column)
    for t in sorted(set(a) & set(b)):
        common = set(a[t]) & set(b[t])
        worst = max(abs(a[t][d] - b[t][d]) for d in common)
        print(f"t = {t / 86400:g} d: max |difference| of {column} = {worst:.4g} over {len(common)} points")


if __name__ == "__main__":
    main(*sys.argv[1:])
