//! `cargo fmu <command>`: package, demo, test, bench, codegen.
fn main() {
    eprintln!("usage: cargo fmu <package|demo|test|bench|codegen [--check]>");
    std::process::exit(2);
}
