//! What the solves did, for `summary.json` (`ContactSolver::counters`): how each one
//! ended, and what its polishes and Newton solves cost. Not in checkpoints: after a
//! resume they count the resumed part.

/// Counts over all solves since the solver was built.
#[derive(Clone, Copy, Debug, Default)]
pub struct Counters {
    pub solves: u64,
    /// Solves that spent the update budget (the cap, in equivalent sweeps), or the
    /// sweep cap (`SWEEPS_PER_CAP` times as many sweeps), before the polish of a spent
    /// cap (which may still solve them, `polished_at_cap`).
    pub spent_budget: u64,
    pub spent_sweeps: u64,
    /// Unconverged solves whose verified residual was within `NEAR` tolerances.
    pub unconverged_near: u64,
    /// Active-set solves tried, and accepted by the verification.
    pub polishes: u64,
    pub polished: u64,
    /// Of the accepted polishes, those of a spent cap (the step's last resort).
    pub polished_at_cap: u64,
    /// Newton solves tried, and accepted by the verification.
    pub newton_solves: u64,
    pub newton_solved: u64,
}

/// An unconverged solve is near when its residual is within this many tolerances.
pub const NEAR: f64 = 2.0;

impl Counters {
    /// The named counts, with the workspaces' factorisation counts.
    pub fn named(&self, work: Work) -> Vec<(&'static str, u64)> {
        vec![
            ("solves", self.solves),
            ("spent_update_budget", self.spent_budget),
            ("spent_sweep_cap", self.spent_sweeps),
            ("unconverged_within_2_tolerances", self.unconverged_near),
            ("polishes", self.polishes),
            ("polished", self.polished),
            ("polished_at_cap", self.polished_at_cap),
            ("polish_lu_factorisations", work.lu_factorisations),
            ("newton_solves", self.newton_solves),
            ("newton_solved", self.newton_solved),
            ("newton_iterations", work.newton_iterations),
            ("newton_ldlt_factorisations", work.ldlt_factorisations),
            ("newton_ldlt_analyses", work.ldlt_analyses),
        ]
    }
}

/// The factorisation counts the solve workspaces keep.
pub struct Work {
    pub lu_factorisations: u64,
    pub newton_iterations: u64,
    pub ldlt_factorisations: u64,
    pub ldlt_analyses: u64,
}
