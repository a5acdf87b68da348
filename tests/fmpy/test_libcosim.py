"""A second, independent importer: libcosim (libcosimpy from PyPI; libcosim loads FMUs with
the FMI Library, FMIL) runs the default experiment, and its results agree with FMPy's.

They need not agree bit for bit: libcosim counts time in integer nanoseconds, so its
communication points (k * 10_000_000 ns as double seconds) differ from FMPy's (k * 0.01) in
the last bits, and the FMU's adaptive integrator sees slightly different step sizes. That
perturbs the results (measured: 3.1e-8 of the current's range, since the integrator's steps
no longer end at every communication point; below 2e-13 while they did); if it
flipped an accept/reject decision of the error control, the runs would still agree to the
integrator's accuracy (rtol = 1e-6). So 1e-5 of each output's range over the 20 s run: far
above both, far below any real disagreement (a step of input timing gives ~1e-2)."""

import numpy as np
import pytest
from fmpy import simulate_fmu
from support import AMPLITUDE, INTERVAL, STOP, outputs, square_wave, square_wave_table

NAMES = ["i", "theta_tip", "Q", "W_in", "E_el", "x_tip", "y_tip", "v[5]", "shape_y[10]"]
STEP_NS = 10_000_000  # 0.01 s


def libcosim_run(fmu_path, vrs):
    try:
        from libcosimpy._internal import get_last_error_message
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimManipulator import CosimManipulator
        from libcosimpy.CosimObserver import CosimObserver
        from libcosimpy.CosimSlave import CosimLocalSlave
    except Exception as e:  # pragma: no cover
        # libcosimpy is pinned in requirements/test.txt: without it the second-importer check
        # would pass by skipping, so a broken install is a failure.
        pytest.fail(f"libcosimpy (requirements/test.txt) cannot be imported: {e!r}")

    log_output_level(CosimLogLevel.WARNING)  # libcosim's debug log names every FMI call
    execution = CosimExecution.from_step_size(step_size=STEP_NS)
    slave = CosimLocalSlave(fmu_path=fmu_path, instance_name="trilayer")
    index = execution.add_local_slave(local_slave=slave)
    if index < 0:
        pytest.fail(f"libcosim could not load the FMU: {get_last_error_message()}")
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator=manipulator)
    assert execution.real_initial_value(slave_index=index, variable_reference=vrs["U"], value=AMPLITUDE)

    out_vrs = [vrs[n] for n in NAMES]
    rows = []
    steps = int(round(STOP / INTERVAL))
    for k in range(steps):
        u = float(square_wave(k * INTERVAL))
        assert manipulator.slave_real_values(index, [vrs["U"]], [u])
        ok = execution.step()
        if not ok:
            pytest.fail(f"libcosim step {k} failed: {get_last_error_message()}")
        rows.append(observer.last_real_values(index, out_vrs))
    return np.array(rows)


def test_libcosim_agrees_with_fmpy(fmu_path, md, vrs):
    cosim = libcosim_run(fmu_path, vrs)
    ref = simulate_fmu(
        fmu_path, stop_time=STOP, output_interval=INTERVAL, input=square_wave_table(), output=outputs(md)
    )
    assert cosim.shape == (len(ref) - 1, len(NAMES))
    for j, name in enumerate(NAMES):
        a, b = cosim[:, j], ref[name][1:]
        scale = np.max(np.abs(b))
        err = np.max(np.abs(a - b)) / scale
        # measured: 3.1e-8 (in i) since the integrator steps past communication points
        # (its steps then depend on where the points fall); 2e-13 when every step landed
        assert err <= 1e-5, (name, err)
