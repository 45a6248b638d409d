//! `sablier`: the command line over the built-in plugins.

fn main() -> std::process::ExitCode {
    sablier::cli::main(&sablier::builtin_registry())
}
