//! The contact set of one solve, as a structure of arrays. Walls enter as contacts with
//! a static body (index `bodies − 1`, infinite mass) whose surface velocity is folded
//! into the contact's velocity bias, so grain–grain and grain–wall contacts share one
//! update.

use sablier_framework::Vec2;
use sablier_framework::broadphase::CellGrid;
use sablier_framework::model::{Grains, Materials, Wall, perp};

/// Marks a wall contact's key; wall keys sort after every grain–grain key.
pub const WALL_FLAG: u64 = 1 << 63;

#[derive(Default)]
pub struct ContactSet {
    /// First body (always a grain).
    pub i: Vec<u32>,
    /// Second body: a grain, or the static body for a wall contact.
    pub j: Vec<u32>,
    /// (i << 32 | j) between grains, WALL_FLAG | (i << 32 | wall) with a wall:
    /// identifies the contact across steps, and the set is sorted by it.
    pub key: Vec<u64>,
    /// Unit normal from i towards j.
    pub normal: Vec<Vec2>,
    /// Normal velocity the contact must not fall below: −(gap/dt + wall normal speed).
    pub bias_n: Vec<f64>,
    /// Tangential velocity of the wall's surface at the contact (0 between grains),
    /// added to u_t.
    pub bias_t: Vec<f64>,
    /// 1 / W_nn and 1 / W_tt: inverse diagonal Delassus terms.
    pub inv_wnn: Vec<f64>,
    pub inv_wtt: Vec<f64>,
    /// W_nn dt and W_tt dt: relative displacement per unit impulse.
    pub wnn_dt: Vec<f64>,
    pub wtt_dt: Vec<f64>,
    pub mu: Vec<f64>,
    pub normal_impulse: Vec<f64>,
    pub tangent_impulse: Vec<f64>,
    pub pairs: Vec<(u32, u32)>,
    pub grid: CellGrid,
}

/// Body arrays of one solve: the grains, then the static body of the walls.
#[derive(Default)]
pub struct Bodies {
    pub velocity: Vec<Vec2>,
    pub omega: Vec<f64>,
    pub inv_mass: Vec<f64>,
    pub inv_inertia: Vec<f64>,
    pub radius: Vec<f64>,
}

impl Bodies {
    pub fn load(&mut self, grains: &Grains) {
        self.velocity.clone_from(&grains.velocity);
        self.velocity.push(Vec2::zeros());
        self.omega.clone_from(&grains.omega);
        self.omega.push(0.0);
        self.inv_mass.clone_from(&grains.inv_mass);
        self.inv_mass.push(0.0);
        self.inv_inertia.clone_from(&grains.inv_inertia);
        self.inv_inertia.push(0.0);
        self.radius.clone_from(&grains.radius);
        self.radius.push(0.0);
    }

    pub fn store(&self, grains: &mut Grains) {
        let n = grains.len();
        grains.velocity.copy_from_slice(&self.velocity[..n]);
        grains.omega.copy_from_slice(&self.omega[..n]);
    }

    pub fn static_body(&self) -> u32 {
        (self.velocity.len() - 1) as u32
    }
}

impl ContactSet {
    pub fn len(&self) -> usize {
        self.i.len()
    }

    fn clear(&mut self) {
        self.i.clear();
        self.j.clear();
        self.key.clear();
        self.normal.clear();
        self.bias_n.clear();
        self.bias_t.clear();
        self.inv_wnn.clear();
        self.inv_wtt.clear();
        self.wnn_dt.clear();
        self.wtt_dt.clear();
        self.mu.clear();
        self.normal_impulse.clear();
        self.tangent_impulse.clear();
    }

    /// Detects every grain–grain and grain–wall pair within the alert distance, in
    /// increasing key order so the solve order is deterministic and cache friendly.
    pub fn detect(
        &mut self,
        grains: &Grains,
        walls: &[Wall],
        materials: &Materials,
        bodies: &Bodies,
        dt: f64,
        alert: f64,
    ) {
        self.clear();
        let mut pairs = std::mem::take(&mut self.pairs);
        self.grid.close_pairs(
            &grains.position,
            &grains.radius,
            |k| !grains.lost[k],
            alert,
            &mut pairs,
        );
        pairs.sort_unstable();
        let static_body = bodies.static_body();
        for &(a, b) in &pairs {
            let (i, j) = (a as usize, b as usize);
            if grains.inv_mass[i] == 0.0 && grains.inv_mass[j] == 0.0 {
                continue;
            }
            let offset = grains.position[j] - grains.position[i];
            let distance = offset.norm();
            let normal = if distance > 0.0 {
                offset / distance
            } else {
                Vec2::x()
            };
            let gap = distance - grains.radius[i] - grains.radius[j];
            let mu = materials.friction(grains.material[i], grains.material[j]);
            self.push(
                bodies,
                a,
                b,
                ((a as u64) << 32) | b as u64,
                normal,
                gap / dt,
                0.0,
                mu,
                dt,
            );
        }
        for i in 0..grains.len() {
            if grains.lost[i] || grains.inv_mass[i] == 0.0 {
                continue;
            }
            for (w, wall) in walls.iter().enumerate() {
                let near = wall.proximity(grains.position[i], grains.radius[i]);
                if near.gap >= alert {
                    continue;
                }
                let surface = wall.surface_velocity(near.point);
                let mu = materials.friction(grains.material[i], wall.material);
                let key = WALL_FLAG | ((i as u64) << 32) | w as u64;
                let bias_n = near.gap / dt + surface.dot(&near.normal);
                self.push(
                    bodies,
                    i as u32,
                    static_body,
                    key,
                    near.normal,
                    bias_n,
                    surface.dot(&perp(near.normal)),
                    mu,
                    dt,
                );
            }
        }
        self.pairs = pairs;
    }

    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        bodies: &Bodies,
        i: u32,
        j: u32,
        key: u64,
        normal: Vec2,
        bias_n: f64,
        bias_t: f64,
        mu: f64,
        dt: f64,
    ) {
        let (a, b) = (i as usize, j as usize);
        // W_nn = 1/m_i + 1/m_j; W_tt adds r²/I per grain (eqs. 1–2 of the seed, per-grain a).
        let wnn = bodies.inv_mass[a] + bodies.inv_mass[b];
        let wtt = wnn
            + bodies.radius[a] * bodies.radius[a] * bodies.inv_inertia[a]
            + bodies.radius[b] * bodies.radius[b] * bodies.inv_inertia[b];
        self.i.push(i);
        self.j.push(j);
        self.key.push(key);
        self.normal.push(normal);
        self.bias_n.push(-bias_n);
        self.bias_t.push(bias_t);
        self.inv_wnn.push(1.0 / wnn);
        self.inv_wtt.push(1.0 / wtt);
        self.wnn_dt.push(wnn * dt);
        self.wtt_dt.push(wtt * dt);
        self.mu.push(mu);
        self.normal_impulse.push(0.0);
        self.tangent_impulse.push(0.0);
    }
}
