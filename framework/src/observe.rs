//! Observables every run writes, measured on the state.

use crate::broadphase::CellGrid;
use crate::state::State;

/// Largest overlap (m) between two grains or a grain and a wall; 0 when none overlap.
pub fn max_penetration(state: &State, grid: &mut CellGrid, pairs: &mut Vec<(u32, u32)>) -> f64 {
    let grains = &state.grains;
    grid.close_pairs(
        &grains.position,
        &grains.radius,
        |i| !grains.lost[i],
        0.0,
        pairs,
    );
    let between_grains = pairs
        .iter()
        .map(|&(i, j)| {
            let (i, j) = (i as usize, j as usize);
            grains.radius[i] + grains.radius[j] - (grains.position[j] - grains.position[i]).norm()
        })
        .fold(0.0, f64::max);
    let with_walls = state
        .walls
        .iter()
        .flat_map(|w| {
            (0..grains.len())
                .filter(|&i| !grains.lost[i])
                .map(move |i| -w.proximity(grains.position[i], grains.radius[i]).gap)
        })
        .fold(0.0, f64::max);
    between_grains.max(with_walls)
}
