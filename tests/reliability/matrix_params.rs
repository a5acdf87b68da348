//! Misuse matrix through the C ABI, part 2: NaN and ±Inf inputs and
//! parameters (refused by the setter, naming the variable), and every out-of-range
//! parameter rule of docs/model.md §1–§5, one case each: set in `instantiated` (accepted:
//! parameters may still change), refused by fmi2ExitInitializationMode with a message
//! naming the parameter; afterwards fmi2Reset brings the defaults back and the instance
//! runs (testkit/src/matrix.rs explains the after-error rule).

use trilayer_testkit::case;
use trilayer_testkit::matrix::{After::*, Setup::*, *};

/// One rule of docs/model.md: parameters set, then exit refuses with `$log` (which names
/// the parameter).
macro_rules! rule {
    ($name:literal, [$(($p:literal, $x:expr)),+], $log:literal) => {
        case! {$name, Instantiated, |f| exit_with_reals(f, &[$(($p, $x)),+]), fmi2Error, Some($log), ResetAndRerun}
    };
}

fn nan_inf_cases() -> Vec<Case> {
    vec![
        case! {"input_nan", Stepping, |f| f.set_real(&[vr("U")], &[f64::NAN]), fmi2Error, Some("fmi2SetReal: value NaN for U (value reference 0) is not finite"), Continues},
        case! {"input_plus_inf", Stepping, |f| f.set_real(&[vr("F_tip_x")], &[f64::INFINITY]), fmi2Error, Some("value inf for F_tip_x (value reference 1) is not finite"), Continues},
        case! {"input_minus_inf", Instantiated, |f| f.set_real(&[vr("F_tip_y")], &[f64::NEG_INFINITY]), fmi2Error, Some("value -inf for F_tip_y (value reference 2) is not finite"), Continues},
        case! {"input_nan_in_a_batch_sets_nothing", Stepping, |f| { let s = f.set_real(&[vr("U"), vr("F_tip_x")], &[0.5, f64::NAN]); assert_eq!(f.real("U"), 0.0); s }, fmi2Error, Some("value NaN for F_tip_x"), Continues},
        case! {"input_derivative_nan", Stepping, |f| f.set_input_derivatives(&[vr("U")], &[1], &[f64::NAN]), fmi2Error, Some("derivative NaN of U is not finite"), Continues},
        case! {"input_derivative_inf", Stepping, |f| f.set_input_derivatives(&[vr("F_tip_y")], &[1], &[f64::INFINITY]), fmi2Error, Some("derivative inf of F_tip_y is not finite"), Continues},
        case! {"input_derivative_order_2", Stepping, |f| f.set_input_derivatives(&[vr("U")], &[2], &[1.0]), fmi2Error, Some("derivative order 2 of U is not supported"), Continues},
        case! {"input_derivative_order_0", Stepping, |f| f.set_input_derivatives(&[vr("U")], &[0], &[1.0]), fmi2Error, Some("derivative order 0 of U is not supported"), Continues},
        case! {"input_derivative_of_a_parameter", Stepping, |f| f.set_input_derivatives(&[vr("L")], &[1], &[1.0]), fmi2Error, Some("L (value reference 52) is not an input"), Continues},
        case! {"parameter_nan", Instantiated, |f| f.set_real(&[vr("L")], &[f64::NAN]), fmi2Error, Some("value NaN for L (value reference 52) is not finite"), Continues},
        case! {"parameter_plus_inf", InitMode, |f| f.set_real(&[vr("E_S")], &[f64::INFINITY]), fmi2Error, Some("value inf for E_S"), Continues},
        case! {"parameter_minus_inf", Instantiated, |f| f.set_real(&[vr("kappa0")], &[f64::NEG_INFINITY]), fmi2Error, Some("value -inf for kappa0"), Continues},
        case! {"law_coefficient_nan", Instantiated, |f| f.set_real(&[vr("c_C_V[3]")], &[f64::NAN]), fmi2Error, Some("value NaN for c_C_V[3]"), Continues},
    ]
}

fn rule_cases() -> Vec<Case> {
    vec![
        // n ≥ 1 and n ≤ N_MAX (an Integer parameter: set with fmi2SetInteger).
        case! {"rule_n_zero", Instantiated, |f| { assert_eq!(f.set_integer(&[vr("n")], &[0]), fmi2OK); exit_with_reals(f, &[]) }, fmi2Error, Some("fmi2ExitInitializationMode: parameter n: must be in 1..=100, got 0"), ResetAndRerun},
        case! {"rule_n_negative", Instantiated, |f| { assert_eq!(f.set_integer(&[vr("n")], &[-3]), fmi2OK); exit_with_reals(f, &[]) }, fmi2Error, Some("parameter n: must be in 1..=100"), ResetAndRerun},
        case! {"rule_n_above_max", Instantiated, |f| { assert_eq!(f.set_integer(&[vr("n")], &[101]), fmi2OK); exit_with_reals(f, &[]) }, fmi2Error, Some("parameter n: must be in 1..=100, got 101"), ResetAndRerun},
        // Geometry and material constants positive.
        rule!(
            "rule_L_zero",
            [("L", 0.0)],
            "parameter L: must be positive and finite, got 0"
        ),
        rule!(
            "rule_b_negative",
            [("b", -1e-3)],
            "parameter b: must be positive and finite, got -0.001"
        ),
        rule!(
            "rule_h_P_zero",
            [("h_P", 0.0)],
            "parameter h_P: must be positive"
        ),
        rule!(
            "rule_h_S_negative",
            [("h_S", -1e-6)],
            "parameter h_S: must be positive"
        ),
        rule!(
            "rule_rho_zero",
            [("rho", 0.0)],
            "parameter rho: must be positive"
        ),
        rule!(
            "rule_E_S_zero",
            [("E_S", 0.0)],
            "parameter E_S: must be positive"
        ),
        rule!(
            "rule_sigma_S_zero",
            [("sigma_S", 0.0)],
            "parameter sigma_S: must be positive"
        ),
        rule!(
            "rule_sigma_i_top_zero",
            [("sigma_i_top", 0.0)],
            "parameter sigma_i_top: must be positive"
        ),
        rule!(
            "rule_sigma_i_bot_negative",
            [("sigma_i_bot", -0.03)],
            "parameter sigma_i_bot: must be positive"
        ),
        rule!(
            "rule_alpha_negative",
            [("alpha", -1e-10)],
            "parameter alpha: must be finite and >= 0"
        ),
        rule!(
            "rule_zeta_negative",
            [("zeta", -0.1)],
            "parameter zeta: must be finite and >= 0"
        ),
        rule!(
            "rule_rtol_zero",
            [("rtol", 0.0)],
            "parameter rtol: must be positive"
        ),
        rule!(
            "rule_rtol_above_0_1",
            [("rtol", 0.5)],
            "parameter rtol: must be in (0, 0.1], got 0.5"
        ),
        case! {"rule_massless_with_zeta_0", Instantiated, |f| { assert_eq!(f.set_boolean(&[vr("massless")], &[1]), fmi2OK); exit_with_reals(f, &[("zeta", 0.0)]) }, fmi2Error, Some("parameter zeta: zeta = 0 with massless = true"), ResetAndRerun},
        // Fit ranges ordered and positive.
        rule!(
            "rule_u_fit_range_empty",
            [("u_fit_min", 1.5)],
            "parameter u_fit_max: u_fit_min (1.5) must be below u_fit_max (1.5)"
        ),
        rule!(
            "rule_window_fit_min_not_positive",
            [("window_fit_min", 0.0)],
            "parameter window_fit_min: must be positive, got 0"
        ),
        rule!(
            "rule_window_fit_range_reversed",
            [("window_fit_max", 0.4)],
            "parameter window_fit_max: window_fit_min (0.5) must be below window_fit_max (0.4)"
        ),
        // Every law strictly positive over its clamped range.
        rule!(
            "rule_sigma_top_not_positive",
            [("c_sigma_top[0]", -2000.0)],
            "parameter c_sigma_top: sigma_top(u) must be strictly positive over its clamped range"
        ),
        rule!(
            "rule_sigma_bot_not_positive",
            [("c_sigma_bot[0]", -1e4)],
            "parameter c_sigma_bot: sigma_bot(-u) must be strictly positive"
        ),
        rule!(
            "rule_C_V_not_positive",
            [("c_C_V[0]", -1e9)],
            "parameter c_C_V: C_V(window) must be strictly positive"
        ),
        rule!(
            "rule_E_P_not_positive",
            [("c_E_P[0]", -1e8)],
            "parameter c_E_P: E_P(u) must be strictly positive"
        ),
        // The charge law Q(u) strictly increasing: C_V = 1e8 − 2e7·a is positive on
        // [0.5, 3.3], but d(a·C_V)/da = 1e8 − 4e7·a is negative above a = 2.5.
        rule!(
            "rule_charge_law_not_increasing",
            [
                ("c_C_V[0]", 1e8),
                ("c_C_V[1]", -2e7),
                ("c_C_V[2]", 0.0),
                ("c_C_V[3]", 0.0),
                ("c_C_V[4]", 0.0),
                ("c_C_V[5]", 0.0),
                ("c_C_V[6]", 0.0)
            ],
            "parameter c_C_V: the charge law Q(u) = C_cell(u)·u must be strictly increasing"
        ),
        // A getter that needs the model reports the same error, and the call is harmless.
        case! {"output_read_with_invalid_parameter", Instantiated, |f| { assert_eq!(f.set_real(&[vr("L")], &[0.0]), fmi2OK); f.get_real(&[vr("theta_tip")]).0 }, fmi2Error, Some("fmi2GetReal: parameter L: must be positive"), ResetAndRerun},
        case! {"calculated_read_with_invalid_parameter", InitMode, |f| { assert_eq!(f.set_real(&[vr("rho")], &[-1.0]), fmi2OK); f.get_real(&[vr("f_1")]).0 }, fmi2Error, Some("parameter rho: must be positive"), ResetAndRerun},
        // Corrected in initializationMode, the same instance initializes (no reset needed).
        case! {"invalid_parameter_corrected_before_exit", Instantiated, |f| { assert_eq!(exit_with_reals(f, &[("E_S", 0.0)]), fmi2Error); assert_eq!(f.set_real(&[vr("E_S")], &[329e3]), fmi2OK); let s = f.exit_init(); assert_eq!(f.do_step(0.0, H), fmi2OK); s }, fmi2OK, Some("parameter E_S: must be positive"), ResetAndRerun},
    ]
}

#[test]
fn misuse_matrix_part_2_nan_and_inf() {
    let cases = nan_inf_cases();
    assert_eq!(cases.len(), 13, "update the counts in docs/reliability.md");
    run_matrix(&cases);
}

#[test]
fn misuse_matrix_part_2_parameter_rules() {
    let cases = rule_cases();
    assert_eq!(cases.len(), 28, "update the counts in docs/reliability.md");
    run_matrix(&cases);
}
