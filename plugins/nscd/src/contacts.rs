//! The contact set of one solve. Walls enter as contacts with a static body (the last
//! body, infinite mass) whose surface velocity is folded into the contact's velocity
//! bias, so grain–grain and grain–wall contacts share one update.

use sablier_framework::Vec2;
use sablier_framework::broadphase::CellGrid;
use sablier_framework::model::{
    CircleSide, Grains, Materials, Wall, WallProximity, WallShape, perp,
};

use crate::grouping;

/// Marks a wall contact's key; wall keys sort after every grain–grain key.
pub const WALL_FLAG: u64 = 1 << 63;

/// The wall of a contact's `key` (`ContactSet::key`), or None between two grains.
pub fn wall_of(key: u64) -> Option<usize> {
    (key & WALL_FLAG != 0).then_some((key & 0xFFFF_FFFF) as usize)
}

/// What the solver reads and writes of a body, packed so that one contact update touches
/// two cache lines of bodies.
#[derive(Clone, Copy, Debug, Default)]
pub struct SolverBody {
    pub velocity: Vec2,
    pub omega: f64,
    pub inv_mass: f64,
    pub radius: f64,
    /// r / I: the spin change per unit tangential impulse.
    pub radius_inv_inertia: f64,
}

/// One contact between body i (a grain) and body j (a grain, or the static body).
#[derive(Clone, Copy, Debug, Default)]
pub struct Contact {
    pub i: u32,
    pub j: u32,
    /// Unit normal from i towards j.
    pub normal: Vec2,
    /// Normal velocity the contact must not fall below: −((gap − target)/dt + wall normal
    /// speed), the target gap clamp(gap, −s, 0) of the slop s (`SLOP_TOLERANCES`).
    pub bias_n: f64,
    /// Tangential velocity of the wall's surface at the contact (0 between grains),
    /// added to u_t.
    pub bias_t: f64,
    /// 1 / W_nn and 1 / W_tt: inverse diagonal Delassus terms.
    pub inv_wnn: f64,
    pub inv_wtt: f64,
    /// W_nn dt and W_tt dt: relative displacement over the step per unit impulse.
    pub wnn_dt: f64,
    pub wtt_dt: f64,
    pub mu: f64,
    /// The overlap the contact keeps at its target, −clamp(g, −s, 0) ≥ 0 (m): the
    /// convergence measure adds it to a violation (`solver::correction`), so that an
    /// accepted solve leaves no overlap above the tolerance.
    pub slack: f64,
    pub normal_impulse: f64,
    pub tangent_impulse: f64,
}

/// What one detection reads of the scene.
pub struct Scene<'a> {
    pub grains: &'a Grains,
    pub walls: &'a [Wall],
    pub materials: &'a Materials,
    pub dt: f64,
    /// The contact tolerance (m), from which the slops follow (`slop`, `held_slop`).
    pub tolerance: f64,
}

/// The slop s, in contact tolerances: an overlap within s is left in place (neither
/// deepened nor pushed apart) and a deeper one is pushed back to s, as Box2D's linear
/// slop. A contact law that removes every overlap within the step cannot be met where
/// grains are wedged between immovable bodies that froze their overlaps (the obstacle
/// channel's held grains, docs/validation.md); with the slop it asks nothing of them.
/// The convergence measure counts the overlap kept (`solver::correction`), so no
/// accepted solve leaves an overlap above the tolerance. 0.5: at 0.25 the full-size dry
/// channel still stalled at t = 0.26 s (docs/validation.md, obstacle channel).
pub const SLOP_TOLERANCES: f64 = 0.5;

/// The overlap s a contact may keep (m), from the contact tolerance.
pub fn slop(tolerance: f64) -> f64 {
    SLOP_TOLERANCES * tolerance
}

/// The slop of a pair with an immovable (held) grain: the whole tolerance. An accepted
/// step may leave an overlap up to the tolerance, and a held grain cannot give way, so a
/// grain wedged between two held grains whose overlaps exceed s could not meet both
/// targets; asking no more than the tolerance keeps "stay put" a solution. The obstacle
/// channel's immersed stream at μ ≥ 0.5 stopped so (docs/validation.md).
pub fn held_slop(tolerance: f64) -> f64 {
    tolerance
}

/// The gap a contact of gap g must keep at the end of the step: 0 when open, g itself
/// (not deeper) for an overlap within the slop s, −s for a deeper one: clamp(g, −s, 0).
#[inline]
fn target_gap(gap: f64, slop: f64) -> f64 {
    gap.clamp(-slop, 0.0)
}

#[derive(Default)]
pub struct ContactSet {
    pub contacts: Vec<Contact>,
    /// (i << 32 | j) between grains, WALL_FLAG | (i << 32 | wall) with a wall: the
    /// contact's identity across steps.
    pub key: Vec<u64>,
    pub pairs: Vec<(u32, u32)>,
    pub grid: CellGrid,
    /// (grain, wall) pairs within the alert distance, with the grain's proximity.
    wall_pairs: Vec<(u32, u32, WallProximity)>,
    /// Counting-sort buffers of the contacts' order.
    cell_start: Vec<u32>,
    order: Vec<u32>,
}

/// Loads the grains into solver bodies, plus the static body of the walls.
pub fn load_bodies(grains: &Grains, bodies: &mut Vec<SolverBody>) {
    bodies.clear();
    bodies.extend((0..grains.len()).map(|k| SolverBody {
        velocity: grains.velocity[k],
        omega: grains.omega[k],
        inv_mass: grains.inv_mass[k],
        radius: grains.radius[k],
        radius_inv_inertia: grains.radius[k] * grains.inv_inertia[k],
    }));
    bodies.push(SolverBody::default());
}

pub fn store_bodies(bodies: &[SolverBody], grains: &mut Grains) {
    for (k, body) in bodies[..grains.len()].iter().enumerate() {
        grains.velocity[k] = body.velocity;
        grains.omega[k] = body.omega;
    }
}

/// The inside of a circle bends towards a grain moving along it, so there the gap
/// linearised at the grain's position is not conservative: moving straight at v from
/// distance d to the centre, the grain ends at √((d + v_n dt)² + (v_t dt)²), farther out
/// by about v_t² dt² / (2d), and a ring of grains turning with a drum would sink into the
/// wall by that much every step. There the gap is linearised about the predicted
/// position x* = x + (v* − w) dt instead (v* the free velocity, w the wall's
/// translation): with n* the normal and g* the gap at x*, the end-of-step gap is
/// g* − n*·(v − v*) dt, exact to O(|v − v*|² dt² / d). The constraint u_n = −v·n* ≥
/// −(g*/dt + v*·n*) replaces u_n ≥ −(g/dt + w·n). (Correcting the drift with v* alone,
/// v*_t² dt² / (2d), left an error of O(|v − v*| |v| dt² / d): 35 % of the tolerance in a
/// drum at Fr = 2.) Segments and the outside of circles are flat or convex: the
/// linearisation at x is exact or conservative there.
fn predicted_proximity(
    wall: &Wall,
    position: Vec2,
    radius: f64,
    free_velocity: Vec2,
    dt: f64,
) -> Option<WallProximity> {
    let WallShape::Circle {
        side: CircleSide::Inside,
        ..
    } = wall.shape
    else {
        return None;
    };
    let predicted = position + (free_velocity - wall.motion.velocity) * dt;
    Some(wall.proximity(predicted, radius))
}

impl ContactSet {
    pub fn len(&self) -> usize {
        self.contacts.len()
    }

    /// Detects every grain–grain and grain–wall pair within the alert distance, ordered
    /// by the cell of grain i, bottom row first (in a cell: the grid's pairs, then the
    /// walls', each in the order met): deterministic, cache friendly, and sweeps that
    /// carry the reaction of a floor up through the pile in one pass. The order is found
    /// on the pairs, and each contact is written once, in its place.
    pub fn detect(&mut self, scene: &Scene<'_>, bodies: &[SolverBody], alert: f64) {
        let grains = scene.grains;
        let mut pairs = std::mem::take(&mut self.pairs);
        self.grid.close_pairs(
            &grains.position,
            &grains.radius,
            |k| !grains.lost[k],
            alert,
            &mut pairs,
        );
        pairs.retain(|&(a, b)| {
            grains.inv_mass[a as usize] != 0.0 || grains.inv_mass[b as usize] != 0.0
        });
        self.wall_pairs.clear();
        for i in (0..grains.len()).filter(|&i| !grains.lost[i] && grains.inv_mass[i] != 0.0) {
            for (w, wall) in scene.walls.iter().enumerate() {
                let near = wall.proximity(grains.position[i], grains.radius[i]);
                if near.gap < alert {
                    self.wall_pairs.push((i as u32, w as u32, near));
                }
            }
        }
        let grain_pairs = pairs.len();
        let grain_i = |k: usize| match k < grain_pairs {
            true => pairs[k].0,
            false => self.wall_pairs[k - grain_pairs].0,
        };
        let cell = |k: usize| self.grid.cell_of(grain_i(k) as usize) as usize;
        let count = grain_pairs + self.wall_pairs.len();
        let (grid_cells, mut order) = (self.grid.cell_count(), std::mem::take(&mut self.order));
        grouping::group(count, grid_cells, cell, &mut self.cell_start, &mut order);
        self.contacts.clear();
        self.key.clear();
        for &k in &order {
            let k = k as usize;
            match k < grain_pairs {
                true => self.push_pair(scene, bodies, pairs[k]),
                false => self.push_wall(scene, bodies, self.wall_pairs[k - grain_pairs]),
            }
        }
        self.order = order;
        self.pairs = pairs;
    }

    fn push_pair(&mut self, scene: &Scene<'_>, bodies: &[SolverBody], (a, b): (u32, u32)) {
        let grains = scene.grains;
        let (i, j) = (a as usize, b as usize);
        let offset = grains.position[j] - grains.position[i];
        let distance = offset.norm();
        let normal = if distance > 0.0 {
            offset / distance
        } else {
            Vec2::x()
        };
        let gap = distance - grains.radius[i] - grains.radius[j];
        let mu = scene
            .materials
            .friction(grains.material[i], grains.material[j]);
        let key = ((a as u64) << 32) | b as u64;
        let dt = scene.dt;
        let held = grains.inv_mass[i] == 0.0 || grains.inv_mass[j] == 0.0;
        let slop = if held {
            held_slop(scene.tolerance)
        } else {
            slop(scene.tolerance)
        };
        let target = target_gap(gap, slop);
        let bias_n = (gap - target) / dt;
        self.push(bodies, a, b, key, normal, [bias_n, 0.0, -target], mu, dt);
    }

    fn push_wall(
        &mut self,
        scene: &Scene<'_>,
        bodies: &[SolverBody],
        (i, w, near): (u32, u32, WallProximity),
    ) {
        let (grains, dt) = (scene.grains, scene.dt);
        let (wall, k) = (&scene.walls[w as usize], i as usize);
        let free = bodies[k].velocity;
        let predicted = predicted_proximity(wall, grains.position[k], grains.radius[k], free, dt);
        let target = target_gap(near.gap, slop(scene.tolerance));
        let near = predicted.unwrap_or(near);
        let surface = wall.surface_velocity(near.point);
        // The velocity about which the end-of-step gap is linearised: the grain's own free
        // velocity about its predicted position (concave walls), or the wall's surface
        // (exact for flat and convex walls).
        let reference = if predicted.is_some() { free } else { surface };
        let bias_n = (near.gap - target) / dt + reference.dot(&near.normal);
        let mu = scene.materials.friction(grains.material[k], wall.material);
        let key = WALL_FLAG | ((i as u64) << 32) | w as u64;
        let bias_t = surface.dot(&perp(near.normal));
        let static_body = (bodies.len() - 1) as u32;
        self.push(
            bodies,
            i,
            static_body,
            key,
            near.normal,
            [bias_n, bias_t, -target],
            mu,
            dt,
        );
    }

    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        bodies: &[SolverBody],
        i: u32,
        j: u32,
        key: u64,
        normal: Vec2,
        [bias_n, bias_t, slack]: [f64; 3],
        mu: f64,
        dt: f64,
    ) {
        let (a, b) = (&bodies[i as usize], &bodies[j as usize]);
        // W_nn = 1/m_i + 1/m_j; W_tt adds r²/I per grain (seed eqs. 1–2, per-grain a).
        let wnn = a.inv_mass + b.inv_mass;
        let wtt = wnn + a.radius * a.radius_inv_inertia + b.radius * b.radius_inv_inertia;
        self.key.push(key);
        self.contacts.push(Contact {
            i,
            j,
            normal,
            bias_n: -bias_n,
            bias_t,
            inv_wnn: 1.0 / wnn,
            inv_wtt: 1.0 / wtt,
            wnn_dt: wnn * dt,
            wtt_dt: wtt * dt,
            mu,
            slack,
            normal_impulse: 0.0,
            tangent_impulse: 0.0,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::target_gap;

    /// The end-of-step gap asked of a contact: an open one closes at most to contact, an
    /// overlap within the slop is kept, a deeper one goes back to the slop.
    #[test]
    fn overlaps_within_the_slop_stay_and_deeper_ones_go_back_to_it() {
        let s = 1e-6;
        assert_eq!(target_gap(2e-6, s), 0.0);
        assert_eq!(target_gap(-0.4e-6, s), -0.4e-6);
        assert_eq!(target_gap(-3e-6, s), -s);
        // Without a slop the law is the old one: every overlap removed.
        assert_eq!(target_gap(-3e-6, 0.0), 0.0);
    }
}
