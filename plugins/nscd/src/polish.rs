//! Exact solve of one step's contact problem on a guessed active set, a primal–dual
//! active-set method (Hintermüller, Ito & Kunisch 2002, the semismooth Newton method
//! of complementarity problems) started from Gauss–Seidel's impulses.
//!
//! With u = u_free + W p (W = H M⁻¹ Hᵀ, the Delassus operator), a guess of each
//! contact's state turns the contact laws into linear equations:
//!   open:   p_n = p_t = 0;
//!   stick:  u_n = b_n,  u_t = 0;
//!   slide:  u_n = b_n,  p_t = s μ p_n  (s = ±1, opposing the slip);
//! solved by one sparse LU. The states are then checked against the laws (open: u_n ≥
//! b_n; closed: p_n ≥ 0; stick: |p_t| ≤ μ p_n; slide: s u_t ≤ 0), the contacts that break
//! them switch, and the solve repeats. Where Gauss–Seidel has found the active set, one
//! solve gives the impulses to round-off, whatever the depth of the chain or the mass
//! ratio that make Gauss–Seidel slow. A dense packing is hyperstatic (W is singular,
//! its impulses are not unique): a diagonal shift of ε W_aa picks one of them, at a
//! velocity error of ε W_aa p_a.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{LuSymbolicParams, NumericLu, factorize_symbolic_lu};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par};
use sablier_framework::model::perp;

use crate::contacts::{Contact, SolverBody};
use crate::least_squares::LeastSquares;
use crate::solver::{apply_impulses, contact_velocity};

/// Relative diagonal shift ε that makes a hyperstatic system solvable. The system is
/// solved for the change Δp from the current impulses, (W + ε D) Δp = b − W p0 with
/// D = diag(W): of the many solutions of a hyperstatic packing it takes the one nearest
/// Gauss–Seidel's (a proximal step), at a velocity error of ε D Δp, far below any
/// tolerance a user sets.
const HYPERSTATIC_SHIFT: f64 = 1e-8;

/// Refinement steps of one solve.
const REFINEMENTS: usize = 2;

/// State switches allowed before the guess is given up.
const MAX_SOLVES: usize = 3;

/// Violations of a law below this fraction of the tolerance (as a displacement over the
/// step) are round-off, not a wrong guess.
const SLACK_FRACTION: f64 = 0.1;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum State {
    Open,
    /// Closed, without friction: the normal impulse is the only unknown.
    Closed,
    /// Closed, the tangential impulse an unknown.
    Stick,
    /// Closed with p_t = sign μ p_n.
    Slide(f64),
}

/// Workspace of the active-set solve, kept between steps.
#[derive(Default)]
pub struct ActiveSetSolve {
    pub(crate) state: Vec<State>,
    /// Index of each contact's normal unknown; its tangential one follows when sticking.
    unknown: Vec<usize>,
    /// (body, contact) for every contact side on a grain, sorted by body.
    sides: Vec<(u32, u32)>,
    triplets: Vec<Triplet<usize, usize, f64>>,
    solution: Vec<f64>,
    pub(crate) saved: Vec<(f64, f64)>,
    /// Proximal shift added to `HYPERSTATIC_SHIFT` by the Newton solve's globalisation.
    pub(crate) proximal: f64,
    /// Solve the least-squares problem of the system instead (`least_squares.rs`).
    pub(crate) least_squares: bool,
    /// The least-squares solve of the system, for the Newton solve.
    pub(crate) least_squares_solve: LeastSquares,
    numeric: NumericLu<usize, f64>,
    /// Numeric LU factorisations over all solves.
    pub(crate) lu_factorisations: u64,
    /// The right-hand side and a refinement step of the last solve.
    rhs: Vec<f64>,
    refinement: Vec<f64>,
    /// D = diag(W) per unknown.
    diagonal: Vec<f64>,
}

impl ActiveSetSolve {
    /// Solves the problem on the active set guessed from the current impulses of
    /// `contacts`, switching states up to `MAX_SOLVES` times. True: the contacts hold
    /// the candidate, `bodies` its velocities, for the caller to verify (and `restore`
    /// if it fails). False (a singular system): both are as they were.
    pub fn solve(
        &mut self,
        contacts: &mut [Contact],
        bodies: &mut [SolverBody],
        free: &[SolverBody],
        tolerance: f64,
        frictionless: bool,
    ) -> bool {
        self.solve_switching(contacts, bodies, free, tolerance, frictionless, MAX_SOLVES)
    }

    /// `solve`, with up to `max_solves` state switches.
    pub fn solve_switching(
        &mut self,
        contacts: &mut [Contact],
        bodies: &mut [SolverBody],
        free: &[SolverBody],
        tolerance: f64,
        frictionless: bool,
        max_solves: usize,
    ) -> bool {
        self.saved.clear();
        self.saved.extend(
            contacts
                .iter()
                .map(|c| (c.normal_impulse, c.tangent_impulse)),
        );
        self.guess_states(contacts, bodies, tolerance, frictionless);
        self.list_sides(contacts, bodies.len() - 1);
        for _ in 0..max_solves {
            if !self.solve_guess(contacts, bodies, free) {
                self.restore(contacts, bodies, free);
                return false;
            }
            if !self.switch_states(contacts, bodies, tolerance, frictionless) {
                break;
            }
        }
        // Consistent states, or the last guess: the caller's verification decides.
        clamp_to_laws(contacts);
        reload(contacts, bodies, free);
        true
    }

    /// Puts back the impulses (and velocities) the last solve started from.
    pub fn restore(
        &self,
        contacts: &mut [Contact],
        bodies: &mut [SolverBody],
        free: &[SolverBody],
    ) {
        for (c, &(pn, pt)) in contacts.iter_mut().zip(&self.saved) {
            c.normal_impulse = pn;
            c.tangent_impulse = pt;
        }
        reload(contacts, bodies, free);
    }

    fn guess_states(
        &mut self,
        contacts: &[Contact],
        bodies: &[SolverBody],
        tolerance: f64,
        frictionless: bool,
    ) {
        self.state.clear();
        self.state.extend(contacts.iter().map(|c| {
            let (u_n, _) = contact_velocity(bodies, c);
            let dt = c.wnn_dt * c.inv_wnn;
            let slack = SLACK_FRACTION * tolerance;
            let closing = (c.bias_n - u_n) * dt > slack;
            // An impulse that moves the contact by less than the slack over the step is
            // round-off left by Gauss–Seidel (1e-16 on a wall it never needed): taking
            // it as closed would add a redundant, singular constraint.
            let carrying = c.normal_impulse * c.wnn_dt > slack;
            if !carrying && !closing {
                State::Open
            } else if closed(c, frictionless) == State::Stick
                && c.tangent_impulse.abs() >= c.mu * c.normal_impulse.max(0.0)
            {
                State::Slide(if c.tangent_impulse < 0.0 { -1.0 } else { 1.0 })
            } else {
                closed(c, frictionless)
            }
        }));
    }

    pub(crate) fn list_sides(&mut self, contacts: &[Contact], static_body: usize) {
        self.sides.clear();
        for (k, c) in contacts.iter().enumerate() {
            self.sides.push((c.i, k as u32));
            if c.j as usize != static_body {
                self.sides.push((c.j, k as u32));
            }
        }
        self.sides.sort_unstable();
    }

    /// Assembles and solves the linear system of the guessed states; sets the contacts'
    /// impulses and the bodies' velocities. False if the system is singular.
    pub(crate) fn solve_guess(
        &mut self,
        contacts: &mut [Contact],
        bodies: &mut [SolverBody],
        free: &[SolverBody],
    ) -> bool {
        let unknowns = self.number_unknowns();
        // The base impulses p0: the current ones, reduced to the guessed states.
        for (c, &state) in contacts.iter_mut().zip(&self.state) {
            match state {
                State::Open => (c.normal_impulse, c.tangent_impulse) = (0.0, 0.0),
                State::Closed => c.tangent_impulse = 0.0,
                State::Stick => {}
                State::Slide(sign) => c.tangent_impulse = sign * c.mu * c.normal_impulse,
            }
        }
        reload(contacts, bodies, free);
        if unknowns == 0 {
            return true;
        }
        self.assemble(contacts, free);
        self.solution.clear();
        self.solution.resize(unknowns, 0.0);
        for (k, c) in contacts.iter().enumerate() {
            let row = self.unknown[k];
            let (u_n, u_t) = contact_velocity(bodies, c);
            match self.state[k] {
                State::Open => {}
                State::Closed | State::Slide(_) => self.solution[row] = c.bias_n - u_n,
                State::Stick => {
                    self.solution[row] = c.bias_n - u_n;
                    self.solution[row + 1] = -u_t;
                }
            }
        }
        if !self.factor_and_solve(unknowns) {
            return false;
        }
        for (k, c) in contacts.iter_mut().enumerate() {
            let row = self.unknown[k];
            match self.state[k] {
                State::Open => {}
                State::Closed => c.normal_impulse += self.solution[row],
                State::Stick => {
                    c.normal_impulse += self.solution[row];
                    c.tangent_impulse += self.solution[row + 1];
                }
                State::Slide(sign) => {
                    c.normal_impulse += self.solution[row];
                    c.tangent_impulse = sign * c.mu * c.normal_impulse;
                }
            }
        }
        reload(contacts, bodies, free);
        true
    }

    fn number_unknowns(&mut self) -> usize {
        self.unknown.clear();
        let mut next = 0;
        for &state in &self.state {
            self.unknown.push(next);
            next += match state {
                State::Open => 0,
                State::Closed | State::Slide(_) => 1,
                State::Stick => 2,
            };
        }
        next
    }
}

/// Sets `bodies` to the free velocities plus every contact's impulse.
pub(crate) fn reload(contacts: &[Contact], bodies: &mut [SolverBody], free: &[SolverBody]) {
    bodies.copy_from_slice(free);
    apply_impulses(bodies, contacts);
}

/// The state of a contact just closed: sticking where it has friction.
pub(crate) fn closed(c: &Contact, frictionless: bool) -> State {
    if frictionless || c.mu == 0.0 {
        State::Closed
    } else {
        State::Stick
    }
}

/// Removes the round-off that may leave an impulse just outside its cone, and the
/// tangential round-off of the sparse LU (1e-42 N s under 3e-2 N s of normal impulse, in
/// a column where nothing pushes sideways): below machine epsilon relative to the
/// normal impulse a double-precision solve resolves nothing, and kept it seeds a
/// sideways motion that an unstable packing (a column of grains) amplifies.
pub(crate) fn clamp_to_laws(contacts: &mut [Contact]) {
    for c in contacts {
        c.normal_impulse = c.normal_impulse.max(0.0);
        let bound = c.mu * c.normal_impulse;
        c.tangent_impulse = c.tangent_impulse.clamp(-bound, bound);
        if c.tangent_impulse.abs() <= f64::EPSILON * c.normal_impulse {
            c.tangent_impulse = 0.0;
        }
    }
}

impl ActiveSetSolve {
    /// The triplets of the guessed states' system: for every grain, W's entries
    /// between each pair of its contact sides, H_a M⁻¹ H_bᵀ restricted to that grain,
    /// with a sliding contact's tangential column folded into its normal one.
    fn assemble(&mut self, contacts: &[Contact], bodies: &[SolverBody]) {
        self.triplets.clear();
        let sides = std::mem::take(&mut self.sides);
        for group in sides.chunk_by(|a, b| a.0 == b.0) {
            let body = group[0].0;
            let grain = &bodies[body as usize];
            for &(_, a) in group {
                for &(_, b) in group {
                    self.add_coupling(contacts, grain, body, a as usize, b as usize);
                }
            }
        }
        self.sides = sides;
        self.diagonal.clear();
        for (k, c) in contacts.iter().enumerate() {
            let (wnn, wtt) = (1.0 / c.inv_wnn, 1.0 / c.inv_wtt);
            match self.state[k] {
                State::Open => {}
                State::Closed | State::Slide(_) => self.diagonal.push(wnn),
                State::Stick => self.diagonal.extend([wnn, wtt]),
            }
        }
    }

    /// Adds W[a·, b·] through `grain` (seed eqs. 1–2 are its diagonal): for the
    /// normal and tangential rows g of H on this grain, m⁻¹ g_lin·g'_lin + I⁻¹ r².
    fn add_coupling(
        &mut self,
        contacts: &[Contact],
        grain: &SolverBody,
        body: u32,
        a: usize,
        b: usize,
    ) {
        let (state_a, state_b) = (self.state[a], self.state[b]);
        if state_a == State::Open || state_b == State::Open {
            return;
        }
        let (ca, cb) = (&contacts[a], &contacts[b]);
        let sign_a = if ca.j == body { 1.0 } else { -1.0 };
        let sign_b = if cb.j == body { 1.0 } else { -1.0 };
        let scale = sign_a * sign_b * grain.inv_mass;
        let (na, ta) = (ca.normal, perp(ca.normal));
        let (nb, tb) = (cb.normal, perp(cb.normal));
        let spin = grain.radius * grain.radius_inv_inertia;
        // W[a α, b β] for α, β ∈ {n, t}.
        let w = [
            [scale * na.dot(&nb), scale * na.dot(&tb)],
            [scale * ta.dot(&nb), scale * ta.dot(&tb) + spin],
        ];
        let (row_a, col_b) = (self.unknown[a], self.unknown[b]);
        let rows: &[(usize, usize)] = match state_a {
            State::Stick => &[(0, row_a), (1, row_a + 1)],
            _ => &[(0, row_a)],
        };
        for &(alpha, row) in rows {
            match state_b {
                State::Open => {}
                State::Closed => self.triplets.push(Triplet::new(row, col_b, w[alpha][0])),
                State::Stick => {
                    self.triplets.push(Triplet::new(row, col_b, w[alpha][0]));
                    self.triplets
                        .push(Triplet::new(row, col_b + 1, w[alpha][1]));
                }
                State::Slide(sign) => {
                    let folded = w[alpha][0] + sign * cb.mu * w[alpha][1];
                    self.triplets.push(Triplet::new(row, col_b, folded));
                }
            }
        }
    }

    /// Factorises the assembled system and solves it in place of `solution`.
    fn factor_and_solve(&mut self, unknowns: usize) -> bool {
        if self.least_squares {
            let shift = HYPERSTATIC_SHIFT + self.proximal;
            let (a, x) = (&self.triplets, &mut self.solution);
            return self.least_squares_solve.solve(a, x, shift, REFINEMENTS);
        }
        let unshifted = self.triplets.len();
        self.rhs.clone_from(&self.solution);
        for (k, &d) in self.diagonal.iter().enumerate() {
            self.triplets
                .push(Triplet::new(k, k, (HYPERSTATIC_SHIFT + self.proximal) * d));
        }
        let Ok(matrix) =
            SparseColMat::<usize, f64>::try_new_from_triplets(unknowns, unknowns, &self.triplets)
        else {
            return false;
        };
        let Ok(symbolic) = factorize_symbolic_lu(matrix.symbolic(), LuSymbolicParams::default())
        else {
            return false;
        };
        let requirement = symbolic
            .factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let Ok(mut scratch) = MemBuffer::try_new(requirement) else {
            return false;
        };
        // faer's numeric factors keep the layout of the last symbolic structure; a
        // polish's structure is new each time.
        self.numeric = NumericLu::new();
        self.lu_factorisations += 1;
        let Ok(lu) = symbolic.factorize_numeric_lu(
            &mut self.numeric,
            matrix.as_ref(),
            Par::Seq,
            MemStack::new(&mut scratch),
            Default::default(),
        ) else {
            return false;
        };
        let mut solve = |x: &mut [f64]| {
            lu.solve_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(x, unknowns, 1),
                Par::Seq,
                MemStack::new(&mut scratch),
            )
        };
        solve(&mut self.solution);
        // Iterative refinement against the unshifted system removes the shift's error
        // where the equations are consistent; it stops where they are not (a
        // hyperstatic packing's overlaps), since there it would only grow the impulses.
        let mut last = f64::INFINITY;
        for _ in 0..REFINEMENTS {
            self.refinement.clone_from(&self.rhs);
            for t in &self.triplets[..unshifted] {
                self.refinement[t.row] -= t.val * self.solution[t.col];
            }
            let size = self.refinement.iter().map(|r| r * r).sum::<f64>();
            // A NaN size fails the test too.
            if size.partial_cmp(&(0.25 * last)) != Some(std::cmp::Ordering::Less) {
                break;
            }
            last = size;
            solve(&mut self.refinement);
            for (x, dx) in self.solution.iter_mut().zip(&self.refinement) {
                *x += dx;
            }
        }
        self.solution.iter().all(|x| x.is_finite())
    }

    /// Switches every contact whose solved state breaks its law by more than the
    /// slack; returns whether any did.
    fn switch_states(
        &mut self,
        contacts: &[Contact],
        bodies: &[SolverBody],
        tolerance: f64,
        frictionless: bool,
    ) -> bool {
        let slack = SLACK_FRACTION * tolerance;
        let mut switched = false;
        for (k, c) in contacts.iter().enumerate() {
            let (u_n, u_t) = contact_velocity(bodies, c);
            let dt = c.wnn_dt * c.inv_wnn;
            let pulls = -c.normal_impulse * c.wnn_dt > slack;
            let next = match self.state[k] {
                State::Open if (c.bias_n - u_n) * dt > slack => closed(c, frictionless),
                State::Closed | State::Stick | State::Slide(_) if pulls => State::Open,
                State::Stick
                    if (c.tangent_impulse.abs() - c.mu * c.normal_impulse) * c.wtt_dt > slack =>
                {
                    State::Slide(c.tangent_impulse.signum())
                }
                State::Slide(sign) if sign * u_t * dt > slack => State::Stick,
                state => state,
            };
            if next != self.state[k] {
                self.state[k] = next;
                switched = true;
            }
        }
        switched
    }
}
