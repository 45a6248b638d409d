//! The output contract: `summary.json`, `series.csv`, ParaView `grains.pvd`, `walls.pvd`, `fluid.pvd` + `.vtu`.

mod folder;
mod series;
mod summary;
mod vtk;

pub use folder::{FolderMode, MARKER, OutputFolder};
pub use series::SeriesWriter;
pub use summary::{SolverStatistics, Summary};
pub use vtk::{PvdCollection, fluid_vtu, grains_vtu, walls_vtu};
