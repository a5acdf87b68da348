"""The cost of the default experiment through FMPy: Co-Simulation (the FMU's own Rodas4)
against Model Exchange with CVODE (BDF, dense Newton, absolute tolerance rtol·nominal), the
latter with CVODE's own difference-quotient Jacobian (what FMPy does) and with the FMU's exact
Jacobian through fmi2GetDirectionalDerivative (a CVODE Jacobian function set on FMPy's
solver). Prints the median wall time of REPEAT runs and CVODE's counters; docs/importers.md
gives the figures.

    .venv/bin/python scripts/model_exchange_cost.py [target/fmu/TrilayerActuator.fmu]
"""

import ctypes
import re
import statistics
import sys
import time

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy import sundials as fs
from fmpy.sundials import cvode, cvode_ls, nvector_serial, sunmatrix_dense
from fmpy.sundials.sundials_matrix import SUNMatrix
from fmpy.sundials.sundials_nvector import N_Vector

# CVodeSetJacFn and SUNDenseMatrix_Data, which FMPy does not bind.
JacFn = ctypes.CFUNCTYPE(
    ctypes.c_int, ctypes.c_double, N_Vector, N_Vector, SUNMatrix, ctypes.c_void_p, N_Vector, N_Vector, N_Vector
)
set_jac = cvode_ls.sundials_cvode.CVodeSetJacFn
set_jac.argtypes = [ctypes.c_void_p, JacFn]
set_jac.restype = ctypes.c_int
dense_data = sunmatrix_dense.sundials_sunmatrixdense.SUNDenseMatrix_Data
dense_data.argtypes = [SUNMatrix]
dense_data.restype = ctypes.POINTER(ctypes.c_double)

FMU = sys.argv[1] if len(sys.argv) > 1 else "target/fmu/TrilayerActuator.fmu"
REPEAT = 5
md = read_model_description(FMU)
STATES = [d.variable.derivative.valueReference for d in md.derivatives]
DERS = [d.variable.valueReference for d in md.derivatives]


def table():
    t = np.concatenate([[0.0], np.repeat([5.0, 10.0, 15.0], 2), [20.0]])
    u = 1.1 * (-1.0) ** np.floor(np.arange(len(t)) / 2)
    z = np.zeros_like(t)
    dtype = [("time", float), ("U", float), ("F_tip_x", float), ("F_tip_y", float)]
    return np.array(list(zip(t, u, z, z)), dtype=dtype)


def counter(name, mem, module):
    f = getattr(module.sundials_cvode, name)
    f.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_long)]
    n = ctypes.c_long()
    f(mem, ctypes.byref(n))
    return n.value


STATS = {}
JACOBIAN = {"on": False, "fmu": None}
_init = fs.CVodeSolver.__init__


def init(self, *args, **kw):
    """FMPy's CVodeSolver, plus (when asked) the FMU's exact Jacobian as CVODE's Jacobian
    function, one fmi2GetDirectionalDerivative per column."""
    _init(self, *args, **kw)
    STATS["solver"] = self
    if not JACOBIAN["on"]:
        return
    fmu = JACOBIAN["fmu"]
    nx = self.nx

    def jac(t, y, fy, J, user_data, tmp1, tmp2, tmp3):
        x = np.ctypeslib.as_array(nvector_serial.NV_DATA_S(y), (nx,))
        self.set_x(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), nx)
        data = np.ctypeslib.as_array(dense_data(J), (nx * nx,))
        for j in range(nx):
            col = fmu.getDirectionalDerivative(DERS, [STATES[j]], [1.0])
            data[j * nx : (j + 1) * nx] = col  # column-major
        return 0

    self._jac = JacFn(jac)
    assert set_jac(self.cvode_mem, self._jac) == 0


fs.CVodeSolver.__init__ = init
_reset = fs.CVodeSolver.reset
COUNTERS = [
    ("steps", "CVodeGetNumSteps", cvode),
    ("rhs", "CVodeGetNumRhsEvals", cvode),
    ("jacobians", "CVodeGetNumJacEvals", cvode_ls),
    ("rhs for difference Jacobians", "CVodeGetNumLinRhsEvals", cvode_ls),
    ("error test fails", "CVodeGetNumErrTestFails", cvode),
]


def add_counters(self):
    total = STATS.setdefault("total", {})
    for key, name, module in COUNTERS:
        total[key] = total.get(key, 0) + counter(name, self.cvode_mem, module)


def reset(self, time):
    # CVodeReInit (at every input event) zeroes CVODE's counters: add them up first.
    add_counters(self)
    _reset(self, time)


fs.CVodeSolver.reset = reset


def me_run(exact):
    from fmpy.fmi2 import FMU2Model
    from fmpy import extract

    JACOBIAN["on"] = exact
    d = extract(FMU)
    fmu = FMU2Model(guid=md.guid, unzipDirectory=d, modelIdentifier=md.modelExchange.modelIdentifier, instanceName="me")
    fmu.instantiate()
    JACOBIAN["fmu"] = fmu
    STATS.pop("total", None)
    t0 = time.perf_counter()
    simulate_fmu(d, fmi_type="ModelExchange", solver="CVode", input=table(), output=["i"], output_interval=0.01, fmu_instance=fmu, model_description=md, terminate=True)
    wall = time.perf_counter() - t0
    add_counters(STATS["solver"])
    return wall, STATS.pop("total")


def cs_run():
    t0 = time.perf_counter()
    simulate_fmu(FMU, fmi_type="CoSimulation", input=table(), output=["i"], output_interval=0.01)
    wall = time.perf_counter() - t0
    # The FMU's own work, from its logSolver lines (an untimed second run).
    lines = []
    simulate_fmu(
        FMU,
        fmi_type="CoSimulation",
        input=table(),
        output=["i"],
        output_interval=0.01,
        debug_logging=True,
        logger=lambda env, name, status, category, message: lines.append(message.decode()),
    )
    total = {}
    for line in lines:
        for n, what in re.findall(r"(\d+) (steps|rejected|rhs|Jacobians)", line):
            total[what] = total.get(what, 0) + int(n)
    return wall, total


for name, f in [
    ("Co-Simulation (Rodas4 inside the FMU)", cs_run),
    ("Model Exchange, CVODE, difference-quotient Jacobian", lambda: me_run(False)),
    ("Model Exchange, CVODE, exact Jacobian from the FMU", lambda: me_run(True)),
]:
    walls = []
    for _ in range(REPEAT):
        wall, stats = f()
        walls.append(wall)
    print(f"{name}: median wall {statistics.median(walls) * 1e3:.0f} ms of {REPEAT}; {stats}")
