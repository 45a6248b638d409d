//! Where the channel's grains start, where a recycled grain re-enters, and where a grain
//! waits when the reinjection zone has no room for it.

use sablier_framework::rng::SplitMix64;
use sablier_framework::{InputError, State, Vec2};

use super::params::{ChannelParams, Zones};

/// Spacing of the parking slots beside the channel, in grain radii: parked grains are
/// immobile, so they touch nothing (the solver skips immobile pairs), and at 2.5 r they
/// do not overlap (which `max_penetration` would report).
const SLOT_PITCH: f64 = 2.5;

/// The initial grains: MigFlow's square lattice of pitch 2 r (1 + gap), columns centred
/// in the channel, rows from `recycle_below` up, sites that would touch the obstacle
/// left out; the rows below `inject_min` first, then those of the reinjection zone.
pub fn initial_sites(p: &ChannelParams, z: &Zones) -> Result<Vec<Vec2>, InputError> {
    let r = p.grain_radius * (1.0 + p.gap);
    let pitch = 2.0 * r;
    let columns = ((p.width - 2.0 * r) / pitch + 1e-9).floor() as usize + 1;
    let x0 = -0.5 * (columns - 1) as f64 * pitch;
    let clear = p.obstacle_radius + r;
    let mut sites = Vec::with_capacity(p.count);
    let mut y = z.recycle_below + r;
    while y <= z.inject_max - r && sites.len() < p.count {
        // The rows straddling inject_min are skipped: the zone starts clear of the bed.
        let in_bed = y <= z.inject_min - r;
        if in_bed || y >= z.inject_min + r {
            for k in 0..columns {
                let x = Vec2::new(x0 + k as f64 * pitch, y);
                if x.norm() >= clear && sites.len() < p.count {
                    sites.push(x);
                }
            }
        }
        y += pitch;
    }
    if sites.len() < p.count {
        return Err(InputError::at(
            "scenario.count",
            format!(
                "only {} grains fit on the lattice between recycle_below and inject_max, got count = {}",
                sites.len(),
                p.count
            ),
        ));
    }
    Ok(sites)
}

/// The parking slots: columns to the right of the channel, `rows` slots tall.
#[derive(Clone, Copy, Debug)]
pub struct Parking {
    pub x0: f64,
    pub y0: f64,
    pub pitch: f64,
    pub rows: usize,
}

impl Parking {
    pub fn new(p: &ChannelParams) -> Parking {
        let r = p.grain_radius;
        let pitch = SLOT_PITCH * r;
        Parking {
            // Beyond the wall by more than a radius and an alert distance of r.
            x0: 0.5 * p.width + 4.0 * r,
            y0: -0.5 * p.height + r,
            pitch,
            rows: ((p.height - 2.0 * r) / pitch).floor().max(1.0) as usize,
        }
    }

    pub fn slot(&self, k: usize) -> Vec2 {
        let (column, row) = (k / self.rows, k % self.rows);
        Vec2::new(
            self.x0 + column as f64 * self.pitch,
            self.y0 + row as f64 * self.pitch,
        )
    }

    /// The slot a parked grain at `x` occupies.
    pub fn index_of(&self, x: Vec2) -> usize {
        let column = ((x.x - self.x0) / self.pitch).round().max(0.0) as usize;
        let row = ((x.y - self.y0) / self.pitch).round().max(0.0) as usize;
        column * self.rows + row
    }

    /// The right edge of the slots `count` grains can need.
    pub fn extent(&self, count: usize) -> f64 {
        self.x0 + (count.div_ceil(self.rows)) as f64 * self.pitch
    }
}

/// A cell grid of the grains near the reinjection zone, to place grains without overlap.
pub struct Injector {
    lo: Vec2,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Centre and radius of each grain, by cell.
    cells: Vec<Vec<(Vec2, f64)>>,
    /// x and y ranges of a new grain's centre.
    x_range: (f64, f64),
    y_range: (f64, f64),
}

impl Injector {
    /// The grains of `state` whose disks can reach the zone (besides `skip`, the grains
    /// about to be moved), for new grains of radius `r`.
    pub fn new(state: &State, p: &ChannelParams, z: &Zones, skip: &[bool]) -> Injector {
        let g = &state.grains;
        let r = p.grain_radius;
        let largest = g.max_radius().unwrap_or(r).max(r);
        let cell = 2.0 * largest;
        let lo = Vec2::new(-0.5 * p.width - cell, z.inject_min - cell);
        let hi = Vec2::new(0.5 * p.width + cell, z.inject_max + cell);
        let nx = ((hi.x - lo.x) / cell).ceil() as usize + 1;
        let ny = ((hi.y - lo.y) / cell).ceil() as usize + 1;
        let mut injector = Injector {
            lo,
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
            x_range: (-0.5 * p.width + r, 0.5 * p.width - r),
            y_range: (z.inject_min + r, z.inject_max - r),
        };
        for i in (0..g.len()).filter(|&i| !g.lost[i] && !skip[i]) {
            let x = g.position[i];
            if x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y {
                let c = injector.cell_of(x);
                injector.cells[c].push((x, g.radius[i]));
            }
        }
        injector
    }

    fn cell_of(&self, x: Vec2) -> usize {
        let i = (((x.x - self.lo.x) / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let j = (((x.y - self.lo.y) / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        j * self.nx + i
    }

    /// A position for a grain of radius `r` at most `attempts` uniform draws away,
    /// overlapping no grain of the grid (|x − x_j| ≥ r + r_j); it joins the grid there.
    pub fn place(&mut self, r: f64, attempts: usize, rng: &mut SplitMix64) -> Option<Vec2> {
        let draw = |range: (f64, f64), u: f64| range.0 + (range.1 - range.0) * u;
        for _ in 0..attempts {
            let x = Vec2::new(
                draw(self.x_range, rng.uniform()),
                draw(self.y_range, rng.uniform()),
            );
            let (ci, cj) = {
                let c = self.cell_of(x);
                (c % self.nx, c / self.nx)
            };
            let free = (cj.saturating_sub(1)..=(cj + 1).min(self.ny - 1)).all(|b| {
                (ci.saturating_sub(1)..=(ci + 1).min(self.nx - 1)).all(|a| {
                    self.cells[b * self.nx + a]
                        .iter()
                        .all(|&(y, r_j)| (y - x).norm() >= r + r_j)
                })
            });
            if free {
                let c = self.cell_of(x);
                self.cells[c].push((x, r));
                return Some(x);
            }
        }
        None
    }
}
