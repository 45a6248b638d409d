//! Sablier's framework: the model, the plugin traits, the registry, case files, the
//! coupled step, the run loop and its outputs. It depends on no plugin.

pub mod broadphase;
pub mod check;
pub mod checkpoint;
pub mod config;
mod error;
pub mod fingerprint;
pub mod generate;
pub mod model;
pub mod observe;
pub mod output;
pub mod plugin;
pub mod registry;
pub mod rng;
pub mod run;
pub mod setup;
pub mod state;
pub mod statistics;
pub mod step;
mod validate;

/// The framework's vector type (2D, f64).
pub type Vec2 = nalgebra::Vector2<f64>;

pub use error::{InputError, RunError};
pub use plugin::{
    ContactProblem, ContactReport, ContactSolver, DragError, DragInput, DragLaw, FluidCoupling,
    FluidFrame, FluidSolver, FluidTimes, NodalField, Observation, Scenario, SceneBuilder,
};
pub use registry::Registry;
pub use setup::{Simulation, WallSpec, build};
pub use state::{Domain, State};
