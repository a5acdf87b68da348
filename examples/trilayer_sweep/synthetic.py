"""Synthetic "measurements" from the FMU: the fit's own experiments simulated at known
parameter values, with seeded Gaussian noise. For the fit's tests, its bench and the worked
example (docs/fit.md); nothing here is needed to fit real data."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .experiments import load_experiment
from .fmu import FmuInfo, FmuRunner


def step_input(t_end: float, dt: float, levels=((0.1, 1.0), None)) -> tuple[np.ndarray, np.ndarray]:
    """Samples of a ±1 V step: 0 V, +1 V from 0.1 s, −1 V from t_end/2 (``levels``: (time,
    volts) pairs, None for the default second step)."""
    t = np.round(np.arange(0.0, t_end + 0.5 * dt, dt), 12)
    u = np.zeros_like(t)
    for lv in levels:
        t0, v = lv if lv is not None else (0.5 * t_end, -1.0)
        u[t >= t0 - 1e-12] = v
    return t, u


def sine_input(t_end: float, dt: float, vpp: float = 2.0, freq: float = 1.0):
    t = np.round(np.arange(0.0, t_end + 0.5 * dt, dt), 12)
    return t, 0.5 * vpp * np.sin(2 * math.pi * freq * t)


def scaled_laws(info: FmuInfo, base: dict, factors: dict) -> dict:
    """``{law base name: factor}`` → every coefficient of each law times its factor."""
    out = {}
    for law, f in factors.items():
        for n in info.expand(law):
            out[n] = base[n] * f
    return out


def write_csv(path: Path, columns: dict):
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    data = np.column_stack([np.asarray(columns[n], float) for n in names])
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.10g")


def synthesize(fmu, table: dict, base_dir, truth: dict, seed: int = 0, inputs=None, freqs=None) -> Path:
    """Write the CSV of one experiment table (as in an experiments file): the model's values
    at ``truth`` (FMU names → values, over the FMU's start values) plus N(0, σ) noise per
    channel, σ the channel's noise level. ``inputs``: (t, U) of a time experiment;
    ``freqs``: the frequencies of a frequency experiment. Returns the CSV path."""
    base_dir = Path(base_dir)
    info = FmuInfo(fmu)
    values = {n: info.start(n) for n in info.parameters}
    values.update(truth)
    path = base_dir / table["csv"]
    chans = table.get("channels", table.get("channel"))
    chans = [chans] if isinstance(chans, dict) else chans
    kind = table.get("kind", "time")
    if kind == "time":
        t, u = inputs
        cols = {"time": t, "U": u, **{c.get("column", c["name"]): np.zeros_like(t) for c in chans}}
    else:
        f = np.asarray(freqs, float)
        cols = {"freq": f, "amplitude": np.zeros_like(f), "phase": np.zeros_like(f)}
    write_csv(path, cols)
    e = load_experiment(table, base_dir, info, values)
    rng = np.random.default_rng(seed)
    with FmuRunner(fmu) as r:
        pred = e.predict([r.run(s)["series"] for s in e.specs(values, 1e-8)])
    if kind == "time":
        for c in e.channels:
            cols[c.column] = pred[c.column] + rng.normal(0.0, c.sigma, len(t))
    else:
        c = e.channels[0]
        cols["amplitude"] = pred["amplitude"] + rng.normal(0.0, c.sigma, len(f))
        cols["phase"] = pred["phase"] + rng.normal(0.0, e.sigma_phase, len(f))
    write_csv(path, cols)
    return path
