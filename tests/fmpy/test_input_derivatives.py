"""canInterpolateInputs: with set_input_derivatives=True FMPy sends the slope of its input
table (fmi2SetRealInputDerivatives, order 1) and the FMU ramps U within each step. On a
triangle wave the input is then the same piecewise-linear function for any communication
step, so a coarse run must match a fine run at the coarse points up to integrator error —
and beat sample-and-hold (set_input_derivatives=False) by a wide margin.

Tolerance: both runs integrate the same ODE with the same input at rtol = 1e-8; the
adaptive integrator keeps the local error below that, the global error over 20 s of this
dissipative system stays far below 1e-6 of each output's range, so 1e-5 leaves room while
the sample-and-hold error (the input lags by half a step, 0.44 V/s x 0.125 s ~ 0.05 V, 5 %
of the amplitude) is 100 times larger."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from support import STOP, signals, triangle_wave

COARSE = 0.25  # s; both steps are exact binary fractions, so the grids share points exactly
FINE = 0.03125
NAMES = ["i", "theta_tip", "Q", "W_in", "v[5]"]


def triangle_table():
    # vertices at 2.5, 7.5, 12.5, 17.5 s, each given twice: FMPy then takes the slope of the
    # segment AFTER the vertex for the step that starts there (after_event), not the one before
    knots = [0.0, 2.5, 7.5, 12.5, 17.5]
    t = [0.0]
    for k in knots[1:]:
        t += [k, k]
    t.append(STOP)
    t = np.array(t)
    return signals(t, triangle_wave(t))


def run(fmu_path, interval, derivatives):
    return simulate_fmu(fmu_path, stop_time=STOP, output_interval=interval, input=triangle_table(),
                        set_input_derivatives=derivatives, relative_tolerance=1e-8, output=NAMES)


@pytest.fixture(scope="module")
def runs(fmu_path):
    fine = run(fmu_path, FINE, True)
    coarse = run(fmu_path, COARSE, True)
    held = run(fmu_path, COARSE, False)
    return fine, coarse, held


def test_grids_share_the_coarse_points(runs):
    fine, coarse, _ = runs
    step = int(round(COARSE / FINE))
    assert np.array_equal(fine["time"][::step], coarse["time"])


def test_coarse_steps_with_derivatives_match_fine_steps(runs):
    fine, coarse, held = runs
    step = int(round(COARSE / FINE))
    for name in NAMES:
        ref = fine[name][::step]
        scale = np.max(np.abs(ref))
        err_ramp = np.max(np.abs(coarse[name] - ref)) / scale
        err_hold = np.max(np.abs(held[name] - ref)) / scale
        assert err_ramp <= 1e-5, (name, err_ramp)
        # sample-and-hold is visibly worse: the ramp is really applied within the step
        assert err_hold > 100 * err_ramp, (name, err_hold, err_ramp)
