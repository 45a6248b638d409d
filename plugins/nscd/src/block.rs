//! The exact solve of one grain's wall contacts when Gauss–Seidel has stalled: solved
//! together by the active-set method (`polish.rs`), the grain's other impulses held, as
//! a block Gauss–Seidel step.
//!
//! A grain wedged into a box's corner with friction has two wall contacts, four
//! unknowns against its three degrees of freedom. Where no impulse within the friction
//! cones meets both closing constraints exactly, Gauss–Seidel drifts along the null
//! direction of the pair's Delassus block (both normal impulses up or down together,
//! the tangential ones in opposite senses) at a constant residual just above the
//! tolerance, for as long as the cap lets it: in the settling bed of 4000 grains, 4
//! contacts listed for 7000 sweeps, each correcting 1.02 tolerances. The block solve
//! takes one contact to its friction bound and ends the drift. The walls do not move, so
//! the block changes the velocity of this grain alone.

use crate::contacts::{Contact, SolverBody};
use crate::polish::ActiveSetSolve;
use crate::solver::apply;
use crate::worklist::Worklist;

/// The most contacts a stall may list for the block solves of its grains' wall contacts:
/// beyond that it is the slow convergence of a whole network, not a wedged grain.
const MAX_BLOCK: usize = 256;

/// State switches allowed in one block: each of its few contacts may need one.
const BLOCK_SOLVES: usize = 8;

#[derive(Default)]
pub struct BlockSolve {
    /// The block's contacts, by index in the set, as they were and as solved.
    index: Vec<usize>,
    block: Vec<Contact>,
    candidate: Vec<Contact>,
    /// The bodies' velocities without the block's impulses.
    free: Vec<SolverBody>,
    active_set: ActiveSetSolve,
}

impl BlockSolve {
    /// At a stall that lists few contacts: solves the wall contacts of each listed
    /// grain that has two or more as a block; the grain's contacts are then listed again.
    pub fn solve_wedged(
        &mut self,
        worklist: &mut Worklist,
        contacts: &mut [Contact],
        bodies: &mut [SolverBody],
        moved: &mut [bool],
        tolerance: f64,
        frictionless: bool,
    ) {
        if worklist.listed_count() > MAX_BLOCK {
            return;
        }
        let static_body = bodies.len() as u32 - 1;
        let mut grains: Vec<usize> = worklist
            .listed_contacts()
            .filter(|&k| contacts[k].j == static_body)
            .map(|k| contacts[k].i as usize)
            .collect();
        grains.sort_unstable();
        grains.dedup();
        for grain in grains {
            let walls: Vec<u32> = worklist
                .contacts_of(grain)
                .iter()
                .copied()
                .filter(|&k| contacts[k as usize].j == static_body)
                .collect();
            if walls.len() >= 2 && self.solve(&walls, contacts, bodies, tolerance, frictionless) {
                moved[grain] = true;
                worklist.list_contacts_of(grain);
            }
        }
    }

    /// Solves the wall contacts `index` together, every other impulse held; true if the
    /// active-set solve gave a candidate, which the contacts and `bodies` then hold
    /// (false: both are as they were).
    fn solve(
        &mut self,
        index: &[u32],
        contacts: &mut [Contact],
        bodies: &mut [SolverBody],
        tolerance: f64,
        frictionless: bool,
    ) -> bool {
        self.index.clear();
        self.index.extend(index.iter().map(|&k| k as usize));
        self.block.clear();
        self.block.extend(self.index.iter().map(|&k| contacts[k]));
        self.free.clear();
        self.free.extend_from_slice(bodies);
        for c in &self.block {
            apply(&mut self.free, c, -c.normal_impulse, -c.tangent_impulse);
        }
        self.candidate.clone_from(&self.block);
        let (candidate, free) = (&mut self.candidate, &self.free);
        let solved = self.active_set.solve_switching(
            candidate,
            bodies,
            free,
            tolerance,
            frictionless,
            BLOCK_SOLVES,
        );
        if solved {
            for (&k, c) in self.index.iter().zip(&self.candidate) {
                contacts[k].normal_impulse = c.normal_impulse;
                contacts[k].tangent_impulse = c.tangent_impulse;
            }
        }
        solved
    }
}
