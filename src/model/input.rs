//! The model's inputs: which quantities drive the actuator from outside.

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
