//! A rectangle meshed to a size field h(x): the element edge length wanted at each point,
//! given as a closure (for example [`crate::size::GrainSizeField`], fine around grains).
//!
//! spade refines to a global area limit only, so the grading is done here:
//! 1. the sides are split at equal steps of ∫ ds / h (the channel's wall seeding);
//! 2. Delaunay refinement with a size criterion (Chew/Ruppert, circumcentre insertion):
//!    while a triangle's circumradius R exceeds [`SIZE_FACTOR`] · h(c) / √3 (an
//!    equilateral triangle of edge h has R = h / √3), its circumcentre c is inserted.
//!    The triangulation stays Delaunay, so c is at distance R from every vertex: no two
//!    points come closer than the insertion radii, and the loop terminates. A
//!    circumcentre outside the rectangle, or inside the diametral circle of one of its
//!    triangle's boundary edges (it would encroach), is left to step 3;
//! 3. spade's own refinement (`crate::refine`) from all these points, with the 30° angle
//!    limit and the area limit of `h_max`: it splits encroached boundary edges and
//!    removes the few bad angles that step 2 leaves near the boundary.
//!
//! Boundary edges are tagged as [`crate::Rectangle`] tags them ([`RECTANGLE_TAGS`]), so
//! the same `[fluid.boundaries]` resolve on either mesh.

use std::collections::HashSet;

use sablier_framework::Vec2;
use spade::handles::{FaceHandle, InnerTag};
use spade::{CdtEdge, ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::channel::{MAX_TRIANGLES, seed_segment};
use crate::rectangle::RECTANGLE_TAGS;
use crate::refine::{self, Refined};
use crate::{BoundaryEdge, GenerateError, Mesh};

/// Step 2 refines while R > SIZE_FACTOR · h / √3: the edges it leaves then average about
/// h (measured: mean edge / h(midpoint) from 0.95 to 1.1 over the tests' fields).
pub const SIZE_FACTOR: f64 = 1.3;

/// Step 2 also inserts the circumcentre of a triangle whose circumradius exceeds this
/// times its shortest edge (smallest angle below 30° at 1): such an insertion makes no
/// edge shorter than that one (Ruppert 1995), so the quality pass does not shrink the
/// sizes, and little is left for spade's angle refinement.
const QUALITY_RATIO: f64 = 1.0;

/// A rectangle `min`–`max` meshed to a size field clamped to [`h_min`, `h_max`].
#[derive(Clone, Debug, PartialEq)]
pub struct GradedRectangle {
    pub min: Vec2,
    pub max: Vec2,
    /// Smallest edge length the field may ask for (m): a bound for the triangle count.
    pub h_min: f64,
    /// Largest edge length (m), also the area limit of the final refinement.
    pub h_max: f64,
}

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;
type CdtFace<'a> = FaceHandle<'a, InnerTag, Point2<f64>, (), CdtEdge<()>, ()>;

impl GradedRectangle {
    /// Checks the parameters; the error names the first field out of range.
    pub fn check(&self) -> Result<(), GenerateError> {
        let bad = GenerateError::parameter;
        if !self
            .min
            .iter()
            .chain(self.max.iter())
            .all(|c| c.is_finite())
        {
            return Err(bad("min", "corners must be finite".into()));
        }
        if self.min.x >= self.max.x || self.min.y >= self.max.y {
            let message = format!(
                "must exceed min in x and y, got min {:?}, max {:?}",
                self.min.as_slice(),
                self.max.as_slice()
            );
            return Err(bad("max", message));
        }
        GenerateError::check_positive(&[("h_min", self.h_min), ("h_max", self.h_max)])?;
        GenerateError::check_at_most(("h_min", self.h_min), ("h_max", self.h_max))?;
        Ok(())
    }

    /// About how many triangles a field gives: ∫ dA / (√3/4 h²) by the midpoint rule on
    /// a grid of at most 2¹² cells.
    pub fn estimated_triangles(&self, size: &dyn Fn(Vec2) -> f64) -> f64 {
        let extent = self.max - self.min;
        let cell = (extent.x * extent.y / 4096.0).sqrt().max(self.h_min);
        let [nx, ny] = [extent.x, extent.y].map(|l| (l / cell).ceil().max(1.0) as usize);
        let (dx, dy) = (extent.x / nx as f64, extent.y / ny as f64);
        let mut sum = 0.0;
        for j in 0..ny {
            for i in 0..nx {
                let p = self.min + Vec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy);
                sum += dx * dy / refine::equilateral_area(self.clamped(size, p));
            }
        }
        sum
    }

    /// Checks the parameters and that `size` asks for at most [`MAX_TRIANGLES`]; returns
    /// the estimated triangle count.
    pub(crate) fn check_field(&self, size: &dyn Fn(Vec2) -> f64) -> Result<f64, GenerateError> {
        self.check()?;
        let estimate = self.estimated_triangles(size);
        if estimate > MAX_TRIANGLES {
            let message = format!(
                "this field gives about {estimate:.1e} triangles, more than {MAX_TRIANGLES:.0e}"
            );
            return Err(GenerateError::parameter("h_min", message));
        }
        Ok(estimate)
    }

    pub(crate) fn clamped(&self, size: &dyn Fn(Vec2) -> f64, p: Vec2) -> f64 {
        let h = size(p);
        if h.is_nan() {
            self.h_min
        } else {
            h.clamp(self.h_min, self.h_max)
        }
    }

    /// The mesh of the rectangle whose edges follow `size` (clamped to [h_min, h_max]).
    pub fn mesh(&self, size: &dyn Fn(Vec2) -> f64) -> Result<Mesh, GenerateError> {
        let estimate = self.check_field(size)?;
        let h = |p: Vec2| self.clamped(size, p);
        let outline = self.outline(&h);
        let constraints: Vec<_> = refine::closed_polygon(0, outline.len()).collect();
        let seeds = outline.iter().map(|p| Point2::new(p.x, p.y)).collect();
        let mut cdt = Cdt::bulk_load_cdt(seeds, constraints.clone())
            .map_err(|e| GenerateError::Triangulation(format!("{e:?}")))?;
        let budget = (2.0 * estimate) as usize + 10 * outline.len();
        self.refine_to_size(&mut cdt, &h, budget)?;
        let points: Vec<Vec2> = cdt
            .vertices()
            .map(|v| Vec2::new(v.position().x, v.position().y))
            .collect();
        let max_area = refine::area_limit(self.h_max);
        let refined = refine::refine(&points, constraints, max_area, budget + points.len())?;
        self.tagged(refined)
    }

    /// The outline counter-clockwise from `min`, each side split to h.
    fn outline(&self, h: &dyn Fn(Vec2) -> f64) -> Vec<Vec2> {
        let corners = [
            self.min,
            Vec2::new(self.max.x, self.min.y),
            self.max,
            Vec2::new(self.min.x, self.max.y),
        ];
        let longest = (self.max - self.min).amax();
        let sample = (0.25 * self.h_min).max(longest * 1e-6);
        (0..4)
            .flat_map(|k| seed_segment(corners[k], corners[(k + 1) % 4], h, sample))
            .collect()
    }

    /// Step 2 of the module's description, in passes: each pass lists the triangles too
    /// large for h at their circumcentre, largest first, and inserts the circumcentre of
    /// each one that is still a triangle of the triangulation (so still Delaunay-empty).
    fn refine_to_size(
        &self,
        cdt: &mut Cdt,
        h: &dyn Fn(Vec2) -> f64,
        budget: usize,
    ) -> Result<(), GenerateError> {
        let limit = SIZE_FACTOR / 3f64.sqrt();
        // Faces found small enough in an earlier pass, by their vertices: a face is only
        // ever destroyed, never changed, so they need no second look.
        let mut small_enough = HashSet::new();
        loop {
            let mut candidates = Vec::new();
            for face in cdt.inner_faces() {
                let vertices = face.vertices().map(|v| v.fix());
                if small_enough.contains(&vertices) {
                    continue;
                }
                let corners = face.positions().map(|q| Vec2::new(q.x, q.y));
                let centre = face.circumcenter();
                let centre = Vec2::new(centre.x, centre.y);
                let radius = (centre - corners[0]).norm();
                let shortest = (0..3)
                    .map(|k| (corners[(k + 1) % 3] - corners[k]).norm())
                    .fold(f64::INFINITY, f64::min);
                if !self.strictly_inside(centre) {
                    continue;
                }
                // Smallest angle θ: sin θ = shortest / (2 R); below 30° when R > shortest.
                let skinny = radius > shortest * QUALITY_RATIO;
                if radius <= limit * h(centre) && !skinny {
                    small_enough.insert(vertices);
                    continue;
                }
                if encroaches(&face, centre) {
                    continue;
                }
                candidates.push((radius, vertices, centre));
            }
            candidates.sort_by(|x, y| y.0.total_cmp(&x.0));
            let mut inserted = 0;
            for (_, [v0, v1, v2], centre) in candidates {
                let still_a_face = cdt
                    .get_edge_from_neighbors(v0, v1)
                    .and_then(|e| e.opposite_vertex())
                    .is_some_and(|v| v.fix() == v2);
                if still_a_face {
                    cdt.insert(Point2::new(centre.x, centre.y))
                        .map_err(|e| GenerateError::Triangulation(format!("{e:?}")))?;
                    inserted += 1;
                }
            }
            if inserted == 0 {
                return Ok(());
            }
            if cdt.num_vertices() > budget {
                return Err(GenerateError::Incomplete {
                    vertices: cdt.num_vertices(),
                });
            }
        }
    }

    fn strictly_inside(&self, p: Vec2) -> bool {
        p.x > self.min.x && p.x < self.max.x && p.y > self.min.y && p.y < self.max.y
    }

    /// Tags each boundary edge by the side its midpoint lies on ([`RECTANGLE_TAGS`]).
    fn tagged(&self, refined: Refined) -> Result<Mesh, GenerateError> {
        let Refined {
            nodes,
            triangles,
            boundary,
            ..
        } = refined;
        let tol = 1e-9 * (self.max - self.min).amax();
        let on = |a: f64, b: f64| (a - b).abs() <= tol;
        let mut tagged = Vec::with_capacity(boundary.len());
        for e in boundary {
            let mid = 0.5 * (nodes[e[0]] + nodes[e[1]]);
            let sides = [
                on(mid.y, self.min.y),
                on(mid.x, self.max.x),
                on(mid.y, self.max.y),
                on(mid.x, self.min.x),
            ];
            let tag = sides.iter().position(|&s| s).ok_or_else(|| {
                GenerateError::Triangulation(format!(
                    "boundary edge at ({:.6e}, {:.6e}) lies on no side of the rectangle",
                    mid.x, mid.y
                ))
            })?;
            tagged.push(BoundaryEdge { nodes: e, tag });
        }
        let tags = RECTANGLE_TAGS.iter().map(|t| t.to_string()).collect();
        Ok(Mesh::new(nodes, triangles, tagged, tags)?)
    }
}

/// Whether `p` lies inside the diametral circle of a constraint (boundary) edge of `face`.
fn encroaches(face: &CdtFace<'_>, p: Vec2) -> bool {
    face.adjacent_edges().iter().any(|edge| {
        if !edge.is_constraint_edge() {
            return false;
        }
        let [a, b] = edge.positions().map(|q| Vec2::new(q.x, q.y));
        (p - 0.5 * (a + b)).norm_squared() < 0.25 * (b - a).norm_squared()
    })
}
