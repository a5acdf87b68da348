"""Benchmark: runs per second of the FMU's default experiment (its square-wave drive, from
``default_experiment``), serial in this process against a Dask LocalCluster (or a given scheduler).

Both sides are warmed up first (FMU extracted and instantiated, one run done), so the
numbers are the steady rate a long study sees; cluster start-up is reported separately.
Each side does ``repeats`` rounds of ``runs`` runs; the median round rate is reported.
"""

from __future__ import annotations

import os
import statistics
import time

from .default_experiment import STOP
from .drive import Drive
from .fmu import FmuRunner, RunSpec
from .study import close_client, make_client, register_fmu, run_dask


def experiment(run_id: int = 0) -> RunSpec:
    return RunSpec(drive=Drive("square"), t_end=STOP, run_id=run_id)


def bench(
    fmu_path,
    runs: int = 32,
    repeats: int = 5,
    workers: int | None = None,
    scheduler: str | None = None,
    batch: int | None = None,
    out=print,
) -> dict:
    specs = [experiment(k) for k in range(runs)]
    res = {"runs": runs, "repeats": repeats}

    with FmuRunner(fmu_path) as r:
        first = r.run_safe(experiment())
        if first["row"]["status"] != "ok":
            raise RuntimeError(f"the benchmark run fails: {first['row']['message']}")
        rates, walls, cpus = [], [], []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for s in specs:
                row = r.run_safe(s)["row"]
                if row["status"] != "ok":
                    raise RuntimeError(row["message"])
                walls.append(row["wall_s"])
                cpus.append(row["cpu_s"])
            rates.append(runs / (time.perf_counter() - t0))
    res["serial_runs_per_s"] = statistics.median(rates)
    res["serial_all"] = rates
    res["serial_run_s"] = statistics.median(walls)
    res["serial_cpu_s"] = statistics.median(cpus)
    res["n_steps"] = first["row"]["n_steps"]

    t0 = time.perf_counter()
    client = make_client(scheduler, workers)
    try:
        name = register_fmu(client, fmu_path)
        nw = len(client.scheduler_info()["workers"])
        run_dask(client, fmu_path, [experiment(k) for k in range(nw)], progress=False, plugin_name=name)
        res["cluster_startup_s"] = time.perf_counter() - t0
        res["workers"] = nw
        rates, walls, cpus = [], [], []
        for _ in range(repeats):
            t1 = time.perf_counter()
            rows, _s = run_dask(client, fmu_path, specs, progress=False, plugin_name=name, batch=batch)
            bad = [r for r in rows if r["status"] != "ok"]
            if bad:
                raise RuntimeError(bad[0]["message"])
            rates.append(runs / (time.perf_counter() - t1))
            walls += [r["wall_s"] for r in rows]
            cpus += [r["cpu_s"] for r in rows]
        res["cluster_runs_per_s"] = statistics.median(rates)
        res["cluster_all"] = rates
        res["cluster_run_s"] = statistics.median(walls)
        res["cluster_cpu_s"] = statistics.median(cpus)
    finally:
        close_client(client)

    out(
        f"default experiment ({Drive('square').describe()}, {STOP:g} s, {res['n_steps']} communication steps), "
        f"{runs} runs x {repeats} repeats, median:"
    )
    out(
        f"  serial (1 process):            {res['serial_runs_per_s']:8.2f} runs/s   "
        f"(all: {', '.join(f'{x:.2f}' for x in res['serial_all'])})"
    )
    out(
        f"  Dask, {res['workers']} workers:              {res['cluster_runs_per_s']:8.2f} runs/s   "
        "(cluster start-up excluded) "
        f"(all: {', '.join(f'{x:.2f}' for x in res['cluster_all'])})"
    )
    out(
        f"  one run, median wall (CPU) time inside its process: serial {1e3 * res['serial_run_s']:.0f} "
        f"({1e3 * res['serial_cpu_s']:.0f}) ms, on a worker {1e3 * res['cluster_run_s']:.0f} "
        f"({1e3 * res['cluster_cpu_s']:.0f}) ms"
    )
    out(f"  load average now {os.getloadavg()[0]:.2f}")
    out(
        f"  speed-up {res['cluster_runs_per_s'] / res['serial_runs_per_s']:.2f}x on {os.cpu_count()} cores; "
        f"cluster start-up + warm-up {res['cluster_startup_s']:.1f} s"
    )
    return res
