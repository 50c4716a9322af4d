#!/usr/bin/env python3
"""Plots docs/images/accuracy.png from the CSV files photon-accuracy writes.

    build/bench/photon-accuracy --out accuracy-results
    build/bench/mesh-accuracy --out accuracy-results       # optional: the fourth panel (meshes)
    python3 bench/plot_accuracy.py accuracy-results docs/images/accuracy.png

Needs matplotlib (pip install matplotlib, or apt install python3-matplotlib). Not run in CI.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "accuracy-results"
    dst = sys.argv[2] if len(sys.argv) > 2 else "docs/images/accuracy.png"
    inter, rng, dens = rows(f"{src}/intersection.csv"), rows(f"{src}/rng.csv"), rows(f"{src}/density.csv")
    meshes = rows(f"{src}/mesh.csv") if os.path.exists(f"{src}/mesh.csv") else []
    fig, axes = plt.subplots(1, 4 if meshes else 3, figsize=(21 if meshes else 16, 6.2))

    # 1. intersection: cost against the fraction of rays whose closest surface is wrong.
    ax = axes[0]
    floor = 1e-7  # zero disagreements are drawn here, on the axis
    markers = {"airball spec run": "o", "grazing": "^"}
    colours = {"float naive": "tab:red", "float robust": "tab:orange", "double naive": "tab:blue",
               "double robust (default)": "tab:green"}
    for r in inter:
        wrong = float(r["wrong_surface"])
        ax.scatter(float(r["ns_per_ray"]), max(wrong, floor), marker=markers[r["rays"]],
                   color=colours[r["variant"]], s=70, edgecolor="black", linewidth=0.5,
                   label=f'{r["variant"]}, {r["rays"]}')
    ax.set_yscale("log")
    ax.axhline(floor, color="gray", linestyle=":", linewidth=1)
    ax.text(ax.get_xlim()[0], floor * 1.3, " none wrong", color="gray", fontsize=8)
    ax.set_xlabel("ns per ray (closest hit, airball, one thread)")
    ax.set_ylabel("fraction of rays with the wrong closest surface")
    ax.set_title("Intersection: cost against error\n(exact answer: __float128)")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)

    # 2. random numbers: cost of a photon's stream against the chi-square p-value.
    ax = axes[1]
    for r in rng:
        colour = "tab:purple" if r["generator"].startswith("spec") else "tab:cyan"
        marker = "s" if r["mode"] == "sequential" else "D"
        ax.scatter(float(r["ns_per_stream"]), float(r["p_value"]), color=colour, marker=marker, s=70,
                   edgecolor="black", linewidth=0.5, label=f'{r["generator"]}, {r["mode"]}')
    ax.axhspan(0, 0.01, color="red", alpha=0.1)
    ax.text(ax.get_xlim()[0], 0.015, " p < 0.01: reject uniformity", color="red", fontsize=8)
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("ns per photon stream (open + 2 draws)")
    ax.set_ylabel("chi-square p-value, (u1, u2) pairs in 64x64 cells")
    ax.set_title("Random numbers: cost against uniformity")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)

    # 3. photon count: cost against the error of the caustic density.
    ax = axes[2]
    n = [int(r["photons"]) for r in dens]
    s = [float(r["seconds"]) for r in dens]
    e = [float(r["relative_l2_error"]) for r in dens]
    ax.loglog(n, e, "o-", color="tab:green", label="against the 10^7-photon reference")
    truth = [float(r["error_against_truth"]) for r in dens]
    ax.loglog(n, truth, "s--", color="tab:olive", markersize=4,
              label="against the truth (reference noise taken out)")
    for x, y, t in zip(n, e, s):
        ax.annotate(f"{t:.2g} s", (x, y), textcoords="offset points", xytext=(5, 5), fontsize=8)
    ax.loglog([n[0], n[-1]], [e[0], e[0] * (n[0] / n[-1]) ** 0.5], ":", color="gray", label="1/sqrt(N) from the first point")
    ax.set_xlabel("caustic photons stored, N (labels: seconds on all threads)")
    ax.set_ylabel("relative L2 error of the floor density (0.1-unit cells)")
    ax.set_title("Photon count: cost against error\n(against a 10^7-photon reference)")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14))

    if meshes:
        plot_meshes(axes[3], meshes)

    fig.tight_layout()
    fig.savefig(dst, dpi=110)
    print(f"wrote {dst}")


def plot_meshes(ax, meshes):
    """4. mesh backends: cost against the fraction of rays whose hit/miss differs from CGAL's."""
    floor = 1e-6  # no wrong ray is drawn here, on the axis
    markers = {"ordinary": "o", "grazing": "^"}
    colours = ["tab:green", "tab:olive", "tab:red", "tab:orange", "tab:purple"]
    backends = list(dict.fromkeys(r["backend"] for r in meshes))
    for r in meshes:
        wrong = float(r["wrong_hit_miss"])
        x, y = float(r["ns_per_ray"]), max(wrong, floor)
        ax.scatter(x, y, marker=markers[r["rays"]], color=colours[backends.index(r["backend"]) % len(colours)],
                   s=70, edgecolor="black", linewidth=0.5, label=f'{r["backend"]}, {r["rays"]}')
        ax.annotate(f'{float(r["median_relative_t_error"]):.0e}', (x, y), textcoords="offset points",
                    xytext=(5, 4), fontsize=7)
    ax.set_yscale("log")
    ax.axhline(floor, color="gray", linestyle=":", linewidth=1)
    ax.text(ax.get_xlim()[0], floor * 1.3, " none wrong", color="gray", fontsize=8)
    ax.set_xlabel("ns per ray (closest hit, elephant.off, one thread)")
    ax.set_ylabel("fraction of rays with the wrong hit/miss")
    ax.set_title("Meshes: cost against error\n(exact answer: CGAL Epeck; labels: median relative t error)")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)


if __name__ == "__main__":
    main()
