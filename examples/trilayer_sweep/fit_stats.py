"""The statistics of a fit (docs/fit.md, "Statistics and their limits").

At the optimum z* (unit box), with J the central-difference Jacobian of the m scaled
residuals r in z and p fitted parameters:

    s² = Σ r² / (m − p)                          residual variance (1 if σ's are right)
    cov_z = s² · (JᵀJ)⁺                           pseudo-inverse through the SVD of J
    σ_x = σ_z · (x_hi − x_lo)                     x = ln p (log scale) or p
    95 % interval: x* ± t₀.₉₇₅(m − p) · σ_x       mapped back to p (log: a factor band)

A direction of parameter space that J does not see (a singular value below 1e-9 of the
largest) has infinite variance: every parameter with a share in it is unidentifiable. So is
one whose interval is wider than its bounds, and each of a pair with |corr| > 0.95.
These are local, linearised statements: see docs/fit.md for their limits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

RCOND = 1e-9
CORR_LIMIT = 0.95
STEADY_LIMIT = 0.005  # a frequency row's amplitude may differ by 0.5 % between windows T/2 apart


@dataclass
class FitResult:
    parameters: list  # one dict per fitted parameter
    correlation: list  # p × p (NaN where a variance is infinite)
    labels: list
    cost: float
    chi2_reduced: float  # s²
    m: int
    success: bool
    message: str
    starts: list
    warnings: list
    unidentifiable: list  # [(label, reason)]
    values: dict  # every FMU parameter at the optimum
    predictions: dict  # experiment name → prediction (fitted and validation)
    validation: dict  # experiment name → {rms of scaled residuals}
    fit_rms: dict  # experiment name → rms of scaled residuals
    z: list
    profile: dict | None = None
    seconds: float = 0.0
    n_runs: int = 0
    workers: int = 0
    extra: dict = field(default_factory=dict)

    def table(self) -> str:
        """The parameter table as text."""
        rows = [f"{'parameter':28s} {'start':>11s} {'fitted':>11s} {'95 % interval':>27s}  note"]
        for p in self.parameters:
            iv = f"[{_g(p['lower95'])}, {_g(p['upper95'])}]"
            rows.append(f"{p['label']:28s} {_g(p['start']):>11s} {_g(p['fitted']):>11s} {iv:>27s}  {p['note']}")
        return "\n".join(rows)

    def to_json(self) -> dict:
        return {
            "success": self.success,
            "message": self.message,
            "cost": self.cost,
            "chi2_reduced": self.chi2_reduced,
            "residuals": self.m,
            "parameters": self.parameters,
            "correlation": {"labels": self.labels, "matrix": _nan_none(self.correlation)},
            "unidentifiable": [{"parameter": a, "reason": b} for a, b in self.unidentifiable],
            "warnings": self.warnings,
            "starts": [
                {k: (list(map(float, v)) if k in ("z", "z0") else v) for k, v in s.items()} for s in self.starts
            ],
            "fit_rms": self.fit_rms,
            "validation_rms": self.validation,
            "profile": self.profile,
            "seconds": self.seconds,
            "runs": self.n_runs,
            "workers": self.workers,
            "fmu_values": self.values,
        }


def _g(x):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "—"
    return f"{x:.4g}"


def _nan_none(m):
    return [[None if (v is None or not math.isfinite(v)) else v for v in row] for row in m]


def covariance(J: np.ndarray, r: np.ndarray):
    """(cov_z, s², singular values, null-space shares) of residuals r with Jacobian J."""
    m, p = J.shape
    s2 = float(r @ r) / max(1, m - p)
    U, S, Vt = np.linalg.svd(J, full_matrices=False)
    keep = S > RCOND * (S[0] if len(S) and S[0] > 0 else 1.0)
    V = Vt.T
    inv = (V[:, keep] / S[keep] ** 2) @ V[:, keep].T
    null_share = np.sum(V[:, ~keep] ** 2, axis=1) if (~keep).any() else np.zeros(p)
    cov = s2 * inv
    cov[null_share > 1e-6, :] = np.inf
    cov[:, null_share > 1e-6] = np.inf
    return cov, s2, S, null_share


def analyse(problem, ev, best: dict, runs: list) -> FitResult:
    from scipy.stats import t as student_t

    from .fit import jacobian, law_report

    z = np.asarray(best["z"], float)
    J, base, _ = jacobian(ev, z, central=True)
    r = base["r"]
    m, p = J.shape
    cov, s2, S, null_share = covariance(J, r)
    tq = float(student_t.ppf(0.975, max(1, m - p)))
    sig_z = np.sqrt(np.where(np.isfinite(np.diag(cov)), np.diag(cov), np.inf))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sig_z, sig_z)
    corr[~np.isfinite(corr)] = np.nan
    np.fill_diagonal(corr, 1.0)
    params, unident = [], []
    for j, prm in enumerate(problem.parameters):
        span = prm.x_hi - prm.x_lo
        xs = prm.x_lo + z[j] * span
        sx = sig_z[j] * span
        lo95 = prm.p(xs - tq * sx) if math.isfinite(sx) else -math.inf if not prm.log else 0.0
        hi95 = prm.p(xs + tq * sx) if math.isfinite(sx) else math.inf
        reasons = []
        if not math.isfinite(sig_z[j]):
            reasons.append("the data do not depend on it (zero sensitivity)")
        elif 2 * tq * sig_z[j] > 1.0:
            reasons.append("its 95 % interval is wider than its bounds")
        partners = [
            f"{problem.parameters[k].label} ({corr[j, k]:+.3f})"
            for k in range(p)
            if k != j and np.isfinite(corr[j, k]) and abs(corr[j, k]) > CORR_LIMIT
        ]
        if partners:
            reasons.append("correlated with " + ", ".join(partners))
        at_bound = z[j] < 1e-6 or z[j] > 1 - 1e-6
        note = "; ".join(reasons) + ("; " if reasons and at_bound else "") + ("at a bound" if at_bound else "")
        if reasons:
            unident.append((prm.label, "; ".join(reasons)))
        params.append(
            {
                "label": prm.label,
                "targets": list(prm.targets),
                "factor": prm.factor,
                "scale": "log" if prm.log else "linear",
                "lower": prm.lower,
                "upper": prm.upper,
                "start": prm.initial,
                "fitted": prm.from_z(z[j]),
                "sigma": sx if prm.log is False else None,
                "sigma_log": sx if prm.log else None,
                "lower95": lo95,
                "upper95": hi95,
                "identifiable": not reasons,
                "note": note,
            }
        )
    values = problem.fmu_values(z)
    warnings = []
    if best["status"] <= 0:
        warnings.append(f"the best start did not converge: {best['message']}")
    if best["failed_runs"]:
        warnings.append(
            "runs failed during the fit (their residuals were set large): " + " | ".join(best["failed_runs"])
        )
    if s2 > 4.0:
        warnings.append(
            f"residual variance s² = {s2:.3g} ≫ 1: the model does not reproduce the data to their stated noise"
            " (wrong noise levels, a missing effect, or a local minimum); intervals are scaled by s²"
        )
    warnings += law_report(values, problem)
    warnings += [w for w in base["warnings"] if w.startswith("law ")]
    preds = dict(base["pred"])
    fit_rms = {}
    for e in problem.fitted_experiments:
        if e.name in preds:
            rr = e.residuals(preds[e.name])
            fit_rms[e.name] = float(np.sqrt(np.mean(rr**2)))
    val = {}
    held = [e for e in problem.experiments if e.validation]
    if held:
        out = ev.evaluate([z], experiments=held)[0]
        preds.update(out["pred"])
        for e in held:
            if e.name in out["pred"]:
                rr = e.residuals(out["pred"][e.name])
                val[e.name] = float(np.sqrt(np.mean(rr**2)))
        warnings += [f"validation run failed: {f}" for f in out["failed"]]
    for e in problem.experiments:
        ch = preds.get(e.name, {}).get("period_change") if e.kind == "frequency" else None
        if ch is not None and np.max(ch) > STEADY_LIMIT:
            k = int(np.argmax(ch))
            warnings.append(
                f"{e.name}: at {e.freq[k]:g} Hz the amplitude still changes by {100 * ch[k]:.2g} % from the window"
                f" to half a period earlier: not yet at periodic steady state (raise settle above {e.settle:g} s)"
            )
    converged = [s for s in runs if s["status"] > 0]
    success = best["status"] > 0 and not best["failed_runs"]
    msg = best["message"] if success else "the fit did not converge: " + best["message"]
    if best["failed_runs"] and best["status"] > 0:
        msg = "the fit ended, but FMU runs failed on the way: " + best["failed_runs"][0]
    spread = [s["cost"] for s in converged]
    if len(spread) > 1 and max(spread) > 1.01 * min(spread) + 1e-9:
        warnings.append(
            f"the starts ended at different costs ({', '.join(f'{c:.4g}' for c in spread)}): several local minima;"
            " the lowest is reported"
        )
    return FitResult(
        parameters=params,
        correlation=corr.tolist(),
        labels=[p.label for p in problem.parameters],
        cost=float(0.5 * r @ r),
        chi2_reduced=s2,
        m=m,
        success=success,
        message=msg,
        starts=runs,
        warnings=list(dict.fromkeys(warnings)),
        unidentifiable=unident,
        values=values,
        predictions=preds,
        validation=val,
        fit_rms=fit_rms,
        z=z.tolist(),
        extra={"singular_values": S.tolist(), "t975": tq},
    )


def profile(problem, ev, result: FitResult, label: str, points: int = 9, max_nfev: int = 20) -> dict:
    """The cost along one parameter with the others re-fitted at each point (warm-started
    from the optimum), over x* ± 3σ clipped to the bounds (the whole box if σ is infinite).
    Returned as Δcost/s² (≈ χ²/2: the 95 % level of one parameter is 3.84/2)."""
    from .fit import run_least_squares

    j = [p.label for p in problem.parameters].index(label)
    prm = problem.parameters[j]
    z = np.asarray(result.z, float)
    info = result.parameters[j]
    s = info["sigma_log"] if prm.log else info["sigma"]
    span = prm.x_hi - prm.x_lo
    if s is not None and math.isfinite(s) and s > 0:
        lo, hi = max(0.0, z[j] - 3 * s / span), min(1.0, z[j] + 3 * s / span)
    else:
        lo, hi = 0.0, 1.0
    grid = np.unique(np.concatenate([np.linspace(lo, hi, points), [z[j]]]))
    free = [k for k in range(len(z)) if k != j]
    costs = []
    for g in grid:
        zf = z.copy()
        zf[j] = g
        if free:
            r = run_least_squares(ev, zf, max_nfev=max_nfev, free=free, fixed_z=zf)
            c = r["cost"]
        else:
            c = float(0.5 * np.sum(ev.evaluate([zf])[0]["r"] ** 2))
        costs.append(c)
    s2 = max(result.chi2_reduced, 1e-300)
    return {
        "parameter": label,
        "values": [prm.from_z(g) for g in grid],
        "cost": costs,
        "delta_cost_over_s2": [(c - result.cost) / s2 for c in costs],
        "level95": 0.5 * 3.841,
    }
