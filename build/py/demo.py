"""`cargo fmu demo`: run the FMU's default experiment through FMPy and show what it does.

The drive is the FMU's default one (trilayer_sweep.default_experiment, from the FMU crate's
src/interface.rs): the paper's square wave, with the default experiment's stop time and interval.
Writes into the output folder: results.csv (every output, `name [unit]` headers),
summary.json (the printed numbers), current.png and tip_angle.png (with the drive U),
shapes.png (beam shapes at a few instants) and energy.png (the energy split), then prints
a short summary.

usage: python build/py/demo.py --fmu TrilayerActuator.fmu --out out/demo
"""

import argparse
import json
import os
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from trilayer_sweep import piecewise_constant  # noqa: E402
from trilayer_sweep.default_experiment import AMPLITUDE, FREQUENCY, INTERVAL, START, STOP  # noqa: E402


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmu", required=True, help="the packaged FMU (target/fmu/TrilayerActuator.fmu)")
    p.add_argument("--out", required=True, help="output folder for results.csv, summary.json and the PNG plots")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)

    md = read_model_description(a.fmu)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    units = {v.name: v.unit or (v.declaredType.unit if v.declaredType else None) or "1" for v in md.modelVariables}
    half_period = 0.5 / FREQUENCY
    switches = np.arange(START, STOP - 1e-9, half_period)
    signals = piecewise_constant(
        [(ts, AMPLITUDE if k % 2 == 0 else -AMPLITUDE) for k, ts in enumerate(switches)], stop_time=STOP
    )
    wall = time.perf_counter()
    r = simulate_fmu(a.fmu, start_time=START, stop_time=STOP, output_interval=INTERVAL, input=signals, output=outputs)
    wall = time.perf_counter() - wall

    t = r["time"]
    # U held over the step that ended at t (what the FMU saw just before the sample)
    u = np.where(np.floor(np.maximum(t - START - 1e-9, 0) / half_period) % 2 == 0, AMPLITUDE, -AMPLITUDE)
    # `name [unit]` headers: one header line and numbers only (FMPy's read_csv reads it; so does any CSV reader)
    header = ["time [s]", "U [V]"] + [f"{n} [{units[n]}]" for n in outputs]
    table = np.column_stack([t, u] + [r[n] for n in outputs])
    csv_path = os.path.join(a.out, "results.csv")
    np.savetxt(csv_path, table, delimiter=",", header=",".join(header), comments="", fmt="%.17g")

    def with_drive(ax):
        """The drive U on a right-hand axis, in grey."""
        ax_u = ax.twinx()
        ax_u.step(t, u, where="pre", color="0.55", lw=1, label="U (drive)")
        ax_u.set_ylabel("drive U (V)", color="0.4")
        ax_u.set_ylim(-1.6 * AMPLITUDE, 1.6 * AMPLITUDE)
        return ax_u

    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t, 1e3 * r["i"], color="tab:red", label="i")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("current i (mA)", color="tab:red")
    ax.set_title(f"Terminal current, ±{AMPLITUDE:g} V square wave at {FREQUENCY:g} Hz (sampled every {INTERVAL:g} s)")
    ax.grid(alpha=0.3)
    with_drive(ax)
    save(fig, os.path.join(a.out, "current.png"))

    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t, r["theta_tip"], color="tab:blue")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("tip angle (rad)", color="tab:blue")
    deg = ax.secondary_yaxis("left", functions=(np.degrees, np.radians))
    deg.set_ylabel("tip angle (°)")
    deg.spines["left"].set_position(("outward", 48))
    ax.set_title("Tip angle")
    ax.grid(alpha=0.3)
    with_drive(ax)
    save(fig, os.path.join(a.out, "tip_angle.png"))

    fig, ax = plt.subplots(figsize=(6, 6))
    stations = sum(1 for n in outputs if n.startswith("shape_x["))
    for when in [0.0, 1.0, 3.0, 5.0, 6.0, 8.0, 10.0]:
        k = int(np.argmin(np.abs(t - when)))
        xs = [1e3 * r[f"shape_x[{j}]"][k] for j in range(stations)]
        ys = [1e3 * r[f"shape_y[{j}]"][k] for j in range(stations)]
        ax.plot(xs, ys, marker=".", label=f"t = {t[k]:g} s")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title("Beam shapes (the drive reverses at 5 s and 10 s)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, os.path.join(a.out, "shapes.png"))

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for name, color in [("W_in", "k"), ("E_el", "tab:green"), ("W_joule", "tab:orange")]:
        ax1.plot(t, 1e3 * r[name], label=name, color=color)
    ax1.set_ylabel("electrical (mJ)")
    ax1.legend(loc="upper left")
    for name in ["W_act", "E_pot", "E_kin", "W_damp", "W_mod", "W_ext"]:
        ax2.plot(t, 1e9 * r[name], label=name)
    ax2.set_ylabel("mechanical (nJ)")
    ax2.set_xlabel("time (s)")
    ax2.legend(loc="upper left", ncol=3, fontsize=8)
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    fig.suptitle("Energy split")
    save(fig, os.path.join(a.out, "energy.png"))

    half = int(np.argmin(np.abs(t - START - half_period)))
    w_in = r["W_in"][half]

    def share(name):
        return 100.0 * r[name][half] / w_in if w_in != 0 else float("nan")

    summary = {
        "experiment": f"±{AMPLITUDE} V square wave, {FREQUENCY} Hz, {STOP:g} s, output interval {INTERVAL} s",
        "peak_current_sampled_A": {"max": float(r["i"].max()), "min": float(r["i"].min())},
        "peak_current_note": f"sampled at the output points, {INTERVAL:g} s after each switch at the earliest",
        "tip_angle_rad": {"min": float(r["theta_tip"].min()), "max": float(r["theta_tip"].max())},
        "first_half_period": {
            "W_in_J": float(w_in),
            "stored_E_el_percent": share("E_el"),
            "dissipated_W_joule_percent": share("W_joule"),
            "mechanical_W_act_percent": share("W_act"),
        },
        "wall_time_s": wall,
        "communication_steps": len(t) - 1,
    }
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)

    print()
    print(f"TrilayerActuator default experiment (±{AMPLITUDE} V square wave, {FREQUENCY} Hz, {STOP:g} s)")
    print(
        f"  peak current       {1e3 * r['i'].max():+.3f} mA / {1e3 * r['i'].min():+.3f} mA"
        f" (sampled at the {INTERVAL:g} s output points; right after a switch it is higher: docs/paper-results.md)"
    )
    print(f"  tip angle range    {r['theta_tip'].min():+.3f} .. {r['theta_tip'].max():+.3f} rad")
    print(
        f"  first half period  W_in = {1e3 * w_in:.4f} mJ: stored E_el {share('E_el'):.1f} %, "
        f"dissipated W_joule {share('W_joule'):.1f} %, mechanical W_act {share('W_act'):.4f} %"
    )
    print(f"  wall time          {wall:.2f} s for {len(t) - 1} communication steps")
    print(f"  results in         {os.path.abspath(a.out)}")


if __name__ == "__main__":
    main()
