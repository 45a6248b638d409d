//! The case file's `[fluid.mesh]` table: which mesh, and its parameters.
//!
//! ```toml
//! [fluid.mesh]
//! kind = "channel"      # or "rectangle", "rectangle-with-hole", "disk", "gmsh"
//! size = 0.01           # the keys of the kind; the others are refused
//! ```

use std::path::{Path, PathBuf};

use sablier_framework::{InputError, Vec2, config::plugin_params};
use serde::Deserialize;

use crate::holed::HoledSpec;
use crate::{Channel, Disk, GenerateError, Mesh, Rectangle, gmsh};

/// A mesh as the case file gives it.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum MeshSpec {
    Rectangle(RectangleSpec),
    Channel(ChannelSpec),
    #[serde(rename = "rectangle-with-hole")]
    RectangleWithHole(HoledSpec),
    Disk(DiskSpec),
    Gmsh(GmshSpec),
}

/// `kind = "rectangle"`: a structured rectangle ([`Rectangle`]).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RectangleSpec {
    pub min: [f64; 2],
    pub max: [f64; 2],
    /// [nx, ny] cells, each split into two triangles.
    pub cells: [usize; 2],
    /// [βx, βy] clustering toward the sides; default [0, 0] (uniform).
    #[serde(default)]
    pub grading: [f64; 2],
}

/// `kind = "channel"`: every key optional, defaults those of [`Channel`].
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChannelSpec {
    pub min: [f64; 2],
    pub max: [f64; 2],
    pub centre: [f64; 2],
    pub radius: f64,
    pub size: f64,
    pub obstacle_size: f64,
    pub growth: f64,
}

impl Default for ChannelSpec {
    fn default() -> Self {
        let c = Channel::default();
        ChannelSpec {
            min: c.min.into(),
            max: c.max.into(),
            centre: c.centre.into(),
            radius: c.radius,
            size: c.size,
            obstacle_size: c.obstacle_size,
            growth: c.growth,
        }
    }
}

/// `kind = "disk"`: every key optional, defaults those of [`Disk`].
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DiskSpec {
    pub centre: [f64; 2],
    pub radius: f64,
    pub size: f64,
}

impl Default for DiskSpec {
    fn default() -> Self {
        let d = Disk::default();
        DiskSpec {
            centre: d.centre.into(),
            radius: d.radius,
            size: d.size,
        }
    }
}

/// `kind = "gmsh"`: a gmsh MSH 4.1 file, relative to the case file's folder.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GmshSpec {
    pub file: PathBuf,
}

/// The kinds, as `kind` names them.
pub const MESH_KINDS: [&str; 5] = [
    "rectangle",
    "channel",
    "rectangle-with-hole",
    "disk",
    "gmsh",
];

/// Parses the mesh table `section` (e.g. `fluid.mesh`) and builds the mesh. A gmsh `file`
/// is relative to `case_dir`. Errors name the key at fault.
pub fn mesh_from_table(
    table: &toml::Table,
    section: &str,
    case_dir: &Path,
) -> Result<Mesh, InputError> {
    let spec = spec_from_table(table, section)?;
    build(&spec, section, case_dir)
}

/// Parses the mesh table without building the mesh.
///
/// `kind` is read first and the rest parsed as that kind's table: serde's internally
/// tagged enums buffer their content and lose the key path of a wrong value.
pub fn spec_from_table(table: &toml::Table, section: &str) -> Result<MeshSpec, InputError> {
    let kind_key = format!("{section}.kind");
    let expected = format!(
        "one of {}",
        MESH_KINDS.map(|k| format!("\"{k}\"")).join(", ")
    );
    let kind = match table.get("kind") {
        None => return Err(InputError::at(kind_key, format!("missing; {expected}"))),
        Some(toml::Value::String(kind)) => kind.as_str(),
        Some(other) => {
            let message = format!("a string expected ({expected}), got {}", other.type_str());
            return Err(InputError::at(kind_key, message));
        }
    };
    let mut rest = table.clone();
    rest.remove("kind");
    Ok(match kind {
        "rectangle" => MeshSpec::Rectangle(plugin_params(section, &rest)?),
        "channel" => MeshSpec::Channel(plugin_params(section, &rest)?),
        "rectangle-with-hole" => MeshSpec::RectangleWithHole(plugin_params(section, &rest)?),
        "disk" => MeshSpec::Disk(plugin_params(section, &rest)?),
        "gmsh" => MeshSpec::Gmsh(plugin_params(section, &rest)?),
        other => {
            let message = format!("unknown mesh kind \"{other}\"; {expected}");
            return Err(InputError::at(kind_key, message));
        }
    })
}

/// Builds the mesh a spec describes; `section` names its table in errors.
pub fn build(spec: &MeshSpec, section: &str, case_dir: &Path) -> Result<Mesh, InputError> {
    let generated = match spec {
        MeshSpec::Rectangle(r) => {
            let rectangle = Rectangle {
                min: Vec2::from(r.min),
                max: Vec2::from(r.max),
                cells: r.cells,
                grading: r.grading,
            };
            rectangle.check().and_then(|()| Ok(rectangle.mesh()?))
        }
        MeshSpec::Channel(c) => Channel {
            min: Vec2::from(c.min),
            max: Vec2::from(c.max),
            centre: Vec2::from(c.centre),
            radius: c.radius,
            size: c.size,
            obstacle_size: c.obstacle_size,
            growth: c.growth,
        }
        .mesh(),
        MeshSpec::RectangleWithHole(h) => h.mesh(),
        MeshSpec::Disk(d) => Disk {
            centre: Vec2::from(d.centre),
            radius: d.radius,
            size: d.size,
        }
        .mesh(),
        MeshSpec::Gmsh(g) => {
            let path = case_dir.join(&g.file);
            return gmsh::read(&path)
                .map_err(|e| InputError::at(format!("{section}.file"), e.to_string()));
        }
    };
    generated.map_err(|e| match e {
        GenerateError::Parameter { parameter, message } => {
            InputError::at(format!("{section}.{parameter}"), message)
        }
        other => InputError::at(section, other.to_string()),
    })
}
