//! The grains as the fluid mesh sees them: one set of pieces, used for everything.
//!
//! Each disk (grain) is cut by the triangles it overlaps into pieces j: the triangle,
//! the overlap area S_j and its centroid ξ_j ([`disk_triangle`]). Because a P1 shape
//! function φ_n is linear on a triangle, its integral over a piece is exact from these
//! two numbers alone:
//!
//!   ∫_{disk ∩ T} φ_n dΩ = S_j φ_n(ξ_j).
//!
//! The nodal porosity is the lumped L2 projection of the solid indicator,
//!
//!   ε_n = 1 − Σ_j φ_n(ξ_j) S_j / V_n,   V_n = ∫_Ω φ_n dΩ = Σ_{T ∋ n} |T| / 3,
//!
//! and the solid flux and the drag source are meant to use the same pieces (with
//! [`Projection::piece_basis`]), so that what the grains give the fluid and what the
//! porosity says they occupy are the same weights. Σ_n φ_n = 1, so Σ_n (1 − ε_n) V_n =
//! Σ_j S_j: the projection conserves the solid area inside the mesh to round-off.
//!
//! Modes: [`ProjectionMode::Exact`] cuts each disk; the part beyond the mesh boundary
//! gives no piece (clipped), so Σ_j S_j < π r² by the area outside.
//! [`ProjectionMode::Centroid`] is MigFlow's cheap mode: one piece per grain, the whole
//! π r² at the centre, in the triangle that holds the centre (wrong near edges, and it
//! overfills wall nodes).
//!
//! A radius that is not a positive finite number gives no piece (the grain is not
//! outside for that); a centre with a NaN coordinate is outside.
//!
//! A grain whose centre lies outside the mesh gets no piece in either mode and is listed
//! in [`GrainPieces::outside`]: the caller refuses it, or treats it as dry. A 2D→3D
//! solid-volume factor is the caller's: ε_n = 1 − f s_n / V_n from
//! [`Projection::nodal_solid_volume`].

pub mod disk_triangle;
pub mod locate;

use std::f64::consts::PI;

use sablier_framework::Vec2;

pub use disk_triangle::disk_triangle_overlap;
pub use locate::TriangleGrid;

use crate::element::P1Triangle;

/// How a grain is cut into pieces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProjectionMode {
    /// The exact disk ∩ triangle overlaps, clipped at the mesh boundary.
    Exact,
    /// One piece per grain: π r² at its centre, in the triangle holding the centre.
    Centroid,
}

/// The part of one grain inside one triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    pub grain: usize,
    pub triangle: usize,
    /// Overlap area S_j (m², per unit depth).
    pub area: f64,
    /// Centroid ξ_j of the overlap.
    pub centroid: Vec2,
}

/// The pieces of every grain, grouped by grain; reused between calls.
#[derive(Clone, Debug, Default)]
pub struct GrainPieces {
    pieces: Vec<Piece>,
    /// CSR: grain i's pieces are `pieces[offsets[i]..offsets[i + 1]]`.
    offsets: Vec<usize>,
    outside: Vec<usize>,
    candidates: Vec<usize>,
}

impl GrainPieces {
    pub fn new() -> Self {
        Self::default()
    }

    /// All pieces, grain by grain.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// CSR offsets, one more than the grains.
    pub fn offsets(&self) -> &[usize] {
        &self.offsets
    }

    #[cfg(test)]
    pub fn grain_count(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    #[cfg(test)]
    /// The pieces of grain `i` (empty when its centre lies outside the mesh).
    pub fn of_grain(&self, i: usize) -> &[Piece] {
        &self.pieces[self.offsets[i]..self.offsets[i + 1]]
    }

    #[cfg(test)]
    /// Σ_j S_j of grain `i`: π r² unless clipped by the mesh boundary (or outside).
    pub fn grain_area(&self, i: usize) -> f64 {
        self.of_grain(i).iter().map(|p| p.area).sum()
    }

    /// Grains whose centre lies outside the mesh, in increasing order.
    pub fn outside(&self) -> &[usize] {
        &self.outside
    }
}

/// For one piece: its triangle's nodes, the shape functions at its centroid φ_a(ξ_j)
/// and their (constant) gradients ∇φ_a.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PieceBasis {
    pub nodes: [usize; 3],
    pub values: [f64; 3],
    pub gradients: [Vec2; 3],
}

/// The projection of grains onto one mesh. Built once per mesh (rebuild after a remesh).
#[derive(Clone, Debug)]
pub struct Projection {
    nodes: Vec<Vec2>,
    elements: Vec<P1Triangle>,
    grid: TriangleGrid,
    nodal_volume: Vec<f64>,
}

impl Projection {
    /// The projection onto counter-clockwise `triangles` over `nodes`.
    pub fn new(nodes: &[Vec2], triangles: &[[usize; 3]]) -> Projection {
        let elements: Vec<P1Triangle> = triangles
            .iter()
            .map(|&t| P1Triangle::new(nodes, t))
            .collect();
        // V_n = ∫ φ_n = Σ_{T ∋ n} |T| / 3: the integral of a hat over a triangle is a
        // third of its area.
        let mut nodal_volume = vec![0.0; nodes.len()];
        for e in &elements {
            for &n in &e.nodes {
                nodal_volume[n] += e.area / 3.0;
            }
        }
        Projection {
            nodes: nodes.to_vec(),
            grid: TriangleGrid::new(nodes, triangles),
            elements,
            nodal_volume,
        }
    }

    #[cfg(test)]
    /// The projection onto a checked mesh (its triangles are counter-clockwise).
    pub fn from_mesh(mesh: &sablier_mesh::Mesh) -> Projection {
        Projection::new(mesh.nodes(), mesh.triangles())
    }

    #[cfg(test)]
    pub fn grid(&self) -> &TriangleGrid {
        &self.grid
    }

    /// V_n = ∫_Ω φ_n dΩ for each node.
    pub fn nodal_volume(&self) -> &[f64] {
        &self.nodal_volume
    }

    #[cfg(test)]
    /// A triangle that contains `point`, or `None` outside the mesh.
    pub fn locate(&self, point: Vec2) -> Option<usize> {
        self.grid.locate(point)
    }

    /// Nodes, φ_a(ξ_j) and ∇φ_a of a piece's triangle: what the coupling needs to
    /// spread a piece's force (Σ_a φ_a(ξ) S f) and to read a field at ξ or its gradient.
    pub fn piece_basis(&self, piece: &Piece) -> PieceBasis {
        let e = &self.elements[piece.triangle];
        PieceBasis {
            nodes: e.nodes,
            values: e.barycentric(&self.nodes, piece.centroid),
            gradients: e.grad,
        }
    }

    /// Cuts the grains (`positions`, `radii`) into pieces, into `out` (its buffers are
    /// reused: no allocation once they have grown).
    pub fn project(
        &self,
        positions: &[Vec2],
        radii: &[f64],
        mode: ProjectionMode,
        out: &mut GrainPieces,
    ) {
        assert_eq!(positions.len(), radii.len(), "one radius per grain");
        out.pieces.clear();
        out.outside.clear();
        out.offsets.clear();
        out.offsets.push(0);
        for (grain, (&centre, &radius)) in positions.iter().zip(radii).enumerate() {
            let inside = match mode {
                ProjectionMode::Exact => self.cut_grain(grain, centre, radius, out),
                ProjectionMode::Centroid => self.centre_piece(grain, centre, radius, out),
            };
            if !inside {
                out.outside.push(grain);
            }
            out.offsets.push(out.pieces.len());
        }
    }

    /// The exact pieces of one grain; false (and no pieces) when its centre lies
    /// outside every triangle.
    fn cut_grain(&self, grain: usize, centre: Vec2, radius: f64, out: &mut GrainPieces) -> bool {
        let start = out.pieces.len();
        let reach = Vec2::repeat(radius.max(0.0));
        let mut candidates = std::mem::take(&mut out.candidates);
        self.grid
            .triangles_overlapping_box(centre - reach, centre + reach, &mut candidates);
        let mut centre_inside = false;
        for &triangle in &candidates {
            centre_inside |= self.grid.triangle_contains(triangle, centre);
            let corners = self.grid.corners(triangle);
            if let Some(o) = disk_triangle_overlap(corners, centre, radius) {
                out.pieces.push(Piece {
                    grain,
                    triangle,
                    area: o.area,
                    centroid: o.centroid,
                });
            }
        }
        out.candidates = candidates;
        if !centre_inside {
            out.pieces.truncate(start);
        }
        centre_inside
    }

    /// The centroid-mode piece of one grain; false (and no piece) outside the mesh.
    fn centre_piece(&self, grain: usize, centre: Vec2, radius: f64, out: &mut GrainPieces) -> bool {
        let Some(triangle) = self.grid.locate(centre) else {
            return false;
        };
        let area = PI * radius * radius;
        if !(radius > 0.0 && area.is_finite()) {
            return true; // no piece, as the exact cut gives none
        }
        out.pieces.push(Piece {
            grain,
            triangle,
            area,
            centroid: centre,
        });
        true
    }

    /// s_n = Σ_j φ_n(ξ_j) S_j = ∫ φ_n over the grains, into `out` (one per node): the
    /// nodal solid volume of the lumped L2 projection.
    pub fn nodal_solid_volume(&self, pieces: &GrainPieces, out: &mut [f64]) {
        assert_eq!(out.len(), self.nodes.len(), "one value per node");
        out.fill(0.0);
        for piece in &pieces.pieces {
            let e = &self.elements[piece.triangle];
            let phi = e.barycentric(&self.nodes, piece.centroid);
            for (&n, w) in e.nodes.iter().zip(phi) {
                out[n] += w * piece.area;
            }
        }
    }

    #[cfg(test)]
    /// ε_n = 1 − s_n / V_n, into `out` (one per node). Not clamped: an overfilled node
    /// (overlapping grains) reads below 0, and the caller clamps where ε enters the
    /// fluid's own terms.
    pub fn porosity(&self, pieces: &GrainPieces, out: &mut [f64]) {
        self.nodal_solid_volume(pieces, out);
        for (eps, &v) in out.iter_mut().zip(&self.nodal_volume) {
            *eps = 1.0 - *eps / v;
        }
    }
}
