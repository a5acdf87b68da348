"""trilayer_sweep: drive the TrilayerActuator FMU from Python, run parameter studies of it
on Dask distributed (grids, one-at-a-time blocks, Latin hypercubes), and fit its parameters to
measurements (``trilayer_sweep.fit``, docs/fit.md).

Command line: ``python -m trilayer_sweep run|bench|params|fit|fit-bench`` (docs/sweep.md,
docs/fit.md). Python API:

    from trilayer_sweep import Drive, RunSpec, FmuRunner, run_study
    with FmuRunner("target/fmu/TrilayerActuator.fmu") as r:
        res = r.run(RunSpec(params={"n": 3}, drive=Drive("square", vpp=2.2, freq=0.1)))
"""

from .design import Factor, Resolver, build_runs, latin_hypercube, parse_factor
from .drive import Drive, Sequence, communication_grid, default_t_end, input_table
from .fmpy_input import piecewise_constant, piecewise_linear
from .fmu import FmuInfo, FmuRunner, RunSpec, default_fmu_path, simulate
from .metrics import strain_difference, summarize
from .study import run_study
from .table import read_table, write_series, write_table

__all__ = [
    "Drive",
    "Sequence",
    "RunSpec",
    "FmuInfo",
    "FmuRunner",
    "Factor",
    "Resolver",
    "build_runs",
    "communication_grid",
    "default_fmu_path",
    "default_t_end",
    "input_table",
    "latin_hypercube",
    "parse_factor",
    "piecewise_constant",
    "piecewise_linear",
    "read_table",
    "run_study",
    "simulate",
    "strain_difference",
    "summarize",
    "write_series",
    "write_table",
]
