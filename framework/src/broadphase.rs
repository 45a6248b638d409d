//! Cell-grid broad phase in f64: every pair of grains whose surfaces are closer than
//! the alert distance. Cells are at least one interaction range wide, so each grain
//! meets only its own cell and half of the eight neighbours (the cell on its right and
//! the three above), and each pair is met once.

use crate::Vec2;

/// Reusable buffers of the cell grid: no allocation once warmed up.
#[derive(Default, Debug)]
pub struct CellGrid {
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
    cell_of: Vec<u32>,
    members: Vec<u32>,
    fill: Vec<u32>,
    sorted_position: Vec<Vec2>,
    sorted_radius: Vec<f64>,
}

impl CellGrid {
    /// Appends to `pairs` every (i, j), i < j, of active grains with
    /// |x_i − x_j| − r_i − r_j < `alert_distance`. The order is deterministic.
    pub fn close_pairs(
        &mut self,
        position: &[Vec2],
        radius: &[f64],
        active: impl Fn(usize) -> bool,
        alert_distance: f64,
        pairs: &mut Vec<(u32, u32)>,
    ) {
        pairs.clear();
        let mut members = std::mem::take(&mut self.members);
        members.clear();
        members.extend((0..position.len() as u32).filter(|&i| active(i as usize)));
        self.fill_cells(&members, position, radius, alert_distance, pairs);
        self.members = members;
    }

    fn fill_cells(
        &mut self,
        members: &[u32],
        position: &[Vec2],
        radius: &[f64],
        alert_distance: f64,
        pairs: &mut Vec<(u32, u32)>,
    ) {
        if members.len() < 2 {
            // One cell holds everything: no pairs, and `cell_of` stays valid.
            self.cell_of.clear();
            self.cell_of.resize(position.len(), 0);
            self.cell_start.clear();
            self.cell_start.resize(2, 0);
            return;
        }
        let mut lo = Vec2::repeat(f64::INFINITY);
        let mut hi = Vec2::repeat(f64::NEG_INFINITY);
        let mut r_max = 0.0f64;
        for &i in members {
            let i = i as usize;
            lo = lo.inf(&position[i]);
            hi = hi.sup(&position[i]);
            r_max = r_max.max(radius[i]);
        }
        let mut cell = 2.0 * r_max + alert_distance;
        // Keep the grid no larger than a few cells per grain (sparse scenes).
        let extent = hi - lo;
        while (extent.x / cell + 1.0) * (extent.y / cell + 1.0) > 4.0 * members.len() as f64 + 16.0
        {
            cell *= 2.0;
        }
        let nx = (extent.x / cell) as i64 + 1;
        let ny = (extent.y / cell) as i64 + 1;
        let cells = (nx * ny) as usize;
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        self.cell_of.clear();
        self.cell_of.resize(position.len(), u32::MAX);
        let cell_index = |p: Vec2| -> (i64, i64) {
            (
                (((p.x - lo.x) / cell) as i64).min(nx - 1),
                (((p.y - lo.y) / cell) as i64).min(ny - 1),
            )
        };
        for &i in members {
            let i = i as usize;
            let (cx, cy) = cell_index(position[i]);
            let c = (cy * nx + cx) as u32;
            self.cell_of[i] = c;
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.clear();
        self.sorted.resize(members.len(), 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.cell_start);
        for &i in members {
            let c = self.cell_of[i as usize] as usize;
            self.sorted[self.fill[c] as usize] = i;
            self.fill[c] += 1;
        }
        // Positions and radii in cell order: a cell's right neighbour follows it, and the
        // three cells above a cell are one run, so the half stencil is two runs.
        self.sorted_position.clear();
        self.sorted_position
            .extend(self.sorted.iter().map(|&i| position[i as usize]));
        self.sorted_radius.clear();
        self.sorted_radius
            .extend(self.sorted.iter().map(|&i| radius[i as usize]));
        let (x, r, start) = (&self.sorted_position, &self.sorted_radius, &self.cell_start);
        let close = |a: usize, b: usize| {
            let limit = r[a] + r[b] + alert_distance;
            (x[b] - x[a]).norm_squared() < limit * limit
        };
        for cy in 0..ny {
            for cx in 0..nx {
                let own = (cy * nx + cx) as usize;
                let same_row_end = start[own + 1 + (cx + 1 < nx) as usize] as usize;
                let above = if cy + 1 < ny {
                    let row = (cy + 1) * nx;
                    let (left, right) = (row + (cx - 1).max(0), row + (cx + 1).min(nx - 1));
                    start[left as usize] as usize..start[right as usize + 1] as usize
                } else {
                    0..0
                };
                for a in start[own] as usize..start[own + 1] as usize {
                    let i = self.sorted[a] as usize;
                    for b in (a + 1..same_row_end).chain(above.clone()) {
                        if close(a, b) {
                            pairs.push(ordered(i, self.sorted[b] as usize));
                        }
                    }
                }
            }
        }
    }

    /// Row-major cell of grain `i` in the last `close_pairs` call (rows go up in y): an
    /// order along which Gauss–Seidel sweeps can follow the load path of gravity.
    pub fn cell_of(&self, i: usize) -> u32 {
        self.cell_of[i]
    }

    /// The number of cells of the last `close_pairs` call: `cell_of` is below it.
    pub fn cell_count(&self) -> usize {
        self.cell_start.len().saturating_sub(1)
    }
}

#[inline]
fn ordered(i: usize, j: usize) -> (u32, u32) {
    if i < j {
        (i as u32, j as u32)
    } else {
        (j as u32, i as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_same_pairs_as_all_pairs() {
        // A deterministic scatter of grains of two sizes.
        let mut position = Vec::new();
        let mut radius = Vec::new();
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..400 {
            position.push(Vec2::new(next(), next() * 0.5));
            radius.push(if next() < 0.5 { 0.01 } else { 0.02 });
        }
        let alert = 0.01;
        let mut grid = CellGrid::default();
        let mut pairs = Vec::new();
        grid.close_pairs(&position, &radius, |i| i != 7, alert, &mut pairs);
        let mut expected = Vec::new();
        for i in 0..position.len() {
            for j in i + 1..position.len() {
                if i == 7 || j == 7 {
                    continue;
                }
                if (position[j] - position[i]).norm() < radius[i] + radius[j] + alert {
                    expected.push((i as u32, j as u32));
                }
            }
        }
        pairs.sort_unstable();
        assert!(!expected.is_empty());
        assert_eq!(pairs, expected);
    }
}
