//! Every parameter of the model (docs/model.md §1–§5): meaning, unit, default and source.
//!
//! Field names are the FMI parameter names of `src/variables.rs`. Polynomial laws are
//! stored as coefficients in ascending powers, SI units (docs/model.md §2).

/// The parameters of one trilayer actuator. `Default` gives the defaults of docs/model.md.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Number of spring-damper elements (SDE); n + 1 rigid elements. docs/model.md §1. Default 5.
    /// Valid: 1..=`N_MAX` (100); the Jacobian costs O(n³) per evaluation.
    pub n: usize,
    /// Free length, m. Default 5 mm (§4 of the paper).
    pub l: f64,
    /// Width, m. Default 1 mm.
    pub b: f64,
    /// Thickness of one PEDOT electrode, m. Default 3.5 µm.
    pub h_p: f64,
    /// Thickness of the solid polymer electrolyte, m. Default 10 µm.
    pub h_s: f64,
    /// Beam density, kg/m³. Table 3: 2000.
    pub rho: f64,
    /// SPE Young's modulus, Pa. Table 3: 329 kPa.
    pub e_s: f64,
    /// Strain-to-charge ratio, m³/C. Table 3: 3.6e-10.
    pub alpha: f64,
    /// SPE ionic conductivity, S/m. Table 2: 0.038.
    pub sigma_s: f64,
    /// Top PEDOT ionic conductivity, S/m (only in τ_D). Table 2: 0.025.
    pub sigma_i_top: f64,
    /// Bottom PEDOT ionic conductivity, S/m (reported only). Table 2: 0.030.
    pub sigma_i_bot: f64,
    /// Damping ratio of the first bending mode. Table 3: 0.39.
    pub zeta: f64,
    /// Initial curvature, 1/m. Default 0 (docs/model.md §5).
    pub kappa0: f64,
    /// Drop the inertia ("mass removed", Fig. 14b). Default false.
    pub massless: bool,
    /// σ_top(u), S/m, argument u clamped to [u_fit_min, u_fit_max]. Table 3 (S/cm → S/m).
    pub c_sigma_top: [f64; 4],
    /// σ_bot(−u), S/m, argument −u clamped to [u_fit_min, u_fit_max]. Table 3.
    pub c_sigma_bot: [f64; 4],
    /// C_V(window), F/m³, window = 2|u| clamped to [window_fit_min, window_fit_max]. Eq. 17.
    pub c_c_v: [f64; 7],
    /// E_P(u), Pa, argument u clamped to [u_fit_min, u_fit_max]. Table 3 (MPa → Pa).
    pub c_e_p: [f64; 4],
    /// Lower end of the fitted voltage range of σ and E_P, V. Default −1.5.
    pub u_fit_min: f64,
    /// Upper end of the fitted voltage range of σ and E_P, V. Default 1.5.
    pub u_fit_max: f64,
    /// Lower end of the fitted potential window of C_V, V. Default 0.5.
    pub window_fit_min: f64,
    /// Upper end of the fitted potential window of C_V, V. Default 3.3.
    pub window_fit_max: f64,
    /// Relative tolerance of the integrator when the importer defines none. Default 1e-6.
    pub rtol: f64,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            n: 5,
            l: 5e-3,
            b: 1e-3,
            h_p: 3.5e-6,
            h_s: 10e-6,
            rho: 2000.0,
            e_s: 329e3,
            alpha: 3.6e-10,
            sigma_s: 0.038,
            sigma_i_top: 0.025,
            sigma_i_bot: 0.030,
            zeta: 0.39,
            kappa0: 0.0,
            massless: false,
            c_sigma_top: [749.0, 989.0, 276.0, -262.0],
            c_sigma_bot: [5910.0, 5170.0, 110.0, -1660.0],
            c_c_v: [6.9e7, -1.7e8, 3.4e8, -2.8e8, 1.1e8, -1.9e7, 1.1e6],
            c_e_p: [22.7e6, -0.63e6, -0.19e6, -0.23e6],
            u_fit_min: -1.5,
            u_fit_max: 1.5,
            window_fit_min: 0.5,
            window_fit_max: 3.3,
            rtol: 1e-6,
        }
    }
}

/// A parameter broke a rule of docs/model.md §1–§5. `parameter` is its FMI name.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The FMI name of the parameter.
    pub parameter: &'static str,
    /// What is wrong with its value.
    pub message: String,
}

impl ParamError {
    /// An error naming `parameter`.
    pub fn new(parameter: &'static str, message: String) -> ParamError {
        ParamError { parameter, message }
    }
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "parameter {}: {}", self.parameter, self.message)
    }
}

impl std::error::Error for ParamError {}

/// Largest supported number of spring-damper elements. The Jacobian and the iteration
/// matrix cost O(n³) per step; docs/model.md §1 allows n = 1 … 100.
pub const N_MAX: usize = 100;

impl Params {
    /// Checks every scalar rule (docs/model.md §1–§5). The laws themselves (positivity,
    /// monotonic Q(u)) are checked by `Laws::new`.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.n == 0 || self.n > N_MAX {
            return Err(ParamError::new(
                "n",
                format!("must be in 1..={N_MAX}, got {}", self.n),
            ));
        }
        let positive: [(&'static str, f64); 10] = [
            ("L", self.l),
            ("b", self.b),
            ("h_P", self.h_p),
            ("h_S", self.h_s),
            ("rho", self.rho),
            ("E_S", self.e_s),
            ("sigma_S", self.sigma_s),
            ("sigma_i_top", self.sigma_i_top),
            ("sigma_i_bot", self.sigma_i_bot),
            ("rtol", self.rtol),
        ];
        for (name, v) in positive {
            if !(v > 0.0 && v.is_finite()) {
                return Err(ParamError::new(
                    name,
                    format!("must be positive and finite, got {v}"),
                ));
            }
        }
        // α = 0 is allowed: it switches the actuation off (a passive beam).
        if !(self.alpha >= 0.0 && self.alpha.is_finite()) {
            return Err(ParamError::new(
                "alpha",
                format!("must be finite and >= 0, got {}", self.alpha),
            ));
        }
        if self.rtol > 0.1 {
            return Err(ParamError::new(
                "rtol",
                format!("must be in (0, 0.1], got {}", self.rtol),
            ));
        }
        if !(self.zeta >= 0.0 && self.zeta.is_finite()) {
            return Err(ParamError::new(
                "zeta",
                format!("must be finite and >= 0, got {}", self.zeta),
            ));
        }
        if !self.kappa0.is_finite() {
            return Err(ParamError::new(
                "kappa0",
                format!("must be finite, got {}", self.kappa0),
            ));
        }
        if self.massless && self.zeta == 0.0 {
            return Err(ParamError::new(
                "zeta",
                "zeta = 0 with massless = true leaves C θ̇ + K(θ − θ⁰) = M singular (no damping, no inertia): set zeta > 0 or massless = false".to_string(),
            ));
        }
        let laws: [(&'static str, &[f64]); 4] = [
            ("c_sigma_top", &self.c_sigma_top),
            ("c_sigma_bot", &self.c_sigma_bot),
            ("c_C_V", &self.c_c_v),
            ("c_E_P", &self.c_e_p),
        ];
        for (name, c) in laws {
            if let Some(k) = c.iter().position(|v| !v.is_finite()) {
                return Err(ParamError::new(
                    name,
                    format!("coefficient {k} is not finite ({})", c[k]),
                ));
            }
        }
        let ends: [(&'static str, f64); 4] = [
            ("u_fit_min", self.u_fit_min),
            ("u_fit_max", self.u_fit_max),
            ("window_fit_min", self.window_fit_min),
            ("window_fit_max", self.window_fit_max),
        ];
        for (name, v) in ends {
            if !v.is_finite() {
                return Err(ParamError::new(name, format!("must be finite, got {v}")));
            }
        }
        if !(self.u_fit_min < self.u_fit_max) {
            return Err(ParamError::new(
                "u_fit_max",
                format!(
                    "u_fit_min ({}) must be below u_fit_max ({})",
                    self.u_fit_min, self.u_fit_max
                ),
            ));
        }
        if !(self.window_fit_min > 0.0) {
            return Err(ParamError::new(
                "window_fit_min",
                format!("must be positive, got {}", self.window_fit_min),
            ));
        }
        if !(self.window_fit_min < self.window_fit_max) {
            return Err(ParamError::new(
                "window_fit_max",
                format!(
                    "window_fit_min ({}) must be below window_fit_max ({})",
                    self.window_fit_min, self.window_fit_max
                ),
            ));
        }
        Ok(())
    }
}
