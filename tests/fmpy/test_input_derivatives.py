"""canInterpolateInputs: with set_input_derivatives=True FMPy sends the slope of its input
table (fmi2SetRealInputDerivatives, order 1) and the FMU ramps U within each step. On a
triangle wave the input is then the same piecewise-linear function for any communication
step, so a coarse run must match a fine run at the coarse points up to integrator error —
and beat sample-and-hold (set_input_derivatives=False) by a wide margin.

Tolerance: both runs integrate the same ODE with the same input at rtol = 1e-8, so they
differ by integrator error only (measured: below 3e-10 of each output's range over 20 s);
1e-7 leaves a margin of 300 and is still 1e5 times smaller than the sample-and-hold error
(the input lags by half a step, 0.44 V/s x 0.125 s ~ 0.05 V, 5 % of the amplitude; measured
8 % to 70 % of the range)."""

import numpy as np
import pytest
import fmpy.simulation
from fmpy import simulate_fmu

from support import STOP, signals, triangle_wave

COARSE = 0.25  # s; both steps are exact binary fractions, so the grids share points exactly
FINE = 0.03125
NAMES = ["i", "theta_tip", "Q", "W_in", "v[5]"]


def triangle_table():
    # Vertices at 2.5, 7.5, 12.5, 17.5 s, each given twice: FMPy then takes the slope of the
    # segment AFTER the vertex for the step that starts there (after_event), not the one
    # before. The table starts at the vertex before t = 0: at its first time stamp FMPy holds
    # the value with slope 0, which would make the first step sample-and-hold.
    t = [-2.5]
    for k in [2.5, 7.5, 12.5, 17.5]:
        t += [k, k]
    t.append(STOP)
    t = np.array(t)
    return signals(t, triangle_wave(t))


@pytest.fixture(scope="module", autouse=True)
def fmpy_derivative_buffers():
    """Work around an FMPy 0.3.32 bug: Input.__init__ allocates the derivative buffer of each
    group of continuous inputs with a fixed length of 9 ("derivatives=(value_type * 9)()"),
    so `derivatives[:] = d` raises "Can only assign sequence of same size" for any FMU that
    does not have exactly nine continuous inputs. Resize it to the group's inputs; the
    values FMPy computes and passes to fmi2SetRealInputDerivatives are unchanged."""
    original = fmpy.simulation.Input.__init__

    def patched(self, *args, **kwargs):
        original(self, *args, **kwargs)
        for k, info in enumerate(getattr(self, "continuous", [])):
            buffer = (type(info.values)._type_ * len(info.vrs))()
            self.continuous[k] = info._replace(derivatives=buffer)

    fmpy.simulation.Input.__init__ = patched
    yield
    fmpy.simulation.Input.__init__ = original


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
        assert err_ramp <= 1e-7, (name, err_ramp)
        # sample-and-hold is visibly worse: the ramp is really applied within the step
        assert err_hold > 1e4 * err_ramp, (name, err_hold, err_ramp)
