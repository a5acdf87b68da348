"""Drive voltages U(t): square, sine, triangle, step, ramp and sequences of them.

A drive is a plain, picklable description (it travels to Dask workers). It answers three
questions for the stepping loop in :mod:`trilayer_sweep.fmu`:

- ``value(t)``: the voltage just *after* t (right-hand limit, so a square wave that jumps
  at t gives the new level);
- ``slope(t)``: dU/dt just after t (used with ``fmi2SetRealInputDerivatives`` when the FMU
  can interpolate inputs);
- ``events(t_end)``: the times at which U jumps (``jumps``) or its slope changes
  (``kinks``); the stepping loop lands on every one of them exactly.

Conventions (docs/sweep.md): a square wave starts at ``offset + vpp/2`` at t = 0 and
reverses every half period; a triangle starts at ``offset`` rising, peaks at T/4; a sine is
``offset + vpp/2 · sin(2π f t)``. ``vpp`` is the peak-to-peak voltage, as in the paper.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .default_experiment import AMPLITUDE, FREQUENCY

WAVEFORMS = ("square", "sine", "triangle", "step", "ramp", "hold")


@dataclass(frozen=True)
class Drive:
    """One periodic or one-shot drive.

    waveform: square | sine | triangle (periodic, ``freq`` in Hz, ``vpp`` in V);
    step (U jumps from ``offset`` to ``offset + vpp/2`` at ``t0``);
    ramp (U rises linearly from ``offset`` at ``t0`` with slope ``vpp/2 · freq`` V/s, i.e.
    it reaches ``offset + vpp/2`` after 1/freq seconds, then holds);
    hold (U = ``offset`` throughout).
    """

    waveform: str = "square"
    vpp: float = 2 * AMPLITUDE
    freq: float = FREQUENCY
    offset: float = 0.0
    t0: float = 0.0

    def __post_init__(self):
        if self.waveform not in WAVEFORMS:
            raise ValueError(f"unknown waveform {self.waveform!r}; one of {', '.join(WAVEFORMS)}")
        if not (math.isfinite(self.vpp) and math.isfinite(self.offset)):
            raise ValueError("vpp and offset must be finite")
        if self.waveform in ("square", "sine", "triangle", "ramp") and not (self.freq > 0):
            raise ValueError(f"freq must be > 0 for a {self.waveform} drive, got {self.freq}")

    @property
    def amplitude(self) -> float:
        return 0.5 * self.vpp

    @property
    def period(self) -> float | None:
        """Period in s for the periodic waveforms, None otherwise."""
        if self.waveform in ("square", "sine", "triangle"):
            return 1.0 / self.freq
        return None

    # -- value and slope ------------------------------------------------------------
    def _phase(self, t: float) -> float:
        """Fraction of the period elapsed at t, in [0, 1), robust to rounding at jumps."""
        x = (t - self.t0) * self.freq
        k = math.floor(x + 1e-12)
        return max(0.0, x - k)

    def value(self, t: float) -> float:
        a, w = self.amplitude, self.waveform
        if w == "hold" or t < self.t0:
            return self.offset
        if w == "square":
            return self.offset + (a if self._phase(t) < 0.5 - 1e-12 else -a)
        if w == "sine":
            return self.offset + a * math.sin(2.0 * math.pi * self.freq * (t - self.t0))
        if w == "triangle":
            p = self._phase(t)
            if p < 0.25:
                y = 4.0 * p
            elif p < 0.75:
                y = 2.0 - 4.0 * p
            else:
                y = 4.0 * p - 4.0
            return self.offset + a * y
        if w == "step":
            return self.offset + a
        if w == "ramp":
            return self.offset + a * min(1.0, (t - self.t0) * self.freq)
        raise AssertionError(w)

    def slope(self, t: float) -> float:
        a, w = self.amplitude, self.waveform
        if w in ("hold", "square", "step") or t < self.t0 - 1e-15:
            return 0.0
        if w == "sine":
            return a * 2.0 * math.pi * self.freq * math.cos(2.0 * math.pi * self.freq * (t - self.t0))
        if w == "triangle":
            p = self._phase(t)
            return (4.0 if (p < 0.25 - 1e-12 or p >= 0.75 - 1e-12) else -4.0) * a * self.freq
        if w == "ramp":
            return a * self.freq if (t - self.t0) * self.freq < 1.0 - 1e-12 else 0.0
        raise AssertionError(w)

    def events(self, t_end: float) -> tuple[list[float], list[float]]:
        """(jumps, kinks) in (0, t_end], sorted."""
        jumps: list[float] = []
        kinks: list[float] = []
        w = self.waveform
        if w == "square":
            half = 0.5 / self.freq
            k = 1
            while self.t0 + k * half <= t_end * (1 + 1e-12):
                jumps.append(self.t0 + k * half)
                k += 1
            if self.t0 > 0:
                jumps.insert(0, self.t0)
        elif w == "triangle":
            q = 0.25 / self.freq
            k = 1
            while self.t0 + k * q <= t_end * (1 + 1e-12):
                if k % 2 == 1:  # peaks and troughs at T/4, 3T/4, ...
                    kinks.append(self.t0 + k * q)
                k += 1
            if self.t0 > 0:
                kinks.insert(0, self.t0)
        elif w == "step":
            if self.t0 > 0:
                jumps.append(self.t0)
        elif w == "ramp":
            if self.t0 > 0:
                kinks.append(self.t0)
            kinks.append(self.t0 + 1.0 / self.freq)
        jumps = [t for t in jumps if 0 < t <= t_end]
        kinks = [t for t in kinks if 0 < t <= t_end]
        return jumps, kinks

    def is_piecewise_constant(self) -> bool:
        return self.waveform in ("square", "step", "hold")

    def describe(self) -> str:
        if self.waveform in ("square", "sine", "triangle"):
            return f"{self.waveform} {self.vpp:g} Vpp {self.freq:g} Hz"
        return f"{self.waveform} {self.vpp:g} Vpp"


@dataclass(frozen=True)
class Sequence:
    """Drives one after another: ``parts[k]`` runs for ``durations[k]`` seconds, each with its
    own clock starting at 0 (Fig. 12: a triangular wave, then a square wave)."""

    parts: tuple = field(default_factory=tuple)
    durations: tuple = field(default_factory=tuple)

    def __post_init__(self):
        if len(self.parts) != len(self.durations) or not self.parts:
            raise ValueError("a Sequence needs as many durations as parts, at least one")

    @property
    def period(self):
        return None

    def _locate(self, t: float):
        start = 0.0
        for d, dur in zip(self.parts, self.durations):
            if t < start + dur - 1e-12:
                return d, start
            start += dur
        return self.parts[-1], start - self.durations[-1]

    def value(self, t):
        d, s = self._locate(t)
        return d.value(t - s)

    def slope(self, t):
        d, s = self._locate(t)
        return d.slope(t - s)

    def events(self, t_end):
        jumps, kinks, start = [], [], 0.0
        for k, (d, dur) in enumerate(zip(self.parts, self.durations)):
            j, kk = d.events(dur)
            jumps += [start + t for t in j if start + t <= t_end]
            kinks += [start + t for t in kk if start + t <= t_end]
            start += dur
            if k + 1 < len(self.parts) and start <= t_end:
                # the boundary: a jump if the levels differ, else a kink
                nxt = self.parts[k + 1]
                if abs(d.value(dur - 1e-12) - nxt.value(0.0)) > 1e-12:
                    jumps.append(start)
                else:
                    kinks.append(start)
        return sorted(set(jumps)), sorted(set(kinks))

    def is_piecewise_constant(self):
        return all(d.is_piecewise_constant() for d in self.parts)

    def describe(self):
        return " then ".join(f"{d.describe()} for {dur:g} s" for d, dur in zip(self.parts, self.durations))


def default_t_end(drive, settle: float = 4.0) -> float:
    """Run length: a settling time, then one full period for the analysis.

    settle = max(one period, ``settle`` s), so that the 0.1 Hz experiment lasts 20 s (the
    paper's two periods) and a 16 Hz one 4 s plus one period (transients of the charge,
    time constant τ_L ≈ 0.76 s, and of the first mode, 1/(ζω₁) ≈ 0.04 s, have died out).
    """
    T = drive.period
    if T is None:
        return max(settle, 1.0)
    return max(T, settle) + T


def communication_grid(
    drive, t_end: float, dt: float, t_fine_from: float = 0.0, dt_coarse: float | None = None, refine_jumps: int = 10
) -> np.ndarray:
    """The communication points 0 = t_0 < t_1 < … < t_N = t_end.

    - every jump and kink of the drive is a point, so inputs change only at step starts;
    - from ``t_fine_from`` on, points every ``dt``; before it, every ``dt_coarse`` (default
      ``dt``): a square wave is exact with any step, so its settling part can be stepped
      coarsely and only the analysis window sampled finely;
    - after each jump, ``refine_jumps`` points at jump + dt·2^-k (k = refine_jumps..1), so that
      the current spike right after a reversal (decay time ≈ R_rail·C of the first cell) is
      sampled, not skipped.
    """
    if not (t_end > 0 and dt > 0):
        raise ValueError(f"need t_end > 0 and dt > 0, got {t_end}, {dt}")
    jumps, kinks = drive.events(t_end)
    pts = [0.0, t_end]
    dtc = dt if dt_coarse is None else dt_coarse
    if t_fine_from > 0:
        n_c = max(1, int(math.ceil(t_fine_from / dtc - 1e-9)))
        pts += list(np.linspace(0.0, t_fine_from, n_c + 1))
    n_f = max(1, int(math.ceil((t_end - t_fine_from) / dt - 1e-9)))
    pts += list(np.linspace(t_fine_from, t_end, n_f + 1))
    pts += jumps + kinks
    # t = 0 counts as a jump: the drive starts at value(0) on an uncharged beam
    for tj in [0.0] + jumps:
        if tj >= t_fine_from - 1e-12 or tj == 0.0:
            pts += [tj + dt * 2.0 ** (-k) for k in range(1, refine_jumps + 1)]
    g = np.unique(np.clip(np.asarray(pts, dtype=float), 0.0, t_end))
    # merge points closer than a relative 1e-9 of t_end (rounding), keeping events exact
    events = set(jumps) | set(kinks)
    keep = [g[0]]
    for t in g[1:]:
        if t - keep[-1] > 1e-9 * max(1.0, t_end):
            keep.append(t)
        elif t in events:  # of two points a rounding error apart, keep the event time
            keep[-1] = t
    keep[-1] = t_end
    return np.asarray(keep)


def input_table(drive, t_end: float, dt: float) -> np.ndarray:
    """The drive as an FMPy input array (structured: time, U, F_tip_x, F_tip_y), with repeated
    time stamps at jumps: the form ``fmpy.simulate_fmu(input=...)`` expects."""
    jumps, kinks = drive.events(t_end)
    ts = sorted(set(list(np.arange(0.0, t_end, dt)) + [t_end] + kinks))
    rows = []
    jset = sorted(jumps)
    ji = 0
    for t in ts:
        while ji < len(jset) and jset[ji] <= t + 1e-12:
            tj = jset[ji]
            rows.append((tj, drive.value(tj - 1e-9 * max(1.0, tj))))
            rows.append((tj, drive.value(tj)))
            ji += 1
        if not any(abs(t - r[0]) < 1e-12 for r in rows[-2:]):
            rows.append((t, drive.value(t)))
    # the tip force inputs too (held at 0), so that FMPy does not warn about missing inputs
    return np.array(
        [(t, u, 0.0, 0.0) for t, u in rows],
        dtype=[("time", np.float64), ("U", np.float64), ("F_tip_x", np.float64), ("F_tip_y", np.float64)],
    )
