//! `sablier plugins`: what the binary registers, by family.

use std::process::ExitCode;

use sablier_framework::Registry;

/// The `plugins` subcommand.
pub fn command(registry: &Registry) -> ExitCode {
    let families: [(&str, Vec<(&str, &str)>); 4] = [
        (
            "contact.solver",
            registry
                .contact
                .iter()
                .map(|(n, e)| (*n, e.description))
                .collect(),
        ),
        ("fluid.solver", {
            let mut v = vec![(
                sablier_framework::registry::NO_FLUID,
                "no fluid: a dry scene builds no mesh and no porosity",
            )];
            v.extend(registry.fluid.iter().map(|(n, e)| (*n, e.description)));
            v
        }),
        (
            "drag.law",
            registry
                .drag
                .iter()
                .map(|(n, e)| (*n, e.description))
                .collect(),
        ),
        (
            "scenario.kind",
            registry
                .scenario
                .iter()
                .map(|(n, e)| (*n, e.description))
                .collect(),
        ),
    ];
    for (family, entries) in families {
        println!("{family}:");
        if entries.is_empty() {
            println!("  (none registered)");
        }
        for (name, description) in entries {
            println!("  {name:<16} {description}");
        }
    }
    ExitCode::SUCCESS
}
