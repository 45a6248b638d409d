//! The FEM fluid solver: stabilised P1-P1 volume-averaged Navier–Stokes on triangle
//! meshes, implicit Euler with Newton iterations, sparse LU from faer.

mod assembly;
mod boundary;
mod checkpoint;
mod coupling;
mod element;
mod expr;
mod follow;
mod kernel;
mod krylov;
mod linear;
mod lu;
mod lu_timing;
mod ordering;
mod params;
mod pattern;
mod projection;
mod remesh;
mod solver;

// The public surface: the solver, its parameters and its reports. Everything else
// (assembly, LU, Krylov, projection, remeshing) is the solver's own business.
pub use linear::LinearSettings;
pub use lu::{ColumnOrdering, FactorPrecision};
pub use lu_timing::LuTiming;
pub use params::FemParams;
pub use plugin::FemFluid;
pub use solver::{FemSolver, FluidConstants, LuThreads, NewtonSettings, StepReport};

mod observe;
mod plugin;
#[cfg(test)]
mod tests;

use sablier_framework::Registry;
use sablier_framework::registry::Factory;

pub fn register(registry: &mut Registry) {
    registry.add(
        "fem",
        "stabilised P1-P1 volume-averaged Navier–Stokes (SUPG/PSPG/LSIC), implicit Euler, Newton, faer LU", Factory::Fluid(plugin::build));
}
