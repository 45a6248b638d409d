//! A disk meshed by constrained Delaunay refinement at a uniform edge length.

use sablier_framework::Vec2;

use crate::channel::MAX_TRIANGLES;
use crate::refine::{self, Refined};
use crate::{BoundaryEdge, GenerateError, Mesh};

/// The tag of the disk's boundary.
pub const DISK_TAGS: [&str; 1] = ["wall"];

/// A disk of edge length about `size`; its boundary is the polygon of its boundary
/// vertices, all on the circle.
#[derive(Clone, Debug, PartialEq)]
pub struct Disk {
    /// Centre (m). Default (0, 0).
    pub centre: Vec2,
    /// Radius (m). Default 1.
    pub radius: f64,
    /// Edge length (m), at most `radius`. Default 0.1.
    pub size: f64,
}

impl Default for Disk {
    fn default() -> Self {
        Disk {
            centre: Vec2::zeros(),
            radius: 1.0,
            size: 0.1,
        }
    }
}

impl Disk {
    /// Checks the parameters; the error names the first field out of range.
    pub fn check(&self) -> Result<(), GenerateError> {
        let bad = GenerateError::parameter;
        if !self.centre.iter().all(|c| c.is_finite()) {
            return Err(bad("centre", "must be finite".into()));
        }
        GenerateError::check_positive(&[("radius", self.radius), ("size", self.size)])?;
        GenerateError::check_at_most(("size", self.size), ("radius", self.radius))?;
        let triangles = self.estimated_triangles();
        if triangles > MAX_TRIANGLES {
            return Err(bad(
                "size",
                format!("gives about {triangles:.1e} triangles, more than {MAX_TRIANGLES:.0e}"),
            ));
        }
        Ok(())
    }

    /// About how many triangles [`Disk::mesh`] makes: π R² / (√3/4 size²).
    pub fn estimated_triangles(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius / refine::equilateral_area(self.size)
    }

    /// The mesh, tagged with [`DISK_TAGS`].
    pub fn mesh(&self) -> Result<Mesh, GenerateError> {
        self.check()?;
        let edges = 2 * (std::f64::consts::PI * self.radius / self.size).ceil() as usize;
        let points = refine::circle_points(self.centre, self.radius, edges, 0.0);
        let constraints = refine::closed_polygon(0, edges).collect();
        let budget = (2.0 * self.estimated_triangles()) as usize + 10 * edges;
        let max_area = refine::area_limit(self.size);
        let mut refined = refine::refine(&points, constraints, max_area, budget)?;
        refine::project_onto_circle(&mut refined, |_| true, edges, self.centre, self.radius);
        let Refined {
            nodes,
            triangles,
            boundary,
            ..
        } = refined;
        let boundary = boundary
            .into_iter()
            .map(|nodes| BoundaryEdge { nodes, tag: 0 })
            .collect();
        let tags = DISK_TAGS.iter().map(|t| t.to_string()).collect();
        Ok(Mesh::new(nodes, triangles, boundary, tags)?)
    }
}
