//! The FEM fluid solver: stabilised P1-P1 volume-averaged Navier–Stokes on triangle
//! meshes, implicit Euler with Newton iterations, sparse LU from faer.

pub mod assembly;
pub mod boundary;
pub mod checkpoint;
pub mod coupling;
pub mod element;
pub mod expr;
pub mod follow;
pub mod kernel;
pub mod krylov;
pub mod linear;
pub mod lu;
pub mod ordering;
pub mod params;
pub mod pattern;
pub mod projection;
pub mod remesh;
pub mod solver;

pub use solver::{FemSolver, FluidConstants, NewtonSettings, StepReport};
pub mod observe;
pub mod plugin;

use sablier_framework::Registry;
use sablier_framework::registry::Factory;

pub fn register(registry: &mut Registry) {
    registry.add(
        "fem",
        "stabilised P1-P1 volume-averaged Navier–Stokes (SUPG/PSPG/LSIC), implicit Euler, Newton, faer LU", Factory::Fluid(plugin::build));
}
