"""``python -m trilayer_sweep fit-bench``: the wall time of a 4-parameter fit (α, ζ, a σ-law
factor, a C_V-law factor) to two synthetic 20 s experiments (a ±1 V step and a 1 Hz sine,
current and a laser spot sampled every 10 ms, 1 % noise) on LocalClusters of 1 and 2
workers (docs/fit.md, "Speed"). The same fit on each; LocalCluster start-up included."""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

from . import synthetic
from .fit import fit
from .fmu import FmuInfo

TRUE_FACTORS = {"alpha": 1.3, "zeta": 0.7, "sigma": 1.25, "C_V": 0.8}


def problem_tables(info: FmuInfo, t_end: float = 20.0, dt: float = 0.01):
    """The bench's (and the fit test's) truth, experiment tables and parameter table."""
    base = {n: info.start(n) for n in info.parameters}
    truth = {"alpha": base["alpha"] * TRUE_FACTORS["alpha"], "zeta": base["zeta"] * TRUE_FACTORS["zeta"]}
    truth.update(
        synthetic.scaled_laws(
            info,
            base,
            {"c_sigma_top": TRUE_FACTORS["sigma"], "c_sigma_bot": TRUE_FACTORS["sigma"], "c_C_V": TRUE_FACTORS["C_V"]},
        )
    )
    chans = [{"name": "i", "sigma": 5e-5}, {"name": "laser", "spot": 4e-3, "sigma": 3e-5}]
    step = {"name": "step", "csv": "step.csv", "input": "hold", "channels": chans}
    sine = {"name": "sine", "csv": "sine.csv", "input": "linear", "channels": chans}
    params = {
        "alpha": {"lower": base["alpha"] / 4, "upper": base["alpha"] * 4},
        "zeta": {"lower": 0.01, "upper": 1.0},
        "c_sigma_top+c_sigma_bot*": {"lower": 0.25, "upper": 4.0},
        "c_C_V*": {"lower": 0.25, "upper": 4.0},
    }
    inputs = {"step": synthetic.step_input(t_end, dt), "sine": synthetic.sine_input(t_end, dt, 2.0, 1.0)}
    return truth, [step, sine], params, inputs


def bench(fmu, workers=(1, 2), starts: int = 3, t_end: float = 20.0, seed: int = 1, out_json=None) -> dict:
    info = FmuInfo(fmu)
    truth, tables, params, inputs = problem_tables(info, t_end)
    d = Path(tempfile.mkdtemp(prefix="trilayer_fit_bench_"))
    for k, t in enumerate(tables):
        synthetic.synthesize(fmu, t, d, truth, seed=seed + k, inputs=inputs[t["name"]])
    out = {"t_end": t_end, "starts": starts, "parameters": list(params), "runs": {}}
    for w in workers:
        t0 = time.perf_counter()
        res = fit(tables, params, fmu=fmu, base_dir=d, starts=starts, workers=w)
        el = time.perf_counter() - t0
        cpu = res.extra["run_cpu_s"]
        load = os.getloadavg()[0]
        out["runs"][str(w)] = {
            "wall_s": el,
            "fit_s": res.seconds,
            "fmu_runs": res.n_runs,
            "run_cpu_s": cpu,
            "load_avg_1min_after": load,
            "cost": res.cost,
        }
        print(
            f"{w} worker(s): {el:.1f} s wall, {res.n_runs} FMU runs of {cpu:.1f} s CPU in all,"
            f" cost {res.cost:.6g}, {res.message} (load average {load:.1f} after)"
        )
    if out_json:
        Path(out_json).write_text(json.dumps(out, indent=2))
    return out


def coverage(fmu, seeds: int = 20, t_end: float = 3.0, starts: int = 1, workers=None, out_json=None) -> dict:
    """How often each true value lies inside its reported 95 % interval over ``seeds``
    noise draws of the short (3 s) problem of the tests: about 95 % if the intervals are
    right (binomial: 20 draws give 19 ± 1)."""
    from .study import close_client, make_client

    info = FmuInfo(fmu)
    truth, tables, params, inputs = problem_tables(info, t_end)
    true = {
        "alpha": truth["alpha"],
        "zeta": truth["zeta"],
        "c_sigma_top+c_sigma_bot*": TRUE_FACTORS["sigma"],
        "c_C_V*": TRUE_FACTORS["C_V"],
    }
    inside = {k: 0 for k in true}
    client = make_client(None, workers)
    try:
        for s in range(seeds):
            d = Path(tempfile.mkdtemp(prefix="trilayer_fit_coverage_"))
            for k, t in enumerate(tables):
                synthetic.synthesize(fmu, t, d, truth, seed=1000 + 10 * s + k, inputs=inputs[t["name"]])
            res = fit(tables, params, fmu=fmu, base_dir=d, starts=starts, client=client)
            for p in res.parameters:
                inside[p["label"]] += int(p["lower95"] <= true[p["label"]] <= p["upper95"])
            print(
                f"seed {s}: "
                + ", ".join(
                    f"{p['label']} {'in' if p['lower95'] <= true[p['label']] <= p['upper95'] else 'OUT'}"
                    for p in res.parameters
                )
            )
    finally:
        close_client(client)
    out = {"seeds": seeds, "t_end": t_end, "inside": inside}
    print("inside the 95 % interval: " + ", ".join(f"{k} {v}/{seeds}" for k, v in inside.items()))
    if out_json:
        Path(out_json).write_text(json.dumps(out, indent=2))
    return out
