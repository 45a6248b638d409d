//! Point location and box queries on a triangle mesh through a uniform grid of cells.
//!
//! Each triangle is listed in every cell its bounding box (inflated by a hair, so that
//! a point on an edge finds both of its triangles) overlaps. A point is located by
//! testing only the triangles of its cell; a box query visits its cells and reports each
//! triangle once, in the cell where its own cell range and the query's first meet — no
//! marks to clear, no allocation beyond the caller's output buffer.

use sablier_framework::Vec2;

/// A point belongs to a triangle when each barycentric coordinate is at least −this:
/// points on an edge or a vertex (to round-off) belong to every triangle that shares it.
pub const CONTAINS_TOLERANCE: f64 = 1e-12;

/// Cells per triangle at most: the cell side is the 10th percentile of the triangles'
/// box extents (so a graded mesh's fine part gets small cells), unless that makes more
/// than this many cells per triangle.
const MAX_CELLS_PER_TRIANGLE: f64 = 4.0;

/// The grid over one mesh's triangles. Built once per mesh.
#[derive(Clone, Debug)]
pub struct TriangleGrid {
    origin: Vec2,
    inverse_side: f64,
    cells: [usize; 2],
    /// CSR: the triangles of cell (i, j) are `cell_triangles[cell_start[k]..cell_start[k + 1]]`,
    /// k = j · cells[0] + i.
    cell_start: Vec<usize>,
    cell_triangles: Vec<u32>,
    corners: Vec<[Vec2; 3]>,
    boxes: Vec<[Vec2; 2]>,
    /// The lowest cell (i, j) of each triangle's box.
    first_cell: Vec<[u32; 2]>,
}

impl TriangleGrid {
    /// The grid of counter-clockwise `triangles` over `nodes`.
    pub fn new(nodes: &[Vec2], triangles: &[[usize; 3]]) -> TriangleGrid {
        let corners: Vec<[Vec2; 3]> = triangles.iter().map(|t| t.map(|n| nodes[n])).collect();
        let (lo, hi) = bounding_box(corners.iter().flatten().copied());
        let pad = 1e-9 * (hi - lo).norm().max(f64::MIN_POSITIVE);
        let boxes: Vec<[Vec2; 2]> = corners
            .iter()
            .map(|c| {
                let (a, b) = bounding_box(c.iter().copied());
                [a.add_scalar(-pad), b.add_scalar(pad)]
            })
            .collect();
        let origin = lo.add_scalar(-2.0 * pad);
        let span = (hi - lo).add_scalar(4.0 * pad);
        let side = cell_side(&boxes, span);
        let cells = [span.x, span.y].map(|l| ((l / side).ceil() as usize).max(1));
        let mut grid = TriangleGrid {
            origin,
            inverse_side: 1.0 / side,
            cells,
            cell_start: Vec::new(),
            cell_triangles: Vec::new(),
            corners,
            boxes,
            first_cell: Vec::new(),
        };
        grid.fill_cells();
        grid
    }

    /// Counting sort of the (cell, triangle) pairs into the CSR lists.
    fn fill_cells(&mut self) {
        let ranges: Vec<[[usize; 2]; 2]> = self
            .boxes
            .iter()
            .map(|&[lo, hi]| [self.cell_of(lo), self.cell_of(hi)])
            .collect();
        let mut count = vec![0usize; self.cells[0] * self.cells[1] + 1];
        for &[lo, hi] in &ranges {
            for j in lo[1]..=hi[1] {
                for i in lo[0]..=hi[0] {
                    count[j * self.cells[0] + i + 1] += 1;
                }
            }
        }
        for k in 1..count.len() {
            count[k] += count[k - 1];
        }
        self.cell_start = count.clone();
        self.cell_triangles = vec![0; *count.last().unwrap()];
        for (t, &[lo, hi]) in ranges.iter().enumerate() {
            for j in lo[1]..=hi[1] {
                for i in lo[0]..=hi[0] {
                    let k = j * self.cells[0] + i;
                    self.cell_triangles[count[k]] = t as u32;
                    count[k] += 1;
                }
            }
        }
        self.first_cell = ranges
            .iter()
            .map(|[lo, _]| [lo[0] as u32, lo[1] as u32])
            .collect();
    }

    /// The cell holding `p`, clamped to the grid.
    fn cell_of(&self, p: Vec2) -> [usize; 2] {
        let local = (p - self.origin) * self.inverse_side;
        [0, 1].map(|a| (local[a].max(0.0) as usize).min(self.cells[a] - 1))
    }

    #[cfg(test)]
    pub fn triangle_count(&self) -> usize {
        self.corners.len()
    }

    /// The corners of triangle `t`, counter-clockwise.
    pub fn corners(&self, t: usize) -> [Vec2; 3] {
        self.corners[t]
    }

    /// Whether `p` lies in triangle `t`, edges and vertices included (to within
    /// [`CONTAINS_TOLERANCE`] in barycentric coordinates).
    pub fn triangle_contains(&self, t: usize, p: Vec2) -> bool {
        let [a, b, c] = self.corners[t];
        let slack = -CONTAINS_TOLERANCE * (b - a).perp(&(c - a));
        (b - a).perp(&(p - a)) >= slack
            && (c - b).perp(&(p - b)) >= slack
            && (a - c).perp(&(p - c)) >= slack
    }

    /// A triangle that contains `p` (the first in its cell's list when it lies on an
    /// edge shared by several), or `None` when `p` is outside the mesh.
    pub fn locate(&self, p: Vec2) -> Option<usize> {
        let local = (p - self.origin) * self.inverse_side;
        let inside = |a: usize| local[a] >= 0.0 && local[a] < self.cells[a] as f64;
        if !(inside(0) && inside(1)) {
            return None; // also for NaN coordinates
        }
        let k = local.y as usize * self.cells[0] + local.x as usize;
        self.cell_triangles[self.cell_start[k]..self.cell_start[k + 1]]
            .iter()
            .map(|&t| t as usize)
            .find(|&t| self.triangle_contains(t, p))
    }

    /// Into `out` (cleared first): each triangle whose bounding box overlaps the box
    /// [`lo`, `hi`], once, in no particular but a deterministic order.
    pub fn triangles_overlapping_box(&self, lo: Vec2, hi: Vec2, out: &mut Vec<usize>) {
        out.clear();
        let far =
            self.origin + Vec2::new(self.cells[0] as f64, self.cells[1] as f64) / self.inverse_side;
        if hi.x < self.origin.x || hi.y < self.origin.y || lo.x > far.x || lo.y > far.y {
            return;
        }
        if lo.iter().chain(hi.iter()).any(|x| x.is_nan()) {
            return;
        }
        let (first, last) = (self.cell_of(lo), self.cell_of(hi));
        for j in first[1]..=last[1] {
            for i in first[0]..=last[0] {
                let k = j * self.cells[0] + i;
                for &t in &self.cell_triangles[self.cell_start[k]..self.cell_start[k + 1]] {
                    let [ti, tj] = self.first_cell[t as usize].map(|c| c as usize);
                    let reported_here = ti.max(first[0]) == i && tj.max(first[1]) == j;
                    let [blo, bhi] = self.boxes[t as usize];
                    let overlaps = blo.x <= hi.x && blo.y <= hi.y && bhi.x >= lo.x && bhi.y >= lo.y;
                    if reported_here && overlaps {
                        out.push(t as usize);
                    }
                }
            }
        }
    }
}

fn bounding_box(points: impl Iterator<Item = Vec2>) -> (Vec2, Vec2) {
    points.fold(
        (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(&p), hi.sup(&p)),
    )
}

/// The cell side: the 10th percentile of the boxes' larger extents, enlarged if the
/// grid would have more than [`MAX_CELLS_PER_TRIANGLE`] cells per triangle.
fn cell_side(boxes: &[[Vec2; 2]], span: Vec2) -> f64 {
    let mut extents: Vec<f64> = boxes.iter().map(|[lo, hi]| (hi - lo).max()).collect();
    let k = extents.len() / 10;
    let (_, &mut small, _) = extents.select_nth_unstable_by(k, f64::total_cmp);
    let budget = MAX_CELLS_PER_TRIANGLE * boxes.len() as f64;
    small.max((span.x * span.y / budget).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles of the unit square, split along its diagonal.
    fn square() -> TriangleGrid {
        let nodes = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        TriangleGrid::new(&nodes, &[[0, 1, 2], [0, 2, 3]])
    }

    #[test]
    fn locates_each_half_of_a_square() {
        let grid = square();
        assert_eq!(grid.locate(Vec2::new(0.7, 0.2)), Some(0));
        assert_eq!(grid.locate(Vec2::new(0.2, 0.7)), Some(1));
        assert!(grid.locate(Vec2::new(0.5, 0.5)).is_some()); // on the diagonal
        assert!(grid.locate(Vec2::new(1.0, 1.0)).is_some()); // a corner
        assert_eq!(grid.locate(Vec2::new(1.0 + 1e-6, 0.5)), None);
        assert_eq!(grid.locate(Vec2::new(-3.0, 9.0)), None);
        assert_eq!(grid.locate(Vec2::new(f64::NAN, 0.5)), None);
    }

    #[test]
    fn a_box_query_reports_each_triangle_once() {
        let grid = square();
        let mut out = Vec::new();
        grid.triangles_overlapping_box(Vec2::new(-1.0, -1.0), Vec2::new(2.0, 2.0), &mut out);
        out.sort();
        assert_eq!(out, [0, 1]);
        grid.triangles_overlapping_box(Vec2::new(5.0, 5.0), Vec2::new(6.0, 6.0), &mut out);
        assert!(out.is_empty());
    }
}
