"""Plots the solid-mechanics validation figures from the CSVs of `solid_figures`.
Usage: solid_figures.py DATA_DIR FIGURE_DIR"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main(data, figures):
    d = read(f"{data}/dispersion.csv")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(d["wavelength_dx"], d["c_p"], "ro-", label="TLSPH, P wave")
    ax.plot(d["wavelength_dx"], d["c_s"], "bs-", label="TLSPH, S wave")
    ax.axhline(d["c_p_exact"][0], color="r", ls="--", label="sqrt((lambda+2G)/rho0)")
    ax.axhline(d["c_s_exact"][0], color="b", ls="--", label="sqrt(G/rho0)")
    ax.set_xscale("log")
    ax.set_xlabel("wavelength (spacings)")
    ax.set_ylabel("phase speed (E = rho0 = 1)")
    ax.set_title("Plane-wave speeds of the TLSPH operator (nu = 0.25, plane strain)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(f"{figures}/solid_dispersion.png", dpi=100)

    e = read(f"{data}/energy.csv")
    fig, ax = plt.subplots(figsize=(7, 4))
    for key, label in (("quarter", "dt = stable / 4"), ("half", "dt = stable / 2 (default)")):
        total = [k + s for k, s in zip(e[f"kinetic_{key}"], e[f"strain_{key}"])]
        ax.plot(e["step"], [100 * (t - total[0]) / total[0] for t in total], label=label)
    ax.set_xlabel("step")
    ax.set_ylabel("(E - E0) / E0 (%)")
    ax.set_title("Free vibration without viscosity: total energy")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(f"{figures}/solid_energy.png", dpi=100)

    k = read(f"{data}/kirsch.csv")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(k["x_over_a"], k["sigma_yy_over_S"], "ko", ms=4, label="TLSPH, hole radius 4 spacings")
    ax.plot(k["x_over_a"], k["kirsch"], "r-", label="Kirsch")
    ax.set_xlabel("distance from the hole centre / radius")
    ax.set_ylabel("sigma_yy / S")
    ax.set_title("Stress concentration next to a circular hole")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(f"{figures}/solid_kirsch.png", dpi=100)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
