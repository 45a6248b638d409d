//! The reference NSCD contact solver: rigid, perfectly inelastic, Coulomb-frictional
//! contacts solved by worklist Gauss–Seidel on the impulses (seed, Algorithm 1).

mod block;
mod contacts;
mod counters;
mod grouping;
mod least_squares;
mod newton;
mod params;
mod polish;
mod progress;
mod solver;
mod stuck;
mod warm;
mod worklist;

use sablier_framework::check::{self, Interval};
use sablier_framework::config::plugin_params;
use sablier_framework::registry::{ContactSetup, Factory};
use sablier_framework::{ContactSolver, InputError, Registry};

pub use params::{
    Convergence, DEFAULT_TOLERANCE_FRACTION, FAR_GAP_TOLERANCES, NscdParams, NscdSettings, Polish,
    QUIET_DISPLACEMENT, Sweeps,
};
pub use solver::Nscd;

/// Builds the solver from its `[contact]` section.
pub fn build(setup: &ContactSetup<'_>) -> Result<Box<dyn ContactSolver>, InputError> {
    let params: NscdParams = plugin_params(setup.section, setup.params)?;
    let tolerance = params
        .tolerance
        .unwrap_or(DEFAULT_TOLERANCE_FRACTION * setup.min_radius);
    let key = |name: &str| format!("{}.{name}", setup.section);
    check::positive(&key("tolerance"), tolerance)?;
    check::at_least(&key("max_iterations"), params.max_iterations, 1)?;
    let relaxation = Interval::open_closed(0.0, 1.0);
    check::within(&key("relaxation"), params.relaxation, relaxation)?;
    let far_gap = params.far_gap.unwrap_or(FAR_GAP_TOLERANCES * tolerance);
    if far_gap.is_nan() || far_gap < 0.0 {
        return Err(InputError::at(
            format!("{}.far_gap", setup.section),
            format!("must be a non-negative length (m) or inf, got {far_gap}"),
        ));
    }
    check::at_least(&key("polish_interval"), params.polish_interval, 1)?;
    Ok(Box::new(Nscd::new(NscdSettings {
        tolerance,
        max_iterations: params.max_iterations,
        relaxation: params.relaxation,
        warm_start: params.warm_start,
        convergence: params.convergence,
        polish: params.polish,
        polish_interval: params.polish_interval,
        far_gap,
        sweeps: params.sweeps,
        newton: params.newton,
    })))
}

pub fn register(registry: &mut Registry) {
    registry.add(
        "nscd",
        "reference NSCD solver: worklist Gauss–Seidel on impulses, Coulomb friction",
        Factory::Contact(build),
    );
}
