//! The `sablier` binary's library side: the registry of built-in plugins, shared by the
//! CLI, the integration tests and the benchmarks.

use std::path::Path;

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

/// Reads and checks a case file with overrides, ready to run.
pub fn load_case(
    path: &Path,
    overrides: &[String],
) -> Result<(CaseSource, Simulation), InputError> {
    let overrides = overrides
        .iter()
        .map(|o| Override::parse(o).map_err(|e| e.in_file(path)))
        .collect::<Result<Vec<_>, _>>()?;
    let source = CaseSource::read(path, &overrides)?;
    let simulation = sablier_framework::build(&source, &builtin_registry())?;
    Ok((source, simulation))
}
