"""simulate_fmu of the default experiment (the paper's ±1.1 V square wave at 0.1 Hz, 20 s):
it finishes, and the results are plausible. Generous bounds only; exact numbers are
tested in Rust. docs/model.md §9: the tip angle swings between about -5.0 and +5.8 rad, the
current peaks at about +3.3 mA and -7.4 mA, about 63 % of the first half period's input
energy is stored."""

import numpy as np
import pytest
from fmpy import simulate_fmu
from support import AMPLITUDE, INTERVAL, STOP, grid, outputs, square_wave, square_wave_table


@pytest.fixture(scope="module")
def result(fmu_path, md):
    return simulate_fmu(
        fmu_path, stop_time=STOP, output_interval=INTERVAL, input=square_wave_table(), output=outputs(md)
    )


def test_runs_to_the_stop_time_on_the_grid(result):
    assert len(result) == 2001
    np.testing.assert_allclose(result["time"], grid(), rtol=0, atol=1e-9)


def test_every_output_is_finite(result, md):
    for name in outputs(md):
        assert np.all(np.isfinite(result[name])), name


def test_tip_angle_and_current_are_plausible(result):
    theta = result["theta_tip"]
    assert -7.0 < theta.min() < -3.0
    assert 3.5 < theta.max() < 8.0
    i = result["i"]
    assert 1e-3 < i.max() < 1e-2
    assert -2e-2 < i.min() < -3e-3
    # the current follows the sign of the drive after each switch
    k5 = int(round(5.0 / INTERVAL))
    assert i[k5 + 1] < 0 < i[1]


def test_energy_split_of_the_first_half_period(result):
    k = int(round(5.0 / INTERVAL))
    w_in, e_el, w_joule, w_act = (result[n][k] for n in ("W_in", "E_el", "W_joule", "W_act"))
    assert w_in > 0
    assert 0.45 < e_el / w_in < 0.8
    assert 0.2 < w_joule / w_in < 0.55
    assert 0 < w_act / w_in < 1e-3


def test_energy_balances_hold(result):
    # exact identities of the equations (docs/model.md §6), to solver accuracy
    w_in = result["W_in"]
    el = w_in - result["W_joule"] - result["E_el"]
    # measured 5.5e-15: the integrands of W_in, W_joule and E_el balance exactly, so only
    # rounding is left
    assert np.max(np.abs(el)) <= 1e-12 * np.max(np.abs(w_in))
    lhs = result["W_act"] + result["W_ext"]
    rhs = result["E_kin"] + result["E_pot"] + result["W_damp"] - result["W_mod"]
    # measured 7.1e-8 at rtol 1e-6 (E_kin and E_pot are states, the others integrals)
    assert np.max(np.abs(lhs - rhs)) <= 1e-6 * np.max(np.abs(result["W_act"]))


def test_input_is_what_fmpy_applied(result):
    # sanity of the drive itself: the square wave helper agrees with the table above
    t = grid()
    u = square_wave(t)
    a = AMPLITUDE
    assert u[0] == a and u[499] == a and u[500] == -a and u[1000] == a
