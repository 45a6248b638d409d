//! A hash of a run's state as bits, for determinism checks: two runs that end with the
//! same fingerprint ended in the same state, to the last bit of every value hashed.

use crate::state::State;
use crate::step::StepWorkspace;

/// FNV-1a, 64 bits (Fowler, Noll, Vo): not cryptographic, enough to tell two states
/// apart, and the same on every platform.
#[derive(Clone, Copy, Debug)]
pub struct Fingerprint(u64);

impl Default for Fingerprint {
    fn default() -> Self {
        Fingerprint(0xcbf2_9ce4_8422_2325)
    }
}

impl Fingerprint {
    pub fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    pub fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }

    /// The bits of `x` (−0 and 0, and each NaN payload, hash apart).
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }

    pub fn f64s(&mut self, xs: impl IntoIterator<Item = f64>) {
        for x in xs {
            self.f64(x);
        }
    }

    pub fn finish(self) -> u64 {
        self.0
    }
}

/// The grains (positions, velocities, spins, angles, lost flags), the walls, the time and
/// step count, and the impulses the step carries on: each wall's over the last step and
/// the grains' contact and fluid forces of the current fluid step.
pub fn hash_state(state: &State, ws: &StepWorkspace, hash: &mut Fingerprint) {
    hash.f64(state.time);
    hash.u64(state.steps);
    let g = &state.grains;
    hash.u64(g.len() as u64);
    hash.f64s(g.position.iter().flat_map(|p| [p.x, p.y]));
    hash.f64s(g.velocity.iter().flat_map(|v| [v.x, v.y]));
    hash.f64s(g.omega.iter().copied());
    hash.f64s(g.angle.iter().copied());
    hash.bytes(&g.lost.iter().map(|&l| l as u8).collect::<Vec<_>>());
    for wall in &state.walls {
        hash.f64s(wall_pose(wall));
    }
    hash.f64s(ws.report.wall_impulse.iter().flat_map(|p| [p.x, p.y]));
    hash.f64s(ws.coupling.force.iter().flat_map(|f| [f.x, f.y]));
    hash.f64s(ws.coupling.other_force.iter().flat_map(|f| [f.x, f.y]));
}

/// The numbers of a wall's shape and motion.
pub fn wall_pose(wall: &crate::model::Wall) -> Vec<f64> {
    use crate::model::{CircleSide, WallShape};
    let m = &wall.motion;
    let mut pose = vec![
        m.velocity.x,
        m.velocity.y,
        m.angular_velocity,
        m.pivot.x,
        m.pivot.y,
    ];
    match wall.shape {
        WallShape::Segment { from, to } => pose.extend([0.0, from.x, from.y, to.x, to.y]),
        WallShape::Circle {
            centre,
            radius,
            side,
        } => {
            let inside = (side == CircleSide::Inside) as u8 as f64;
            pose.extend([1.0, centre.x, centre.y, radius, inside]);
        }
    }
    pose
}
