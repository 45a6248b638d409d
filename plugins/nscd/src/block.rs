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
//!
//! The Newton solve of a cluster when Gauss–Seidel has reached a plateau: a flowing bed
//! whose solve spends the sweep cap keeps a few dozen contacts listed for thousands of
//! sweeps at 5–100 tolerances, the rest of the bed converged around them. The listed
//! contacts and `CLUSTER_RINGS` rings of their neighbours are solved together by the
//! globalised Newton solve (`newton.rs`), every other impulse held, as a block
//! Gauss–Seidel step; it is kept only if Newton solved the block.

use crate::contacts::{Contact, SolverBody};
use crate::newton::NewtonSolve;
use crate::polish::ActiveSetSolve;
use crate::solver::apply;
use crate::worklist::Worklist;

/// The most contacts a stall may list for the block solves of its grains' wall contacts:
/// beyond that it is the slow convergence of a whole network, not a wedged grain.
const MAX_BLOCK: usize = 256;

/// State switches allowed in one block: each of its few contacts may need one.
const BLOCK_SOLVES: usize = 8;

/// The most contacts a plateau may list for the cluster solve.
const MAX_CLUSTER: usize = 1024;

/// Rings of neighbouring contacts added to the listed ones: with none, the cluster's
/// exact solve was undone by its neighbours' next updates (on the drum at Fr 2, 37
/// spent caps with 0 rings, 25 with 1 and 26 with 2; the resting pile 7, 4 and 2).
const CLUSTER_RINGS: usize = 2;

#[derive(Default)]
pub struct BlockSolve {
    /// The block's contacts, by index in the set, as they were and as solved.
    index: Vec<usize>,
    block: Vec<Contact>,
    candidate: Vec<Contact>,
    /// The bodies' velocities without the block's impulses.
    free: Vec<SolverBody>,
    active_set: ActiveSetSolve,
    newton: NewtonSolve,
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

    /// At a plateau that lists at most `MAX_CLUSTER` contacts: solves them and
    /// `CLUSTER_RINGS` rings of neighbours together by the Newton solve, every other
    /// impulse held; true if it solved them, and the contacts of their grains are then
    /// listed again (false: nothing changed).
    pub fn solve_cluster(
        &mut self,
        worklist: &mut Worklist,
        contacts: &mut [Contact],
        bodies: &mut [SolverBody],
        moved: &mut [bool],
        tolerance: f64,
        frictionless: bool,
    ) -> bool {
        if worklist.listed_count() > MAX_CLUSTER {
            return false;
        }
        let static_body = bodies.len() - 1;
        self.index.clear();
        self.index.extend(worklist.listed_contacts());
        for _ in 0..CLUSTER_RINGS {
            let ring = self.index.len();
            for a in 0..ring {
                let c = &contacts[self.index[a]];
                for body in [c.i as usize, c.j as usize] {
                    if body != static_body {
                        let of_body = worklist.contacts_of(body).iter();
                        self.index.extend(of_body.map(|&k| k as usize));
                    }
                }
            }
            self.index.sort_unstable();
            self.index.dedup();
        }
        self.hold_others(contacts, bodies);
        // Each cluster is a new problem: no round-off floor carries over (nor goes into
        // a checkpoint).
        (self.newton.floor, self.newton.persistent) = (0.0, true);
        let (candidate, free) = (&mut self.candidate, &self.free);
        let active_set = &mut self.active_set;
        if !self
            .newton
            .solve(active_set, candidate, bodies, free, tolerance, frictionless)
        {
            return false;
        }
        for (&k, c) in self.index.iter().zip(&self.candidate) {
            contacts[k].normal_impulse = c.normal_impulse;
            contacts[k].tangent_impulse = c.tangent_impulse;
            for body in [c.i as usize, c.j as usize] {
                if body != static_body {
                    moved[body] = true;
                    worklist.list_contacts_of(body);
                }
            }
        }
        true
    }

    /// The block of contacts `self.index` as they are, and the bodies' velocities
    /// without their impulses.
    fn hold_others(&mut self, contacts: &[Contact], bodies: &[SolverBody]) {
        self.block.clear();
        self.block.extend(self.index.iter().map(|&k| contacts[k]));
        self.free.clear();
        self.free.extend_from_slice(bodies);
        for c in &self.block {
            apply(&mut self.free, c, -c.normal_impulse, -c.tangent_impulse);
        }
        self.candidate.clone_from(&self.block);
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
        self.hold_others(contacts, bodies);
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
