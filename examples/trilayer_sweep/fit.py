"""Fit FMU parameters to measured experiments (docs/fit.md).

Bounded non-linear least squares (scipy ``least_squares``, trust-region reflective) on the
residuals (model − data)·weight/σ of every fitted sample of every experiment. The fitted
parameters are mapped to the unit box, z = (x − x_lo)/(x_hi − x_lo) with x = ln p for a log
parameter and x = p otherwise, so one finite-difference step (``FD_STEP`` in z) suits all of
them. Every simulation, and every column of the forward-difference Jacobian, is one FMU run;
the runs of one residual or Jacobian evaluation go out together to Dask (or run serially).
The fit is started from the given initial point and from Latin-hypercube points of the box
(side by side on Dask, one thread each); the lowest cost wins.

Uncertainty (:mod:`trilayer_sweep.fit_stats`): from a central-difference Jacobian at the
optimum, cov = s²·(JᵀJ)⁺ with s² = Σr²/(m − p).
"""

from __future__ import annotations

import math
import threading
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .experiments import Experiment, ExperimentError, load_experiment
from .fmu import FmuInfo, FmuRunner, default_fmu_path

FD_STEP = 1e-3  # forward-difference step in the unit box (central at the optimum)
FIT_TOLERANCE = 1e-6  # integrator rtol of fit runs (the FMU default): far below the FD step's effect (~3e-3)
FAIL_RESIDUAL = 1e3  # a failed run's scaled residuals: the trust region shrinks away from it
# law coefficients → the parameters bounding the law's argument a (u, −u or 2|u|, docs/model.md §2)
LAWS = {
    "c_sigma_top": ("u_fit_min", "u_fit_max"),
    "c_sigma_bot": ("u_fit_min", "u_fit_max"),
    "c_E_P": ("u_fit_min", "u_fit_max"),
    "c_C_V": ("window_fit_min", "window_fit_max"),
}


class FitError(ValueError):
    """Bad input: the fit does not start."""


@dataclass
class FitParameter:
    """One fitted quantity: an FMU parameter, or a factor on several (``c_C_V*`` scales
    every coefficient of the C_V law; ``c_sigma_top+c_sigma_bot*`` both σ laws by one
    factor). Bounds, scale and initial value are in its own units (a factor: 1 = nominal)."""

    label: str
    targets: tuple
    factor: bool
    lower: float
    upper: float
    log: bool
    initial: float
    nominal: dict = field(default_factory=dict)

    def x(self, p):
        return math.log(p) if self.log else p

    def p(self, x):
        if not self.log:
            return float(x)
        return math.exp(x) if x < 709.0 else math.inf

    @property
    def x_lo(self):
        return self.x(self.lower)

    @property
    def x_hi(self):
        return self.x(self.upper)

    def to_z(self, p):
        return (self.x(p) - self.x_lo) / (self.x_hi - self.x_lo)

    def from_z(self, z):
        return self.p(self.x_lo + float(z) * (self.x_hi - self.x_lo))

    def values(self, p) -> dict:
        if self.factor:
            return {n: v * p for n, v in self.nominal.items()}
        return {n: p for n in self.targets}


def parse_parameters(spec: dict, info: FmuInfo, base: dict) -> list[FitParameter]:
    """``{label: {lower, upper, scale, initial}}`` → FitParameters, every mistake an error."""
    if not spec:
        raise FitError("no parameter to fit")
    out, claimed = [], {}
    for label, opts in spec.items():
        if not isinstance(opts, dict):
            raise FitError(f"parameter {label!r}: expected a table {{lower, upper, scale, initial}}")
        extra = set(opts) - {"lower", "upper", "scale", "initial"}
        if extra:
            raise FitError(f"parameter {label!r}: unknown keys {', '.join(sorted(extra))}")
        factor = label.endswith("*")
        bases = [t.strip() for t in label.rstrip("*").split("+") if t.strip()]
        if len(bases) > 1 and not factor:
            raise FitError(f"parameter {label!r}: several names joined by + need a factor (end the name with *)")
        targets = []
        for b in bases:
            try:
                names = info.expand(b)
            except KeyError:
                raise FitError(
                    f"unknown parameter {b!r} in {label!r} (see `python -m trilayer_sweep params`)"
                ) from None
            if len(names) > 1 and not factor:
                raise FitError(f"{b!r} is a law of {len(names)} coefficients: fit {b}* (a factor) or {names[0]} ...")
            for n in names:
                v = info.vars[n]
                if v.causality != "parameter" or v.type != "Real":
                    raise FitError(f"{n} is not a Real parameter (a {v.type} {v.causality}): it cannot be fitted")
                if n in claimed:
                    raise FitError(f"{n} is fitted twice (by {claimed[n]!r} and {label!r})")
                claimed[n] = label
                targets.append(n)
        try:
            lo, hi = float(opts["lower"]), float(opts["upper"])
        except KeyError as e:
            raise FitError(f"parameter {label!r}: no {e.args[0]} bound") from None
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise FitError(f"parameter {label!r}: bounds must be finite")
        if not lo < hi:
            raise FitError(f"parameter {label!r}: lower bound {lo:g} is not below upper bound {hi:g}")
        scale = opts.get("scale", "log" if lo > 0 else "linear")
        if scale not in ("log", "linear"):
            raise FitError(f"parameter {label!r}: scale must be 'log' or 'linear', got {scale!r}")
        if scale == "log" and lo <= 0:
            raise FitError(f"parameter {label!r}: a log scale needs a lower bound > 0, got {lo:g}")
        nominal = {n: float(base[n]) for n in targets}
        if "initial" in opts:
            init = float(opts["initial"])
        else:
            init = 1.0 if factor else nominal[targets[0]]
            if not lo <= init <= hi:
                init = math.sqrt(lo * hi) if scale == "log" else 0.5 * (lo + hi)
        if not lo <= init <= hi:
            raise FitError(f"parameter {label!r}: initial value {init:g} is outside [{lo:g}, {hi:g}]")
        out.append(FitParameter(label, tuple(targets), factor, lo, hi, scale == "log", init, nominal))
    return out


@dataclass
class FitProblem:
    fmu: Path
    info: FmuInfo
    experiments: list
    parameters: list
    base: dict  # every FMU parameter's value when not fitted
    tolerance: float = FIT_TOLERANCE
    options: dict = field(default_factory=dict)

    @property
    def fitted_experiments(self):
        return [e for e in self.experiments if not e.validation]

    def fmu_values(self, z) -> dict:
        v = dict(self.base)
        for prm, zj in zip(self.parameters, z):
            v.update(prm.values(prm.from_z(zj)))
        return v

    def natural(self, z) -> list[float]:
        return [prm.from_z(zj) for prm, zj in zip(self.parameters, z)]


def build_problem(experiments, parameters: dict, fmu=None, base=None, tolerance=None, options=None, base_dir=None):
    """A FitProblem from experiment tables (dicts as in the experiments file, or Experiments)
    and a parameter table; checks everything before any simulation."""
    fmu = Path(fmu) if fmu else default_fmu_path()
    info = FmuInfo(fmu)
    base_values = {n: info.start(n) for n in info.parameters}
    if base:
        from .ssp import parameter_set

        base_values.update(parameter_set(base, info) if isinstance(base, (str, Path)) else dict(base))
    exps = []
    for e in experiments:
        exps.append(e if isinstance(e, Experiment) else load_experiment(e, Path(base_dir or "."), info, base_values))
    if not exps:
        raise FitError("no experiment given")
    names = [e.name for e in exps]
    if len(set(names)) != len(names):
        raise FitError(f"experiment names must be unique: {names}")
    if not any(not e.validation for e in exps):
        raise FitError("every experiment is marked for validation: none is left to fit")
    prms = parse_parameters(parameters, info, base_values)
    for e in exps:
        clash = [n for p in prms for n in p.targets if n in e.params]
        if clash:
            raise FitError(f"experiment {e.name!r} fixes {', '.join(clash)}, which is also fitted")
    return FitProblem(fmu, info, exps, prms, base_values, tolerance or FIT_TOLERANCE, dict(options or {}))


def load_fit_file(path) -> FitProblem:
    """The experiments file (TOML, docs/fit.md) → FitProblem."""
    path = Path(path)
    try:
        doc = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise FitError(f"{path}: no such file") from None
    except tomllib.TOMLDecodeError as e:
        raise FitError(f"{path}: not valid TOML: {e}") from None
    extra = set(doc) - {"fmu", "base", "tolerance", "fit", "parameters", "experiment"}
    if extra:
        raise FitError(f"{path}: unknown top-level keys {', '.join(sorted(extra))}")
    d = path.parent
    fmu = doc.get("fmu")
    base = doc.get("base")
    return build_problem(
        doc.get("experiment", []),
        doc.get("parameters", {}),
        fmu=(d / fmu) if fmu else None,
        base=(d / base) if base else None,
        tolerance=doc.get("tolerance"),
        options=doc.get("fit", {}),
        base_dir=d,
    )


# -- running the model -----------------------------------------------------------------------
class Evaluator:
    """Runs batches of parameter points: each point → every run of every experiment, all of a
    batch at once (serially, or on Dask, one FMU instance per worker)."""

    def __init__(self, problem: FitProblem, client=None, serial=False):
        self.problem, self.client, self.serial = problem, client, serial
        self.runner = FmuRunner(problem.fmu) if serial or client is None else None
        self.plugin = None
        if self.runner is None:
            from .study import register_fmu

            self.plugin = register_fmu(client, problem.fmu)
        self.n_runs = 0
        self.cpu_seconds = 0.0  # the FMU runs' own CPU time (their threads), summed
        self.cache: dict = {}
        self.lock = threading.Lock()

    def close(self):
        if self.runner is not None:
            self.runner.close()

    def _run(self, specs):
        with self.lock:
            self.n_runs += len(specs)
        if self.runner is not None:
            return [self.runner.run_safe(s) for s in specs]
        from .worker import run_batch_on_worker

        futures = self.client.map(run_batch_on_worker, [[s] for s in specs], plugin_name=self.plugin, pure=False)
        outs = []
        for f in futures:
            try:
                outs.append(f.result()[0])
            except BaseException as exc:  # the worker died
                outs.append({"row": {"status": "failed", "message": f"{type(exc).__name__}: {exc}"}, "series": None})
        return outs

    def evaluate(self, points, experiments=None) -> list[dict]:
        """For each point z: {'r': residuals, 'pred': {exp: prediction}, 'failed': [...],
        'warnings': [...]}; cached by z."""
        exps = experiments if experiments is not None else self.problem.fitted_experiments
        key = lambda z: (tuple(np.round(np.asarray(z, float), 14)), tuple(e.name for e in exps))  # noqa: E731
        todo = [z for z in points if key(z) not in self.cache]
        specs, where = [], []
        for i, z in enumerate(todo):
            values = self.problem.fmu_values(z)
            for e in exps:
                ss = e.specs(values, self.problem.tolerance)
                where.append((i, e, len(specs), len(ss)))
                specs += ss
        outs = self._run(specs) if specs else []
        results = [{"r": [], "pred": {}, "failed": [], "warnings": []} for _ in todo]
        with self.lock:
            self.cpu_seconds += sum(o["row"].get("cpu_s", 0.0) for o in outs)
        for i, e, k0, n in where:
            chunk = outs[k0 : k0 + n]
            res = results[i]
            bad = [o["row"].get("message", "") for o in chunk if o["row"].get("status") != "ok"]
            if bad:
                res["failed"].append(f"{e.name}: {bad[0][:300]}")
                res["r"].append(np.full(_n_residuals(e), FAIL_RESIDUAL))
                continue
            for o in chunk:
                w = o["row"].get("warnings", "")
                if w:
                    res["warnings"] += [x.strip() for x in w.split(" | ") if x.strip()]
            pred = e.predict([o["series"] for o in chunk])
            res["pred"][e.name] = pred
            res["r"].append(e.residuals(pred))
        for z, res in zip(todo, results):
            res["r"] = np.concatenate(res["r"]) if res["r"] else np.zeros(0)
            res["warnings"] = list(dict.fromkeys(res["warnings"]))
            self.cache[key(z)] = res
        return [self.cache[key(z)] for z in points]


def _n_residuals(e: Experiment) -> int:
    if e.kind == "time":
        return int(e.mask.sum()) * len(e.channels)
    return len(e.freq) * (2 if e.phase is not None else 1)


def jacobian(ev: Evaluator, z, central=False, step=FD_STEP):
    """Finite-difference Jacobian of the residuals in z (forward, or central), every column's
    runs in one batch. A step that would leave the box is taken inward."""
    z = np.asarray(z, float)
    pts, hs = [], []
    for j in range(len(z)):
        h = step if z[j] + step <= 1.0 else -step
        if central:
            lo, hi = max(0.0, z[j] - step), min(1.0, z[j] + step)
            a, b = z.copy(), z.copy()
            a[j], b[j] = lo, hi
            pts += [a, b]
            hs.append(hi - lo)
        else:
            a = z.copy()
            a[j] += h
            pts.append(a)
            hs.append(h)
    base = ev.evaluate([z])[0]
    res = ev.evaluate(pts)
    cols = []
    for j, h in enumerate(hs):
        if central:
            cols.append((res[2 * j + 1]["r"] - res[2 * j]["r"]) / h)
        else:
            cols.append((res[j]["r"] - base["r"]) / h)
    return np.column_stack(cols), base, res


# -- the fit -------------------------------------------------------------------------------
def _starts(problem: FitProblem, n: int, seed: int) -> list[np.ndarray]:
    from .design import latin_hypercube

    z0 = np.array([p.to_z(p.initial) for p in problem.parameters])
    pts = [z0]
    if n > 1:
        lhs = latin_hypercube(n - 1, len(z0), np.random.default_rng(seed))
        pts += [0.05 + 0.9 * row for row in lhs]  # off the bounds, where TRF starts badly
    return pts


STATUS = {
    -1: "improper input to least_squares",
    0: "the maximum number of evaluations was reached before convergence",
    1: "converged: gradient below gtol",
    2: "converged: cost change below ftol",
    3: "converged: step below xtol",
    4: "converged: cost change and step below ftol and xtol",
}


def run_least_squares(ev: Evaluator, z0, max_nfev=40, free=None, fixed_z=None):
    """One TRF run from z0 (in the unit box). ``free``: indices fitted (others fixed at
    ``fixed_z``), for the profile."""
    from scipy.optimize import least_squares

    p = len(z0)
    free = list(range(p)) if free is None else list(free)
    full = np.array(fixed_z if fixed_z is not None else z0, float)

    def expand(y):
        z = full.copy()
        z[free] = y
        return z

    failures = []

    def fun(y):
        r = ev.evaluate([expand(y)])[0]
        failures.extend(r["failed"])
        return r["r"]

    def jac(y):
        J, _, res = jacobian(ev, expand(y))
        for x in res:
            failures.extend(x["failed"])
        return J[:, free]

    t0 = time.perf_counter()
    sol = least_squares(
        fun,
        np.clip(np.asarray(z0, float)[free], 0.0, 1.0),
        jac=jac,
        bounds=(0.0, 1.0),
        method="trf",
        x_scale=1.0,
        ftol=1e-8,
        xtol=1e-8,
        gtol=1e-8,
        max_nfev=max_nfev,
    )
    return {
        "z0": np.asarray(z0, float).tolist(),
        "z": expand(sol.x),
        "cost": float(sol.cost),
        "status": int(sol.status),
        "message": STATUS.get(int(sol.status), sol.message),
        "nfev": int(sol.nfev),
        "njev": int(sol.njev or 0),
        "failed_runs": list(dict.fromkeys(failures))[:5],
        "seconds": time.perf_counter() - t0,
    }


def fit(
    experiments,
    parameters=None,
    fmu=None,
    base=None,
    starts=None,
    seed=None,
    scheduler=None,
    workers=None,
    serial=False,
    client=None,
    profile=None,
    max_nfev=None,
    tolerance=None,
    progress=None,
    base_dir=None,
):
    """Fit ``parameters`` (``{label: {lower, upper, scale, initial}}``) to ``experiments``
    (experiment tables or Experiments; or pass a FitProblem, or the path of an experiments
    file, as the only argument). Returns a :class:`~trilayer_sweep.fit_stats.FitResult`.

    starts: how many starts (the initial point, then Latin-hypercube points; default 3);
    scheduler/workers/serial/client: where the runs go (default a LocalCluster of one worker
    per core); profile: a parameter label whose cost profile to compute; base_dir: where
    the experiments' CSV paths are relative to."""
    from . import fit_stats

    if isinstance(experiments, FitProblem):
        problem = experiments
    elif isinstance(experiments, (str, Path)):
        problem = load_fit_file(experiments)
    else:
        problem = build_problem(experiments, parameters, fmu=fmu, base=base, tolerance=tolerance, base_dir=base_dir)
    o = problem.options
    starts = int(starts if starts is not None else o.get("starts", 3))
    seed = int(seed if seed is not None else o.get("seed", 0))
    max_nfev = int(max_nfev if max_nfev is not None else o.get("max_nfev", 40))
    profile = profile if profile is not None else o.get("profile")
    scheduler = scheduler or o.get("scheduler")
    workers = workers or o.get("workers")
    if starts < 1:
        raise FitError("starts must be >= 1")
    if profile is not None and profile not in [p.label for p in problem.parameters]:
        raise FitError(
            f"profile: {profile!r} is not a fitted parameter ({', '.join(p.label for p in problem.parameters)})"
        )
    say = progress or (lambda msg: None)
    own = None
    if not serial and client is None:
        from .study import make_client

        own = client = make_client(scheduler, workers)
    t0 = time.perf_counter()
    ev = Evaluator(problem, client=client, serial=serial)
    try:
        points = _starts(problem, starts, seed)
        if serial or len(points) == 1:
            runs = [run_least_squares(ev, z0, max_nfev=max_nfev) for z0 in points]
        else:
            # the starts side by side, so that the workers are busy while one start waits for
            # its slowest run; each start's path is the same as alone (results are cached by z)
            from concurrent.futures import ThreadPoolExecutor

            with ThreadPoolExecutor(len(points)) as pool:
                runs = list(pool.map(lambda z0: run_least_squares(ev, z0, max_nfev=max_nfev), points))
        for k, r in enumerate(runs):
            say(f"start {k + 1}/{starts}: cost {r['cost']:.6g} after {r['nfev']} evaluations, {r['message']}")
        best = min(runs, key=lambda r: r["cost"])
        result = fit_stats.analyse(problem, ev, best, runs)
        if profile is not None:
            result.profile = fit_stats.profile(problem, ev, result, profile, max_nfev=max(10, max_nfev // 2))
        result.seconds = time.perf_counter() - t0
        result.n_runs = ev.n_runs
        result.extra["run_cpu_s"] = ev.cpu_seconds
        result.workers = 0 if serial else len(client.scheduler_info().get("workers", {}))
        return result
    finally:
        ev.close()
        if own is not None:
            from .study import close_client

            close_client(own)


def law_report(values: dict, problem: FitProblem) -> list[str]:
    """Each fitted law that turns non-positive inside its fitted window (a conductivity,
    capacitance or modulus must stay > 0 there)."""
    fitted = {n for p in problem.parameters for n in p.targets}
    out = []
    for law, (lo_name, hi_name) in LAWS.items():
        names = problem.info.expand(law)
        if not fitted & set(names):
            continue
        c = np.array([values[n] for n in names])
        lo, hi = float(values[lo_name]), float(values[hi_name])
        a = np.linspace(lo, hi, 201)
        y = np.polyval(c[::-1], a)
        if np.min(y) <= 0:
            k = int(np.argmin(y))
            out.append(
                f"law {law}: the fitted coefficients make it {y[k]:.3g} at a = {a[k]:.3g} V, inside its fitted"
                f" window [{lo:g}, {hi:g}] V ({lo_name}, {hi_name}): not a physical value"
            )
    return out


__all__ = ["fit", "FitError", "ExperimentError", "FitParameter", "FitProblem", "build_problem", "load_fit_file"]
