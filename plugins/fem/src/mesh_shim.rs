//! Until sablier-mesh's case-file reader lands: `[fluid.mesh] kind = "rectangle"` only.

use sablier_framework::config::plugin_params;
use sablier_framework::{InputError, Vec2};
use sablier_mesh::Mesh;
use sablier_mesh::rectangle::Rectangle;
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
enum Spec {
    Rectangle {
        min: [f64; 2],
        max: [f64; 2],
        cells: [usize; 2],
        #[serde(default)]
        grading: [f64; 2],
    },
}

pub fn mesh_from_table(
    table: &toml::Table,
    section: &str,
    _case_dir: &std::path::Path,
) -> Result<Mesh, InputError> {
    let Spec::Rectangle {
        min,
        max,
        cells,
        grading,
    } = plugin_params(section, table)?;
    Rectangle {
        min: Vec2::from(min),
        max: Vec2::from(max),
        cells,
        grading,
    }
    .mesh()
    .map_err(|e| InputError::at(section, e.to_string()))
}
