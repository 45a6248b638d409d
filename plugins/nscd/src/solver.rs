//! Worklist Gauss–Seidel on the contact impulses (the seed's Algorithm 1), each update
//! derived from the impulse equations rather than transcribed:
//!
//! with u = velocity of j's contact point relative to i's,
//!   u_n = (v_j − v_i)·n,  u_t = (v_j − v_i)·t − ω_i r_i − ω_j r_j,  t = ẑ × n,
//! an impulse P = p_n n + p_t t on j (−P on i) changes them by
//!   Δu_n = W_nn Δp_n,  W_nn = 1/m_i + 1/m_j                           (seed eq. 1)
//!   Δu_t = W_tt Δp_t,  W_tt = W_nn + r_i²/I_i + r_j²/I_j = Σ (1 + 1/a)/m  (seed eq. 2)
//! Non-penetration at the end of the step, gap + dt u_n ≥ 0, with p_n ≥ 0 complementary:
//!   p_n ← max(0, p_n − (u_n + gap/dt) / W_nn).
//! Coulomb: p_t ← proj_[−μ p_n, μ p_n](p_t − u_t / W_tt), relaxed by ω.
//! The sliding impulse is μ p_n (not μ δv_n in velocity), and ω_i changes by
//! −r_i Δp_t / I_i (r_i, not r_j): the two slips of the printed algorithm.

use std::collections::VecDeque;

use sablier_framework::{ContactProblem, ContactReport, ContactSolver};

use crate::contacts::{Bodies, ContactSet, WALL_FLAG};
use crate::params::NscdSettings;
use crate::warm::WarmStart;

pub struct Nscd {
    settings: NscdSettings,
    contacts: ContactSet,
    bodies: Bodies,
    /// CSR adjacency: contacts of each grain.
    adjacency_start: Vec<u32>,
    adjacency: Vec<u32>,
    queue: VecDeque<u32>,
    queued: Vec<bool>,
    last_correction: Vec<f64>,
    warm: WarmStart,
}

impl Nscd {
    pub fn new(settings: NscdSettings) -> Self {
        Nscd {
            settings,
            contacts: ContactSet::default(),
            bodies: Bodies::default(),
            adjacency_start: Vec::new(),
            adjacency: Vec::new(),
            queue: VecDeque::new(),
            queued: Vec::new(),
            last_correction: Vec::new(),
            warm: WarmStart::default(),
        }
    }

    fn build_adjacency(&mut self, grains: usize) {
        let c = &self.contacts;
        self.adjacency_start.clear();
        self.adjacency_start.resize(grains + 2, 0);
        for k in 0..c.len() {
            self.adjacency_start[c.i[k] as usize + 1] += 1;
            self.adjacency_start[c.j[k] as usize + 1] += 1;
        }
        for g in 0..=grains {
            self.adjacency_start[g + 1] += self.adjacency_start[g];
        }
        self.adjacency.clear();
        self.adjacency.resize(2 * c.len(), 0);
        let mut fill: Vec<u32> = self.adjacency_start.clone();
        for k in 0..c.len() {
            for body in [c.i[k], c.j[k]] {
                let slot = &mut fill[body as usize];
                self.adjacency[*slot as usize] = k as u32;
                *slot += 1;
            }
        }
    }

    /// Applies impulse changes (Δp_n, Δp_t) of contact `k` to its two bodies.
    #[inline(always)]
    fn apply(bodies: &mut Bodies, contacts: &ContactSet, k: usize, dpn: f64, dpt: f64) {
        let (i, j) = (contacts.i[k] as usize, contacts.j[k] as usize);
        let n = contacts.normal[k];
        let t = sablier_framework::model::perp(n);
        let impulse = dpn * n + dpt * t;
        bodies.velocity[i] -= bodies.inv_mass[i] * impulse;
        bodies.velocity[j] += bodies.inv_mass[j] * impulse;
        bodies.omega[i] -= bodies.radius[i] * bodies.inv_inertia[i] * dpt;
        bodies.omega[j] -= bodies.radius[j] * bodies.inv_inertia[j] * dpt;
    }

    /// One local solve of contact `k`; returns the relative displacement it corrected (m).
    #[inline(always)]
    fn update(&mut self, k: usize, frictionless: bool) -> f64 {
        let c = &mut self.contacts;
        let b = &mut self.bodies;
        let (i, j) = (c.i[k] as usize, c.j[k] as usize);
        let n = c.normal[k];
        let relative = b.velocity[j] - b.velocity[i];
        let u_n = relative.dot(&n);
        let pn_old = c.normal_impulse[k];
        let pn = (pn_old - (u_n - c.bias_n[k]) * c.inv_wnn[k]).max(0.0);
        let dpn = pn - pn_old;
        c.normal_impulse[k] = pn;
        let mut dpt = 0.0;
        if !frictionless {
            let t = sablier_framework::model::perp(n);
            let u_t = relative.dot(&t) - b.omega[i] * b.radius[i] - b.omega[j] * b.radius[j]
                + c.bias_t[k];
            let pt_old = c.tangent_impulse[k];
            let bound = c.mu[k] * pn;
            let projected = (pt_old - u_t * c.inv_wtt[k]).clamp(-bound, bound);
            let pt =
                (pt_old + self.settings.relaxation * (projected - pt_old)).clamp(-bound, bound);
            dpt = pt - pt_old;
            c.tangent_impulse[k] = pt;
        }
        Self::apply(b, c, k, dpn, dpt);
        (dpn.abs() * c.wnn_dt[k]).max(dpt.abs() * c.wtt_dt[k])
    }

    fn enqueue_neighbours(&mut self, k: usize, static_body: u32) {
        for body in [self.contacts.i[k], self.contacts.j[k]] {
            if body == static_body {
                continue;
            }
            let range = self.adjacency_start[body as usize] as usize
                ..self.adjacency_start[body as usize + 1] as usize;
            for a in range {
                let other = self.adjacency[a];
                if !self.queued[other as usize] {
                    self.queued[other as usize] = true;
                    self.queue.push_back(other);
                }
            }
        }
    }
}

impl ContactSolver for Nscd {
    fn solve(&mut self, problem: ContactProblem<'_>, report: &mut ContactReport) {
        let grains = problem.grains;
        report.reset(grains.len(), problem.walls.len());
        report.tolerance = self.settings.tolerance;
        self.bodies.load(grains);
        self.contacts.detect(
            grains,
            problem.walls,
            problem.materials,
            &self.bodies,
            problem.dt,
            problem.alert_distance,
        );
        let count = self.contacts.len();
        report.contacts = count;
        if count == 0 {
            self.warm.store(&self.contacts, problem.dt);
            return;
        }
        self.build_adjacency(grains.len());
        let frictionless = problem.materials.frictionless();
        if self.settings.warm_start {
            self.warm.load(&mut self.contacts, problem.dt);
            for k in 0..count {
                let (pn, pt) = (
                    self.contacts.normal_impulse[k],
                    self.contacts.tangent_impulse[k],
                );
                if pn != 0.0 || pt != 0.0 {
                    Self::apply(&mut self.bodies, &self.contacts, k, pn, pt);
                }
            }
        }
        self.queue.clear();
        self.queue.extend(0..count as u32);
        self.queued.clear();
        self.queued.resize(count, true);
        self.last_correction.clear();
        self.last_correction.resize(count, f64::INFINITY);
        let budget = self.settings.max_iterations as u64 * count as u64;
        let static_body = self.bodies.static_body();
        let mut updates = 0u64;
        while let Some(k) = self.queue.pop_front() {
            let k = k as usize;
            self.queued[k] = false;
            let correction = self.update(k, frictionless);
            self.last_correction[k] = correction;
            updates += 1;
            if correction > self.settings.tolerance {
                self.enqueue_neighbours(k, static_body);
            }
            if updates >= budget {
                break;
            }
        }
        report.updates = updates;
        report.iterations = updates as f64 / count as f64;
        report.residual = self.last_correction.iter().copied().fold(0.0, f64::max);
        report.converged = self.queue.is_empty() && report.residual <= self.settings.tolerance;
        self.finish(grains, report);
        self.warm.store(&self.contacts, problem.dt);
    }

    fn reject_step(&mut self) {
        self.warm.reject();
    }
}

impl Nscd {
    fn finish(&self, grains: &mut sablier_framework::model::Grains, report: &mut ContactReport) {
        self.bodies.store(grains);
        let c = &self.contacts;
        let static_body = self.bodies.static_body();
        for k in 0..c.len() {
            if c.normal_impulse[k] <= 0.0 {
                continue;
            }
            report.active_contacts += 1;
            report.contacts_per_grain[c.i[k] as usize] += 1;
            if c.j[k] == static_body {
                let wall = (c.key[k] & 0xFFFF_FFFF) as usize;
                debug_assert!(c.key[k] & WALL_FLAG != 0);
                let t = sablier_framework::model::perp(c.normal[k]);
                report.wall_impulse[wall] +=
                    c.normal_impulse[k] * c.normal[k] + c.tangent_impulse[k] * t;
            } else {
                report.contacts_per_grain[c.j[k] as usize] += 1;
            }
        }
    }
}
