"""Pictures packed into the FMU by `cargo fmu package`:

- default_experiment.png: the reference result of the default experiment (voltage,
  current, tip angle, energies), shown by documentation/index.html;
- model.png: the icon, a clamped trilayer beam (electrode / electrolyte / electrode) curled
  as far as the default experiment curls it.

usage: python build/py/figures.py --reference default_experiment.csv --out-dir DIR
"""

import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from trilayer_sweep.default_experiment import AMPLITUDE, FREQUENCY  # noqa: E402


def read_csv(path):
    """Columns of a result CSV as a dict name -> float array (names like v[0] kept)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]], dtype=float)
    return {n: data[:, j] for j, n in enumerate(names)}


def plot_experiment(r, path):
    t = r["time"]
    fig, ax = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    ax[0].plot(t, r["U"], color="k")
    ax[0].set_ylabel("U (V)")
    ax[1].plot(t, 1e3 * r["i"], color="tab:red")
    ax[1].set_ylabel("i (mA)")
    ax[2].plot(t, r["theta_tip"], color="tab:blue")
    ax[2].set_ylabel("tip angle (rad)")
    for name, color in [("W_in", "k"), ("E_el", "tab:green"), ("W_joule", "tab:orange")]:
        ax[3].plot(t, 1e3 * r[name], label=name, color=color)
    ax[3].set_ylabel("energy (mJ)")
    ax[3].set_xlabel("time (s)")
    ax[3].legend(loc="upper left")
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(f"TrilayerActuator, default experiment: ±{AMPLITUDE:g} V square wave at {FREQUENCY:g} Hz")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_icon(r, path):
    # A constant-curvature arc through the tip angle the beam reaches, with the three
    # layers drawn (thickness exaggerated) in three colours, clamped on the left.
    reach = float(np.max(np.abs(r["theta_tip"]))) if "theta_tip" in r else 0.0
    total = reach if reach > 1.0 else 1.5 * math.pi
    total = min(total, 1.5 * math.pi)  # a full turn would hide the clamp
    s = np.linspace(0.0, 1.0, 200)
    phi = total * s
    radius = 1.0 / total
    x = radius * np.sin(phi)
    y = radius * (1.0 - np.cos(phi))
    nx, ny = -np.sin(phi), np.cos(phi)  # normal, towards the centre of curvature
    h = 0.035
    layers = [(h / 2, 1.5 * h, "#1f4e9c"), (-h / 2, h / 2, "#f2c14e"), (-1.5 * h, -h / 2, "#b8332b")]
    fig = plt.figure(figsize=(2.56, 2.56), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    for lo, hi, color in layers:
        xs = np.concatenate([x + lo * nx, (x + hi * nx)[::-1]])
        ys = np.concatenate([y + lo * ny, (y + hi * ny)[::-1]])
        ax.fill(xs, ys, color=color, lw=0)
    ax.add_patch(plt.Rectangle((-0.08, -0.09), 0.08, 0.18, color="#555555"))
    xs = np.concatenate([x + 2 * h * nx, x - 2 * h * nx, [-0.08, 0.0]])
    ys = np.concatenate([y + 2 * h * ny, y - 2 * h * ny, [-0.09, 0.09]])
    cx, cy = (xs.max() + xs.min()) / 2, (ys.max() + ys.min()) / 2
    half = 0.55 * max(xs.max() - xs.min(), ys.max() - ys.min())
    ax.set_aspect("equal")
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.axis("off")
    fig.savefig(path, transparent=True)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--reference", required=True)
    p.add_argument("--out-dir", required=True)
    a = p.parse_args()
    r = read_csv(a.reference)
    os.makedirs(a.out_dir, exist_ok=True)
    plot_experiment(r, os.path.join(a.out_dir, "default_experiment.png"))
    plot_icon(r, os.path.join(a.out_dir, "model.png"))
    print(f"    wrote default_experiment.png and model.png to {a.out_dir}")


if __name__ == "__main__":
    main()
