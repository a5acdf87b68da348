//! White-box tests of the safe physics core at single evaluations: laws, transmission
//! line, chain, energies, Jacobian, constants and parameter checks. Unit tests (not in
//! tests/) because they read the model's internals (the line's node currents, the chain's
//! mass matrix, the Jacobian's fallback counter), which are not public API.

mod constants;
mod electrical;
mod energy;
mod jacobian;
mod mechanics;
mod params;

/// A small deterministic generator (xorshift64), uniform in [−1, 1): random states that
/// are the same on every run and every machine. The same generator as the testkit's `Rng`
/// (the crate's unit tests cannot link the testkit, which links the crate).
pub(crate) struct Rng(pub u64);

impl Rng {
    #[allow(clippy::should_implement_trait)]
    pub(crate) fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}
