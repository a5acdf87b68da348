//! The rows of the variable table: inputs, outputs, parameters, calculated parameters, in
//! value-reference order. Edit here to change the FMU's interface (the GUID follows).
//!
//! A row is one variable or an array of them (`name[k]`, with `{k}` in the description
//! replaced by k). Type, causality, variability and `initial` follow from the row's kind;
//! a parameter's start value is its `Params::default()`; an output reads its `OutputId`
//! of `Outputs`, a calculated parameter its `ConstantId` of `Constants`. A unit or
//! display unit of `""` means none.

use super::{Causality, Initial, InputVar, Slot, Start, VarType, Variability, Variable};
use crate::model::{Actuator, ConstantId as C, OutputId as O, Params, STATIONS};

/// A real parameter: the `Params` field (or array element) it reads and writes.
macro_rules! real {
    ($($field:tt)+) => {
        Slot::RealParam { get: |p| p.$($field)+, set: |p, v| p.$($field)+ = v }
    };
}

/// The coefficients `name[k]` of a polynomial law, each with its unit.
macro_rules! coefficients {
    ($field:ident: $($k:literal $unit:literal),+) => {
        &[$((real!($field[$k]), $unit)),+]
    };
}

#[rustfmt::skip]
static ROWS: &[Row] = &[
    // ---- inputs: name, unit, display unit, description
    input(InputVar::U, "U", "V", "", "Terminal voltage, top electrode minus bottom electrode"),
    input(InputVar::FTipX, "F_tip_x", "N", "uN", "External tip force, x component (clamp frame)"),
    input(InputVar::FTipY, "F_tip_y", "N", "uN", "External tip force, y component (clamp frame)"),

    // ---- outputs: dependencies, name, unit, display unit, description
    output(O::I, FROM_U, "i", "A", "mA", "Terminal current"),
    output(O::ThetaTip, STATE, "theta_tip", "rad", "deg",
        "Tip angle (absolute angle of the last rigid element)"),
    output(O::XTip, STATE, "x_tip", "m", "mm", "Tip position, x (clamp frame)"),
    output(O::YTip, STATE, "y_tip", "m", "mm", "Tip position, y (clamp frame)"),
    output(O::Q, ZERO, "Q", "C", "uC", "Total charge of the cells"),
    output(O::Strain, STATE, "strain", "1", "%", "Bending strain h*theta_tip/(2L)"),
    output(O::WIn, ZERO, "W_in", "J", "mJ", "Electrical energy put in, integral of U*i"),
    output(O::WJoule, ZERO, "W_joule", "J", "mJ", "Energy dissipated in the SPE and rail resistances"),
    output(O::EEl, ZERO, "E_el", "J", "mJ", "Electrical energy stored in the cells"),
    output(O::WAct, ZERO, "W_act", "J", "nJ",
        "Energy converted from electrical to mechanical (actuation moments)"),
    output(O::WExt, ZERO, "W_ext", "J", "nJ", "Work of the external tip force"),
    output(O::EKin, ZERO, "E_kin", "J", "nJ", "Kinetic energy"),
    output(O::EPot, ZERO, "E_pot", "J", "nJ", "Elastic energy of the joints"),
    output(O::WDamp, ZERO, "W_damp", "J", "nJ", "Energy dissipated by the joint dampers"),
    output(O::WMod, ZERO, "W_mod", "J", "nJ", "Work done by stiffness changes with charge state"),
    stations(O::V, FROM_U, "v", "V", "", "Local voltage at x = {k}L/10"),
    stations(O::ShapeX, STATE, "shape_x", "m", "mm", "Centreline x at arc length {k}L/10"),
    stations(O::ShapeY, STATE, "shape_y", "m", "mm", "Centreline y at arc length {k}L/10"),

    // ---- parameters: slot, name, unit, display unit, min, max, description
    param(
        Slot::IntParam { get: |p| p.n as i32, set: |p, v| p.n = usize::try_from(v).unwrap_or(0) },
        "n", "", "", Some(1.0), Some(100.0),
        "Number of spring-damper elements (n + 1 rigid elements, n electrical cells)",
    ),
    param(real!(l), "L", "m", "mm", POS, None, "Free length"),
    param(real!(b), "b", "m", "mm", POS, None, "Width"),
    param(real!(h_p), "h_P", "m", "um", POS, None, "Thickness of one PEDOT electrode"),
    param(real!(h_s), "h_S", "m", "um", POS, None, "Thickness of the solid polymer electrolyte"),
    param(real!(rho), "rho", "kg/m3", "", POS, None, "Beam density"),
    param(real!(e_s), "E_S", "Pa", "kPa", POS, None, "Young's modulus of the SPE"),
    param(real!(alpha), "alpha", "m3/C", "", POS, None, "Strain-to-charge ratio"),
    param(real!(sigma_s), "sigma_S", "S/m", "", POS, None, "Ionic conductivity of the SPE"),
    param(real!(sigma_i_top), "sigma_i_top", "S/m", "", POS, None,
        "Ionic conductivity of the top PEDOT electrode (only in tau_D)"),
    param(real!(sigma_i_bot), "sigma_i_bot", "S/m", "", POS, None,
        "Ionic conductivity of the bottom PEDOT electrode (reported only)"),
    param(real!(zeta), "zeta", "1", "", POS, None, "Damping ratio of the first bending mode"),
    param(real!(kappa0), "kappa0", "1/m", "", None, None, "Initial curvature"),
    param(
        Slot::BoolParam { get: |p| p.massless, set: |p, v| p.massless = v },
        "massless", "", "", None, None,
        "Drop the inertia (\"mass removed\", Fig. 14b of the paper)",
    ),
    law(
        coefficients!(c_sigma_top: 0 "S/m", 1 "S/(m.V)", 2 "S/(m.V2)", 3 "S/(m.V3)"),
        "c_sigma_top", "Top electrode electronic conductivity law, coefficient of u^{k}",
    ),
    law(
        coefficients!(c_sigma_bot: 0 "S/m", 1 "S/(m.V)", 2 "S/(m.V2)", 3 "S/(m.V3)"),
        "c_sigma_bot", "Bottom electrode electronic conductivity law, coefficient of (-u)^{k}",
    ),
    law(
        coefficients!(c_c_v: 0 "F/m3", 1 "F/(m3.V)", 2 "F/(m3.V2)", 3 "F/(m3.V3)",
            4 "F/(m3.V4)", 5 "F/(m3.V5)", 6 "F/(m3.V6)"),
        "c_C_V", "Volumetric capacitance law, coefficient of (2|u|)^{k}",
    ),
    law(
        coefficients!(c_e_p: 0 "Pa", 1 "Pa/V", 2 "Pa/V2", 3 "Pa/V3"),
        "c_E_P", "PEDOT Young's modulus law, coefficient of u^{k}",
    ),
    param(real!(u_fit_min), "u_fit_min", "V", "", None, None,
        "Lower end of the fitted voltage range of the sigma and E_P laws"),
    param(real!(u_fit_max), "u_fit_max", "V", "", None, None,
        "Upper end of the fitted voltage range of the sigma and E_P laws"),
    param(real!(window_fit_min), "window_fit_min", "V", "", POS, None,
        "Lower end of the fitted potential window of the C_V law"),
    param(real!(window_fit_max), "window_fit_max", "V", "", POS, None,
        "Upper end of the fitted potential window of the C_V law"),
    param(real!(rtol), "rtol", "1", "", Some(1e-14), Some(0.1),
        "Relative tolerance of the integrator when the importer defines none"),

    // ---- calculated parameters: name, unit, description
    calculated(C::F(0), "f_1", "Hz", "First natural frequency of the undamped chain at u = 0"),
    calculated(C::F(1), "f_2", "Hz", "Second natural frequency (0 when n < 2)"),
    calculated(C::F(2), "f_3", "Hz", "Third natural frequency (0 when n < 3)"),
    calculated(C::TauD, "tau_D", "s", "Diffusion time through the electrode thickness (Table 1, eq. 2)"),
    calculated(C::TauS, "tau_S", "s", "Ion transport time through the SPE (Table 1, eq. 3)"),
    calculated(C::TauL, "tau_L", "s", "Charging time along the length (Table 1, eq. 4)"),
    calculated(C::Ei, "EI", "N.m2", "Bending stiffness at u = 0"),
    calculated(C::Beta, "beta", "s", "Stiffness-proportional damping factor 2 zeta/omega_1"),

    // ---- continuous states (Model Exchange), n of each at the default n, then the seven
    // energies (outputs above); their derivatives der(...) follow, built in `build`.
    // block, name, unit, description
    state(Block::Charge, "Q_cell", "C", "Charge of cell {k}"),
    state(Block::Angle, "theta", "rad", "Angle of joint {k}"),
    state(Block::Rate, "omega", "rad/s", "Angular rate of joint {k}"),
];

/// The blocks of the state vector before the energies (src/model/system.rs).
#[derive(Clone, Copy)]
enum Block {
    Charge = 0,
    Angle = 1,
    Rate = 2,
}

/// The energy outputs in state order after the three blocks.
const ENERGY_OUTPUTS: [O; 7] = [
    O::WIn,
    O::WJoule,
    O::EEl,
    O::WAct,
    O::WExt,
    O::WDamp,
    O::WMod,
];

const POS: Option<f64> = Some(0.0);

/// How an output depends on the knowns: the inputs it feeds through from at communication
/// points, and whether it is 0 at the end of Initialization Mode whatever they are.
#[derive(Clone, Copy)]
struct Deps {
    feed_through: &'static [InputVar],
    zero_at_start: bool,
}

/// An algebraic function of `U` and the state (the current, the local voltages).
const FROM_U: Deps = Deps {
    feed_through: &[InputVar::U],
    zero_at_start: false,
};
/// A function of the state alone; its initial value depends on the parameters.
const STATE: Deps = Deps {
    feed_through: &[],
    zero_at_start: false,
};
/// A function of the state that is 0 at the start: the energies (integrals from the
/// start), the charge (the cells start uncharged), the beam's energies (it starts at rest
/// in its rest shape: θ = θ⁰, θ̇ = 0).
const ZERO: Deps = Deps {
    feed_through: &[],
    zero_at_start: true,
};

enum Kind {
    Input(InputVar),
    Output(O, Deps),
    /// `name[k]` at the stations `k < STATIONS`.
    Stations(fn(usize) -> O, Deps),
    Param(Slot),
    /// `name[k]`: the coefficients of a polynomial law, each with its unit.
    Law(&'static [(Slot, &'static str)]),
    Calculated(C),
    /// `name[k]`, k = 1..n, the states of one block.
    States(Block),
}

struct Row {
    kind: Kind,
    name: Str,
    unit: Str,
    display_unit: Str,
    min: Bound,
    max: Bound,
    description: Str,
}

type Str = &'static str;

const fn input(which: InputVar, name: Str, unit: Str, du: Str, d: Str) -> Row {
    Row::new(Kind::Input(which), name, unit, du, d)
}

const fn output(id: O, deps: Deps, name: Str, unit: Str, du: Str, d: Str) -> Row {
    Row::new(Kind::Output(id, deps), name, unit, du, d)
}

const fn stations(id: fn(usize) -> O, deps: Deps, name: Str, unit: Str, du: Str, d: Str) -> Row {
    Row::new(Kind::Stations(id, deps), name, unit, du, d)
}

type Bound = Option<f64>;

const fn param(slot: Slot, name: Str, unit: Str, du: Str, min: Bound, max: Bound, d: Str) -> Row {
    let row = Row::new(Kind::Param(slot), name, unit, du, d);
    Row { min, max, ..row }
}

const fn law(coefficients: &'static [(Slot, Str)], name: Str, d: Str) -> Row {
    Row::new(Kind::Law(coefficients), name, "", "", d)
}

const fn state(block: Block, name: Str, unit: Str, d: Str) -> Row {
    Row::new(Kind::States(block), name, unit, "", d)
}

const fn calculated(id: C, name: Str, unit: Str, d: Str) -> Row {
    Row::new(Kind::Calculated(id), name, unit, "", d)
}

impl Row {
    const fn new(kind: Kind, name: Str, unit: Str, display_unit: Str, description: Str) -> Row {
        Row {
            kind,
            name,
            unit,
            display_unit,
            min: None,
            max: None,
            description,
        }
    }

    /// The variable of this row, or its element `k` (name `name[k]`).
    fn variable(&self, k: Option<usize>, slot: Slot, unit: Str, defaults: &Params) -> Variable {
        let (name, description) = match k {
            Some(k) => (
                format!("{}[{k}]", self.name),
                self.description.replace("{k}", &k.to_string()),
            ),
            None => (self.name.to_string(), self.description.to_string()),
        };
        use {Causality as Ca, Initial as In, VarType as Ty, Variability as Va};
        #[rustfmt::skip]
        let (ty, causality, variability, initial) = match slot {
            Slot::Input(_) => (Ty::Real, Ca::Input, Va::Continuous, None),
            Slot::Output(_) => (Ty::Real, Ca::Output, Va::Continuous, Some(In::Calculated)),
            Slot::Calculated(_) => (Ty::Real, Ca::CalculatedParameter, Va::Fixed, Some(In::Calculated)),
            Slot::RealParam { .. } => (Ty::Real, Ca::Parameter, Va::Fixed, Some(In::Exact)),
            Slot::IntParam { .. } => (Ty::Integer, Ca::Parameter, Va::Fixed, Some(In::Exact)),
            Slot::BoolParam { .. } => (Ty::Boolean, Ca::Parameter, Va::Fixed, Some(In::Exact)),
            Slot::State(_) | Slot::Derivative(_) => (Ty::Real, Ca::Local, Va::Continuous, Some(In::Calculated)),
        };
        let start = match slot {
            Slot::Input(_) => Some(Start::Real(0.0)),
            Slot::RealParam { get, .. } => Some(Start::Real(get(defaults))),
            Slot::IntParam { get, .. } => Some(Start::Integer(get(defaults))),
            Slot::BoolParam { get, .. } => Some(Start::Boolean(get(defaults))),
            Slot::Output(_) | Slot::Calculated(_) | Slot::State(_) | Slot::Derivative(_) => None,
        };
        let deps = match self.kind {
            Kind::Output(_, d) | Kind::Stations(_, d) => d,
            _ => STATE,
        };
        let some = |s: Str| (!s.is_empty()).then_some(s);
        Variable {
            vr: 0,
            name,
            ty,
            causality,
            variability,
            initial,
            start,
            unit: some(unit),
            display_unit: some(self.display_unit),
            min: self.min,
            max: self.max,
            description,
            depends_on_inputs: deps.feed_through,
            zero_at_start: deps.zero_at_start,
            slot,
            nominal: None,
            derivative_of: None,
        }
    }
}

/// Every variable, value reference = position.
pub(super) fn build() -> Vec<Variable> {
    let defaults = Params::default();
    let mut vars = Vec::new();
    for row in ROWS {
        let one = |slot| row.variable(None, slot, row.unit, &defaults);
        match row.kind {
            Kind::Input(which) => vars.push(one(Slot::Input(which))),
            Kind::Output(id, _) => vars.push(one(Slot::Output(id))),
            Kind::Param(slot) => vars.push(one(slot)),
            Kind::Calculated(id) => vars.push(one(Slot::Calculated(id))),
            Kind::Stations(id, _) => vars.extend(
                (0..STATIONS)
                    .map(|k| row.variable(Some(k), Slot::Output(id(k)), row.unit, &defaults)),
            ),
            Kind::Law(coefficients) => vars.extend(
                coefficients
                    .iter()
                    .enumerate()
                    .map(|(k, &(slot, unit))| row.variable(Some(k), slot, unit, &defaults)),
            ),
            Kind::States(block) => vars.extend((1..=defaults.n).map(|k| {
                let slot = Slot::State(block as usize * defaults.n + k - 1);
                let mut v = row.variable(Some(k), slot, row.unit, &defaults);
                // Q = 0 and θ̇ = 0 at the start whatever the parameters; θ = κ₀L/n.
                v.zero_at_start = !matches!(block, Block::Angle);
                v
            })),
        }
    }
    for (vr, v) in vars.iter_mut().enumerate() {
        v.vr = vr as u32;
    }
    add_derivatives(&mut vars, &defaults);
    vars
}

/// The state index of a variable of the table, if it is a continuous state.
fn state_slot(v: &Variable, n: usize) -> Option<usize> {
    match v.slot {
        Slot::State(k) => Some(k),
        Slot::Output(id) => ENERGY_OUTPUTS
            .iter()
            .position(|&e| e == id)
            .map(|e| 3 * n + e),
        _ => None,
    }
}

/// The nominals of the states and the variables der(x) of each, in state order, after the
/// table (so the value references of every other variable stay where they were).
fn add_derivatives(vars: &mut Vec<Variable>, defaults: &Params) {
    let n = defaults.n;
    // The nominals: the error weights of the FMU's own integrator at rtol = 1. The
    // default parameters are valid (a test of the model checks that).
    let nominals = Actuator::new(defaults.clone())
        .map(|a| a.tolerances(1.0).atol)
        .unwrap_or_default();
    let mut states: Vec<(usize, usize)> = vars
        .iter()
        .enumerate()
        .filter_map(|(i, v)| state_slot(v, n).map(|k| (k, i)))
        .collect();
    states.sort_unstable();
    for &(k, i) in &states {
        vars[i].nominal = nominals.get(k).copied();
        let state = &vars[i];
        let unit = match state.unit {
            Some("C") => "A",
            Some("rad") => "rad/s",
            Some("rad/s") => "rad/s2",
            _ => "W",
        };
        let der = Variable {
            vr: vars.len() as u32,
            name: format!("der({})", state.name),
            ty: VarType::Real,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            start: None,
            unit: Some(unit),
            display_unit: None,
            min: None,
            max: None,
            description: format!("Time derivative of {}", state.name),
            depends_on_inputs: &[],
            zero_at_start: false,
            slot: Slot::Derivative(k),
            nominal: None,
            derivative_of: Some(state.vr),
        };
        vars.push(der);
    }
}

/// The value references of the states and of their derivatives, in state order.
pub(super) fn states_in_order() -> (Vec<u32>, Vec<u32>) {
    let n = Params::default().n;
    let vars = super::variables();
    let mut states: Vec<(usize, u32)> = vars
        .iter()
        .filter_map(|v| state_slot(v, n).map(|k| (k, v.vr)))
        .collect();
    states.sort_unstable();
    let mut ders: Vec<(usize, u32)> = vars
        .iter()
        .filter_map(|v| match v.slot {
            Slot::Derivative(k) => Some((k, v.vr)),
            _ => None,
        })
        .collect();
    ders.sort_unstable();
    (
        states.into_iter().map(|s| s.1).collect(),
        ders.into_iter().map(|s| s.1).collect(),
    )
}
