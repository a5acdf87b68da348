"""Measured experiments for a fit (docs/fit.md): what was applied, what was measured, how
much each channel is trusted, and how the FMU reproduces it.

Two kinds:

- ``time``: a CSV with a ``time`` column, the applied ``U`` (and ``F_tip_x``/``F_tip_y`` where
  used; held constant at their first value) and one column per measured channel. A channel is
  any FMU output (``i``, ``theta_tip``, ``x_tip``, ``y_tip``, ``strain``, ``Q``, ...) or a laser
  spot: the y displacement of the point at arc length ``spot`` (m) from the clamp, interpolated
  (cubic spline) from the FMU's 11 shape points ``shape_y[k]`` at s = kL/10.
- ``frequency``: a CSV with ``freq`` (Hz), ``amplitude`` and optionally ``phase`` (degrees) of
  one channel under a sine drive of ``vpp``; the model's values are the first harmonic of the
  channel over the last period at periodic steady state (after ``settle`` s).

Every check that can fail on the user's input fails here, before any simulation, with a
message naming the experiment, the file and the column.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .drive import Drive
from .fmu import RunSpec

SHAPE_POINTS = 11  # shape_x[0..10], shape_y[0..10] at s = kL/10
INPUT_COLUMNS = ("U", "F_tip_x", "F_tip_y")


class ExperimentError(ValueError):
    pass


@dataclass(frozen=True)
class TableDrive:
    """U(t) from the measured samples: held from each sample to the next (``hold``) or
    linear between them (``linear``, passed to the FMU as an input derivative)."""

    times: tuple
    values: tuple
    mode: str = "linear"

    @property
    def period(self):
        return None

    def _k(self, t):
        import bisect

        return max(0, min(len(self.times) - 1, bisect.bisect_right(self.times, t + 1e-12) - 1))

    def value(self, t):
        k = self._k(t)
        if self.mode == "hold" or k == len(self.times) - 1:
            return self.values[k]
        t0, t1 = self.times[k], self.times[k + 1]
        return self.values[k] + (self.values[k + 1] - self.values[k]) * (t - t0) / (t1 - t0)

    def slope(self, t):
        k = self._k(t)
        if self.mode == "hold" or k == len(self.times) - 1:
            return 0.0
        return (self.values[k + 1] - self.values[k]) / (self.times[k + 1] - self.times[k])

    def events(self, t_end):
        if self.mode == "hold":
            j = [t for t, a, b in zip(self.times[1:], self.values[:-1], self.values[1:]) if a != b and t <= t_end]
            return j, []
        return [], [t for t in self.times[1:-1] if t <= t_end]

    def is_piecewise_constant(self):
        return self.mode == "hold"

    def describe(self):
        return f"measured U, {len(self.times)} samples ({self.mode})"


@dataclass
class Channel:
    name: str  # FMU output, or a label for a spot
    column: str  # CSV column
    sigma: float  # noise level (standard deviation), channel units
    weight: float = 1.0
    spot: float | None = None  # arc length of a laser spot, m
    relative: bool = False  # subtract the value at the first sample (model and data)

    @property
    def outputs(self) -> tuple:
        if self.spot is not None:
            return tuple(f"shape_y[{k}]" for k in range(SHAPE_POINTS))
        return (self.name,)


@dataclass
class Experiment:
    name: str
    kind: str  # time | frequency
    path: Path
    params: dict  # fixed FMU parameters of this sample (geometry ...)
    channels: list
    validation: bool = False
    # time experiments
    time: np.ndarray | None = None  # all samples, from the CSV
    inputs: dict = field(default_factory=dict)  # column → samples
    data: dict = field(default_factory=dict)  # channel column → samples
    mask: np.ndarray | None = None  # samples in the fit (windows, decimation)
    input_mode: str = "linear"
    # frequency experiments
    freq: np.ndarray | None = None
    amplitude: np.ndarray | None = None
    phase: np.ndarray | None = None  # degrees
    vpp: float = 2.0
    settle: float = 4.0
    sigma_phase: float | None = None  # degrees

    # -- the runs ---------------------------------------------------------------------
    def specs(self, params: dict, tolerance: float | None) -> list[RunSpec]:
        """The FMU runs that reproduce this experiment with ``params`` (all FMU values)."""
        p = {**params, **self.params}
        if self.kind == "time":
            t = self.time - self.time[0]
            drive = TableDrive(tuple(float(x) for x in t), tuple(float(x) for x in self.inputs["U"]), self.input_mode)
            consts = {k: float(v[0]) for k, v in self.inputs.items() if k != "U"}
            rec = tuple(dict.fromkeys(o for c in self.channels for o in c.outputs))
            return [
                RunSpec(
                    params=p,
                    drive=drive,
                    t_end=float(t[-1]),
                    inputs=consts,
                    tolerance=tolerance,
                    record=rec,
                    keep_series=True,
                    times=tuple(float(x) for x in t),
                )
            ]
        ch = self.channels[0]
        out = []
        for f in self.freq:
            T = 1.0 / float(f)
            settle = max(T, self.settle)
            out.append(
                RunSpec(
                    params=p,
                    drive=Drive("sine", vpp=self.vpp, freq=float(f)),
                    t_end=settle + T,
                    dt=T / 64,
                    tolerance=tolerance,
                    record=ch.outputs,
                    keep_series=True,
                )
            )
        return out

    # -- model values and residuals -----------------------------------------------------
    def predict(self, series_list: list[dict]) -> dict:
        """Model values at the measured points: channel column → array (time experiments:
        at every sample; frequency: ``amplitude``, ``phase``)."""
        if self.kind == "time":
            s = series_list[0]
            L = float(self.params.get("L", self._L))
            out = {}
            for c in self.channels:
                y = spot_y(s, c.spot, L) if c.spot is not None else np.asarray(s[c.name])
                if len(y) != len(self.time):
                    y = _at(s["time"], y, self.time - self.time[0])
                if c.relative:
                    y = y - y[0]
                out[c.column] = y
            return out
        ch = self.channels[0]
        amp, ph, drift = [], [], []
        L = float(self.params.get("L", self._L))
        for f, s in zip(self.freq, series_list):
            y = spot_y(s, ch.spot, L) if ch.spot is not None else np.asarray(s[ch.name])
            t = np.asarray(s["time"])
            a, p = first_harmonic(t, y, float(f))
            # periodic steady state: the period half a period earlier has the same amplitude
            m = t <= t[-1] - 0.5 / float(f) + 1e-9 / float(f)
            a0, _ = first_harmonic(t[m], y[m], float(f))
            amp.append(a)
            ph.append(p)
            drift.append(abs(a - a0) / a if a > 0 else 0.0)
        return {"amplitude": np.asarray(amp), "phase": np.asarray(ph), "period_change": np.asarray(drift)}

    def residuals(self, pred: dict) -> np.ndarray:
        """Scaled residuals (model − data)·weight/σ of the fitted samples."""
        parts = []
        if self.kind == "time":
            for c in self.channels:
                d = self.measured(c)
                r = (pred[c.column] - d) * (c.weight / c.sigma)
                parts.append(r[self.mask])
            return np.concatenate(parts)
        c = self.channels[0]
        parts.append((pred["amplitude"] - self.amplitude) * (c.weight / c.sigma))
        if self.phase is not None:
            dp = (pred["phase"] - self.phase + 180.0) % 360.0 - 180.0
            parts.append(dp * (c.weight / self.sigma_phase))
        return np.concatenate(parts)

    def measured(self, c: Channel) -> np.ndarray:
        d = self.data[c.column]
        return d - d[0] if c.relative else d

    _L = 5e-3  # replaced by the base parameter set's L when loaded


def spot_y(series: dict, s: float, L: float) -> np.ndarray:
    """y of the centreline at arc length s, from the 11 shape points (cubic spline in s)."""
    from scipy.interpolate import CubicSpline

    Y = np.column_stack([series[f"shape_y[{k}]"] for k in range(SHAPE_POINTS)])
    grid = np.linspace(0.0, L, SHAPE_POINTS)
    return CubicSpline(grid, Y, axis=1)(s)


def _at(t_model, y, t_want):
    idx = np.searchsorted(t_model, t_want - 1e-12)
    idx = np.clip(idx, 0, len(t_model) - 1)
    if np.max(np.abs(t_model[idx] - t_want)) > 1e-9 * max(1.0, float(t_want[-1])):
        return np.interp(t_want, t_model, y)
    return y[idx]


def first_harmonic(t: np.ndarray, y: np.ndarray, f: float) -> tuple[float, float]:
    """Amplitude and phase (degrees, relative to sin 2πft) of y's first harmonic over the
    last full period (trapezoidal projection on a uniform grid)."""
    T = 1.0 / f
    m = t >= t[-1] - T - 1e-9 * T
    tt, yy = t[m], y[m]
    w = 2 * math.pi * f
    a = 2.0 / T * np.trapezoid(yy * np.sin(w * tt), tt)
    b = 2.0 / T * np.trapezoid(yy * np.cos(w * tt), tt)
    return float(math.hypot(a, b)), float(math.degrees(math.atan2(b, a)))


# -- loading -------------------------------------------------------------------------------
def read_csv(path: Path) -> dict:
    """Columns of a CSV with a header row; every cell must be a number."""
    if not path.is_file():
        raise ExperimentError(f"{path}: no such file")
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    if len(rows) < 2:
        raise ExperimentError(f"{path}: needs a header row and at least one data row")
    header = [h.strip() for h in rows[0]]
    if len(set(header)) != len(header):
        raise ExperimentError(f"{path}: repeated column names in the header {header}")
    cols = {h: [] for h in header}
    for k, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            raise ExperimentError(f"{path}, line {k}: {len(r)} cells, the header has {len(header)}")
        for h, v in zip(header, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                raise ExperimentError(f"{path}, line {k}, column {h!r}: {v!r} is not a number") from None
    return {h: np.asarray(v) for h, v in cols.items()}


def _need(cols: dict, names, where: str):
    missing = [n for n in names if n not in cols]
    if missing:
        raise ExperimentError(f"{where}: no column {', '.join(map(repr, missing))} (the file has {', '.join(cols)})")
    for n in names:
        if not np.all(np.isfinite(cols[n])):
            k = int(np.flatnonzero(~np.isfinite(cols[n]))[0])
            raise ExperimentError(f"{where}: column {n!r} has a NaN or infinite value (row {k + 1})")


def _positive(x, what: str) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise ExperimentError(f"{what} must be a number, got {x!r}") from None
    if not (v > 0 and math.isfinite(v)):
        raise ExperimentError(f"{what} must be > 0, got {x!r}")
    return v


def load_experiment(d: dict, base_dir: Path, info, base_params: dict) -> Experiment:
    """One ``[[experiment]]`` table of the experiments file, its CSV read and checked."""
    name = str(d.get("name") or "")
    if not name:
        raise ExperimentError("every [[experiment]] needs a name")
    where0 = f"experiment {name!r}"
    known = {
        "name", "kind", "csv", "params", "channel", "channels", "validation", "input", "windows",
        "decimate", "vpp", "settle", "sigma_phase",
    }  # fmt: skip
    extra = set(d) - known
    if extra:
        raise ExperimentError(f"{where0}: unknown keys {', '.join(sorted(extra))}")
    kind = d.get("kind", "time")
    if kind not in ("time", "frequency"):
        raise ExperimentError(f"{where0}: kind must be 'time' or 'frequency', got {kind!r}")
    if "csv" not in d:
        raise ExperimentError(f"{where0}: no csv file given")
    path = (base_dir / d["csv"]).resolve()
    where = f"{where0} ({path.name})"
    params = dict(d.get("params", {}))
    for n in params:
        if n not in info.vars or info.vars[n].causality != "parameter":
            raise ExperimentError(f"{where0}: params: {n!r} is not a parameter of the FMU")
    raw = d.get("channels", d.get("channel"))
    if raw is None:
        raise ExperimentError(f"{where0}: no channel given")
    if isinstance(raw, dict):
        raw = [raw]
    channels = [_channel(c, info, where0) for c in raw]
    if len({c.column for c in channels}) != len(channels):
        raise ExperimentError(f"{where0}: two channels read the same column")
    cols = read_csv(path)
    e = Experiment(name, kind, path, params, channels, validation=bool(d.get("validation", False)))
    e._L = float(params.get("L", base_params.get("L", 5e-3)))
    for c in channels:
        if c.spot is not None and not (0 <= c.spot <= e._L):
            raise ExperimentError(f"{where0}: channel {c.name!r}: spot {c.spot} m is not on the beam (L = {e._L} m)")
    if kind == "time":
        if any(c.column in INPUT_COLUMNS or c.column == "time" for c in channels):
            raise ExperimentError(f"{where0}: a channel column may not be time or an input")
        _need(cols, ["time", "U"] + [c.column for c in channels], where)
        t = cols["time"]
        if len(t) < 3:
            raise ExperimentError(f"{where}: needs at least 3 samples")
        if np.any(np.diff(t) <= 0):
            k = int(np.flatnonzero(np.diff(t) <= 0)[0])
            raise ExperimentError(f"{where}: time is not increasing at row {k + 2} ({t[k]} then {t[k + 1]})")
        e.time = t
        e.inputs = {k: cols[k] for k in INPUT_COLUMNS if k in cols}
        _need(cols, list(e.inputs), where)
        e.data = {c.column: cols[c.column] for c in channels}
        mode = d.get("input", "linear")
        if mode not in ("linear", "hold"):
            raise ExperimentError(f"{where0}: input must be 'linear' or 'hold', got {mode!r}")
        e.input_mode = mode
        m = np.ones(len(t), dtype=bool)
        windows = d.get("windows")
        if windows:
            m[:] = False
            for w in windows:
                if len(w) != 2 or not float(w[0]) < float(w[1]):
                    raise ExperimentError(f"{where0}: a window is [start, end] with start < end, got {w!r}")
                m |= (t >= float(w[0])) & (t <= float(w[1]))
            if not m.any():
                raise ExperimentError(f"{where0}: no sample lies in the windows {windows}")
        dec = int(d.get("decimate", 1))
        if dec < 1:
            raise ExperimentError(f"{where0}: decimate must be >= 1")
        keep = np.zeros(len(t), dtype=bool)
        keep[::dec] = True
        e.mask = m & keep
    else:
        if len(channels) != 1:
            raise ExperimentError(f"{where0}: a frequency experiment has exactly one channel")
        _need(cols, ["freq", "amplitude"], where)
        if np.any(cols["freq"] <= 0):
            raise ExperimentError(f"{where}: every freq must be > 0")
        e.freq, e.amplitude = cols["freq"], cols["amplitude"]
        if "phase" in cols:
            _need(cols, ["phase"], where)
            e.phase = cols["phase"]
            e.sigma_phase = _positive(d.get("sigma_phase", 5.0), f"{where0}: sigma_phase")
        e.vpp = _positive(d.get("vpp", 2.0), f"{where0}: vpp")
        e.settle = _positive(d.get("settle", 4.0), f"{where0}: settle")
    return e


def _channel(c: dict, info, where: str) -> Channel:
    if not isinstance(c, dict) or "name" not in c:
        raise ExperimentError(f"{where}: every channel needs a name")
    name = str(c["name"])
    extra = set(c) - {"name", "column", "sigma", "weight", "spot", "relative"}
    if extra:
        raise ExperimentError(f"{where}: channel {name!r}: unknown keys {', '.join(sorted(extra))}")
    spot = c.get("spot")
    if spot is None and (name not in info.vars or info.vars[name].causality != "output"):
        outs = ", ".join(n for n in info.outputs if "[" not in n)
        raise ExperimentError(
            f"{where}: channel {name!r} is not an output of the FMU (one of {outs}, v[k], shape_x[k],"
            " shape_y[k]; or give spot = arc length for a laser spot)"
        )
    if "sigma" not in c and "weight" not in c:
        raise ExperimentError(f"{where}: channel {name!r} needs a noise level sigma (or a weight)")
    weight = _positive(c.get("weight", 1.0), f"{where}: channel {name!r}: weight")
    sigma = _positive(c["sigma"], f"{where}: channel {name!r}: sigma") if "sigma" in c else 1.0
    return Channel(
        name=name,
        column=str(c.get("column", name)),
        sigma=sigma,
        weight=weight,
        spot=None if spot is None else float(spot),
        relative=bool(c.get("relative", False)),
    )
