//! Triangle meshes with tagged boundary edges, for the fluid solvers.
//!
//! A [`Mesh`] is only ever built through [`Mesh::new`], which checks it: every triangle
//! has positive area and the same orientation (counter-clockwise after construction),
//! every edge is shared by at most two triangles, and every boundary edge carries a tag.
//!
//! Meshes come from the built-in generators — [`Rectangle`] (structured, optionally
//! graded), [`Channel`] (a channel with a circular obstacle, graded toward it) and
//! [`Disk`], the last two by spade's constrained Delaunay refinement, the channel's mesh
//! also with a rectangle's tags ([`holed`], `kind = "rectangle-with-hole"`) — or from gmsh MSH
//! 4.1 files ([`gmsh::read`]). [`spec::mesh_from_table`] builds one from the case file's
//! `[fluid.mesh]` table.

pub mod channel;
mod check;
pub mod disk;
pub mod gmsh;
pub mod graded;
pub mod holed;
pub mod quadtree;
pub mod rectangle;
mod refine;
pub mod size;
pub mod spec;

pub use channel::Channel;
pub use check::MeshError;
pub use disk::Disk;
pub use graded::GradedRectangle;
pub use rectangle::Rectangle;
use sablier_framework::Vec2;
pub use spec::mesh_from_table;

/// A boundary edge: two nodes and the index of its tag in [`Mesh::tags`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoundaryEdge {
    pub nodes: [usize; 2],
    pub tag: usize,
}

/// Why a built-in generator ([`Channel`], [`Disk`], [`Rectangle`]) gave no mesh.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenerateError {
    /// A parameter out of range; `parameter` is the field's name.
    #[error("{parameter}: {message}")]
    Parameter {
        parameter: &'static str,
        message: String,
    },
    #[error(
        "Delaunay refinement stopped at its vertex limit ({vertices} vertices) before every triangle met the angle and size limits"
    )]
    Incomplete { vertices: usize },
    #[error("triangulation failed: {0}")]
    Triangulation(String),
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

impl GenerateError {
    pub(crate) fn parameter(parameter: &'static str, message: String) -> Self {
        GenerateError::Parameter { parameter, message }
    }

    /// The first of `lengths` that is not a positive finite number.
    pub(crate) fn check_positive(lengths: &[(&'static str, f64)]) -> Result<(), Self> {
        match lengths.iter().find(|(_, v)| !(*v > 0.0 && v.is_finite())) {
            Some(&(name, value)) => Err(Self::parameter(
                name,
                format!("must be positive, got {value}"),
            )),
            None => Ok(()),
        }
    }

    /// `name` = `value` must not exceed `limit_name` = `limit`.
    pub(crate) fn check_at_most(
        (name, value): (&'static str, f64),
        (limit_name, limit): (&'static str, f64),
    ) -> Result<(), Self> {
        if value > limit {
            Err(Self::parameter(
                name,
                format!("must be at most {limit_name} ({limit}), got {value}"),
            ))
        } else {
            Ok(())
        }
    }
}

/// A checked triangle mesh. Fields are read-only after [`Mesh::new`].
#[derive(Clone, Debug)]
pub struct Mesh {
    nodes: Vec<Vec2>,
    triangles: Vec<[usize; 3]>,
    boundary: Vec<BoundaryEdge>,
    tags: Vec<String>,
}

impl Mesh {
    /// Checks and builds a mesh. Triangles given clockwise throughout are reoriented;
    /// a mesh with mixed orientation (folded) is rejected.
    pub fn new(
        nodes: Vec<Vec2>,
        triangles: Vec<[usize; 3]>,
        boundary: Vec<BoundaryEdge>,
        tags: Vec<String>,
    ) -> Result<Mesh, MeshError> {
        let triangles = check::oriented_triangles(&nodes, triangles)?;
        check::boundary_is_tagged(&nodes, &triangles, &boundary, tags.len())?;
        Ok(Mesh {
            nodes,
            triangles,
            boundary,
            tags,
        })
    }

    pub fn nodes(&self) -> &[Vec2] {
        &self.nodes
    }

    /// Counter-clockwise node triples.
    pub fn triangles(&self) -> &[[usize; 3]] {
        &self.triangles
    }

    pub fn boundary(&self) -> &[BoundaryEdge] {
        &self.boundary
    }

    /// Boundary tag names; [`BoundaryEdge::tag`] indexes this.
    pub fn tags(&self) -> &[String] {
        &self.tags
    }

    pub fn tag_index(&self, name: &str) -> Option<usize> {
        self.tags.iter().position(|t| t == name)
    }

    /// Signed area of triangle `t` (positive).
    pub fn area(&self, t: usize) -> f64 {
        triangle_area(&self.nodes, self.triangles[t])
    }
}

/// Signed area of a node triple: positive when counter-clockwise.
pub fn triangle_area(nodes: &[Vec2], [a, b, c]: [usize; 3]) -> f64 {
    let (ab, ac) = (nodes[b] - nodes[a], nodes[c] - nodes[a]);
    0.5 * (ab.x * ac.y - ab.y * ac.x)
}
