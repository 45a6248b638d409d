//! A structured triangulation of a rectangle, uniform or graded toward its sides.

use sablier_framework::Vec2;

use crate::channel::MAX_TRIANGLES;
use crate::{BoundaryEdge, GenerateError, Mesh, MeshError};

/// Tags of the rectangle's sides, in this order: y = min, x = max, y = max, x = min.
pub const RECTANGLE_TAGS: [&str; 4] = ["bottom", "right", "top", "left"];

/// A structured rectangle mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Rectangle {
    pub min: Vec2,
    pub max: Vec2,
    /// Cells along x and y (each cell is split into two triangles).
    pub cells: [usize; 2],
    /// β of the node spacing x(s) = ½ (1 + tanh(β (2s − 1)) / tanh β) along each axis,
    /// s uniform in [0, 1]: 0 (the default) is uniform, larger clusters nodes at the sides.
    pub grading: [f64; 2],
}

impl Rectangle {
    pub fn uniform(min: Vec2, max: Vec2, cells: [usize; 2]) -> Self {
        Rectangle {
            min,
            max,
            cells,
            grading: [0.0, 0.0],
        }
    }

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
        let [nx, ny] = self.cells;
        if nx == 0 || ny == 0 {
            return Err(bad(
                "cells",
                format!("must be at least 1 each, got {:?}", self.cells),
            ));
        }
        let triangles = 2.0 * nx as f64 * ny as f64;
        if triangles > MAX_TRIANGLES {
            let message = format!("give {triangles:.1e} triangles, more than {MAX_TRIANGLES:.0e}");
            return Err(bad("cells", message));
        }
        if !self.grading.iter().all(|b| b.is_finite() && *b >= 0.0) {
            let message = format!("must be finite and non-negative, got {:?}", self.grading);
            return Err(bad("grading", message));
        }
        Ok(())
    }

    /// The mesh. Cell diagonals alternate in a chequerboard so that the mesh has the
    /// rectangle's mirror symmetries.
    pub fn mesh(&self) -> Result<Mesh, MeshError> {
        let [nx, ny] = self.cells;
        let xs = graded(self.min.x, self.max.x, nx, self.grading[0]);
        let ys = graded(self.min.y, self.max.y, ny, self.grading[1]);
        let node = |i: usize, j: usize| j * (nx + 1) + i;
        let nodes = ys
            .iter()
            .flat_map(|&y| xs.iter().map(move |&x| Vec2::new(x, y)))
            .collect();
        let mut triangles = Vec::with_capacity(2 * nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let (a, b, c, d) = (
                    node(i, j),
                    node(i + 1, j),
                    node(i + 1, j + 1),
                    node(i, j + 1),
                );
                if (i + j) % 2 == 0 {
                    triangles.extend([[a, b, c], [a, c, d]]);
                } else {
                    triangles.extend([[a, b, d], [b, c, d]]);
                }
            }
        }
        let mut boundary = Vec::with_capacity(2 * (nx + ny));
        let mut side = |tag: usize, edges: &mut dyn Iterator<Item = [usize; 2]>| {
            boundary.extend(edges.map(|nodes| BoundaryEdge { nodes, tag }));
        };
        side(0, &mut (0..nx).map(|i| [node(i, 0), node(i + 1, 0)]));
        side(1, &mut (0..ny).map(|j| [node(nx, j), node(nx, j + 1)]));
        side(2, &mut (0..nx).map(|i| [node(i + 1, ny), node(i, ny)]));
        side(3, &mut (0..ny).map(|j| [node(0, j + 1), node(0, j)]));
        let tags = RECTANGLE_TAGS.iter().map(|t| t.to_string()).collect();
        Mesh::new(nodes, triangles, boundary, tags)
    }
}

/// `cells + 1` coordinates from `lo` to `hi`, clustered at both ends by `beta`.
fn graded(lo: f64, hi: f64, cells: usize, beta: f64) -> Vec<f64> {
    (0..=cells)
        .map(|k| {
            let s = k as f64 / cells as f64;
            let unit = if beta > 0.0 {
                0.5 * (1.0 + (beta * (2.0 * s - 1.0)).tanh() / beta.tanh())
            } else {
                s
            };
            lo + (hi - lo) * unit
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn areas_sum_to_the_rectangle_and_every_side_is_tagged() {
        let rect = Rectangle {
            min: Vec2::new(-1.0, 0.0),
            max: Vec2::new(2.0, 0.5),
            cells: [7, 4],
            grading: [1.5, 0.0],
        };
        let mesh = rect.mesh().unwrap();
        assert_eq!(mesh.nodes().len(), 8 * 5);
        assert_eq!(mesh.triangles().len(), 56);
        let area: f64 = (0..mesh.triangles().len()).map(|t| mesh.area(t)).sum();
        assert!((area - 1.5).abs() < 1e-13, "area {area}");
        assert!((0..mesh.triangles().len()).all(|t| mesh.area(t) > 0.0));
        let per_tag = |tag| mesh.boundary().iter().filter(|e| e.tag == tag).count();
        assert_eq!(
            [per_tag(0), per_tag(1), per_tag(2), per_tag(3)],
            [7, 4, 7, 4]
        );
    }
}
