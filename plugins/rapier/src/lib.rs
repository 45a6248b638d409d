//! Baseline contact solver: the same grains and walls resolved by rapier2d-f64 (soft
//! contacts, substepped projected Gauss–Seidel, warm-started by rapier itself), behind
//! the same trait as NSCD, so that `[contact] solver = "rapier"` is the only edit a case
//! needs to compare them.

mod hooks;
mod params;
mod report;
mod solver;
mod walls;

use sablier_framework::config::plugin_params;
use sablier_framework::registry::{ContactSetup, Factory};
use sablier_framework::{ContactSolver, InputError, Registry};

pub use params::{RapierParams, RapierSettings};
pub use solver::Rapier;
pub use walls::{RING_ERROR_FRACTION, ring_error, ring_segments};

/// Builds the solver from its `[contact.rapier]` table.
pub fn build(setup: &ContactSetup<'_>) -> Result<Box<dyn ContactSolver>, InputError> {
    let params: RapierParams = plugin_params(setup.section, setup.params)?;
    let settings = params.resolve(setup.section, setup.min_radius)?;
    Ok(Box::new(Rapier::new(settings)))
}

pub fn register(registry: &mut Registry) {
    registry.add(
        "rapier",
        "baseline: rapier2d-f64 soft contacts with substeps, exact friction per material pair",
        Factory::Contact(build),
    );
}
