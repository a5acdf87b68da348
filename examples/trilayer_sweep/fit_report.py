"""What a fit writes (docs/fit.md): the fitted set as an SSP 1.0 .ssv and as JSON, and one
HTML page with PNG figures: measured vs fitted per channel and experiment (held-out ones
marked), residuals, the parameter table with intervals, the correlation matrix, the profile."""

from __future__ import annotations

import html
import json
import math
from pathlib import Path

import numpy as np

from .ssp import write_ssv


def write_outputs(result, problem, out_dir, name: str = "fitted") -> dict:
    """fitted.ssv, fit.json, report.html (+ PNGs) in ``out_dir``; returns their paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ssv = write_ssv(
        out / f"{name}.ssv",
        name,
        {n: result.values[n] for n in problem.info.parameters},
        problem.info,
        description="fitted: " + ", ".join(f"{p['label']} = {p['fitted']:.6g}" for p in result.parameters),
    )
    js = out / f"{name}.json"
    js.write_text(json.dumps(result.to_json(), indent=2, default=_json_default))
    rep = write_report(result, problem, out)
    return {"ssv": ssv, "json": js, "report": rep}


def _json_default(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, float) and not math.isfinite(o):
        return None
    return str(o)


def _figure_experiment(e, pred, path: Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    chans = e.channels
    if e.kind == "time":
        fig, axes = plt.subplots(2, len(chans), figsize=(5.2 * len(chans), 5.2), squeeze=False, sharex=True)
        t = e.time
        for j, c in enumerate(chans):
            d, m = e.measured(c), pred[c.column]
            ax, axr = axes[0, j], axes[1, j]
            ax.plot(t, d, ".", ms=2, color="0.55", label="measured")
            ax.plot(
                t,
                m,
                "-",
                lw=1.2,
                color="C3" if e.validation else "C0",
                label="validation" if e.validation else "fitted",
            )
            if not e.mask.all():
                ax.plot(t[~e.mask], d[~e.mask], ".", ms=2, color="0.85")
            ax.set_title(f"{c.name}" + (f" (spot at {c.spot * 1e3:g} mm)" if c.spot is not None else ""))
            ax.legend(fontsize=8)
            axr.plot(t[e.mask], ((m - d) / c.sigma)[e.mask], ".", ms=2, color="C1")
            axr.axhline(0, color="k", lw=0.6)
            axr.set_ylabel("residual / σ")
            axr.set_xlabel("time (s)")
    else:
        c = chans[0]
        n = 2 if e.phase is not None else 1
        fig, axes = plt.subplots(1, n, figsize=(5.2 * n, 3.8), squeeze=False)
        ax = axes[0, 0]
        ax.errorbar(e.freq, e.amplitude, yerr=c.sigma, fmt="o", color="0.5", label="measured")
        ax.plot(e.freq, pred["amplitude"], "s-", color="C3" if e.validation else "C0", label="model")
        ax.set_xscale("log")
        ax.set_xlabel("frequency (Hz)")
        ax.set_title(f"{c.name} amplitude")
        ax.legend(fontsize=8)
        if e.phase is not None:
            ax = axes[0, 1]
            ax.errorbar(e.freq, e.phase, yerr=e.sigma_phase, fmt="o", color="0.5")
            ax.plot(e.freq, pred["phase"], "s-", color="C0")
            ax.set_xscale("log")
            ax.set_xlabel("frequency (Hz)")
            ax.set_title(f"{c.name} phase (deg)")
    fig.suptitle(f"{e.name}" + ("  — held out for validation" if e.validation else ""))
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _figure_correlation(result, path: Path):
    import matplotlib.pyplot as plt

    c = np.array(result.correlation, float)
    p = len(result.labels)
    fig, ax = plt.subplots(figsize=(1.2 * p + 2.5, 1.0 * p + 1.8))
    im = ax.imshow(np.nan_to_num(c, nan=0.0), vmin=-1, vmax=1, cmap="RdBu_r")
    for i in range(p):
        for j in range(p):
            ax.text(j, i, "—" if not np.isfinite(c[i, j]) else f"{c[i, j]:+.2f}", ha="center", va="center", fontsize=8)
    ax.set_xticks(range(p), result.labels, rotation=30, ha="right", fontsize=8)
    ax.set_yticks(range(p), result.labels, fontsize=8)
    fig.colorbar(im, ax=ax, shrink=0.8)
    ax.set_title("correlation")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _figure_profile(prof: dict, path: Path):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.2, 3.6))
    ax.plot(prof["values"], prof["delta_cost_over_s2"], "o-")
    ax.axhline(prof["level95"], color="C3", ls="--", lw=0.8, label="95 % (χ²₁/2)")
    ax.set_xlabel(prof["parameter"])
    ax.set_ylabel("Δcost / s²")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _fmt(x):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "—"
    return f"{x:.5g}"


def write_report(result, problem, out: Path) -> Path:
    figs = []
    for k, e in enumerate(problem.experiments):
        if e.name not in result.predictions:
            continue
        f = out / f"fit_{k}_{_safe(e.name)}.png"
        _figure_experiment(e, result.predictions[e.name], f)
        figs.append((e, f.name))
    _figure_correlation(result, out / "fit_correlation.png")
    if result.profile:
        _figure_profile(result.profile, out / "fit_profile.png")
    esc = html.escape
    rows = "".join(
        f"<tr class={'bad' if not p['identifiable'] else 'ok'}><td>{esc(p['label'])}</td><td>{esc(p['scale'])}</td>"
        f"<td>[{_fmt(p['lower'])}, {_fmt(p['upper'])}]</td><td>{_fmt(p['start'])}</td>"
        f"<td><b>{_fmt(p['fitted'])}</b></td>"
        f"<td>[{_fmt(p['lower95'])}, {_fmt(p['upper95'])}]</td><td>{esc(p['note'])}</td></tr>"
        for p in result.parameters
    )
    exp_rows = "".join(
        f"<tr><td>{esc(e.name)}</td><td>{e.kind}</td><td>{'validation' if e.validation else 'fit'}</td>"
        f"<td>{esc(', '.join(c.name for c in e.channels))}</td>"
        f"<td>{_fmt(result.validation.get(e.name) if e.validation else result.fit_rms.get(e.name))}</td></tr>"
        for e in problem.experiments
    )
    warn = "".join(f"<li>{esc(w)}</li>" for w in result.warnings) or "<li>none</li>"
    unid = "".join(f"<li><b>{esc(a)}</b>: {esc(b)}</li>" for a, b in result.unidentifiable) or "<li>none</li>"
    starts = "".join(
        f"<tr><td>{k + 1}</td><td>{s['cost']:.6g}</td><td>{s['nfev']}</td><td>{esc(s['message'])}</td></tr>"
        for k, s in enumerate(result.starts)
    )
    figures = "".join(
        f"<h3>{esc(e.name)}{' (held out for validation)' if e.validation else ''}</h3>"
        f'<img src="{f}" alt="{esc(e.name)}">'
        for e, f in figs
    )
    prof = ""
    if result.profile:
        prof = f'<h2>Profile of {esc(result.profile["parameter"])}</h2><img src="fit_profile.png" alt="profile">'
    body = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>Fit report</title>
<style>body{{font-family:sans-serif;max-width:1150px;margin:1.5em auto;color:#222}}
table{{border-collapse:collapse;margin:.5em 0}}td,th{{border:1px solid #bbb;padding:3px 8px;font-size:13px}}
th{{background:#eee}}tr.bad td{{background:#fde2e2}}.status{{font-size:15px}}img{{max-width:100%}}</style></head>
<body><h1>Fit of the TrilayerActuator FMU</h1>
<p class="status"><b>{"Fitted" if result.success else "NOT converged"}</b> ({esc(result.message)}).
Cost {result.cost:.6g} over {result.m} residuals, s² = {result.chi2_reduced:.4g}
(1 when the stated noise levels are right); {len(result.starts)} starts, {result.n_runs} FMU runs,
{result.seconds:.1f} s on {result.workers or "no"} Dask workers{" (serial)" if not result.workers else ""}.</p>
<h2>Parameters</h2>
<table><tr><th>parameter</th><th>scale</th><th>bounds</th><th>start</th><th>fitted</th><th>95 % interval</th>
<th>note</th></tr>
{rows}</table>
<p>Intervals are local (linearised at the optimum, Student t): see docs/fit.md. A factor (name ending in *)
multiplies every coefficient of the law(s) named.</p>
<h3>Not identifiable from these data</h3><ul>{unid}</ul>
<h3>Warnings</h3><ul>{warn}</ul>
<h2>Experiments</h2>
<table><tr><th>experiment</th><th>kind</th><th>use</th><th>channels</th><th>rms residual / σ</th></tr>{exp_rows}</table>
{figures}
<h2>Correlation matrix</h2><img src="fit_correlation.png" alt="correlation">
{prof}
<h2>Starts</h2><table><tr><th>#</th><th>cost</th><th>evaluations</th><th>status</th></tr>{starts}</table>
</body></html>
"""
    path = out / "report.html"
    path.write_text(body, encoding="utf-8")
    return path


def _safe(s: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in s)
