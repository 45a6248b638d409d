//! Constrained Delaunay refinement with spade (Ruppert/Chew): the generators give seed
//! points and closed constraint polygons, spade inserts Steiner points until every
//! triangle's smallest angle is above [`ANGLE_LIMIT_DEGREES`] and its area below a limit.

use std::collections::HashSet;

use sablier_framework::Vec2;
use spade::handles::FixedFaceHandle;
use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};

use crate::GenerateError;

/// Ruppert's algorithm terminates for angle limits up to about 20.7°; spade's 30° limit
/// works in practice on domains without small input angles (ours have 90° corners and
/// circles of many edges) and is checked by every generator's tests.
pub(crate) const ANGLE_LIMIT_DEGREES: f64 = 30.0;

/// Area of the equilateral triangle of edge `h`, √3/4 h².
pub(crate) fn equilateral_area(h: f64) -> f64 {
    0.25 * 3f64.sqrt() * h * h
}

/// The area limit that gives triangles of mean edge `h`: refinement leaves triangles
/// between about a quarter of the limit and the limit, so a limit of the equilateral area
/// of `h` gave a mean edge of 0.81 h; 1.5 times it gave 1.01 h (channel far field).
pub(crate) fn area_limit(h: f64) -> f64 {
    1.5 * equilateral_area(h)
}

/// A refined triangulation of the region enclosed by the constraint polygons.
pub(crate) struct Refined {
    pub nodes: Vec<Vec2>,
    /// Counter-clockwise.
    pub triangles: Vec<[usize; 3]>,
    /// Edges with a triangle on one side only, directed with the domain on their left.
    pub boundary: Vec<[usize; 2]>,
    /// For each node, its index in the seed points, or a value ≥ their count for a
    /// Steiner point inserted by the refinement.
    pub origin: Vec<usize>,
}

/// Triangulates `points` with the closed `constraints` polygons, drops the faces outside
/// them (the outside of the outer polygon, holes inside inner ones: odd winding number
/// is inside) and refines what is left. `points` must hold no duplicates, so that spade
/// keeps their order.
pub(crate) fn refine(
    points: &[Vec2],
    constraints: Vec<[usize; 2]>,
    max_area: f64,
    vertex_budget: usize,
) -> Result<Refined, GenerateError> {
    let seeds = points.iter().map(|p| Point2::new(p.x, p.y)).collect();
    let mut cdt =
        ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(seeds, constraints)
            .map_err(|e| GenerateError::Triangulation(format!("{e:?}")))?;
    if cdt.num_vertices() != points.len() {
        return Err(GenerateError::Triangulation(format!(
            "{} of {} seed points coincide",
            points.len() - cdt.num_vertices(),
            points.len()
        )));
    }
    let parameters = RefinementParameters::<f64>::new()
        .with_angle_limit(AngleLimit::from_deg(ANGLE_LIMIT_DEGREES))
        .with_max_allowed_area(max_area)
        .with_max_additional_vertices(vertex_budget)
        .exclude_outer_faces(true);
    // spade panics where it loses precision (a circumcentre it cannot insert) or on
    // crossing constraints; the generators' checks rule both out, and this keeps a case
    // that slips through from aborting the run.
    let refined = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| cdt.refine(parameters)));
    let result = refined.map_err(|panic| {
        let reason = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        GenerateError::Triangulation(format!("refinement failed: {reason}"))
    })?;
    if !result.refinement_complete {
        return Err(GenerateError::Incomplete {
            vertices: cdt.num_vertices(),
        });
    }
    let excluded: HashSet<FixedFaceHandle<_>> = result.excluded_faces.into_iter().collect();
    Ok(collect(&cdt, &excluded))
}

/// The kept faces of `cdt`, renumbered to the vertices they use (in spade's order).
fn collect(
    cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>,
    excluded: &HashSet<FixedFaceHandle<spade::handles::InnerTag>>,
) -> Refined {
    let kept = |face: FixedFaceHandle<spade::handles::InnerTag>| !excluded.contains(&face);
    let mut triangles_old = Vec::new();
    let mut boundary_old = Vec::new();
    for face in cdt.inner_faces().filter(|f| kept(f.fix())) {
        let [a, b, c] = face.vertices().map(|v| v.fix().index());
        triangles_old.push([a, b, c]);
        for edge in face.adjacent_edges() {
            let outside = edge.rev().face().as_inner().is_none_or(|f| !kept(f.fix()));
            if outside {
                boundary_old.push([edge.from().fix().index(), edge.to().fix().index()]);
            }
        }
    }
    let mut new_index = vec![usize::MAX; cdt.num_vertices()];
    let mut origin = Vec::new();
    for &v in triangles_old.iter().flatten() {
        if new_index[v] == usize::MAX {
            new_index[v] = 0;
        }
    }
    for (old, index) in new_index.iter_mut().enumerate() {
        if *index == 0 {
            *index = origin.len();
            origin.push(old);
        }
    }
    let vertices: Vec<_> = cdt.vertices().map(|v| v.position()).collect();
    let nodes = origin
        .iter()
        .map(|&old| Vec2::new(vertices[old].x, vertices[old].y))
        .collect();
    let renumber = |old: &[usize]| old.iter().map(|&v| new_index[v]).collect::<Vec<_>>();
    Refined {
        nodes,
        triangles: triangles_old
            .iter()
            .map(|t| renumber(t).try_into().unwrap())
            .collect(),
        boundary: boundary_old
            .iter()
            .map(|e| renumber(e).try_into().unwrap())
            .collect(),
        origin,
    }
}

/// Moves the Steiner points that refinement put on the chords of a circle (splitting a
/// constraint edge at a point of the chord) radially onto the circle, so that every
/// boundary vertex of a circular boundary lies on it. A chord of length h split at its
/// midpoint moves by its sagitta, h²/(8 radius).
pub(crate) fn project_onto_circle(
    refined: &mut Refined,
    on_circle: impl Fn([Vec2; 2]) -> bool,
    seeds: usize,
    centre: Vec2,
    radius: f64,
) {
    let mut moved = Vec::new();
    for &[a, b] in &refined.boundary {
        if on_circle([refined.nodes[a], refined.nodes[b]]) {
            moved.extend([a, b].into_iter().filter(|&v| refined.origin[v] >= seeds));
        }
    }
    moved.sort_unstable();
    moved.dedup();
    for v in moved {
        let offset = refined.nodes[v] - centre;
        refined.nodes[v] = centre + offset * (radius / offset.norm());
    }
}

/// `n` points on a circle, the first at angle `phase`.
pub(crate) fn circle_points(centre: Vec2, radius: f64, n: usize, phase: f64) -> Vec<Vec2> {
    (0..n)
        .map(|j| {
            let angle = phase + std::f64::consts::TAU * j as f64 / n as f64;
            centre + radius * Vec2::new(angle.cos(), angle.sin())
        })
        .collect()
}

/// Constraint edges closing the polygon of points `first..first + n`.
pub(crate) fn closed_polygon(first: usize, n: usize) -> impl Iterator<Item = [usize; 2]> {
    (0..n).map(move |j| [first + j, first + (j + 1) % n])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The generators' meshes seldom split a circle's chord, so the projection is tested
    /// on a hexagon whose chord 0–1 refinement split at its midpoint (node 6).
    #[test]
    fn split_chords_are_projected_onto_the_circle_and_seeds_stay() {
        let (centre, radius) = (Vec2::new(1.0, 2.0), 0.5);
        let mut nodes = circle_points(centre, radius, 6, 0.0);
        let seeds = nodes.clone();
        nodes.push(0.5 * (nodes[0] + nodes[1]));
        let mut boundary: Vec<[usize; 2]> = closed_polygon(0, 6).skip(1).collect();
        boundary.extend([[0, 6], [6, 1]]);
        let mut refined = Refined {
            nodes,
            triangles: Vec::new(),
            boundary,
            origin: (0..7).collect(),
        };
        project_onto_circle(&mut refined, |_| true, 6, centre, radius);
        let moved = refined.nodes[6] - centre;
        assert!((moved.norm() - radius).abs() < 1e-15);
        // Radially: along the bisector of the chord, at angle π/6.
        assert!((moved.y.atan2(moved.x) - std::f64::consts::PI / 6.0).abs() < 1e-15);
        assert_eq!(&refined.nodes[..6], &seeds[..]);
    }
}
