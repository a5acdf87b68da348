//! What the model reports (docs/model.md §6 and §7).

/// Number of stations along the beam for `v`, `shape_x`, `shape_y` (k = 0..10).
pub const STATIONS: usize = 11;

/// Outputs at one instant (docs/model.md §6). All SI.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Terminal current, A.
    pub i: f64,
    /// Tip angle φ_n, rad.
    pub theta_tip: f64,
    /// Tip position in the clamp frame, m.
    pub x_tip: f64,
    /// Tip position, y (deflection) in the clamp frame, m.
    pub y_tip: f64,
    /// Total charge Σ Q_i, C.
    pub q: f64,
    /// Bending strain h·θ_tip/(2L).
    pub strain: f64,
    /// Energies, J (docs/model.md §6).
    pub w_in: f64,
    /// Energy dissipated in the resistances (Joule heat).
    pub w_joule: f64,
    /// Electrical energy stored in the cells.
    pub e_el: f64,
    /// Work of the actuation moments on the beam.
    pub w_act: f64,
    /// Work of the tip force on the beam.
    pub w_ext: f64,
    /// Kinetic energy of the beam.
    pub e_kin: f64,
    /// Elastic (potential) energy of the beam.
    pub e_pot: f64,
    /// Energy dissipated by the structural damping.
    pub w_damp: f64,
    /// Work of the voltage-dependent stiffness (modulus change) on the beam.
    pub w_mod: f64,
    /// Local voltage at x = kL/10, V.
    pub v: [f64; STATIONS],
    /// Centreline at arc length kL/10, m.
    pub shape_x: [f64; STATIONS],
    /// Centreline at arc length kL/10, y, m.
    pub shape_y: [f64; STATIONS],
}

/// Constants calculated once at initialization, at u = 0 (docs/model.md §7).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Constants {
    /// f_1, f_2, f_3, Hz (0 for a missing mode when n < 3).
    pub f: [f64; 3],
    /// Time constants of Table 1, s.
    pub tau_d: f64,
    /// Time constant τ_S of Table 1, s.
    pub tau_s: f64,
    /// Time constant τ_L of Table 1, s.
    pub tau_l: f64,
    /// Bending stiffness at u = 0, N·m².
    pub ei: f64,
    /// Stiffness-proportional damping factor β = 2ζ/ω₁, s.
    pub beta: f64,
}

/// One output of [`Outputs`] by name, a station's by its index `k < STATIONS`: how the
/// variable table addresses the outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputId {
    /// [`Outputs::i`].
    I,
    /// [`Outputs::theta_tip`].
    ThetaTip,
    /// [`Outputs::x_tip`].
    XTip,
    /// [`Outputs::y_tip`].
    YTip,
    /// [`Outputs::q`].
    Q,
    /// [`Outputs::strain`].
    Strain,
    /// [`Outputs::w_in`].
    WIn,
    /// [`Outputs::w_joule`].
    WJoule,
    /// [`Outputs::e_el`].
    EEl,
    /// [`Outputs::w_act`].
    WAct,
    /// [`Outputs::w_ext`].
    WExt,
    /// [`Outputs::e_kin`].
    EKin,
    /// [`Outputs::e_pot`].
    EPot,
    /// [`Outputs::w_damp`].
    WDamp,
    /// [`Outputs::w_mod`].
    WMod,
    /// [`Outputs::v`] at station k.
    V(usize),
    /// [`Outputs::shape_x`] at station k.
    ShapeX(usize),
    /// [`Outputs::shape_y`] at station k.
    ShapeY(usize),
}

impl Outputs {
    /// The value of output `id` (a station index past `STATIONS - 1` panics, as indexing does).
    pub fn get(&self, id: OutputId) -> f64 {
        match id {
            OutputId::I => self.i,
            OutputId::ThetaTip => self.theta_tip,
            OutputId::XTip => self.x_tip,
            OutputId::YTip => self.y_tip,
            OutputId::Q => self.q,
            OutputId::Strain => self.strain,
            OutputId::WIn => self.w_in,
            OutputId::WJoule => self.w_joule,
            OutputId::EEl => self.e_el,
            OutputId::WAct => self.w_act,
            OutputId::WExt => self.w_ext,
            OutputId::EKin => self.e_kin,
            OutputId::EPot => self.e_pot,
            OutputId::WDamp => self.w_damp,
            OutputId::WMod => self.w_mod,
            OutputId::V(k) => self.v[k],
            OutputId::ShapeX(k) => self.shape_x[k],
            OutputId::ShapeY(k) => self.shape_y[k],
        }
    }
}

/// One constant of [`Constants`]; `F(k)` is the natural frequency f_{k+1}, `k < 3`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConstantId {
    /// [`Constants::f`]`[k]`.
    F(usize),
    /// [`Constants::tau_d`].
    TauD,
    /// [`Constants::tau_s`].
    TauS,
    /// [`Constants::tau_l`].
    TauL,
    /// [`Constants::ei`].
    Ei,
    /// [`Constants::beta`].
    Beta,
}

impl Constants {
    /// The value of constant `id`.
    pub fn get(&self, id: ConstantId) -> f64 {
        match id {
            ConstantId::F(k) => self.f[k],
            ConstantId::TauD => self.tau_d,
            ConstantId::TauS => self.tau_s,
            ConstantId::TauL => self.tau_l,
            ConstantId::Ei => self.ei,
            ConstantId::Beta => self.beta,
        }
    }
}
