//! The output contract: `summary.json`, `series.csv`, ParaView `grains.pvd` + `.vtu`.

mod series;
mod summary;
mod vtk;

pub use series::SeriesWriter;
pub use summary::{SolverStatistics, Summary};
pub use vtk::{PvdCollection, grains_vtu, walls_vtu};
