"""One instance reused through fmi2Reset, as FMPy's parameter_variation.py does:
instantiate -> reset -> (setupExperiment, set start values, initialize, step) -> reset -> ...
A reset instance must reproduce its first run bit for bit, and a parameter set in one run
must not leak into the next."""

import numpy as np
from support import new_slave, square_wave

H = 0.01
STEPS = 600  # 6 s: across the switch at 5 s


def one_run(fmu, vrs, start_values):
    fmu.reset()
    fmu.setupExperiment(tolerance=1e-6, startTime=0.0)
    for name, value in start_values.items():
        fmu.setReal([vrs[name]], [value])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    out = [vrs[n] for n in ("i", "theta_tip", "Q", "W_in", "E_pot")]
    rows = []
    time = 0.0
    for _ in range(STEPS):
        fmu.setReal([vrs["U"]], [float(square_wave(time))])
        fmu.doStep(currentCommunicationPoint=time, communicationStepSize=H)
        time += H  # the drifting accumulation of parameter_variation.py (docs/importers.md, item 3)
        rows.append(fmu.getReal(out))
    fmu.terminate()
    return np.array(rows)


def test_reset_reproduces_the_first_run(md, vrs, unzipdir):
    fmu = new_slave(md, unzipdir)
    first = one_run(fmu, vrs, {})
    other = one_run(fmu, vrs, {"zeta": 0.039, "L": 6e-3})
    again = one_run(fmu, vrs, {})
    fmu.freeInstance()
    assert np.array_equal(first.view(np.uint64), again.view(np.uint64))
    assert not np.allclose(first, other), "the parameters of the second run had no effect"
