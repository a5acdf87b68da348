//! The shared test code of the trilayer FMU (not published): one crate instead of modules
//! copied or `#[path]`-included into every test binary.
//!
//! - [`abi2`], [`abi3`]: the C types and the exported functions of FMI 2.0 and FMI 3.0,
//!   declared from the standard's headers as an importer declares them;
//! - [`fmi`], [`fmi3`]: the FMI 2.0 and FMI 3.0 FMUs driven through their C ABIs as an
//!   importer drives them ([`fmi::Fmu`], [`fmi3::Fmu3`]), one driver per version, used by
//!   the tests, the benches and the fuzz harnesses alike; the FMI 2.0 one records and
//!   checks through a real C-variadic logger ([`logger`]).
//! - [`alloc`]: a counting global allocator (per thread: allocation calls and live bytes).
//! - [`Rng`]: a small deterministic generator for random states.
//! - [`matrix`]: the table-driven misuse matrix ([`case!`], [`matrix::run_matrix`]).
//! - [`ode`]: small ODEs for the integrator's tests ([`ode::van_der_pol`]).
//! - [`fuzz`]: the fuzz harnesses (on [`fmi::Fmu`]), called by the libFuzzer targets in
//!   fuzz/ and by the stable corpus replay in tests/reliability/.
//!
//! Test code, not FMU code: the unsafe calls of the C ABI are wrapped here once, each with
//! its SAFETY argument, so that the tests read as plain Rust.

pub mod abi2;
pub mod abi3;
pub mod alloc;
pub mod fmi;
pub mod fmi3;
pub mod fuzz;
pub mod logger;
pub mod matrix;
pub mod ode;
mod rng;

pub use rng::Rng;

// The FMU's exports are reached through `extern "C"` declarations only ([`abi2`],
// [`abi3`]): this keeps its rlib linked into every test binary.
use trilayer_fmu as _;
