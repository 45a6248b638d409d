//! The `sablier` binary's library side: the registry of built-in plugins and the
//! command line, shared by the binary, the integration tests and the benchmarks. A
//! binary of one's own with more plugins adds them to [`builtin_registry`] and hands the
//! registry to [`cli::main`] (`examples/` does so).

use std::path::Path;

pub mod cli;
pub mod plot;

pub use sablier_framework as framework;
use sablier_framework::config::{CaseSource, Override};
use sablier_framework::{InputError, Registry, Simulation};

/// Every plugin built into this binary.
pub fn builtin_registry() -> Registry {
    let mut registry = Registry::default();
    sablier_nscd::register(&mut registry);
    sablier_fem::register(&mut registry);
    sablier_drag::register(&mut registry);
    sablier_rapier::register(&mut registry);
    sablier_scenarios::register(&mut registry);
    registry.default_contact = Some("nscd");
    registry.default_scenario = Some("scene");
    registry
}

/// Reads and checks a case file with overrides against the built-in plugins.
pub fn load_case(
    path: &Path,
    overrides: &[String],
) -> Result<(CaseSource, Simulation), InputError> {
    load_case_with(&builtin_registry(), path, overrides)
}

/// Reads and checks a case file with overrides against `registry`, ready to run.
pub fn load_case_with(
    registry: &Registry,
    path: &Path,
    overrides: &[String],
) -> Result<(CaseSource, Simulation), InputError> {
    let source = read_case(path, overrides)?;
    let simulation = sablier_framework::build(&source, registry)?;
    Ok((source, simulation))
}

/// Reads a case file and applies the overrides, without building its plugins.
pub fn read_case(path: &Path, overrides: &[String]) -> Result<CaseSource, InputError> {
    let overrides = overrides
        .iter()
        .map(|o| Override::parse(o).map_err(|e| e.in_file(path)))
        .collect::<Result<Vec<_>, _>>()?;
    CaseSource::read(path, &overrides)
}
