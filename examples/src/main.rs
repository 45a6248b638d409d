//! `my-sablier`: Sablier's whole command line (run, check, compare, sweep, plugins) over
//! the built-in plugins plus this crate's. Nothing in `framework/` or in the built-in
//! plugins changes: a plugin is registered by the binary that wants it.

fn main() -> std::process::ExitCode {
    let mut registry = sablier::builtin_registry();
    sablier_examples::register(&mut registry);
    sablier::cli::main(&registry)
}
