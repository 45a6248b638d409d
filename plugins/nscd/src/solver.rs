//! Gauss–Seidel on the contact impulses over a worklist (the seed's Algorithm 1), each
//! update derived from the impulse equations rather than transcribed:
//!
//! with u the velocity of j's contact point relative to i's,
//!   u_n = (v_j − v_i)·n,  u_t = (v_j − v_i)·t − ω_i r_i − ω_j r_j,  t = ẑ × n,
//! an impulse P = p_n n + p_t t on j (−P on i) changes them by
//!   Δu_n = W_nn Δp_n,  W_nn = 1/m_i + 1/m_j                             (seed eq. 1)
//!   Δu_t = W_tt Δp_t,  W_tt = W_nn + r_i²/I_i + r_j²/I_j = Σ (1 + 1/a)/m   (seed eq. 2)
//! Non-penetration at the end of the step, gap + dt u_n ≥ g*, complementary to p_n ≥ 0,
//! with g* = clamp(gap, −s, 0) the target gap of the slop s (`contacts::slop`):
//!   p_n ← max(0, p_n − (u_n + (gap − g*)/dt) / W_nn).
//! Coulomb: p_t ← proj_[−μ p_n, μ p_n](p_t − u_t / W_tt), relaxed by ω.
//! The sliding impulse is μ p_n (the printed algorithm clamps a velocity to μ δv_n), and
//! ω_i changes by −r_i Δp_t / I_i (the printed one divides by r_j).
//!
//! The worklist (`worklist.rs`): a contact is solved again while an update of a contact
//! it shares a grain with corrected the relative displacement by more than the
//! tolerance. Sweeps visit the listed contacts in the set's order, bottom row first
//! (`contact.nscd.sweeps`: or alternately top row first, symmetric Gauss–Seidel), which
//! is deterministic and cache friendly.

mod convergence;
mod polishing;
mod state;

use sablier_framework::model::{Grains, perp};
use sablier_framework::plugin::Unconverged;
use sablier_framework::{ContactProblem, ContactReport, ContactSolver};

use crate::block::BlockSolve;
use crate::contacts::{Contact, ContactSet, Scene, SolverBody, load_bodies, store_bodies, wall_of};
use crate::counters::{self, Counters};
use crate::newton::NewtonSolve;
use crate::params::{Convergence, NscdSettings, Polish, QUIET_DISPLACEMENT, Sweeps};
use crate::polish::ActiveSetSolve;
use crate::progress::Progress;
use crate::stuck::Stuck;
use crate::warm::WarmStart;
use crate::worklist::{WORD, Worklist};

/// Sweeps allowed per equivalent sweep of the cap. A few dozen contacts of a deep bed
/// converging at a few dozen updates a sweep finish within 3.3 times the cap's sweeps
/// (a settling bed of 1000 grains); a stalled cluster of a flowing bed does not finish
/// at 100 times, and each of its sweeps is short. 4 against 2: the dropped block of 2000
/// grains took 10 % fewer updates (2 % rejected, against 25 %), drums at Fr 0.8 and 2
/// 25–32 % more.
const SWEEPS_PER_CAP: u32 = 4;

/// The longest wait between polishes, in polish intervals.
const MAX_POLISH_BACKOFF: u32 = 16;

pub struct Nscd {
    settings: NscdSettings,
    set: ContactSet,
    bodies: Vec<SolverBody>,
    /// The bodies' velocities before any impulse of this step (kept only when the
    /// polish is on).
    free_bodies: Vec<SolverBody>,
    active_set: ActiveSetSolve,
    newton: NewtonSolve,
    /// The last polish was the Newton solve's, after the active-set solve had failed:
    /// the next polish goes to the Newton solve at once (a resting hyperstatic bed,
    /// where the active-set solve fails on every step).
    newton_first: bool,
    /// Sweeps between polishes: the interval, doubled by each failed polish up to
    /// `MAX_POLISH_BACKOFF` intervals, reset by a success, across steps. Where the
    /// active set keeps changing (a flowing bed) failed polishes stay a small share of
    /// the sweeps; where it settles they come back at once.
    polish_wait: u32,
    /// Solves whose result is the polish's (accepted by the verification).
    polished_solves: u64,
    /// `always`: converged steps left before the next polish of a converged solve,
    /// backed off in the same way.
    steps_to_polish: u32,
    worklist: Worklist,
    last_correction: Vec<f64>,
    /// Bodies whose velocity may have changed since the last `verify`: a contact between
    /// two others keeps the residual that verification found.
    moved: Vec<bool>,
    warm: WarmStart,
    block: BlockSolve,
    counters: Counters,
    stuck: Stuck,
}

/// Applies the impulse change (Δp_n, Δp_t) of `c` to its two bodies. The normal part is
/// applied first: Δp_n is known before Δp_t, whose Coulomb bound waits on it, so in a
/// chain of updates that share a body the last operations after Δp_t are few.
#[inline(always)]
pub(crate) fn apply(bodies: &mut [SolverBody], c: &Contact, dpn: f64, dpt: f64) {
    let (normal, tangent) = (c.normal, perp(c.normal));
    let (i, j) = (c.i as usize, c.j as usize);
    let bi = &mut bodies[i];
    let (normal_i, tangent_i) = (bi.inv_mass * normal, bi.inv_mass * tangent);
    bi.velocity = bi.velocity - dpn * normal_i - dpt * tangent_i;
    bi.omega -= bi.radius_inv_inertia * dpt;
    let bj = &mut bodies[j];
    let (normal_j, tangent_j) = (bj.inv_mass * normal, bj.inv_mass * tangent);
    bj.velocity = bj.velocity + dpn * normal_j + dpt * tangent_j;
    bj.omega -= bj.radius_inv_inertia * dpt;
}

/// Applies every contact's whole impulse to its bodies.
pub(crate) fn apply_impulses(bodies: &mut [SolverBody], contacts: &[Contact]) {
    for c in contacts {
        if c.normal_impulse != 0.0 || c.tangent_impulse != 0.0 {
            apply(bodies, c, c.normal_impulse, c.tangent_impulse);
        }
    }
}

/// The relative velocity (u_n, u_t) of `c`'s contact point, the wall's surface
/// velocity included.
#[inline(always)]
pub(crate) fn contact_velocity(bodies: &[SolverBody], c: &Contact) -> (f64, f64) {
    let (bi, bj) = (&bodies[c.i as usize], &bodies[c.j as usize]);
    let relative = bj.velocity - bi.velocity;
    let u_n = relative.dot(&c.normal);
    let u_t =
        relative.dot(&perp(c.normal)) - bi.omega * bi.radius - bj.omega * bj.radius + c.bias_t;
    (u_n, u_t)
}

/// The local solution of `c` given the current body velocities: the impulse changes
/// (Δp_n, Δp_t) that satisfy its constraint and Coulomb's law, others held fixed.
///
/// The terms are grouped so that what depends only on the contact (its impulses, biases
/// and scaled directions) is computed apart from the body velocities: in a chain of
/// updates that share a body, only the velocity terms wait on the previous update.
///   p_n ← max(0, (p_n + b_n / W_nn) − (v_j − v_i)·(n / W_nn))
///   p_t ← proj(p_t − b_t / W_tt − (v_j − v_i)·(t / W_tt) + (ω_i r_i + ω_j r_j) / W_tt)
#[inline(always)]
pub(crate) fn local_solve(
    bodies: &[SolverBody],
    c: &Contact,
    relaxation: f64,
    frictionless: bool,
) -> (f64, f64) {
    let (bi, bj) = (&bodies[c.i as usize], &bodies[c.j as usize]);
    let relative = bj.velocity - bi.velocity;
    let normal_trial = c.normal_impulse + c.bias_n * c.inv_wnn;
    let pn = (normal_trial - relative.dot(&(c.inv_wnn * c.normal))).max(0.0);
    let dpn = pn - c.normal_impulse;
    if frictionless {
        return (dpn, 0.0);
    }
    let pt_old = c.tangent_impulse;
    let tangent_trial = pt_old - c.bias_t * c.inv_wtt;
    let spin = (bi.omega * bi.radius + bj.omega * bj.radius) * c.inv_wtt;
    let sliding = relative.dot(&(c.inv_wtt * perp(c.normal)));
    let bound = c.mu * pn;
    let projected = (tangent_trial - sliding + spin).clamp(-bound, bound);
    if relaxation == 1.0 {
        return (dpn, projected - pt_old);
    }
    let pt = (pt_old + relaxation * (projected - pt_old)).clamp(-bound, bound);
    (dpn, pt - pt_old)
}

/// The relative displacement over the step (m) that an impulse change corrects; where
/// the normal impulse must grow (Δp_n > 0), the overlap the step would end with: the
/// violation plus the slop the contact keeps (`Contact::slack`).
#[inline(always)]
pub(crate) fn correction(c: &Contact, dpn: f64, dpt: f64) -> f64 {
    let kept = if dpn > 0.0 { c.slack } else { 0.0 };
    (dpn.abs() * c.wnn_dt + kept).max(dpt.abs() * c.wtt_dt)
}

/// One local solve of `c`, applied; returns the relative displacement it corrected (m).
#[inline(always)]
fn update(bodies: &mut [SolverBody], c: &mut Contact, relaxation: f64, frictionless: bool) -> f64 {
    let (dpn, dpt) = local_solve(bodies, c, relaxation, frictionless);
    c.normal_impulse += dpn;
    c.tangent_impulse += dpt;
    apply(bodies, c, dpn, dpt);
    correction(c, dpn, dpt)
}

impl Nscd {
    pub fn new(settings: NscdSettings) -> Self {
        Nscd {
            settings,
            set: ContactSet::default(),
            bodies: Vec::new(),
            free_bodies: Vec::new(),
            active_set: ActiveSetSolve::default(),
            newton: NewtonSolve::default(),
            newton_first: false,
            polish_wait: settings.polish_interval,
            steps_to_polish: 0,
            polished_solves: 0,
            worklist: Worklist::default(),
            last_correction: Vec::new(),
            moved: Vec::new(),
            warm: WarmStart::default(),
            block: BlockSolve::default(),
            counters: Counters::default(),
            stuck: Stuck::default(),
        }
    }

    /// Lists every near contact: all, or with `far_gap` those that start the solve with
    /// an impulse or whose gap at the end of the step, at the velocities the solve starts
    /// from, is at most `far_gap`.
    fn build_worklist(&mut self, dt: f64) {
        let (contacts, bodies) = (&self.set.contacts, &self.bodies);
        let far_gap = self.settings.far_gap;
        let near = |k: usize| {
            let c = &contacts[k];
            let far = || {
                c.normal_impulse == 0.0
                    && c.tangent_impulse == 0.0
                    && (contact_velocity(bodies, c).0 - c.bias_n) * dt > far_gap
            };
            far_gap == f64::INFINITY || !far()
        };
        self.worklist.build(contacts, bodies.len(), near);
    }

    /// Sweeps until no contact is listed or the iteration cap, in equivalent sweeps (its
    /// updates over the contacts), is spent, or `SWEEPS_PER_CAP` times as many sweeps;
    /// returns the number of updates and whether it converged. (A cap of as many sweeps
    /// gave up where a few dozen contacts of a deep bed were converging slowly at a few
    /// dozen updates a sweep, and the retry at dt/2 cost more than finishing.)
    fn iterate(&mut self, frictionless: bool, dt: f64) -> (u64, bool) {
        self.build_worklist(dt);
        let budget = u64::from(self.settings.max_iterations) * self.set.len() as u64;
        let mut updates = 0u64;
        let mut next_polish = self.polish_wait;
        self.steps_to_polish = self.steps_to_polish.saturating_sub(1);
        let mut sweep = 0u32;
        let sweep_cap = self.settings.max_iterations.saturating_mul(SWEEPS_PER_CAP);
        let (mut progress, mut plateau) = (Progress::new(), Progress::plateau());
        let mut plateaued = false;
        while updates < budget && sweep < sweep_cap {
            let backward = self.settings.sweeps == Sweeps::Symmetric && sweep % 2 == 1;
            let (largest, swept) = if backward {
                self.sweep::<false>(frictionless)
            } else {
                self.sweep::<true>(frictionless)
            };
            updates += swept;
            sweep += 1;
            let any = largest > self.settings.tolerance;
            if progress.stalled(largest) && any {
                let tolerance = self.settings.tolerance;
                let (contacts, bodies) = (&mut self.set.contacts, &mut self.bodies);
                let (worklist, moved) = (&mut self.worklist, &mut self.moved);
                self.block
                    .solve_wedged(worklist, contacts, bodies, moved, tolerance, frictionless);
            }
            plateaued |= any && plateau.stalled(largest);
            let due = sweep == next_polish;
            let polish = match self.settings.polish {
                Polish::Off => false,
                Polish::Stalled => any && due,
                Polish::Always => (!any && self.steps_to_polish == 0) || (any && due),
                Polish::Auto => !any && self.steps_to_polish == 0 && self.quiet(dt),
            };
            if polish {
                let newton = self.settings.newton && !any && self.quiet(dt);
                let solved = self.polish(frictionless, newton);
                self.record_polish(solved);
                if solved || (!any && self.converged_at_empty_worklist(frictionless)) {
                    return (updates, true);
                }
                if due {
                    next_polish = next_polish.saturating_add(self.polish_wait);
                }
                // Whatever the bodies now hold, every contact is solved again from it.
                self.worklist.list_all();
            } else if !any && self.converged_at_empty_worklist(frictionless) {
                return (updates, true);
            }
        }
        // The last resort before the step is given up: Gauss–Seidel's active set is
        // often right where its impulses still converge slowly (a deep chain), and
        // otherwise the Newton solve may finish it (a sheared drum's network).
        match updates >= budget {
            true => self.counters.spent_budget += 1,
            false => self.counters.spent_sweeps += 1,
        }
        let listed = self.worklist.listed_contacts();
        self.stuck.capture(listed, sweep, plateaued);
        let solved = self.settings.polish == Polish::Auto && self.polish_at_cap(frictionless);
        self.polished_solves += solved as u64;
        self.counters.polished_at_cap += solved as u64;
        (updates, solved)
    }

    /// Solves listed contact `k`; returns its correction (m). If that exceeded the
    /// tolerance, every contact of its grains is listed again (itself included, for the
    /// next sweep).
    #[inline(always)]
    fn solve_listed(&mut self, k: usize, frictionless: bool) -> f64 {
        self.worklist.unlist(k);
        let c = &mut self.set.contacts[k];
        let (i, j) = (c.i as usize, c.j as usize);
        let correction = update(&mut self.bodies, c, self.settings.relaxation, frictionless);
        self.moved[i] = true;
        self.moved[j] = true;
        self.last_correction[k] = correction;
        let corrected = correction > self.settings.tolerance;
        self.worklist.relist_neighbours(k, i, j, corrected);
        correction
    }

    /// One sweep over the listed contacts in the set's order (bottom row first if
    /// `FORWARD`, else top row first); returns the largest correction and the number of
    /// updates. Each word of the worklist is read once and
    /// its contacts solved from that copy, so which contact comes next does not wait on
    /// the relisting; the word is read again when the copy runs out, for contacts
    /// relisted ahead of the sweep.
    fn sweep<const FORWARD: bool>(&mut self, frictionless: bool) -> (f64, u64) {
        let (mut largest, mut updates) = (0.0f64, 0);
        let words = self.worklist.words();
        for step in 0..words {
            let word = if FORWARD { step } else { words - 1 - step };
            let mut pending = self.worklist.word(word);
            while pending != 0 {
                let bit = if FORWARD {
                    pending.trailing_zeros()
                } else {
                    WORD as u32 - 1 - pending.leading_zeros()
                };
                pending &= !(1 << bit);
                largest = largest.max(self.solve_listed(word * WORD + bit as usize, frictionless));
                updates += 1;
                if pending == 0 {
                    // The bits after `bit` in the sweep's direction.
                    let ahead = if FORWARD {
                        u64::MAX.checked_shl(bit + 1).unwrap_or(0)
                    } else {
                        (1 << bit) - 1
                    };
                    pending = self.worklist.word(word) & ahead;
                }
            }
        }
        (largest, updates)
    }

    /// No grain moves, or turns its rim, by more than `QUIET_DISPLACEMENT` tolerances
    /// over the step at the current velocities.
    fn quiet(&self, dt: f64) -> bool {
        let limit = QUIET_DISPLACEMENT * self.settings.tolerance / dt;
        let grains = &self.bodies[..self.bodies.len() - 1];
        grains
            .iter()
            .all(|b| b.velocity.norm() <= limit && (b.omega * b.radius).abs() <= limit)
    }

    /// Solves so far whose impulses are the active-set solve's.
    pub fn polished_solves(&self) -> u64 {
        self.polished_solves
    }

    fn finish(&self, grains: &mut Grains, report: &mut ContactReport) {
        store_bodies(&self.bodies, grains);
        for (c, &key) in self.set.contacts.iter().zip(&self.set.key) {
            if c.normal_impulse <= 0.0 {
                continue;
            }
            report.active_contacts += 1;
            report.contacts_per_grain[c.i as usize] += 1;
            match wall_of(key) {
                Some(wall) => {
                    report.wall_impulse[wall] +=
                        c.normal_impulse * c.normal + c.tangent_impulse * perp(c.normal)
                }
                None => report.contacts_per_grain[c.j as usize] += 1,
            }
        }
    }
}

impl ContactSolver for Nscd {
    fn solve(&mut self, problem: ContactProblem<'_>, report: &mut ContactReport) {
        let grains = problem.grains;
        report.reset(grains.len(), problem.walls.len());
        report.tolerance = Some(self.settings.tolerance);
        load_bodies(grains, &mut self.bodies);
        if self.settings.polish != Polish::Off {
            self.free_bodies.clone_from(&self.bodies);
        }
        let scene = Scene {
            grains,
            walls: problem.walls,
            materials: problem.materials,
            dt: problem.dt,
            tolerance: self.settings.tolerance,
        };
        self.set
            .detect(&scene, &self.bodies, problem.alert_distance);
        let count = self.set.len();
        report.contacts = count;
        self.stuck.clear();
        if count > 0 {
            self.warm
                .load(&mut self.set, problem.dt, self.settings.warm_start);
            apply_impulses(&mut self.bodies, &self.set.contacts);
            self.last_correction.clear();
            self.last_correction.resize(count, f64::INFINITY);
            self.moved.clear();
            self.moved.resize(self.bodies.len(), true);
            let frictionless = problem.materials.frictionless();
            let (updates, converged) = self.iterate(frictionless, problem.dt);
            if self.settings.convergence == Convergence::Local || !converged {
                // The honest residual at the final velocities, whatever stopped the loop
                // (contacts left out of the sweeps included).
                self.verify(frictionless);
            }
            if !converged {
                self.stuck
                    .name(&self.set, &self.last_correction, problem.walls);
            }
            report.updates = updates;
            report.iterations = updates as f64 / count as f64;
            report.residual = Some(self.last_correction.iter().copied().fold(0.0, f64::max));
            report.converged = converged;
            self.counters.solves += 1;
            let near = counters::NEAR * self.settings.tolerance;
            self.counters.unconverged_near += (!converged && report.residual <= Some(near)) as u64;
        }
        self.finish(grains, report);
        // Kept for a retry even without warm start.
        self.warm.store(&self.set, problem.dt, grains.len());
    }

    fn counters(&self) -> Vec<(&'static str, u64)> {
        let ls = &self.active_set.least_squares_solve;
        self.counters.named(counters::Work {
            lu_factorisations: self.active_set.lu_factorisations,
            newton_iterations: self.newton.iterations,
            ldlt_factorisations: ls.factorisations,
            ldlt_analyses: ls.analyses,
        })
    }

    fn unconverged(&self) -> Option<Unconverged> {
        self.stuck.unconverged()
    }

    fn reject_step(&mut self) {
        self.warm.reject();
    }

    fn save_state(&self) -> Option<Vec<u8>> {
        Some(self.encode_state())
    }

    fn load_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.decode_state(bytes)
    }
}
