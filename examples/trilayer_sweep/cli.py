"""Command line: ``python -m trilayer_sweep {run,bench,params,fit,fit-bench} ...`` (docs/sweep.md,
docs/fit.md)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from .design import Resolver, build_runs, parse_factor
from .drive import WAVEFORMS, Drive
from .fmu import FmuInfo, default_fmu_path


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m trilayer_sweep",
        description="Parameter studies of the TrilayerActuator FMU on Dask distributed.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=(
            "factor syntax: NAME=VALUES (absolute) or NAME*=VALUES (times the nominal value);\n"
            "  NAME: an FMU parameter (zeta, c_E_P[0]), an array base (c_E_P = all its elements),\n"
            "  several joined by + (c_sigma_top+c_sigma_bot), a drive key (waveform, vpp, freq,\n"
            "  offset, settle, t_end, dt) or a constant input (F_tip_x, F_tip_y);\n"
            "  VALUES: a,b,c | lin:A:B:N | log:A:B:N; Latin-hypercube ranges: A:B | log:A:B.\n"
            "example: python -m trilayer_sweep run --grid freq=0.1,16 --oat 'c_E_P*=0.8,1.2' \\\n"
            "           --oat 'L*=0.8,1.2' --set vpp=2.4 --out out/sweep/fig16.csv"
        ),
    )
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("run", help="run a study and write its table")
    r.add_argument("--fmu", default=None, help="FMU file (default: $TRILAYER_FMU or target/fmu/TrilayerActuator.fmu)")
    r.add_argument(
        "--out", default=None, help="table file, .parquet (needs pyarrow) or .csv (default out/sweep/results.*)"
    )
    r.add_argument("--grid", action="append", default=[], metavar="SPEC", help="a factor of the full grid (repeatable)")
    r.add_argument(
        "--oat",
        action="append",
        default=[],
        metavar="SPEC",
        help="a one-at-a-time factor: nominal run + each value alone (repeatable)",
    )
    r.add_argument(
        "--lhs",
        action="append",
        default=[],
        metavar="SPEC",
        help="a Latin-hypercube factor with a range A:B or log:A:B (repeatable)",
    )
    r.add_argument("--samples", type=int, default=0, help="number of Latin-hypercube points")
    r.add_argument("--seed", type=int, default=0, help="seed of the Latin hypercube (default 0)")
    r.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="fix a parameter, drive key or input for every run (repeatable; NAME*=X scales)",
    )
    r.add_argument(
        "--waveform", default="square", choices=[w for w in WAVEFORMS], help="drive waveform (default square)"
    )
    r.add_argument(
        "--vpp", type=float, default=Drive.vpp, help=f"drive peak-to-peak voltage, V (default {Drive.vpp:g})"
    )
    r.add_argument("--freq", type=float, default=Drive.freq, help=f"drive frequency, Hz (default {Drive.freq:g})")
    r.add_argument(
        "--settle",
        type=float,
        default=4.0,
        help="settling time before the analysed last period: max(period, SETTLE) s (default 4)",
    )
    r.add_argument("--t-end", type=float, default=None, help="run length, s (default: settle + one period)")
    r.add_argument(
        "--dt", type=float, default=None, help="communication step in the analysed period (default min(T/200, 10 ms))"
    )
    r.add_argument("--tolerance", type=float, default=None, help="relative tolerance passed to setupExperiment")
    r.add_argument(
        "--timeseries",
        nargs="?",
        const="",
        default=None,
        metavar="VARS",
        help="also write the time series (comma-separated extra outputs, e.g. 'v[9],E_kin')",
    )
    r.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler, e.g. tcp://host:8786")
    r.add_argument("--workers", type=int, default=None, help="LocalCluster worker processes (default: all cores)")
    r.add_argument("--serial", action="store_true", help="run in this process, without Dask")
    r.add_argument("--batch", type=int, default=None, help="runs per Dask task (default: n/(8 workers), 1..16)")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    r.add_argument("--dry-run", action="store_true", help="print the runs, do not run them")

    b = sub.add_parser("bench", help="runs/s of the 0.1 Hz experiment, serial vs LocalCluster")
    b.add_argument("--fmu", default=None, help="FMU file (default: $TRILAYER_FMU or target/fmu/TrilayerActuator.fmu)")
    b.add_argument("--runs", type=int, default=32, help="runs per round (default 32)")
    b.add_argument("--repeats", type=int, default=5, help="rounds per side; the median is reported (default 5)")
    b.add_argument("--batch", type=int, default=None, help="runs per Dask task (default: auto)")
    b.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: all cores)")
    b.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler instead of a LocalCluster")
    b.add_argument("--json", default=None, help="also write the numbers to this JSON file")

    r.add_argument(
        "--parameter-set", default=None, metavar="SSV", help="an SSP .ssv whose values every run starts from"
    )

    f = sub.add_parser("fit", help="fit parameters to measurements (docs/fit.md)")
    f.add_argument("experiments", help="the experiments file (TOML)")
    f.add_argument(
        "--out", default="out/fit", help="directory of fitted.ssv, fitted.json, report.html (default out/fit)"
    )
    f.add_argument("--starts", type=int, default=None, help="number of starts (default [fit] starts, else 3)")
    f.add_argument("--seed", type=int, default=None, help="seed of the Latin-hypercube starts")
    f.add_argument("--profile", default=None, metavar="PARAMETER", help="also profile the cost along this parameter")
    f.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler")
    f.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: all cores)")
    f.add_argument("--serial", action="store_true", help="run in this process, without Dask")

    fb = sub.add_parser("fit-bench", help="wall time of a 4-parameter fit to two 20 s experiments, 1 and 2 workers")
    fb.add_argument("--fmu", default=None, help="FMU file (default: $TRILAYER_FMU or target/fmu/TrilayerActuator.fmu)")
    fb.add_argument("--workers", default="1,2", help="comma list of LocalCluster sizes (default 1,2)")
    fb.add_argument("--starts", type=int, default=3, help="starts per fit (default 3)")
    fb.add_argument("--json", default=None, help="also write the numbers to this JSON file")
    fb.add_argument(
        "--coverage",
        type=int,
        default=0,
        metavar="N",
        help="instead: over N noise draws of the tests' 3 s problem, how often each true value is inside its interval",
    )

    q = sub.add_parser("params", help="list the FMU's parameters and their start values")
    q.add_argument("--fmu", default=None, help="FMU file (default: $TRILAYER_FMU or target/fmu/TrilayerActuator.fmu)")
    return p


def cmd_run(a) -> int:
    from .study import run_study
    from .table import default_extension, write_series, write_table

    fmu = Path(a.fmu) if a.fmu else default_fmu_path()
    info = FmuInfo(fmu)
    record = tuple(v.strip() for v in (a.timeseries or "").split(",") if v.strip())
    for v in record:
        if v not in info.vars:
            raise SystemExit(f"--timeseries: the FMU has no variable {v!r}")
    base_params = None
    if a.parameter_set:
        from .ssp import parameter_set

        base_params = parameter_set(a.parameter_set, info)
    resolver = Resolver(
        info,
        Drive(a.waveform, a.vpp, a.freq),
        fixed=[parse_factor(s) for s in a.set],
        settle=a.settle,
        t_end=a.t_end,
        dt=a.dt,
        record=record,
        keep_series=a.timeseries is not None,
        tolerance=a.tolerance,
        base_params=base_params,
    )
    runs = build_runs(
        resolver,
        [parse_factor(s) for s in a.grid],
        [parse_factor(s) for s in a.oat],
        [parse_factor(s, "lhs") for s in a.lhs],
        a.samples,
        a.seed,
    )
    if a.dry_run:
        for s in runs:
            print(s.run_id, s.factors, s.drive.describe(), s.params)
        return 0
    out = Path(a.out) if a.out else Path("out/sweep/results" + default_extension())
    where = "in this process" if a.serial else (a.scheduler or f"a LocalCluster of {a.workers or 'all'} workers")
    print(f"{len(runs)} runs of {fmu} {where}", file=sys.stderr)
    t0 = time.perf_counter()
    rows, series = run_study(
        fmu, runs, scheduler=a.scheduler, workers=a.workers, serial=a.serial, progress=not a.no_progress, batch=a.batch
    )
    el = time.perf_counter() - t0
    write_table(rows, out)
    sp = write_series(series, out) if a.timeseries is not None else None
    failed = [r for r in rows if r.get("status") != "ok"]
    print(
        f"wrote {out}"
        + (f" and {sp}" if sp else "")
        + f": {len(rows)} runs, {len(failed)} failed, {el:.1f} s ({len(rows) / el:.2f} runs/s"
        + ("" if a.serial or a.scheduler else ", LocalCluster start-up included")
        + ")",
        file=sys.stderr,
    )
    for r in failed[:5]:
        print(f"  run {r['run_id']} failed: {r.get('message', '')[:300]}", file=sys.stderr)
    return 0


def cmd_bench(a) -> int:
    from .bench import bench

    fmu = Path(a.fmu) if a.fmu else default_fmu_path()
    res = bench(fmu, runs=a.runs, repeats=a.repeats, workers=a.workers, scheduler=a.scheduler, batch=a.batch)
    if a.json:
        Path(a.json).parent.mkdir(parents=True, exist_ok=True)
        Path(a.json).write_text(json.dumps(res, indent=2))
    return 0


def cmd_fit(a) -> int:
    from .fit import FitError, fit, load_fit_file
    from .fit_report import write_outputs

    try:
        problem = load_fit_file(a.experiments)
    except (FitError, KeyError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    say = lambda m: print(m, file=sys.stderr)  # noqa: E731
    res = fit(
        problem,
        starts=a.starts,
        seed=a.seed,
        profile=a.profile,
        scheduler=a.scheduler,
        workers=a.workers,
        serial=a.serial,
        progress=say,
    )
    paths = write_outputs(res, problem, a.out)
    print(res.table())
    print(f"\n{res.message}; s² = {res.chi2_reduced:.4g}, {res.n_runs} runs in {res.seconds:.1f} s")
    for lbl, why in res.unidentifiable:
        print(f"not identifiable: {lbl}: {why}")
    for w in res.warnings:
        print(f"warning: {w}")
    print("wrote " + ", ".join(str(p) for p in paths.values()))
    return 0 if res.success else 1


def cmd_fit_bench(a) -> int:
    from .fit_bench import bench

    fmu = Path(a.fmu) if a.fmu else default_fmu_path()
    if a.coverage:
        from .fit_bench import coverage

        coverage(fmu, seeds=a.coverage, out_json=a.json)
        return 0
    bench(fmu, workers=[int(w) for w in a.workers.split(",")], starts=a.starts, out_json=a.json)
    return 0


def cmd_params(a) -> int:
    info = FmuInfo(Path(a.fmu) if a.fmu else default_fmu_path())
    for n in info.parameters:
        v = info.vars[n]
        print(f"{n:18s} {v.type:8s} {v.start!r}")
    return 0


def main(argv=None) -> int:
    a = _parser().parse_args(argv)
    try:
        return {"run": cmd_run, "bench": cmd_bench, "params": cmd_params, "fit": cmd_fit, "fit-bench": cmd_fit_bench}[
            a.command
        ](a)
    except (KeyError, ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
