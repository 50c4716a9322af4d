#!/usr/bin/env python3
"""Plots docs/images/rendering-error-time.png from the CSV render-bench writes.

    build/bench/render-bench --out render-results
    /usr/bin/python3 bench/plot_rendering.py render-results docs/images/rendering-error-time.png

Error (RMSE with the reference's own noise taken out, and relMSE) against wall time, log-log,
one line per method and setting swept (the photon map, light tracing, SPPM), on the covered pixels
of the caustic scene. Needs
matplotlib (Debian: python3-matplotlib). Not run in CI.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def series(data):
    """(label, [rows]) for each line of the study, in the order render-bench writes them."""
    pm = [r for r in data if r["method"] == "photon-map"]
    lt = [r for r in data if r["method"] == "light-trace"]
    sppm = [r for r in data if r["method"] == "sppm"]
    gather = [r for r in pm if r["gather"] == "16" and r["photons"] != "100000"]
    preview = [r for r in pm if r["gather"] == "0"]
    k_sweep = [r for r in pm if r["photons"] == "100000" and r["gather"] == "16"]
    g_sweep = [r for r in pm if r["photons"] == "100000" and r["k"] == "100"]
    g_sweep = sorted(g_sweep, key=lambda r: int(r["gather"]))
    return [
        ("photon map, photons 1e4..6.4e5 (k ~ sqrt N), 16 gather rays", gather, "o-", "photons"),
        ("photon map preview (no gathering), photons 1e4..6.4e5", preview, "s-", "photons"),
        ("photon map, 1e5 photons, k 25..400", k_sweep, "^--", "k"),
        ("photon map, 1e5 photons, k 100, gather rays 4..64", g_sweep, "v--", "gather"),
        ("light tracing, photons 3e4..3e6", lt, "D-", "photons"),
        ("SPPM, 2e4 photons an iteration, r0 0.15, iterations 4..1024 (one run)", sppm, "P-", "iterations"),
    ]


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "render-results"
    dst = sys.argv[2] if len(sys.argv) > 2 else "docs/images/rendering-error-time.png"
    data = rows(f"{src}/study.csv")
    fig, axes = plt.subplots(1, 2, figsize=(15, 6))
    for ax, column, name in ((axes[0], "corrected_rmse", "RMSE (reference noise removed)"),
                             (axes[1], "rel_mse", "relMSE: mean (x - y)^2 / (y^2 + 0.01)")):
        for label, line, style, key in series(data):
            if not line:
                continue
            xs = [float(r["seconds"]) for r in line]
            ys = [max(float(r[column]), 1e-12) for r in line]
            ax.loglog(xs, ys, style, label=label)
            for r, x, y in zip(line, xs, ys):
                ax.annotate(r[key], (x, y), textcoords="offset points", xytext=(4, 3), fontsize=7)
        ax.set_xlabel("wall seconds (maps + render, 2 threads, shared machine)")
        ax.set_ylabel(name)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_title("cornell-glass 64x48: error against time, covered pixels")
    axes[1].set_title("the same runs, relative error")
    axes[1].legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(dst, dpi=90)
    print(f"wrote {dst}")


if __name__ == "__main__":
    main()
