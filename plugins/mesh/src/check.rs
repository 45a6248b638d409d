//! The checks [`crate::Mesh::new`] runs: orientation, degeneracy, manifoldness, tags.

use std::collections::HashMap;

use sablier_framework::Vec2;

use crate::{BoundaryEdge, triangle_area};

/// What is wrong with a mesh, with the entity that shows it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error("the mesh has no triangles")]
    Empty,
    #[error("triangle {triangle} names node {node}, but the mesh has {nodes} nodes")]
    NodeOutOfRange {
        triangle: usize,
        node: usize,
        nodes: usize,
    },
    #[error("triangle {triangle} (near ({x:.6e}, {y:.6e})) is degenerate: area {area:.3e}")]
    Degenerate {
        triangle: usize,
        x: f64,
        y: f64,
        area: f64,
    },
    #[error(
        "triangle {triangle} (near ({x:.6e}, {y:.6e})) is inverted: its orientation differs from the rest of the mesh"
    )]
    Inverted { triangle: usize, x: f64, y: f64 },
    #[error("edge ({a}, {b}) near ({x:.6e}, {y:.6e}) is shared by more than two triangles")]
    NonManifold { a: usize, b: usize, x: f64, y: f64 },
    #[error("boundary edge ({a}, {b}) near ({x:.6e}, {y:.6e}) has no boundary tag")]
    Untagged { a: usize, b: usize, x: f64, y: f64 },
    #[error("tagged edge ({a}, {b}) is not an edge on the boundary of the mesh")]
    NotOnBoundary { a: usize, b: usize },
    #[error("boundary edge ({a}, {b}) names tag {tag}, but the mesh has {tags} tags")]
    TagOutOfRange {
        a: usize,
        b: usize,
        tag: usize,
        tags: usize,
    },
}

/// Relative area below which a triangle counts as degenerate (of its longest edge squared).
const DEGENERATE_AREA: f64 = 1e-10;

/// Checks node indices and areas; returns the triangles counter-clockwise.
pub(crate) fn oriented_triangles(
    nodes: &[Vec2],
    mut triangles: Vec<[usize; 3]>,
) -> Result<Vec<[usize; 3]>, MeshError> {
    if triangles.is_empty() {
        return Err(MeshError::Empty);
    }
    let mut clockwise = None;
    for (t, tri) in triangles.iter().enumerate() {
        if let Some(&node) = tri.iter().find(|&&n| n >= nodes.len()) {
            return Err(MeshError::NodeOutOfRange {
                triangle: t,
                node,
                nodes: nodes.len(),
            });
        }
        let area = triangle_area(nodes, *tri);
        let longest = (0..3)
            .map(|k| (nodes[tri[k]] - nodes[tri[(k + 1) % 3]]).norm_squared())
            .fold(0.0, f64::max);
        let centre = (nodes[tri[0]] + nodes[tri[1]] + nodes[tri[2]]) / 3.0;
        if area.abs() <= DEGENERATE_AREA * longest || !area.is_finite() {
            return Err(MeshError::Degenerate {
                triangle: t,
                x: centre.x,
                y: centre.y,
                area,
            });
        }
        match clockwise {
            None => clockwise = Some(area < 0.0),
            Some(cw) if cw != (area < 0.0) => {
                return Err(MeshError::Inverted {
                    triangle: t,
                    x: centre.x,
                    y: centre.y,
                });
            }
            Some(_) => {}
        }
    }
    if clockwise == Some(true) {
        for tri in &mut triangles {
            tri.swap(1, 2);
        }
    }
    Ok(triangles)
}

/// Every edge on one triangle only is a boundary edge and must be tagged; every tagged
/// edge must be such an edge.
pub(crate) fn boundary_is_tagged(
    nodes: &[Vec2],
    triangles: &[[usize; 3]],
    boundary: &[BoundaryEdge],
    tags: usize,
) -> Result<(), MeshError> {
    let key = |a: usize, b: usize| (a.min(b), a.max(b));
    let mut uses: HashMap<(usize, usize), u8> = HashMap::with_capacity(3 * triangles.len());
    for tri in triangles {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            let count = uses.entry(key(a, b)).or_insert(0);
            *count += 1;
            if *count > 2 {
                let mid = 0.5 * (nodes[a] + nodes[b]);
                return Err(MeshError::NonManifold {
                    a,
                    b,
                    x: mid.x,
                    y: mid.y,
                });
            }
        }
    }
    let mut tagged = HashMap::with_capacity(boundary.len());
    for edge in boundary {
        let [a, b] = edge.nodes;
        if edge.tag >= tags {
            return Err(MeshError::TagOutOfRange {
                a,
                b,
                tag: edge.tag,
                tags,
            });
        }
        if uses.get(&key(a, b)) != Some(&1) {
            return Err(MeshError::NotOnBoundary { a, b });
        }
        tagged.insert(key(a, b), edge.tag);
    }
    let mut untagged: Vec<_> = uses
        .iter()
        .filter(|&(edge, &count)| count == 1 && !tagged.contains_key(edge))
        .map(|(&edge, _)| edge)
        .collect();
    untagged.sort_unstable();
    if let Some(&(a, b)) = untagged.first() {
        let mid = 0.5 * (nodes[a] + nodes[b]);
        return Err(MeshError::Untagged {
            a,
            b,
            x: mid.x,
            y: mid.y,
        });
    }
    Ok(())
}
