//! The physical model: grains, walls, materials.

mod grains;
mod materials;
mod walls;

pub use grains::{GrainSpec, Grains, InertiaModel};
pub use materials::Materials;
pub use walls::{CircleSide, Wall, WallMotion, WallProximity, WallShape, perp};
