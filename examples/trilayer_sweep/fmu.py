"""Drive the TrilayerActuator FMU with FMPy's ``FMU2Slave``: instantiate once, run many times.

``FmuRunner`` follows the pattern of FMPy's ``parameter_variation`` example (docs/importers.md, item 11):
the FMU is extracted once and instantiated once; every run is

    reset → setupExperiment → set parameters → enterInitializationMode → set inputs
    → exitInitializationMode → (set U [and dU/dt] → doStep)* → terminate

so a 10,000-run study pays for one ``dlopen`` and one ``fmi2Instantiate`` per worker.
A failed run never takes the runner down: the next run resets the instance, and if even
``fmi2Reset`` fails the instance is freed and instantiated anew.
"""

from __future__ import annotations

import ctypes
import math
import os
import shutil
import tempfile
import time as _time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import fmi_log
from .drive import Drive, communication_grid, default_t_end

CALCULATED = ("f_1", "f_2", "f_3", "tau_D", "tau_S", "tau_L", "EI", "beta")
ENERGIES = ("W_in", "W_joule", "E_el", "W_act", "W_ext", "E_kin", "E_pot", "W_damp", "W_mod")
# what every run records (the summary needs these)
BASE_RECORD = ("U", "i", "theta_tip", "x_tip", "y_tip", "Q", "strain") + ENERGIES
INPUTS = ("U", "F_tip_x", "F_tip_y")


def repo_root() -> Path:
    return Path(__file__).resolve().parents[2]


def default_fmu_path() -> Path:
    """$TRILAYER_FMU, else target/fmu/TrilayerActuator.fmu of this checkout."""
    env = os.environ.get("TRILAYER_FMU")
    if env:
        return Path(env)
    return repo_root() / "target" / "fmu" / "TrilayerActuator.fmu"


@dataclass
class Var:
    name: str
    vr: int
    type: str  # Real | Integer | Boolean
    causality: str
    start: float | int | bool | None


class FmuInfo:
    """What the study needs from modelDescription.xml: names, value references, types, start
    values, and which parameters are arrays (``c_E_P`` → ``c_E_P[0]..c_E_P[3]``)."""

    def __init__(self, fmu_path: str | os.PathLike):
        from fmpy import read_model_description

        self.path = Path(fmu_path)
        if not self.path.is_file():
            raise FileNotFoundError(
                f"FMU not found: {self.path} (build it with `cargo fmu package`, or pass --fmu / set TRILAYER_FMU)"
            )
        md = read_model_description(str(self.path), validate=False)
        self.md = md
        self.guid = md.guid
        cs = md.coSimulation
        if cs is None:
            raise ValueError(f"{self.path} has no Co-Simulation interface")
        self.model_identifier = cs.modelIdentifier
        self.can_interpolate_inputs = bool(getattr(cs, "canInterpolateInputs", False))
        self.can_vary_step = bool(getattr(cs, "canHandleVariableCommunicationStepSize", True))
        self.vars: dict[str, Var] = {}
        for v in md.modelVariables:
            self.vars[v.name] = Var(v.name, v.valueReference, v.type, v.causality, _parse_start(v))
        self.parameters = [n for n, v in self.vars.items() if v.causality == "parameter"]
        self.outputs = [n for n, v in self.vars.items() if v.causality == "output"]
        self.calculated = [n for n, v in self.vars.items() if v.causality == "calculatedParameter"]

    def expand(self, name: str) -> list[str]:
        """A parameter name, or an array base name → its elements in index order."""
        if name in self.vars:
            return [name]
        elems = [n for n in self.vars if n.startswith(name + "[") and n.endswith("]")]
        if not elems:
            raise KeyError(f"no FMU variable or array named {name!r}")
        return sorted(elems, key=lambda n: int(n[len(name) + 1 : -1]))

    def start(self, name: str):
        return self.vars[name].start


def _parse_start(v):
    s = v.start
    if s is None:
        return None
    if v.type == "Boolean":
        return str(s).lower() in ("true", "1")
    if v.type == "Integer":
        return int(s)
    try:
        return float(s)
    except (TypeError, ValueError):
        return s


@dataclass
class RunSpec:
    """One run: parameter values (absolute, by FMU name), a drive, what to record."""

    params: dict = field(default_factory=dict)
    drive: object = field(default_factory=Drive)
    t_end: float | None = None  # default: drive.default_t_end(settle)
    settle: float = 4.0
    dt: float | None = None  # default: min(period/200, 10 ms)
    inputs: dict = field(default_factory=dict)  # constant F_tip_x, F_tip_y
    tolerance: float | None = None  # None: the FMU's rtol parameter applies
    record: tuple = ()  # extra outputs to record (beyond BASE_RECORD), e.g. ("v[0]", ...)
    keep_series: bool = False  # return the time series with the result
    run_id: int = 0
    factors: dict = field(default_factory=dict)  # design columns, for the table
    times: tuple | None = None  # communication points instead of the drive's grid (measured samples)

    def resolved_t_end(self) -> float:
        return self.t_end if self.t_end is not None else default_t_end(self.drive, self.settle)

    def resolved_dt(self) -> float:
        if self.dt is not None:
            return self.dt
        T = getattr(self.drive, "period", None)
        return min(T / 200.0, 0.01) if T else 0.01


class FmiRunError(RuntimeError):
    pass


class FmuRunner:
    """One FMU instance, reused for many runs. Not thread-safe: one runner per thread."""

    def __init__(self, fmu_path, unzip_dir: str | None = None, instance_name: str = "trilayer"):
        from fmpy import extract

        self.info = FmuInfo(fmu_path)
        self._own_dir = unzip_dir is None
        if unzip_dir is not None and os.path.isfile(os.path.join(unzip_dir, "modelDescription.xml")):
            # already extracted (a worker's shared tree): never rewrite a shared library that
            # another instance of this process has loaded — that is a SIGBUS
            self.unzip_dir = unzip_dir
        else:
            self.unzip_dir = extract(
                str(self.info.path), unzipdir=unzip_dir or tempfile.mkdtemp(prefix="trilayer_fmu_")
            )
        # unique in the process: log messages are routed to their runner by instance name
        self.instance_name = f"{instance_name}-{os.getpid()}-{id(self):x}"
        self.log: list[tuple[int, str]] = []
        self._slave = None
        self._fresh = False
        self._instantiate()

    # -- instance lifetime ----------------------------------------------------------
    def _instantiate(self):
        from fmpy.fmi2 import FMU2Slave

        cb = fmi_log.callbacks()
        self._callbacks = cb  # keep alive as long as the instance
        fmi_log.route(self.instance_name, self.log)
        slave = FMU2Slave(
            guid=self.info.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.info.model_identifier,
            instanceName=self.instance_name,
        )
        slave.instantiate(callbacks=cb, loggingOn=False)
        self._slave = slave
        self._fresh = True

    def close(self):
        """Free the instance, unload the library, remove the extracted files."""
        fmi_log.unroute(self.instance_name)
        if self._slave is not None:
            try:
                self._slave.freeInstance()
            except Exception:
                pass
            self._slave = None
        if self._own_dir:
            shutil.rmtree(self.unzip_dir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _messages(self, min_status: int) -> list[str]:
        return [m for s, m in self.log if s >= min_status]

    # -- one run --------------------------------------------------------------------
    def run(self, spec: RunSpec) -> dict:
        """Run one experiment; raises on failure (see :meth:`run_safe`)."""
        info, fmu = self.info, self._slave
        self.log.clear()
        fmi_log.claim()
        if not self._fresh:
            try:
                fmu.reset()
            except Exception:
                # the instance is unusable: start over with a new one
                self._discard_instance()
                self._instantiate()
                fmu = self._slave
        self._fresh = False
        t_end = spec.resolved_t_end()
        dt = spec.resolved_dt()
        drive = spec.drive
        T = getattr(drive, "period", None)
        fine_from = max(0.0, t_end - T) if T else 0.0
        coarse = None
        if T and drive.is_piecewise_constant() and not spec.keep_series:
            coarse = min(0.5 * T, 1.0)  # exact for a held input: coarse steps while settling
        if spec.times is not None:
            # the measured samples (and the drive's events between them): outputs exactly there
            jumps, kinks = drive.events(t_end)
            grid = np.unique(np.clip(np.concatenate([[0.0], spec.times, jumps, kinks, [t_end]]), 0.0, t_end))
        else:
            grid = communication_grid(drive, t_end, dt, t_fine_from=fine_from, dt_coarse=coarse)

        fmu.setupExperiment(tolerance=spec.tolerance, startTime=0.0, stopTime=t_end)
        self._set_values(spec.params)
        fmu.enterInitializationMode()
        const_inputs = {"F_tip_x": 0.0, "F_tip_y": 0.0, **spec.inputs}
        self._set_values(const_inputs)
        vr_u = info.vars["U"].vr
        fmu.setReal([vr_u], [drive.value(0.0)])
        fmu.exitInitializationMode()

        calc = dict(zip(info.calculated, fmu.getReal([info.vars[n].vr for n in info.calculated])))
        names = list(dict.fromkeys(BASE_RECORD[1:] + tuple(spec.record)))
        vrs = [info.vars[n].vr for n in names]
        rows = np.empty((len(grid), len(names) + 2))
        rows[0, 0], rows[0, 1] = 0.0, drive.value(0.0)
        rows[0, 2:] = fmu.getReal(vrs)
        use_der = info.can_interpolate_inputs
        # the per-step calls go straight to the C functions with arrays built once: at
        # ~1000 steps a run, FMPy's per-call list-to-array conversions cost ~20 % of a run
        n_out = len(vrs)
        c_vrs = (ctypes.c_uint * n_out)(*vrs)
        c_out = (ctypes.c_double * n_out)()
        c_vr_u = (ctypes.c_uint * 1)(vr_u)
        c_u = (ctypes.c_double * 1)()
        c_order = (ctypes.c_int * 1)(1)
        c_slope = (ctypes.c_double * 1)()
        comp = fmu.component
        set_real, get_real, do_step = fmu.fmi2SetReal, fmu.fmi2GetReal, fmu.fmi2DoStep
        set_der = fmu.fmi2SetRealInputDerivatives if use_der else None
        last_u, last_slope = drive.value(0.0), 0.0
        t = 0.0
        k_done = 0
        try:
            for k in range(1, len(grid)):
                t_next = float(grid[k])
                # the value just after t, held (or ramped) over the step: at a jump the
                # new level applies from t on. An FMU keeps an input until it is set again,
                # so a held value is set only when it changes.
                u = drive.value(t)
                slope = drive.slope(t) if use_der else 0.0
                if u != last_u or slope != 0.0:
                    c_u[0] = u
                    set_real(comp, c_vr_u, 1, c_u)
                    last_u = u
                if use_der and (slope != 0.0 or last_slope != 0.0):
                    c_slope[0] = slope
                    set_der(comp, c_vr_u, 1, c_order, c_slope)
                last_slope = slope
                do_step(comp, t, t_next - t, 1)
                if slope != 0.0:
                    last_u = u + slope * (t_next - t)  # where the ramp left the input
                t = t_next
                get_real(comp, c_vrs, n_out, c_out)
                rows[k, 0] = t
                rows[k, 1] = u + slope * (t - float(grid[k - 1]))
                rows[k, 2:] = c_out
                k_done = k
        except Exception as exc:
            last = t
            try:
                from fmpy.fmi2 import fmi2LastSuccessfulTime

                last = fmu.getRealStatus(fmi2LastSuccessfulTime)
            except Exception:
                pass
            errs = self._messages(2)
            raise FmiRunError(
                f"doStep failed at t = {t:.6g} s (last successful time {last:.6g} s): {exc}"
                + (f" | FMU log: {' | '.join(errs[-3:])}" if errs else "")
            ) from exc
        finally:
            try:
                fmu.terminate()
            except Exception:
                pass
        series = {"time": rows[: k_done + 1, 0], "U": rows[: k_done + 1, 1]}
        for j, n in enumerate(names):
            series[n] = rows[: k_done + 1, j + 2]
        return {
            "series": series,
            "calculated": calc,
            "t_end": t_end,
            "dt": dt,
            "n_steps": len(grid) - 1,
            "warnings": self._messages(1),
        }

    def run_safe(self, spec: RunSpec) -> dict:
        """Run and summarise; never raises. The result row carries ``status`` ('ok' or
        'failed') and ``message``."""
        from .metrics import summarize

        t0, c0 = _time.perf_counter(), _time.thread_time()
        row = {"run_id": spec.run_id, **spec.factors, **spec_columns(spec)}
        try:
            res = self.run(spec)
            row.update(summarize(res, spec))
            row["status"] = "ok"
            row["message"] = ""
            series = res["series"] if spec.keep_series else None
        except Exception as exc:  # recorded, never fatal to the study
            errs = self._messages(2)
            msg = f"{type(exc).__name__}: {exc}"
            if errs and "FMU log" not in msg:
                msg += " | FMU log: " + " | ".join(errs[-3:])
            row["status"] = "failed"
            row["message"] = msg
            series = None
            self._fresh = False
        row["wall_s"] = _time.perf_counter() - t0
        row["cpu_s"] = _time.thread_time() - c0  # this thread's CPU time: the run's own cost
        row["host"] = os.uname().nodename
        row["pid"] = os.getpid()
        return {"row": row, "series": series}

    def _discard_instance(self):
        try:
            self._slave.fmi2FreeInstance(self._slave.component)
        except Exception:
            pass
        try:
            self._slave.freeLibrary()
        except Exception:
            pass
        self._slave = None

    def _set_values(self, values: dict):
        fmu, info = self._slave, self.info
        reals, ints, bools = ([], []), ([], []), ([], [])
        for name, value in values.items():
            v = info.vars.get(name)
            if v is None:
                raise KeyError(f"the FMU has no variable {name!r}")
            if v.type == "Real":
                reals[0].append(v.vr)
                reals[1].append(float(value))
            elif v.type == "Integer":
                if float(value) != math.floor(float(value)):
                    raise ValueError(f"{name} is an Integer, got {value!r}")
                ints[0].append(v.vr)
                ints[1].append(int(value))
            elif v.type == "Boolean":
                bools[0].append(v.vr)
                bools[1].append(_to_bool(value))
        if reals[0]:
            fmu.setReal(*reals)
        if ints[0]:
            fmu.setInteger(*ints)
        if bools[0]:
            fmu.setBoolean(*bools)


def spec_columns(spec: RunSpec) -> dict:
    """The table columns that describe a run's set-up (present for failed runs too)."""
    d = spec.drive
    cols = {"drive": d.describe()}
    for k in ("waveform", "vpp", "freq"):
        if hasattr(d, k):
            cols[k] = getattr(d, k)
    cols.update(spec.params)  # the resolved FMU parameter values, by FMU name
    return cols


def _to_bool(value) -> bool:
    if isinstance(value, str):
        return value.strip().lower() in ("1", "true", "yes", "on")
    return bool(value)


def simulate(fmu_path, spec: RunSpec, parameter_set=None) -> dict:
    """One run with a throw-away runner (examples that need only a few runs).
    ``parameter_set``: an .ssv whose values apply under ``spec.params``."""
    with FmuRunner(fmu_path) as r:
        if parameter_set is not None:
            from dataclasses import replace

            from .ssp import parameter_set as load

            spec = replace(spec, params={**load(parameter_set, r.info), **spec.params})
        return r.run(spec)
