//! The displacement bound of a step: the largest dt for which no pair of bodies farther
//! apart than the alert distance at its start can close it, in the lab frame or in the
//! frame of the bodies' common motion (`case.relative_displacement`).

use crate::Vec2;
use crate::plugin::FluidCoupling;
use crate::state::State;

/// Largest dt (at most `dt_max`) for which no grain moves more than half the alert
/// distance A, from the speeds at the start of the step and gravity: a grain in free
/// flight moves by dt (v + g dt) in a semi-implicit Euler step, so dt is the positive
/// root of g dt² + v dt = A, written 2A / (v + √(v² + 4 g A)) to stay exact at g = 0.
/// A wall moves by its speed times dt. (Contacts and drag can speed a grain up beyond
/// this; the step checks the speeds after the solve and retries.)
///
/// With `relative` (`case.relative_displacement`), the same bound holds in the frame
/// of a common velocity c, with the accelerations each grain's free velocity takes
/// (g plus the fluid's held force per mass, `coupling`). What the bound protects is a
/// pair farther apart than A at the start of a step, which detection skips: its gap
/// closes by |Δx_i − Δx_j| ≤ |Δx_i − c dt| + |Δx_j − c dt| ≤ A, in any frame. A falling
/// cloud then steps by its internal motion, not by its fall.
pub fn stable_dt(
    state: &State,
    dt_max: f64,
    relative: bool,
    coupling: Option<&FluidCoupling>,
) -> f64 {
    if relative {
        let (speed, accel) = (velocity_spread(state), acceleration_spread(state, coupling));
        let reach = 0.5 * state.alert_distance;
        return dt_max.min(free_flight_dt(speed, accel, reach));
    }
    let reach = 0.5 * state.alert_distance;
    let g = state.gravity.norm();
    let grain_speed = (0..state.grains.len())
        .filter(|&i| state.grains.inv_mass[i] > 0.0)
        .map(|i| state.grains.velocity[i].norm())
        .reduce(f64::max);
    let wall_speed = state
        .walls
        .iter()
        .map(|w| w.geometry_speed())
        .fold(0.0, f64::max);
    // No grain moves: gravity pulls nothing (a fluid-only case steps at dt_max).
    let grain_dt = grain_speed.map_or(f64::INFINITY, |v| free_flight_dt(v, g, reach));
    let wall_dt = reach / wall_speed;
    // Both are +∞ when nothing moves and nothing pulls (x / 0 = ∞ for x > 0).
    dt_max.min(grain_dt).min(wall_dt)
}

/// The largest distance of `points` from the centre of their bounding box (0 for none):
/// for that centre c, every pair has |p − q| ≤ |p − c| + |q − c|.
fn spread(points: impl Iterator<Item = Vec2> + Clone) -> f64 {
    let (lo, hi) = points.clone().fold(
        (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(&p), hi.sup(&p)),
    );
    let centre = 0.5 * (lo + hi);
    points.map(|p| (p - centre).norm()).fold(0.0, f64::max)
}

/// A wall's surface may move either way at its speed: the corners of that square.
fn wall_corners(state: &State) -> impl Iterator<Item = Vec2> + Clone + '_ {
    state.walls.iter().flat_map(|w| {
        let s = w.geometry_speed();
        [(-s, -s), (-s, s), (s, -s), (s, s)].map(|(x, y)| Vec2::new(x, y))
    })
}

/// The grains in the domain (not lost).
fn in_domain(state: &State) -> impl Iterator<Item = usize> + Clone + '_ {
    (0..state.grains.len()).filter(|&i| !state.grains.lost[i])
}

/// The spread of the bodies' velocities: the grains in the domain and the walls.
fn velocity_spread(state: &State) -> f64 {
    let velocities = in_domain(state).map(|i| state.grains.velocity[i]);
    spread(velocities.chain(wall_corners(state)))
}

/// The spread of the accelerations of the free velocity (g + F/m; 0 for a fixed grain
/// or a wall) over the same bodies.
fn acceleration_spread(state: &State, coupling: Option<&FluidCoupling>) -> f64 {
    let grains = &state.grains;
    let acceleration = |i: usize| match grains.inv_mass[i] > 0.0 {
        false => Vec2::zeros(),
        true => state.gravity + coupling.map_or(Vec2::zeros(), |c| grains.inv_mass[i] * c.force[i]),
    };
    let walls = state.walls.iter().map(|_| Vec2::zeros());
    spread(in_domain(state).map(acceleration).chain(walls))
}

/// The largest speed after a contact solve that the step's bound checks: each grain's
/// own, or with `relative` the spread of the velocities (`velocity_spread`).
pub(super) fn checked_speed(state: &State, relative: bool) -> f64 {
    match relative {
        true => velocity_spread(state),
        false => state
            .grains
            .velocity
            .iter()
            .map(|v| v.norm())
            .fold(0.0, f64::max),
    }
}

/// The dt in which a grain at `speed` under gravity `g` moves by `reach` in one
/// semi-implicit Euler step: the positive root of g dt² + speed dt = reach.
fn free_flight_dt(speed: f64, g: f64, reach: f64) -> f64 {
    2.0 * reach / (speed + (speed * speed + 4.0 * g * reach).sqrt())
}

#[cfg(test)]
mod tests {
    use super::{free_flight_dt, spread};
    use crate::Vec2;

    /// The spread is the radius about the bounding box's centre: a common velocity
    /// added to every body leaves it, and no two bodies differ by more than twice it.
    #[test]
    fn the_spread_ignores_a_common_motion() {
        let v = [
            Vec2::new(0.3, -1.0),
            Vec2::new(0.5, -1.2),
            Vec2::new(0.1, -0.9),
        ];
        let s = spread(v.iter().copied());
        let boosted = spread(v.iter().map(|p| p + Vec2::new(40.0, -7.0)));
        assert!((s - boosted).abs() < 1e-12, "{s} against {boosted}");
        assert!((s - Vec2::new(0.2, 0.15).norm()).abs() < 1e-15, "{s}");
        for p in &v {
            for q in &v {
                assert!((p - q).norm() <= 2.0 * s + 1e-15);
            }
        }
        assert_eq!(spread(std::iter::empty()), 0.0);
    }

    #[test]
    fn a_free_flight_step_moves_a_grain_by_exactly_the_reach() {
        let reach = 1.25e-3;
        for (speed, g) in [(0.0, 9.81), (0.3, 9.81), (40.0, 9.81), (2.0, 0.0)] {
            let dt = free_flight_dt(speed, g, reach);
            // Semi-implicit Euler: x += dt (v + g dt).
            let moved = dt * (speed + g * dt);
            assert!(
                (moved - reach).abs() <= 1e-15,
                "v = {speed}, g = {g}: {moved}"
            );
        }
        assert_eq!(free_flight_dt(0.0, 0.0, reach), f64::INFINITY);
    }
}
