//! The rows of the variable table: inputs, outputs, parameters, calculated parameters, in
//! value-reference order. Edit here to change the FMU's interface (the GUID follows).

use super::{Causality, Initial, InputVar, Slot, Start, VarType, Variability, Variable};
use crate::model::{Constants, Outputs, Params, STATIONS};

const SIGMA_UNITS: [&str; 4] = ["S/m", "S/(m.V)", "S/(m.V2)", "S/(m.V3)"];
const C_V_UNITS: [&str; 7] = [
    "F/m3",
    "F/(m3.V)",
    "F/(m3.V2)",
    "F/(m3.V3)",
    "F/(m3.V4)",
    "F/(m3.V5)",
    "F/(m3.V6)",
];
const E_P_UNITS: [&str; 4] = ["Pa", "Pa/V", "Pa/V2", "Pa/V3"];

struct Builder {
    vars: Vec<Variable>,
}

impl Builder {
    fn push(&mut self, mut v: Variable) {
        v.vr = self.vars.len() as u32;
        self.vars.push(v);
    }

    #[allow(clippy::too_many_arguments)]
    fn real_param(
        &mut self,
        name: impl Into<String>,
        unit: Option<&'static str>,
        display_unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
        description: impl Into<String>,
        get: fn(&Params) -> f64,
        set: fn(&mut Params, f64),
    ) {
        let start = get(&Params::default());
        self.push(Variable {
            vr: 0,
            name: name.into(),
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            start: Some(Start::Real(start)),
            unit,
            display_unit,
            min,
            max,
            description: description.into(),
            depends_on_inputs: &[],
            slot: Slot::RealParam { get, set },
        });
    }

    fn output(
        &mut self,
        name: impl Into<String>,
        unit: &'static str,
        display_unit: Option<&'static str>,
        description: impl Into<String>,
        depends_on_inputs: &'static [InputVar],
        get: fn(&Outputs) -> f64,
    ) {
        self.push(Variable {
            vr: 0,
            name: name.into(),
            ty: VarType::Real,
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            start: None,
            unit: Some(unit),
            display_unit,
            min: None,
            max: None,
            description: description.into(),
            depends_on_inputs,
            slot: Slot::Output(get),
        });
    }

    fn calculated(
        &mut self,
        name: &str,
        unit: &'static str,
        description: &str,
        get: fn(&Constants) -> f64,
    ) {
        self.push(Variable {
            vr: 0,
            name: name.into(),
            ty: VarType::Real,
            causality: Causality::CalculatedParameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Calculated),
            start: None,
            unit: Some(unit),
            display_unit: None,
            min: None,
            max: None,
            description: description.into(),
            depends_on_inputs: &[],
            slot: Slot::Calculated(get),
        });
    }
}

const POS: Option<f64> = Some(0.0);

pub(super) fn build() -> Vec<Variable> {
    let mut b = Builder { vars: Vec::new() };

    // ---- inputs -------------------------------------------------------------------
    for (inp, name, unit, du, desc) in [
        (
            InputVar::U,
            "U",
            "V",
            None,
            "Terminal voltage, top electrode minus bottom electrode",
        ),
        (
            InputVar::FTipX,
            "F_tip_x",
            "N",
            Some("uN"),
            "External tip force, x component (clamp frame)",
        ),
        (
            InputVar::FTipY,
            "F_tip_y",
            "N",
            Some("uN"),
            "External tip force, y component (clamp frame)",
        ),
    ] {
        b.push(Variable {
            vr: 0,
            name: name.into(),
            ty: VarType::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            start: Some(Start::Real(0.0)),
            unit: Some(unit),
            display_unit: du,
            min: None,
            max: None,
            description: desc.into(),
            depends_on_inputs: &[],
            slot: Slot::Input(inp),
        });
    }

    // ---- outputs ------------------------------------------------------------------
    const U_ONLY: &[InputVar] = &[InputVar::U];
    b.output("i", "A", Some("mA"), "Terminal current", U_ONLY, |o| o.i);
    b.output(
        "theta_tip",
        "rad",
        Some("deg"),
        "Tip angle (absolute angle of the last rigid element)",
        &[],
        |o| o.theta_tip,
    );
    b.output(
        "x_tip",
        "m",
        Some("mm"),
        "Tip position, x (clamp frame)",
        &[],
        |o| o.x_tip,
    );
    b.output(
        "y_tip",
        "m",
        Some("mm"),
        "Tip position, y (clamp frame)",
        &[],
        |o| o.y_tip,
    );
    b.output(
        "Q",
        "C",
        Some("uC"),
        "Total charge of the cells",
        &[],
        |o| o.q,
    );
    b.output(
        "strain",
        "1",
        Some("%"),
        "Bending strain h*theta_tip/(2L)",
        &[],
        |o| o.strain,
    );
    b.output(
        "W_in",
        "J",
        Some("mJ"),
        "Electrical energy put in, integral of U*i",
        &[],
        |o| o.w_in,
    );
    b.output(
        "W_joule",
        "J",
        Some("mJ"),
        "Energy dissipated in the SPE and rail resistances",
        &[],
        |o| o.w_joule,
    );
    b.output(
        "E_el",
        "J",
        Some("mJ"),
        "Electrical energy stored in the cells",
        &[],
        |o| o.e_el,
    );
    b.output(
        "W_act",
        "J",
        Some("nJ"),
        "Energy converted from electrical to mechanical (actuation moments)",
        &[],
        |o| o.w_act,
    );
    b.output(
        "W_ext",
        "J",
        Some("nJ"),
        "Work of the external tip force",
        &[],
        |o| o.w_ext,
    );
    b.output("E_kin", "J", Some("nJ"), "Kinetic energy", &[], |o| o.e_kin);
    b.output(
        "E_pot",
        "J",
        Some("nJ"),
        "Elastic energy of the joints",
        &[],
        |o| o.e_pot,
    );
    b.output(
        "W_damp",
        "J",
        Some("nJ"),
        "Energy dissipated by the joint dampers",
        &[],
        |o| o.w_damp,
    );
    b.output(
        "W_mod",
        "J",
        Some("nJ"),
        "Work done by stiffness changes with charge state",
        &[],
        |o| o.w_mod,
    );
    const V_GET: [fn(&Outputs) -> f64; STATIONS] = [
        |o| o.v[0],
        |o| o.v[1],
        |o| o.v[2],
        |o| o.v[3],
        |o| o.v[4],
        |o| o.v[5],
        |o| o.v[6],
        |o| o.v[7],
        |o| o.v[8],
        |o| o.v[9],
        |o| o.v[10],
    ];
    const SX_GET: [fn(&Outputs) -> f64; STATIONS] = [
        |o| o.shape_x[0],
        |o| o.shape_x[1],
        |o| o.shape_x[2],
        |o| o.shape_x[3],
        |o| o.shape_x[4],
        |o| o.shape_x[5],
        |o| o.shape_x[6],
        |o| o.shape_x[7],
        |o| o.shape_x[8],
        |o| o.shape_x[9],
        |o| o.shape_x[10],
    ];
    const SY_GET: [fn(&Outputs) -> f64; STATIONS] = [
        |o| o.shape_y[0],
        |o| o.shape_y[1],
        |o| o.shape_y[2],
        |o| o.shape_y[3],
        |o| o.shape_y[4],
        |o| o.shape_y[5],
        |o| o.shape_y[6],
        |o| o.shape_y[7],
        |o| o.shape_y[8],
        |o| o.shape_y[9],
        |o| o.shape_y[10],
    ];
    for (k, get) in V_GET.into_iter().enumerate() {
        b.output(
            format!("v[{k}]"),
            "V",
            None,
            format!("Local voltage at x = {k}L/10"),
            U_ONLY,
            get,
        );
    }
    for (k, get) in SX_GET.into_iter().enumerate() {
        b.output(
            format!("shape_x[{k}]"),
            "m",
            Some("mm"),
            format!("Centreline x at arc length {k}L/10"),
            &[],
            get,
        );
    }
    for (k, get) in SY_GET.into_iter().enumerate() {
        b.output(
            format!("shape_y[{k}]"),
            "m",
            Some("mm"),
            format!("Centreline y at arc length {k}L/10"),
            &[],
            get,
        );
    }

    // ---- parameters ---------------------------------------------------------------
    b.push(Variable {
        vr: 0,
        name: "n".into(),
        ty: VarType::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        start: Some(Start::Integer(Params::default().n as i32)),
        unit: None,
        display_unit: None,
        min: Some(1.0),
        max: Some(100.0),
        description: "Number of spring-damper elements (n + 1 rigid elements, n electrical cells)"
            .into(),
        depends_on_inputs: &[],
        slot: Slot::IntParam {
            get: |p| p.n as i32,
            set: |p, v| p.n = usize::try_from(v).unwrap_or(0),
        },
    });
    b.real_param(
        "L",
        Some("m"),
        Some("mm"),
        POS,
        None,
        "Free length",
        |p| p.l,
        |p, v| p.l = v,
    );
    b.real_param(
        "b",
        Some("m"),
        Some("mm"),
        POS,
        None,
        "Width",
        |p| p.b,
        |p, v| p.b = v,
    );
    b.real_param(
        "h_P",
        Some("m"),
        Some("um"),
        POS,
        None,
        "Thickness of one PEDOT electrode",
        |p| p.h_p,
        |p, v| p.h_p = v,
    );
    b.real_param(
        "h_S",
        Some("m"),
        Some("um"),
        POS,
        None,
        "Thickness of the solid polymer electrolyte",
        |p| p.h_s,
        |p, v| p.h_s = v,
    );
    b.real_param(
        "rho",
        Some("kg/m3"),
        None,
        POS,
        None,
        "Beam density",
        |p| p.rho,
        |p, v| p.rho = v,
    );
    b.real_param(
        "E_S",
        Some("Pa"),
        Some("kPa"),
        POS,
        None,
        "Young's modulus of the SPE",
        |p| p.e_s,
        |p, v| p.e_s = v,
    );
    b.real_param(
        "alpha",
        Some("m3/C"),
        None,
        POS,
        None,
        "Strain-to-charge ratio",
        |p| p.alpha,
        |p, v| p.alpha = v,
    );
    b.real_param(
        "sigma_S",
        Some("S/m"),
        None,
        POS,
        None,
        "Ionic conductivity of the SPE",
        |p| p.sigma_s,
        |p, v| p.sigma_s = v,
    );
    b.real_param(
        "sigma_i_top",
        Some("S/m"),
        None,
        POS,
        None,
        "Ionic conductivity of the top PEDOT electrode (only in tau_D)",
        |p| p.sigma_i_top,
        |p, v| p.sigma_i_top = v,
    );
    b.real_param(
        "sigma_i_bot",
        Some("S/m"),
        None,
        POS,
        None,
        "Ionic conductivity of the bottom PEDOT electrode (reported only)",
        |p| p.sigma_i_bot,
        |p, v| p.sigma_i_bot = v,
    );
    b.real_param(
        "zeta",
        Some("1"),
        None,
        POS,
        None,
        "Damping ratio of the first bending mode",
        |p| p.zeta,
        |p, v| p.zeta = v,
    );
    b.real_param(
        "kappa0",
        Some("1/m"),
        None,
        None,
        None,
        "Initial curvature",
        |p| p.kappa0,
        |p, v| p.kappa0 = v,
    );
    b.push(Variable {
        vr: 0,
        name: "massless".into(),
        ty: VarType::Boolean,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        start: Some(Start::Boolean(false)),
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        description: "Drop the inertia (\"mass removed\", Fig. 14b of the paper)".into(),
        depends_on_inputs: &[],
        slot: Slot::BoolParam {
            get: |p| p.massless,
            set: |p, v| p.massless = v,
        },
    });
    const ST_GET: [fn(&Params) -> f64; 4] = [
        |p| p.c_sigma_top[0],
        |p| p.c_sigma_top[1],
        |p| p.c_sigma_top[2],
        |p| p.c_sigma_top[3],
    ];
    const ST_SET: [fn(&mut Params, f64); 4] = [
        |p, v| p.c_sigma_top[0] = v,
        |p, v| p.c_sigma_top[1] = v,
        |p, v| p.c_sigma_top[2] = v,
        |p, v| p.c_sigma_top[3] = v,
    ];
    const SB_GET: [fn(&Params) -> f64; 4] = [
        |p| p.c_sigma_bot[0],
        |p| p.c_sigma_bot[1],
        |p| p.c_sigma_bot[2],
        |p| p.c_sigma_bot[3],
    ];
    const SB_SET: [fn(&mut Params, f64); 4] = [
        |p, v| p.c_sigma_bot[0] = v,
        |p, v| p.c_sigma_bot[1] = v,
        |p, v| p.c_sigma_bot[2] = v,
        |p, v| p.c_sigma_bot[3] = v,
    ];
    const CV_GET: [fn(&Params) -> f64; 7] = [
        |p| p.c_c_v[0],
        |p| p.c_c_v[1],
        |p| p.c_c_v[2],
        |p| p.c_c_v[3],
        |p| p.c_c_v[4],
        |p| p.c_c_v[5],
        |p| p.c_c_v[6],
    ];
    const CV_SET: [fn(&mut Params, f64); 7] = [
        |p, v| p.c_c_v[0] = v,
        |p, v| p.c_c_v[1] = v,
        |p, v| p.c_c_v[2] = v,
        |p, v| p.c_c_v[3] = v,
        |p, v| p.c_c_v[4] = v,
        |p, v| p.c_c_v[5] = v,
        |p, v| p.c_c_v[6] = v,
    ];
    const EP_GET: [fn(&Params) -> f64; 4] = [
        |p| p.c_e_p[0],
        |p| p.c_e_p[1],
        |p| p.c_e_p[2],
        |p| p.c_e_p[3],
    ];
    const EP_SET: [fn(&mut Params, f64); 4] = [
        |p, v| p.c_e_p[0] = v,
        |p, v| p.c_e_p[1] = v,
        |p, v| p.c_e_p[2] = v,
        |p, v| p.c_e_p[3] = v,
    ];
    for k in 0..4 {
        b.real_param(
            format!("c_sigma_top[{k}]"),
            Some(SIGMA_UNITS[k]),
            None,
            None,
            None,
            format!("Top electrode electronic conductivity law, coefficient of u^{k}"),
            ST_GET[k],
            ST_SET[k],
        );
    }
    for k in 0..4 {
        b.real_param(
            format!("c_sigma_bot[{k}]"),
            Some(SIGMA_UNITS[k]),
            None,
            None,
            None,
            format!("Bottom electrode electronic conductivity law, coefficient of (-u)^{k}"),
            SB_GET[k],
            SB_SET[k],
        );
    }
    for k in 0..7 {
        b.real_param(
            format!("c_C_V[{k}]"),
            Some(C_V_UNITS[k]),
            None,
            None,
            None,
            format!("Volumetric capacitance law, coefficient of (2|u|)^{k}"),
            CV_GET[k],
            CV_SET[k],
        );
    }
    for k in 0..4 {
        b.real_param(
            format!("c_E_P[{k}]"),
            Some(E_P_UNITS[k]),
            None,
            None,
            None,
            format!("PEDOT Young's modulus law, coefficient of u^{k}"),
            EP_GET[k],
            EP_SET[k],
        );
    }
    b.real_param(
        "u_fit_min",
        Some("V"),
        None,
        None,
        None,
        "Lower end of the fitted voltage range of the sigma and E_P laws",
        |p| p.u_fit_min,
        |p, v| p.u_fit_min = v,
    );
    b.real_param(
        "u_fit_max",
        Some("V"),
        None,
        None,
        None,
        "Upper end of the fitted voltage range of the sigma and E_P laws",
        |p| p.u_fit_max,
        |p, v| p.u_fit_max = v,
    );
    b.real_param(
        "window_fit_min",
        Some("V"),
        None,
        POS,
        None,
        "Lower end of the fitted potential window of the C_V law",
        |p| p.window_fit_min,
        |p, v| p.window_fit_min = v,
    );
    b.real_param(
        "window_fit_max",
        Some("V"),
        None,
        POS,
        None,
        "Upper end of the fitted potential window of the C_V law",
        |p| p.window_fit_max,
        |p, v| p.window_fit_max = v,
    );
    b.real_param(
        "rtol",
        Some("1"),
        None,
        Some(1e-14),
        Some(0.1),
        "Relative tolerance of the integrator when the importer defines none",
        |p| p.rtol,
        |p, v| p.rtol = v,
    );

    // ---- calculated parameters -----------------------------------------------------
    b.calculated(
        "f_1",
        "Hz",
        "First natural frequency of the undamped chain at u = 0",
        |c| c.f[0],
    );
    b.calculated(
        "f_2",
        "Hz",
        "Second natural frequency (0 when n < 2)",
        |c| c.f[1],
    );
    b.calculated("f_3", "Hz", "Third natural frequency (0 when n < 3)", |c| {
        c.f[2]
    });
    b.calculated(
        "tau_D",
        "s",
        "Diffusion time through the electrode thickness (Table 1, eq. 2)",
        |c| c.tau_d,
    );
    b.calculated(
        "tau_S",
        "s",
        "Ion transport time through the SPE (Table 1, eq. 3)",
        |c| c.tau_s,
    );
    b.calculated(
        "tau_L",
        "s",
        "Charging time along the length (Table 1, eq. 4)",
        |c| c.tau_l,
    );
    b.calculated("EI", "N.m2", "Bending stiffness at u = 0", |c| c.ei);
    b.calculated(
        "beta",
        "s",
        "Stiffness-proportional damping factor 2 zeta/omega_1",
        |c| c.beta,
    );

    b.vars
}
