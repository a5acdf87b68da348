//! The model's inputs: which quantities drive the actuator from outside ([`InputVar`]),
//! their values over a step ([`Input`]: a value and a ramp), and the square wave of the
//! default experiment ([`SquareWave`]).

/// The three inputs, in the order of the input arrays used throughout (`index`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputVar {
    /// Terminal voltage U, V.
    U,
    /// Tip force, x component in the clamp frame, N.
    FTipX,
    /// Tip force, y component in the clamp frame, N.
    FTipY,
}

impl InputVar {
    /// All three, in input-array order.
    pub const ALL: [InputVar; 3] = [InputVar::U, InputVar::FTipX, InputVar::FTipY];

    /// Position in input arrays (`[U, F_tip_x, F_tip_y]`).
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The inputs: value at time t is `u + du·(t − t0)`, `f_tip + df_tip·(t − t0)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Input {
    /// Time the ramps start from, s.
    pub t0: f64,
    /// Terminal voltage at `t0`, V.
    pub u: f64,
    /// Slope of the terminal voltage, V/s.
    pub du: f64,
    /// Tip force (x, y) at `t0`, N.
    pub f_tip: [f64; 2],
    /// Slope of the tip force, N/s.
    pub df_tip: [f64; 2],
}

impl Input {
    /// Voltage and tip force at time `t`.
    pub fn at(&self, t: f64) -> (f64, [f64; 2]) {
        let dt = t - self.t0;
        (
            self.u + self.du * dt,
            [
                self.f_tip[0] + self.df_tip[0] * dt,
                self.f_tip[1] + self.df_tip[1] * dt,
            ],
        )
    }
}

/// The square-wave drive of the input `U`: `+amplitude` in the first half period, then
/// `-amplitude`, and so on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SquareWave {
    /// V.
    pub amplitude: f64,
    /// Hz.
    pub frequency: f64,
}

impl SquareWave {
    /// Half the period, s: the time between two switches.
    pub fn half_period(&self) -> f64 {
        0.5 / self.frequency
    }

    /// The value at `t` seconds after the start. At a switch (within 1e-9 half periods) it
    /// is the value after the switch, whatever the last bits of `t` are: `k·h` on a
    /// communication grid lands on either side of `5.0`.
    pub fn at(&self, t: f64) -> f64 {
        let phase = (t / self.half_period() + 1e-9).floor() as i64;
        if phase.rem_euclid(2) == 0 {
            self.amplitude
        } else {
            -self.amplitude
        }
    }
}
