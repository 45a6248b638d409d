//! Measures of mesh quality shared by the generator tests.
#![allow(dead_code)]

use sablier_framework::Vec2;
use sablier_mesh::Mesh;

/// Smallest interior angle of triangle `t`, in degrees.
pub fn min_angle(mesh: &Mesh, t: usize) -> f64 {
    let p = mesh.triangles()[t].map(|n| mesh.nodes()[n]);
    (0..3)
        .map(|k| {
            let (u, v) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            (u.dot(&v) / (u.norm() * v.norm()))
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees()
        })
        .fold(180.0, f64::min)
}

pub fn total_area(mesh: &Mesh) -> f64 {
    (0..mesh.triangles().len()).map(|t| mesh.area(t)).sum()
}

/// Boundary edges carrying `tag`.
pub fn edges_tagged<'a>(mesh: &'a Mesh, tag: &str) -> impl Iterator<Item = [Vec2; 2]> + 'a {
    let index = mesh.tag_index(tag).expect("tag exists");
    mesh.boundary()
        .iter()
        .filter(move |e| e.tag == index)
        .map(|e| e.nodes.map(|n| mesh.nodes()[n]))
}

/// Area of the polygon inscribed in the circle through the vertices of the edges tagged
/// `tag`, from their angles: ½ R² Σ sin Δθ.
pub fn inscribed_polygon_area(mesh: &Mesh, tag: &str, centre: Vec2, radius: f64) -> f64 {
    let mut angles: Vec<f64> = edges_tagged(mesh, tag)
        .map(|[a, _]| (a.y - centre.y).atan2(a.x - centre.x))
        .collect();
    angles.sort_by(f64::total_cmp);
    let n = angles.len();
    (0..n)
        .map(|k| {
            let step = (angles[(k + 1) % n] - angles[k]).rem_euclid(std::f64::consts::TAU);
            0.5 * radius * radius * step.sin()
        })
        .sum()
}

/// Lengths of the edges of the triangles whose centroid satisfies `keep`.
pub fn edge_lengths(mesh: &Mesh, keep: impl Fn(Vec2) -> bool) -> Vec<f64> {
    let mut lengths = Vec::new();
    for tri in mesh.triangles() {
        let p = tri.map(|n| mesh.nodes()[n]);
        if keep((p[0] + p[1] + p[2]) / 3.0) {
            lengths.extend((0..3).map(|k| (p[(k + 1) % 3] - p[k]).norm()));
        }
    }
    lengths
}

/// (mean, 5th percentile, 95th percentile).
pub fn spread(mut values: Vec<f64>) -> (f64, f64, f64) {
    assert!(!values.is_empty());
    values.sort_by(f64::total_cmp);
    let at = |q: f64| values[((values.len() - 1) as f64 * q).round() as usize];
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    (mean, at(0.05), at(0.95))
}

/// Every boundary edge runs with its triangle on its left (counter-clockwise around the
/// domain, clockwise around holes).
pub fn domain_is_on_the_left(mesh: &Mesh) -> bool {
    let directed: std::collections::HashSet<(usize, usize)> = mesh
        .triangles()
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .collect();
    mesh.boundary()
        .iter()
        .all(|e| directed.contains(&(e.nodes[0], e.nodes[1])))
}
