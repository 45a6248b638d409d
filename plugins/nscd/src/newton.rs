//! A globalised semismooth Newton solve of the exact Coulomb contact problem, for the
//! quiet converged steps where the active-set solve's state switches cycle (a resting,
//! hyperstatic, frictional bed).
//!
//! With ρ_n = 1/W_nn, ρ_t = 1/W_tt and u = u_free + W p, the Alart–Curnier function
//! (Alart & Curnier 1991; Acary, Brémond & Huber 2018, §3) is, per contact,
//!   z_n = p_n − ρ_n (u_n − b_n),   F_n = p_n − max(0, z_n),
//!   z_t = p_t − ρ_t u_t,           F_t = p_t − proj_[−μ max(0, z_n), μ max(0, z_n)](z_t),
//! whose zeros are the solutions of the contact laws, and whose F is exactly the impulse
//! change of Gauss–Seidel's local solve (−F = `local_solve` at the current velocities).
//! A generalised Jacobian of F follows from the sign of z at the current impulses:
//!   z_n ≤ 0:           open,  Newton sets p = 0;
//!   |z_t| ≤ μ z_n:      stick, ρ W Δp = −F on both rows;
//!   z_t = ±(> μ z_n):   slide, ρ_n W_n Δp = −F_n and p_t + Δp_t = ±μ (p_n + Δp_n);
//! which is the active-set system of `polish.rs` with these states. Its least-squares
//! solution (a Levenberg–Marquardt step, `least_squares.rs`) gives the Newton point: a
//! hyperstatic packing's system is singular, and may be inconsistent. Globalisation (Acary et al. 2018, §5.2): a
//! backtracking Armijo line search on the merit ψ = Σ (|F_n| W_nn dt)² + (|F_t| W_tt dt)²
//! (the squared displacements that the verification measures), and where no step
//! decreases ψ, a proximal shift λ diag(AᵀA) on the least-squares problem, grown tenfold until one does
//! and shrunk after each accepted step. The Newton direction is a descent direction of
//! ψ for any diagonal weighting, so the line search only fails near a kink of F or
//! where the shifted system of a singular W is inconsistent.

use crate::contacts::{Contact, SolverBody};
use crate::polish::{ActiveSetSolve, State, clamp_to_laws, closed, reload};
use crate::solver::{contact_velocity, local_solve};

/// Newton iterations allowed per solve.
const MAX_NEWTON: usize = 6;

/// The solve stops once no contact's local correction exceeds this fraction of the
/// tolerance: round-off, so that a column at rest keeps its floor force to 1e-9 (a
/// target of 1e-4 left the polished column of 100 2.5e-7 off), and a step warm-started
/// from such a solve needs none.
const TARGET_FRACTION: f64 = 1e-10;

/// Armijo's sufficient decrease σ: ψ(p + α d) ≤ (1 − 2 σ α) ψ(p).
const ARMIJO: f64 = 1e-4;

/// The shortest step of the line search.
const MIN_STEP: f64 = 1.0 / 256.0;

/// A full Newton step that leaves more than this share of ψ, with every correction
/// below `FLOOR_FRACTION` of the tolerance, has reached round-off: at rest in
/// `cases/box_pile.toml` steps from 5e-17 m kept 0.9996 of ψ at 3.4e-17 m (10⁻¹⁰ of
/// the tolerance is 1e-17 m there), and each further iteration was a wasted
/// factorisation.
const STAGNATION: f64 = 0.5;
const FLOOR_FRACTION: f64 = 1e-6;

/// A step whose corrections are within this factor of the last floor reached is solved.
const FLOOR_MARGIN: f64 = 4.0;

/// The solve gives up after `MAX_DAMPED` iterations running whose step was at most
/// `DAMPED` or failed: there the Newton direction is far from the solution's (a
/// flowing or rearranging bed). In `cases/settled_bed.toml` (2 s) every failed solve
/// began with such steps, and of 176 successful solves one began with one (1/128, then
/// 1/8); in the 500-grain `drop_block.toml` all 24 solves failed after 6 such steps.
const DAMPED: f64 = 1.0 / 32.0;
const MAX_DAMPED: usize = 2;

/// The solve also gives up when its first `MAX_DAMPED` steps were all at most
/// `DAMPED_FROM_START`: in the 500-grain `drop_block.toml` at rest every solve failed
/// (24 of 24, 4.6 iterations each) and most began so; of the 1100 successful solves of
/// `settled_bed.toml` (3 s, both densities) and `large_dt.toml`, none did.
const DAMPED_FROM_START: f64 = 1.0 / 16.0;

/// The first proximal shift (relative to diag W), and the largest before giving up.
const PROXIMAL_START: f64 = 1e-6;
const PROXIMAL_MAX: f64 = 1e2;

/// Workspace of the Newton solve, kept between steps.
#[derive(Default)]
pub struct NewtonSolve {
    /// The impulses at the current iterate, and at the Newton point.
    start: Vec<(f64, f64)>,
    full: Vec<(f64, f64)>,
    /// Newton iterations (one sparse factorisation each) over all solves.
    pub iterations: u64,
    /// The round-off floor (m) at which the last stagnating solve stopped; 0 if none.
    pub floor: f64,
}

/// ψ and the largest local correction (m) at the current velocities.
fn merit(contacts: &[Contact], bodies: &[SolverBody], frictionless: bool) -> (f64, f64) {
    let (mut sum, mut largest) = (0.0, 0.0f64);
    for c in contacts {
        let (dpn, dpt) = local_solve(bodies, c, 1.0, frictionless);
        let (a, b) = (dpn.abs() * c.wnn_dt, dpt.abs() * c.wtt_dt);
        sum += a * a + b * b;
        largest = largest.max(a).max(b);
    }
    (sum, largest)
}

fn impulses(contacts: &[Contact], into: &mut Vec<(f64, f64)>) {
    into.clear();
    into.extend(
        contacts
            .iter()
            .map(|c| (c.normal_impulse, c.tangent_impulse)),
    );
}

/// Sets the impulses to start + step (full − start).
fn set_between(contacts: &mut [Contact], start: &[(f64, f64)], full: &[(f64, f64)], step: f64) {
    for ((c, &(n0, t0)), &(n1, t1)) in contacts.iter_mut().zip(start).zip(full) {
        c.normal_impulse = n0 + step * (n1 - n0);
        c.tangent_impulse = t0 + step * (t1 - t0);
    }
}

/// The states of F's generalised Jacobian at the current impulses (module doc).
fn newton_states(
    state: &mut Vec<State>,
    contacts: &[Contact],
    bodies: &[SolverBody],
    frictionless: bool,
) {
    state.clear();
    state.extend(contacts.iter().map(|c| {
        let (u_n, u_t) = contact_velocity(bodies, c);
        let z_n = c.normal_impulse + (c.bias_n - u_n) * c.inv_wnn;
        if z_n <= 0.0 {
            return State::Open;
        }
        let closed = closed(c, frictionless);
        if closed == State::Closed {
            return closed;
        }
        let z_t = c.tangent_impulse - u_t * c.inv_wtt;
        match z_t.abs() <= c.mu * z_n {
            true => State::Stick,
            false => State::Slide(z_t.signum()),
        }
    }));
}

impl NewtonSolve {
    /// True if no local correction at the current velocities exceeds the Newton
    /// solve's target: a step warm-started from an exact solve at rest needs none.
    pub fn already_solved(
        &self,
        contacts: &[Contact],
        bodies: &[SolverBody],
        tolerance: f64,
        frictionless: bool,
    ) -> bool {
        merit(contacts, bodies, frictionless).1 <= self.target(tolerance)
    }

    /// The largest correction (m) a solve stops at: `TARGET_FRACTION` of the tolerance,
    /// or near the round-off floor last reached where that is larger.
    fn target(&self, tolerance: f64) -> f64 {
        (TARGET_FRACTION * tolerance).max(FLOOR_MARGIN * self.floor)
    }

    /// Solves the step's contact problem from the impulses `contacts` hold (and the
    /// velocities `bodies` hold with them). True: no local correction exceeds
    /// `tolerance`, and the contacts and `bodies` hold the solution. False: both are as
    /// they were.
    pub fn solve(
        &mut self,
        active: &mut ActiveSetSolve,
        contacts: &mut [Contact],
        bodies: &mut [SolverBody],
        free: &[SolverBody],
        tolerance: f64,
        frictionless: bool,
    ) -> bool {
        impulses(contacts, &mut active.saved);
        reload(contacts, bodies, free);
        let (mut psi, mut largest) = merit(contacts, bodies, frictionless);
        active.list_sides(contacts, bodies.len() - 1);
        active.proximal = 0.0;
        active.least_squares = true;
        let (mut damped, mut from_start) = (0, true);
        for iteration in 0..MAX_NEWTON {
            if largest <= self.target(tolerance) {
                break;
            }
            self.iterations += 1;
            impulses(contacts, &mut self.start);
            newton_states(&mut active.state, contacts, bodies, frictionless);
            let solved = active.solve_guess(contacts, bodies, free);
            let mut accepted = None;
            if solved {
                impulses(contacts, &mut self.full);
                accepted = self.line_search(contacts, bodies, free, psi, frictionless);
            }
            let step = accepted.map_or(0.0, |(_, _, step)| step);
            damped = if step <= DAMPED { damped + 1 } else { 0 };
            from_start &= step <= DAMPED_FROM_START;
            let hopeless = from_start && iteration + 1 >= MAX_DAMPED;
            let go_on = match accepted {
                Some((p, l, step)) => {
                    self.accept(active, (&mut psi, &mut largest), (p, l, step), tolerance)
                }
                None => {
                    set_between(contacts, &self.start, &self.start, 0.0);
                    reload(contacts, bodies, free);
                    active.proximal = (10.0 * active.proximal).max(PROXIMAL_START);
                    largest > tolerance && active.proximal <= PROXIMAL_MAX
                }
            };
            if !go_on || damped >= MAX_DAMPED || hopeless {
                break;
            }
        }
        active.proximal = 0.0;
        active.least_squares = false;
        clamp_to_laws(contacts);
        reload(contacts, bodies, free);
        if merit(contacts, bodies, frictionless).1 <= tolerance {
            return true;
        }
        active.restore(contacts, bodies, free);
        false
    }

    /// Takes an accepted step's merit ψ and largest correction; false at the round-off
    /// floor, where the solve stops. The proximal shift shrinks after each step.
    fn accept(
        &mut self,
        active: &mut ActiveSetSolve,
        (psi, largest): (&mut f64, &mut f64),
        (p, l, step): (f64, f64, f64),
        tolerance: f64,
    ) -> bool {
        let stagnated = step == 1.0 && p > STAGNATION * *psi;
        (*psi, *largest) = (p, l);
        if stagnated && l <= FLOOR_FRACTION * tolerance {
            self.floor = l;
            return false;
        }
        active.proximal = if active.proximal > PROXIMAL_START {
            0.1 * active.proximal
        } else {
            0.0
        };
        true
    }

    /// Backtracks from the Newton point towards the current iterate; the merit, the
    /// largest correction and the length of the step accepted, which the contacts then
    /// hold.
    fn line_search(
        &self,
        contacts: &mut [Contact],
        bodies: &mut [SolverBody],
        free: &[SolverBody],
        psi: f64,
        frictionless: bool,
    ) -> Option<(f64, f64, f64)> {
        let mut step = 1.0;
        while step >= MIN_STEP {
            set_between(contacts, &self.start, &self.full, step);
            reload(contacts, bodies, free);
            let (trial, largest) = merit(contacts, bodies, frictionless);
            if trial <= (1.0 - 2.0 * ARMIJO * step) * psi {
                return Some((trial, largest, step));
            }
            step *= 0.5;
        }
        None
    }
}
