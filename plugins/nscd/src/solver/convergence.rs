//! When a Gauss–Seidel solve has converged: at an empty worklist, by the local criterion
//! (no far contact closing) or by the verified one (every contact's local correction at
//! the final velocities within the tolerance).

use super::{Nscd, correction, local_solve};
use crate::params::Convergence;

impl Nscd {
    /// At an empty worklist: true if the solve has converged, otherwise the contacts to
    /// solve again are listed.
    pub(super) fn converged_at_empty_worklist(&mut self, frictionless: bool) -> bool {
        match self.settings.convergence {
            Convergence::Local => !self.take_in_closing(frictionless),
            Convergence::Verified => self.verify(frictionless),
        }
    }

    /// Takes into the sweeps every far contact whose local solve would now correct more
    /// than the tolerance; true if there was one.
    fn take_in_closing(&mut self, frictionless: bool) -> bool {
        let mut taken = false;
        for (k, c) in self.set.contacts.iter().enumerate() {
            if self.worklist.is_near(k) {
                continue;
            }
            let (dpn, dpt) = local_solve(&self.bodies, c, self.settings.relaxation, frictionless);
            if correction(c, dpn, dpt) > self.settings.tolerance {
                self.worklist.take_in(k);
                taken = true;
            }
        }
        self.worklist.refresh_adjacency(&self.set.contacts);
        taken
    }

    /// Evaluates every contact's local correction at the final velocities (without
    /// applying it): the honest residual. Contacts above the tolerance are listed again.
    pub(super) fn verify(&mut self, frictionless: bool) -> bool {
        let (tolerance, relaxation) = (self.settings.tolerance, self.settings.relaxation);
        let mut converged = true;
        for (k, c) in self.set.contacts.iter().enumerate() {
            // Where neither body moved, the local solve is the last verification's: the
            // same bits, so its residual stands (a sweep update that moved nothing
            // corrected 0, which is then also the residual).
            let residual = if self.moved[c.i as usize] || self.moved[c.j as usize] {
                let (dpn, dpt) = local_solve(&self.bodies, c, relaxation, frictionless);
                correction(c, dpn, dpt)
            } else {
                self.last_correction[k]
            };
            self.last_correction[k] = residual;
            if residual > tolerance {
                self.worklist.take_in(k);
                converged = false;
            }
        }
        self.worklist.refresh_adjacency(&self.set.contacts);
        self.moved.fill(false);
        converged
    }
}
