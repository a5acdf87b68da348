"""Helpers of the FMPy tests: the packaged FMU's path, a recording logger, instances with
it, and the drives of the experiments.

The FMU is target/fmu/TrilayerActuator.fmu (or $TRILAYER_FMU), written by
`cargo fmu package`; `cargo fmu test` packages it before running these tests.
"""

import os
import pathlib

import numpy as np
from fmpy.fmi2 import FMU2Slave
from trilayer_sweep import fmi_log
from trilayer_sweep.default_experiment import AMPLITUDE, FREQUENCY, INTERVAL, STOP  # noqa: F401

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = pathlib.Path(os.environ.get("TRILAYER_FMU", ROOT / "target" / "fmu" / "TrilayerActuator.fmu"))


# ---- the recording logger: the process's one FMI logger (trilayer_sweep.fmi_log), with every
# message kept in LOG for the tests to read and clear
fmi_log.record_all(True)
LOG = fmi_log.RECORDS


def recording_callbacks(env=None):
    """fmi2CallbackFunctions with the recording logger and `env` as componentEnvironment."""
    return fmi_log.callbacks(env)


def messages():
    return [r["message"] for r in LOG]


def new_slave(md, unzipdir, name="instance", env=None, logging_on=False):
    """An instantiated FMU2Slave with the recording logger."""
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    fmu.instantiate(callbacks=recording_callbacks(env), loggingOn=logging_on)
    return fmu


# ---- drives ---------------------------------------------------------------------------------


def grid(stop=STOP, interval=INTERVAL, start=0.0):
    """The communication points FMPy's simulate_fmu uses: start + k*interval."""
    n = int(round((stop - start) / interval))
    return start + np.arange(n + 1) * interval


def square_wave(t, amplitude=AMPLITUDE, frequency=FREQUENCY):
    """+A in the first half period, -A in the second; at a switch point the value after it."""
    phase = np.floor(t / (0.5 / frequency) + 1e-9)
    return np.where(phase % 2 == 0, amplitude, -amplitude)


def square_wave_table(stop=STOP, amplitude=AMPLITUDE, frequency=FREQUENCY):
    """FMPy input table of the square wave: each switch given twice (value before, then after)."""
    half = 0.5 / frequency
    switches = np.arange(half, stop - 1e-9, half)
    t = np.concatenate([[0.0], np.repeat(switches, 2), [stop]])
    u = amplitude * (-1.0) ** np.floor(np.arange(len(t)) / 2)
    return signals(t, u)


def triangle_wave(t, amplitude=AMPLITUDE, frequency=FREQUENCY):
    """0 at t = 0, rising to +A at a quarter period, -A at three quarters, ..."""
    p = (t * frequency) % 1.0
    return amplitude * np.where(p < 0.25, 4 * p, np.where(p < 0.75, 2 - 4 * p, 4 * p - 4))


def signals(t, u):
    """FMPy input table: U, and zero tip force (so FMPy sets every input and does not warn)."""
    zero = np.zeros_like(np.asarray(t, dtype=np.float64))
    dtype = [("time", np.float64), ("U", np.float64), ("F_tip_x", np.float64), ("F_tip_y", np.float64)]
    return np.array(list(zip(t, u, zero, zero)), dtype=dtype)


def outputs(md):
    return [v.name for v in md.modelVariables if v.causality == "output"]
