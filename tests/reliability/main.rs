//! Rock solid inside someone else's process: the misuse matrix, the fuzz corpus replay,
//! memory cycles (also run under valgrind by scripts/valgrind.sh), threads and extreme use
//! (one test binary).

mod cycles;
mod extreme;
mod fuzz_corpus;
mod matrix;
mod matrix_params;
mod model_exchange;
mod scale;
mod threads;
