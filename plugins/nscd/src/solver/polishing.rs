//! The polish of a Gauss–Seidel solve: the active-set solve (`polish.rs`), and where its
//! candidate fails on a quiet converged step or a spent cap, the Newton solve
//! (`newton.rs`); each result is kept only if the verification accepts it.

use super::{MAX_POLISH_BACKOFF, Nscd};

impl Nscd {
    pub(super) fn record_polish(&mut self, solved: bool) {
        self.polished_solves += solved as u64;
        let interval = self.settings.polish_interval;
        self.polish_wait = if solved {
            interval
        } else {
            self.polish_wait
                .saturating_mul(2)
                .min(interval.saturating_mul(MAX_POLISH_BACKOFF))
        };
        self.steps_to_polish = if solved {
            0
        } else {
            self.polish_wait / interval
        };
    }

    /// Hands the current impulses to the active-set solve, and where its candidate fails
    /// the verification and `newton` (a quiet step on which Gauss–Seidel has converged),
    /// to the Newton solve; true if one of them solved the step. (Newton also on every
    /// spent cap took the rejected share of `large_dt` from 41 % to 7 % and of the
    /// resting pile from 27 % to 14 %, at 10× the wall time: its failed solves on
    /// flowing beds cost up to 20 factorisations each.)
    pub(super) fn polish(&mut self, frictionless: bool, newton: bool) -> bool {
        let (contacts, bodies, tolerance) =
            (&self.set.contacts, &self.bodies, self.settings.tolerance);
        if self
            .newton
            .already_solved(contacts, bodies, tolerance, frictionless)
        {
            return self.verify(frictionless);
        }
        if self.newton_first && newton {
            self.newton_first = self.newton_polish(frictionless);
            return self.newton_first;
        }
        self.counters.polishes += 1;
        let candidate = self.active_set.solve(
            &mut self.set.contacts,
            &mut self.bodies,
            &self.free_bodies,
            self.settings.tolerance,
            frictionless,
        );
        if self.verified_or_restored(candidate, frictionless) {
            self.counters.polished += 1;
            return true;
        }
        self.newton_first = newton && self.newton_polish(frictionless);
        self.newton_first
    }

    /// The polish of a spent cap: the active-set solve, then with `newton` the Newton
    /// solve, each kept only if the verification accepts it (else Gauss–Seidel's
    /// impulses are restored). It leaves the polish order of quiet steps
    /// (`newton_first`) as it was: a flowing bed's spent cap says nothing of them.
    pub(super) fn polish_at_cap(&mut self, frictionless: bool) -> bool {
        let newton_first = self.newton_first;
        self.newton_first = false;
        let solved = self.polish(frictionless, false)
            || (self.settings.newton && self.newton_polish(frictionless));
        self.newton_first = newton_first;
        solved
    }

    /// After a polish that gave a `candidate`: true if it passes the verification;
    /// otherwise the impulses and velocities go back to Gauss–Seidel's.
    pub(super) fn verified_or_restored(&mut self, candidate: bool, frictionless: bool) -> bool {
        self.moved.fill(true);
        if candidate && self.verify(frictionless) {
            return true;
        }
        if candidate {
            self.active_set
                .restore(&mut self.set.contacts, &mut self.bodies, &self.free_bodies);
            self.moved.fill(true);
        }
        false
    }

    /// The globalised Newton solve (`newton.rs`) from Gauss–Seidel's impulses, where the
    /// active-set solve has failed; true if it solved the step.
    pub(super) fn newton_polish(&mut self, frictionless: bool) -> bool {
        self.counters.newton_solves += 1;
        let solved = self.newton.solve(
            &mut self.active_set,
            &mut self.set.contacts,
            &mut self.bodies,
            &self.free_bodies,
            self.settings.tolerance,
            frictionless,
        );
        let solved = self.verified_or_restored(solved, frictionless);
        self.counters.newton_solved += solved as u64;
        solved
    }
}
