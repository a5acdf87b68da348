"""Model Exchange of the FMI 2.0 FMU through FMPy: the model description declares it with
the state vector, its nominals and exact dependencies; FMPy's CVODE (BDF, absolute
tolerance rtol·nominal, its own finite-difference Jacobian) integrating the FMU's
derivatives agrees with the Co-Simulation FMU (its own Rosenbrock solver) on the default
experiment, under a tip force and with an initial curvature; FMPy's forward Euler agrees
over a short run; the directional derivatives are those of finite differences of the
FMU's own derivatives and outputs; misuse gets fmi2Error and a named log line, no crash."""

import ctypes
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model
from support import INTERVAL, STOP, messages, recording_callbacks, signals, square_wave_table

# Largest deviation of ME (CVODE) from CS, as a fraction of each output's range over the
# run, both at the default tolerance 1e-6 (measured: 8.3e-6, E_pot of the default
# experiment). CVODE's error control is local, per step, so
# the two solutions differ by the accumulated error of each (measured: see docs/importers.md).
AGREE = 3e-5
WATCHED = ["i", "theta_tip", "x_tip", "y_tip", "Q", "E_el", "W_in", "E_pot", "v[5]", "shape_y[10]"]


def run(fmu_path, kind, **kw):
    kw.setdefault("input", square_wave_table())
    kw.setdefault("stop_time", STOP)
    kw.setdefault("output_interval", INTERVAL)
    return simulate_fmu(fmu_path, fmi_type=kind, output=WATCHED, **kw)


def deviation(a, b, names=WATCHED, skip=()):
    """Largest |a − b| per output as a fraction of b's range, over the rows not in `skip`."""
    keep = np.ones(len(b), dtype=bool)
    keep[list(skip)] = False
    out = {}
    for name in names:
        span = np.ptp(b[name]) or 1.0
        out[name] = float(np.max(np.abs(a[name][keep] - b[name][keep])) / span)
    return out


def switch_rows(t):
    """Rows at the square wave's switches: there CS reports the output for the input after
    the switch, ME for either side (an event instant), so they are not compared."""
    return [k for k, x in enumerate(t) if k > 0 and abs(x / 5.0 - round(x / 5.0)) < 1e-9]


def test_the_model_description_declares_model_exchange(md, fmu_path):
    me = md.modelExchange
    assert me is not None and me.modelIdentifier == md.coSimulation.modelIdentifier
    assert me.providesDirectionalDerivative and md.coSimulation.providesDirectionalDerivative
    # FMPy 0.3 does not read completedIntegratorStepNotNeeded of FMI 2.0: the XML says it.
    with zipfile.ZipFile(fmu_path) as z:
        xml = z.read("modelDescription.xml").decode()
    assert 'completedIntegratorStepNotNeeded="true"' in xml
    assert md.numberOfEventIndicators == 0
    states = [d.variable.derivative for d in md.derivatives]
    assert len(states) == 22
    names = [s.name for s in states]
    assert names[:5] == [f"Q_cell[{k}]" for k in range(1, 6)]
    assert names[15:] == ["W_in", "W_joule", "E_el", "W_act", "W_ext", "W_damp", "W_mod"]
    assert all(s.nominal is not None and float(s.nominal) > 0 for s in states)


@pytest.mark.parametrize(
    "scenario, kw",
    [
        ("default experiment", {}),
        (
            "tip force",
            {"input": signals(np.array([0.0, STOP]), np.zeros(2)), "start_values": {}},
        ),
        ("initial curvature", {"start_values": {"kappa0": 100.0}}),
    ],
)
def test_cvode_agrees_with_co_simulation(fmu_path, scenario, kw):
    if scenario == "tip force":
        t = np.array([0.0, 2.0, 2.0, STOP])
        zero = np.zeros(4)
        f = np.array([0.0, 0.0, 2e-5, 2e-5])
        dtype = [("time", float), ("U", float), ("F_tip_x", float), ("F_tip_y", float)]
        kw = {"input": np.array(list(zip(t, zero, zero, f)), dtype=dtype)}
    cs = run(fmu_path, "CoSimulation", **kw)
    me = run(fmu_path, "ModelExchange", solver="CVode", **kw)
    # FMPy's ME loop adds rows at events (the input's switches): compare on the CS grid.
    rows = [int(np.argmin(np.abs(me["time"] - t))) for t in cs["time"]]
    me = me[rows]
    assert np.allclose(me["time"], cs["time"], rtol=0, atol=1e-9)
    skip = switch_rows(cs["time"])
    if scenario == "tip force":
        skip = [k for k, x in enumerate(cs["time"]) if abs(x - 2.0) < 1e-9]
    dev = deviation(me, cs, skip=skip)
    print(scenario, {k: f"{v:.1e}" for k, v in dev.items()})
    assert max(dev.values()) <= AGREE, dev


def test_forward_euler_agrees_over_a_short_run(fmu_path):
    # Explicit Euler is stable only for steps below 2/|λ_max| (≈ 2 µs here: docs/solver.md).
    kw = {"stop_time": 0.02, "output_interval": 1e-6, "input": signals(np.array([0.0, 0.02]), np.full(2, 1.1))}
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="Euler", step_size=1e-6, output=WATCHED, **kw)
    kw["output_interval"] = 1e-3
    cs = simulate_fmu(fmu_path, fmi_type="CoSimulation", output=WATCHED, **kw)
    rows = [int(np.argmin(np.abs(me["time"] - t))) for t in cs["time"]]
    dev = deviation(me[rows], cs, names=["i", "Q", "E_el", "W_in"])
    print(dev)
    # First order in h = 1 µs against the charging time of a cell (≈ 1 ms at the clamp).
    assert max(dev.values()) <= 2e-4, dev


def test_fmi3_model_exchange_agrees_with_fmi2(fmu_path):
    """The FMI 3.0 FMU's Model Exchange, through FMPy's CVODE, gives the FMI 2.0 FMU's."""
    fmu3 = fmu_path.replace(".fmu", "-fmi3.fmu")
    me3 = run(fmu3, "ModelExchange", solver="CVode")
    me2 = run(fmu_path, "ModelExchange", solver="CVode")
    assert len(me3) == len(me2)
    dev = deviation(me3, me2)
    print(dev)
    assert max(dev.values()) <= 1e-12, dev


def me_instance(md, unzipdir):
    fmu = FMU2Model(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName="me",
    )
    fmu.instantiate(callbacks=recording_callbacks())
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu


def test_directional_derivatives_through_fmpy(md, unzipdir, vrs):
    """∂der(x)/∂x column by column (what an importer's Newton iteration asks for) equals
    central differences of fmi2GetDerivatives, and ∂i/∂U the difference of fmi2GetReal."""
    fmu = me_instance(md, unzipdir)
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    fmu.setReal([vrs["U"]], [1.1])
    nx = md.numberOfContinuousStates
    x = np.zeros(nx)
    fmu.getContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), nx)
    # Charge the cells a little, bend the joints.
    x[:5] = 2e-4 * np.arange(1, 6)
    x[5:10] += 0.01 * np.arange(5)
    nominal = np.zeros(nx)
    fmu.getNominalsOfContinuousStates(nominal.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), nx)
    states = [d.variable.derivative.valueReference for d in md.derivatives]
    ders = [d.variable.valueReference for d in md.derivatives]

    def dx(xs):
        fmu.setContinuousStates(xs.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), nx)
        out = np.zeros(nx)
        fmu.getDerivatives(out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), nx)
        return out

    worst = 0.0
    for j in range(nx):
        dx(x)
        exact = np.array(fmu.getDirectionalDerivative(ders, [states[j]], [1.0]))
        h = 1e-4 * nominal[j]
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        fd = (dx(xp) - dx(xm)) / (2 * h)
        scale = np.max(np.abs(exact)) or 1.0
        big = np.abs(exact) > 1e-3 * scale
        if big.any():
            worst = max(worst, float(np.max(np.abs((fd[big] - exact[big]) / exact[big]))))
    dx(x)
    di = fmu.getDirectionalDerivative([vrs["i"]], [vrs["U"]], [1.0])[0]
    fmu.setReal([vrs["U"]], [1.1 + 1e-6])
    ip = fmu.getReal([vrs["i"]])[0]
    fmu.setReal([vrs["U"]], [1.1 - 1e-6])
    im = fmu.getReal([vrs["i"]])[0]
    assert di == pytest.approx((ip - im) / 2e-6, rel=1e-6)
    print("worst", worst)
    assert worst <= 1e-4
    fmu.terminate()
    fmu.freeInstance()


def test_misuse_of_model_exchange_is_a_named_error(md, unzipdir):
    fmu = me_instance(md, unzipdir)
    nx = md.numberOfContinuousStates
    x = np.zeros(nx)
    # In event mode the states cannot be set; nx must be the state count; no crash.
    with pytest.raises(FMICallException):
        fmu.setContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), nx)
    assert "illegal call sequence (state eventMode)" in messages()[-1]
    fmu.enterContinuousTimeMode()
    with pytest.raises(FMICallException):
        fmu.getDerivatives(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), 3)
    assert "nx = 3, but the model has 22 continuous states" in messages()[-1]
    x[2] = np.nan
    with pytest.raises(FMICallException):
        fmu.setContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), nx)
    assert "state 2 = NaN is not finite" in messages()[-1]
    # A Co-Simulation function on the Model Exchange instance, through the library.
    do_step = fmu.dll.fmi2DoStep
    do_step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    assert do_step(fmu.component, 0.0, 0.01, 1) == 3  # fmi2Error
    assert "fmi2DoStep: illegal call sequence (state continuousTimeMode)" in messages()[-1]
    fmu.enterEventMode()
    needed, terminate, *_ = fmu.newDiscreteStates()
    assert not needed and not terminate
    fmu.terminate()
    fmu.freeInstance()
