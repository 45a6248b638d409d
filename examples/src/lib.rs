//! Two plugins written outside Sablier's tree, as a user would write them:
//! - [`hopper`]: a scenario, a flat-bottomed hopper that discharges onto a floor;
//! - [`jacobi`]: a contact solver, frictionless projected Jacobi on the normal impulses.
//!
//! A drag law is the third kind of plugin; it is written as a shared library instead
//! (`plugins/drag-example`), so that no binary needs rebuilding.

pub mod hopper;
pub mod jacobi;

use sablier_framework::Registry;
use sablier_framework::registry::Factory;

/// Adds this crate's plugins to `registry`.
pub fn register(registry: &mut Registry) {
    registry.add(
        "hopper",
        "example: a hopper of lattice grains discharging through its outlet onto a floor",
        Factory::Scenario(hopper::build),
    );
    registry.add(
        "jacobi",
        "example: frictionless projected Jacobi on the normal impulses",
        Factory::Contact(jacobi::build),
    );
}
