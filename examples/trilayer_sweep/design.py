"""Study designs: full grids, one-at-a-time blocks and Latin-hypercube samples.

A *factor* is written ``TARGETS=VALUES`` (absolute values) or ``TARGETS*=VALUES`` (factors
that multiply the nominal value). TARGETS is one name or several joined by ``+``, each
either an FMU parameter (``zeta``, ``c_E_P[2]``), an array base name standing for all its
elements (``c_E_P`` = ``c_E_P[0..3]``), a drive key (``waveform``, ``vpp``, ``freq``,
``offset``, ``settle``, ``t_end``, ``dt``) or a constant input (``F_tip_x``, ``F_tip_y``).
VALUES is a comma list (``0.8,1,1.2``; ``square,sine``; ``true,false``), ``lin:A:B:N`` or
``log:A:B:N`` (N points); for a Latin hypercube a range ``A:B`` or ``log:A:B``.

Examples: ``c_sigma_top+c_sigma_bot*=0.8,1.2`` scales both conductivity laws together;
``freq=log:0.05:15:12`` is 12 log-spaced frequencies.

The runs of a study are the full product of the ``grid`` factors, crossed with one block:
either the one-at-a-time block (the nominal point, then each ``oat`` factor through its
values with the others at nominal — the ±20 % study of Fig. 16) or ``samples`` Latin-
hypercube points over the ``lhs`` factors.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace

import numpy as np

from .drive import Drive
from .fmu import RunSpec

DRIVE_KEYS = ("waveform", "vpp", "freq", "offset")
RUN_KEYS = ("settle", "t_end", "dt")
INPUT_KEYS = ("F_tip_x", "F_tip_y")


@dataclass
class Factor:
    targets: tuple
    scale: bool
    values: list | None = None  # grid / oat / set
    lo: float | None = None  # lhs
    hi: float | None = None
    log: bool = False

    @property
    def label(self) -> str:
        return "+".join(self.targets) + ("*" if self.scale else "")

    @property
    def nominal(self):
        return 1.0 if self.scale else None


def _atom(text: str):
    t = text.strip()
    low = t.lower()
    if low in ("true", "false"):
        return low == "true"
    try:
        return int(t)
    except ValueError:
        pass
    try:
        return float(t)
    except ValueError:
        return t


def parse_values(text: str) -> list:
    text = text.strip()
    for kind in ("lin", "log"):
        if text.startswith(kind + ":"):
            parts = text.split(":")
            if len(parts) != 4:
                raise ValueError(f"{text!r}: expected {kind}:A:B:N")
            a, b, n = float(parts[1]), float(parts[2]), int(parts[3])
            if n < 1:
                raise ValueError(f"{text!r}: N must be >= 1")
            if kind == "log":
                if a <= 0 or b <= 0:
                    raise ValueError(f"{text!r}: log spacing needs positive ends")
                return [float(v) for v in np.geomspace(a, b, n)]
            return [float(v) for v in np.linspace(a, b, n)]
    vals = [_atom(v) for v in text.split(",") if v.strip() != ""]
    if not vals:
        raise ValueError(f"no values in {text!r}")
    return vals


def parse_factor(text: str, kind: str = "grid") -> Factor:
    """Parse ``TARGETS=VALUES`` / ``TARGETS*=VALUES``; kind 'lhs' expects a range."""
    if "=" not in text:
        raise ValueError(f"{text!r}: expected NAME=VALUES or NAME*=VALUES")
    lhs, rhs = text.split("=", 1)
    lhs = lhs.strip()
    scale = lhs.endswith("*")
    if scale:
        lhs = lhs[:-1]
    targets = tuple(t.strip() for t in lhs.split("+") if t.strip())
    if not targets:
        raise ValueError(f"{text!r}: no parameter name")
    if kind == "lhs":
        log = rhs.startswith("log:")
        r = rhs[4:] if log else rhs
        parts = r.split(":")
        if len(parts) != 2:
            raise ValueError(f"{text!r}: a Latin-hypercube factor needs a range A:B or log:A:B")
        lo, hi = float(parts[0]), float(parts[1])
        if log and (lo <= 0 or hi <= 0):
            raise ValueError(f"{text!r}: a log range needs positive ends")
        return Factor(targets, scale, lo=lo, hi=hi, log=log)
    return Factor(targets, scale, values=parse_values(rhs))


def latin_hypercube(n: int, k: int, rng: np.random.Generator) -> np.ndarray:
    """n points in [0, 1)^k, one in each of the n strata of every axis (McKay et al. 1979):
    column j is a random permutation of the strata, jittered uniformly within each."""
    if n < 1 or k < 1:
        raise ValueError("need n >= 1 points and k >= 1 factors")
    u = rng.random((n, k))
    strata = np.column_stack([rng.permutation(n) for _ in range(k)])
    return (strata + u) / n


def _lhs_points(factors: list[Factor], samples: int, seed: int) -> list[dict]:
    rng = np.random.default_rng(seed)
    x = latin_hypercube(samples, len(factors), rng)
    pts = []
    for row in x:
        p = {}
        for f, q in zip(factors, row):
            if f.log:
                v = math.exp(math.log(f.lo) + q * (math.log(f.hi) - math.log(f.lo)))
            else:
                v = f.lo + q * (f.hi - f.lo)
            p[f.label] = float(v)
        pts.append(p)
    return pts


class Resolver:
    """Turns design points (factor label → value) into RunSpecs, using the FMU's start values
    as nominal values (after ``--set`` overrides)."""

    def __init__(
        self,
        info,
        base_drive: Drive,
        fixed: list[Factor] | None = None,
        settle: float = 4.0,
        t_end: float | None = None,
        dt: float | None = None,
        record: tuple = (),
        keep_series: bool = False,
        tolerance: float | None = None,
        base_params: dict | None = None,
    ):
        self.info = info
        self.base = {
            "waveform": base_drive.waveform,
            "vpp": base_drive.vpp,
            "freq": base_drive.freq,
            "offset": base_drive.offset,
            "settle": settle,
            "t_end": t_end,
            "dt": dt,
        }
        # a parameter set (.ssv) under the fixed values: the nominal point of every factor
        self.nominal_params: dict = dict(base_params or {})
        self.nominal_inputs: dict = {}
        self.record, self.keep_series, self.tolerance = tuple(record), keep_series, tolerance
        for f in fixed or []:
            for v in f.values[:1]:
                self._apply(f, v, self.base, self.nominal_params, self.nominal_inputs, nominal=True)

    def check(self, f: Factor):
        for t in f.targets:
            if t in DRIVE_KEYS or t in RUN_KEYS or t in INPUT_KEYS:
                continue
            names = self.info.expand(t)  # raises KeyError for a typo
            for n in names:
                if self.info.vars[n].causality != "parameter":
                    raise ValueError(f"{n} is not a parameter (causality {self.info.vars[n].causality})")

    def _nominal(self, name):
        if name in self.nominal_params:
            return self.nominal_params[name]
        return self.info.start(name)

    def _apply(self, f: Factor, value, drive: dict, params: dict, inputs: dict, nominal=False):
        self.check(f)
        for t in f.targets:
            if t in DRIVE_KEYS or t in RUN_KEYS:
                if f.scale:
                    base = self.base[t]
                    if not isinstance(base, (int, float)) or base is None:
                        raise ValueError(f"cannot scale {t}")
                    drive[t] = base * float(value)
                else:
                    drive[t] = value
            elif t in INPUT_KEYS:
                base = self.nominal_inputs.get(t, 0.0)
                inputs[t] = base * float(value) if f.scale else float(value)
            else:
                for n in self.info.expand(t):
                    if f.scale:
                        nom = self._nominal(n)
                        if isinstance(nom, bool) or nom is None:
                            raise ValueError(f"cannot scale {n} (start {nom!r})")
                        params[n] = nom * float(value)
                    else:
                        params[n] = value

    def spec(self, point: dict, factors: dict, run_id: int, extra: dict | None = None) -> RunSpec:
        drive = dict(self.base)
        params = dict(self.nominal_params)
        inputs = dict(self.nominal_inputs)
        for label, value in point.items():
            self._apply(factors[label], value, drive, params, inputs)
        d = Drive(
            waveform=str(drive["waveform"]),
            vpp=float(drive["vpp"]),
            freq=float(drive["freq"]),
            offset=float(drive["offset"]),
        )
        cols = dict(point)
        if extra:
            cols.update(extra)
        return RunSpec(
            params=params,
            drive=d,
            settle=float(drive["settle"]),
            t_end=None if drive["t_end"] is None else float(drive["t_end"]),
            dt=None if drive["dt"] is None else float(drive["dt"]),
            inputs=inputs,
            tolerance=self.tolerance,
            record=self.record,
            keep_series=self.keep_series,
            run_id=run_id,
            factors=cols,
        )


def build_runs(
    resolver: Resolver,
    grid: list[Factor] = (),
    oat: list[Factor] = (),
    lhs: list[Factor] = (),
    samples: int = 0,
    seed: int = 0,
) -> list[RunSpec]:
    """All runs of a study, numbered from 0."""
    grid, oat, lhs = list(grid), list(oat), list(lhs)
    if oat and lhs:
        raise ValueError("use either one-at-a-time factors or Latin-hypercube factors, not both")
    if lhs and samples < 1:
        raise ValueError("a Latin-hypercube design needs --samples N >= 1")
    factors = {}
    for f in grid + oat + lhs:
        resolver.check(f)
        if f.values is not None and not _is_integer_target(resolver, f):
            # 1 and 1.0 are the same frequency: one type per column
            f.values = [float(v) if isinstance(v, int) and not isinstance(v, bool) else v for v in f.values]
        if f.label in factors:
            raise ValueError(f"factor {f.label} given twice")
        factors[f.label] = f
    grid_pts = (
        [dict(zip([f.label for f in grid], combo)) for combo in itertools.product(*[f.values for f in grid])]
        if grid
        else [{}]
    )
    block: list[tuple[dict, dict]] = []
    if oat:
        base = {}
        for f in oat:
            base[f.label] = f.nominal if f.scale else _nominal_of(resolver, f)
        block.append((dict(base), {"varied": "nominal"}))
        for f in oat:
            for v in f.values:
                if _same(v, base[f.label]):
                    continue
                p = dict(base)
                p[f.label] = v
                block.append((p, {"varied": f.label}))
    elif lhs:
        block = [(p, {}) for p in _lhs_points(lhs, samples, seed)]
    else:
        block = [({}, {})]
    runs = []
    for g in grid_pts:
        for p, extra in block:
            runs.append(resolver.spec({**g, **p}, factors, len(runs), extra))
    return runs


def _is_integer_target(resolver: Resolver, f: Factor) -> bool:
    for t in f.targets:
        v = resolver.info.vars.get(t)
        if v is not None and v.type == "Integer":
            return True
    return False


def _nominal_of(resolver: Resolver, f: Factor):
    t = f.targets[0]
    if t in resolver.base:
        return resolver.base[t]
    if t in INPUT_KEYS:
        return resolver.nominal_inputs.get(t, 0.0)
    return resolver._nominal(resolver.info.expand(t)[0])


def _same(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=0.0)
    return a == b


def with_run_ids(runs: list[RunSpec]) -> list[RunSpec]:
    return [replace(r, run_id=k) for k, r in enumerate(runs)]
