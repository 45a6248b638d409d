//! `kind = "rectangle-with-hole"`: a rectangle less a disk, for a fixed obstacle in a
//! stream of any direction. The mesh is [`Channel`]'s (graded from the hole outward);
//! only the tags differ: a rectangle's `bottom`, `right`, `top`, `left`, and `obstacle`
//! for the hole. Defaults: the flow zone of the `obstacle-channel` scenario at MigFlow's
//! `2d_drag` size (x ∈ [−0.15, 0.15], y ∈ [−0.5, 0.4], R = 25 mm at the origin).
//!
//! [`check_hole_walls`] ties the mesh to the grains' walls: a fluid mesh with a hole and
//! a circle wall keeping grains outside must describe the same circle.

use sablier_framework::model::{CircleSide, WallShape};
use sablier_framework::{InputError, State, Vec2};
use serde::Deserialize;

use crate::spec::{MeshSpec, spec_from_table};
use crate::{Channel, GenerateError, Mesh};

/// Tags, indexed as [`crate::channel::CHANNEL_TAGS`] (x = min, x = max, y = min,
/// y = max, the hole).
pub const HOLED_TAGS: [&str; 5] = ["left", "right", "bottom", "top", "obstacle"];

/// `kind = "rectangle-with-hole"`: every key optional.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HoledSpec {
    /// Lower-left corner (m). Default (−0.15, −0.5).
    pub min: [f64; 2],
    /// Upper-right corner (m). Default (0.15, 0.4).
    pub max: [f64; 2],
    /// Centre of the hole (m). Default (0, 0).
    pub centre: [f64; 2],
    /// Radius of the hole (m). Default 0.025.
    pub radius: f64,
    /// Edge length far from the hole (m). Default 0.02.
    pub size: f64,
    /// Edge length on the hole (m). Default 0.0025 (64 edges on the circle).
    pub obstacle_size: f64,
    /// Growth of the edge length per row of elements away from the hole. Default 1.2.
    pub growth: f64,
}

impl Default for HoledSpec {
    fn default() -> Self {
        HoledSpec {
            min: [-0.15, -0.5],
            max: [0.15, 0.4],
            centre: [0.0, 0.0],
            radius: 0.025,
            size: 0.02,
            obstacle_size: 0.0025,
            growth: 1.2,
        }
    }
}

impl HoledSpec {
    fn channel(&self) -> Channel {
        Channel {
            min: Vec2::from(self.min),
            max: Vec2::from(self.max),
            centre: Vec2::from(self.centre),
            radius: self.radius,
            size: self.size,
            obstacle_size: self.obstacle_size,
            growth: self.growth,
        }
    }

    /// The channel's mesh with the rectangle's tags.
    pub fn mesh(&self) -> Result<Mesh, GenerateError> {
        let mesh = self.channel().mesh()?;
        Ok(Mesh {
            tags: HOLED_TAGS.iter().map(|t| t.to_string()).collect(),
            ..mesh
        })
    }
}

/// The hole of a mesh spec: (centre, radius, the spec's extent for the tolerance).
fn hole(spec: &MeshSpec) -> Option<(Vec2, f64, f64)> {
    let extent = |min: [f64; 2], max: [f64; 2]| (Vec2::from(max) - Vec2::from(min)).amax();
    match spec {
        MeshSpec::Channel(c) => Some((Vec2::from(c.centre), c.radius, extent(c.min, c.max))),
        MeshSpec::RectangleWithHole(h) => {
            Some((Vec2::from(h.centre), h.radius, extent(h.min, h.max)))
        }
        _ => None,
    }
}

/// With grains, a mesh with a hole (`channel`, `rectangle-with-hole`) needs a circle wall
/// with `side = "outside"` on the same circle (centre and radius within 1e-9 of the
/// mesh's extent), and every such wall whose centre lies in the hole must be it: the
/// fluid then sees the obstacle the grains meet. Errors name `section.radius` or
/// `section.centre`.
pub fn check_hole_walls(
    table: &toml::Table,
    section: &str,
    state: &State,
) -> Result<(), InputError> {
    let Some((centre, radius, extent)) = hole(&spec_from_table(table, section)?) else {
        return Ok(());
    };
    let tol = 1e-9 * extent;
    let obstacles: Vec<(&str, Vec2, f64)> = state
        .walls
        .iter()
        .filter_map(|w| match w.shape {
            WallShape::Circle {
                centre,
                radius,
                side: CircleSide::Outside,
            } => Some((w.name.as_str(), centre, radius)),
            _ => None,
        })
        .collect();
    let same = |c: Vec2, r: f64| (c - centre).norm() <= tol && (r - radius).abs() <= tol;
    for &(name, c, r) in &obstacles {
        if (c - centre).norm() < radius && !same(c, r) {
            return Err(InputError::at(
                format!("{section}.radius"),
                format!(
                    "the mesh's hole (centre {:?}, radius {radius}) and the obstacle wall `{name}` (centre {:?}, radius {r}) must be the same circle",
                    centre.as_slice(),
                    c.as_slice()
                ),
            ));
        }
    }
    if !state.grains.is_empty() && !obstacles.iter().any(|&(_, c, r)| same(c, r)) {
        return Err(InputError::at(
            format!("{section}.centre"),
            format!(
                "the mesh's hole (centre {:?}, radius {radius}) has no circle wall with side = \"outside\" on it: grains would cross the obstacle the fluid sees",
                centre.as_slice()
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each boundary edge's tag is the side it lies on; the hole's edges are on the
    /// circle; the area is the rectangle's less the hole's polygon.
    #[test]
    fn the_tags_are_the_sides_and_the_hole() {
        let spec = HoledSpec {
            size: 0.05,
            ..HoledSpec::default()
        };
        let mesh = spec.mesh().unwrap();
        let on = |tag: &str, test: &dyn Fn(Vec2) -> bool| {
            let k = mesh.tag_index(tag).unwrap();
            let edges: Vec<_> = mesh.boundary().iter().filter(|e| e.tag == k).collect();
            assert!(!edges.is_empty(), "{tag}");
            for e in edges {
                let mid = 0.5 * (mesh.nodes()[e.nodes[0]] + mesh.nodes()[e.nodes[1]]);
                assert!(test(mid), "{tag} edge at {mid}");
            }
        };
        on("left", &|m| m.x == -0.15);
        on("right", &|m| m.x == 0.15);
        on("bottom", &|m| m.y == -0.5);
        on("top", &|m| m.y == 0.4);
        on("obstacle", &|m| (m.norm() - 0.025).abs() < 1e-4);
        let area: f64 = (0..mesh.triangles().len()).map(|t| mesh.area(t)).sum();
        // The hole is the inscribed 64-gon: n/2 R² sin(2π/n).
        let n = 64.0;
        let polygon = 0.5 * n * 0.025f64.powi(2) * (std::f64::consts::TAU / n).sin();
        let exact = 0.3 * 0.9 - polygon;
        assert!(
            (area / exact - 1.0).abs() < 1e-12,
            "area {area} against {exact}"
        );
    }

    #[test]
    fn the_kind_is_read_from_the_case_table() {
        let table: toml::Table =
            toml::from_str("kind = \"rectangle-with-hole\"\nradius = 0.02\nsize = 0.05").unwrap();
        let mesh = crate::mesh_from_table(&table, "fluid.mesh", std::path::Path::new(".")).unwrap();
        assert_eq!(mesh.tags(), HOLED_TAGS.map(String::from));
        let table: toml::Table =
            toml::from_str("kind = \"rectangle-with-hole\"\nradius = -1.0").unwrap();
        let error =
            crate::mesh_from_table(&table, "fluid.mesh", std::path::Path::new(".")).unwrap_err();
        assert_eq!(error.key.as_deref(), Some("fluid.mesh.radius"));
    }
}
