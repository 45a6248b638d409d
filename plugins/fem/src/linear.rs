//! The Newton step's linear solve J δ = −r: a fresh LU of J each time, or GMRES
//! preconditioned by the LU of an earlier Jacobian, refactorised when GMRES does not
//! reach its tolerance within its cap (the lagged preconditioner of PETSc's
//! `-snes_lag_preconditioner`; Knoll & Keyes 2004, J. Comput. Phys. 193, 357).

use faer::Par;
use faer::sparse::SparseColMatRef;

use crate::krylov::Gmres;
use crate::lu::{ColumnOrdering, FactorPrecision, SparseLu};

/// How the Newton corrections are solved for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearSettings {
    /// Keep the LU of an earlier Jacobian (across Newton iterations and time steps) as
    /// GMRES's preconditioner; refactorise only when GMRES fails. Default true.
    pub jacobian_reuse: bool,
    /// GMRES stops at ‖J δ + r‖ ≤ this × ‖r‖. Default 1e-10.
    pub krylov_tolerance: f64,
    /// The same for the first Newton correction of each step, whose error the next
    /// Newton iteration removes (the forcing term of an inexact Newton method,
    /// Eisenstat & Walker 1996, SIAM J. Sci. Comput. 17, 16): every later correction,
    /// the last among them, is solved to `krylov_tolerance`. Default 1e-10, as every
    /// other: τ is held from the first iterate, so a looser solve moves the converged
    /// fields (by 2.5e-7 at 1e-3 on the cavity, 2e-10 at 1e-6: tests/newton_stop.rs),
    /// and at 1e-6 a resting bed's grains kept 5× the speed (1.2e-7 against 2.3e-8 m/s
    /// at 2 s of settled_bed.toml).
    pub first_krylov_tolerance: f64,
    /// GMRES iterations (preconditioner solves) before the LU is refreshed. Default 10.
    pub max_krylov_iterations: usize,
    /// Precision of the LU factors; `Single` always solves by GMRES, and falls back on
    /// f64 factors where GMRES on fresh f32 ones fails. Default `Single`.
    pub factor_precision: FactorPrecision,
    /// Fill-reducing column ordering of the LU. Default `NodeColamd`.
    pub column_ordering: ColumnOrdering,
}

impl Default for LinearSettings {
    fn default() -> Self {
        LinearSettings {
            jacobian_reuse: true,
            krylov_tolerance: 1e-10,
            first_krylov_tolerance: 1e-10,
            max_krylov_iterations: 10,
            factor_precision: FactorPrecision::Single,
            column_ordering: ColumnOrdering::default(),
        }
    }
}

/// What one linear solve did.
#[derive(Clone, Copy, Debug, Default)]
pub struct LinearOutcome {
    pub factorisations: usize,
    pub krylov_iterations: usize,
    /// ‖J δ + r‖ / ‖r‖ of the accepted GMRES solution; 0 after a direct solve.
    pub relative_residual: f64,
    /// Seconds in the numeric LU, and in the solves (GMRES included).
    pub factorisation_time: f64,
    pub solve_time: f64,
}

/// The LU, GMRES's workspace and the right-hand side, kept between solves.
pub struct LinearSolver {
    pub settings: LinearSettings,
    pub lu: SparseLu,
    gmres: Gmres,
    rhs: Vec<f64>,
}

impl LinearSolver {
    pub fn new(lu: SparseLu, n: usize, settings: LinearSettings) -> Self {
        LinearSolver {
            gmres: Gmres::new(n, settings.max_krylov_iterations),
            settings,
            lu,
            rhs: vec![0.0; n],
        }
    }

    /// δ = −J⁻¹ r: GMRES on the LU held if reuse is on, else (or if GMRES fails) a
    /// new LU of J, then a direct solve (f64 factors) or GMRES on it (f32 factors,
    /// with an f64 LU as the last resort). GMRES stops at ‖J δ + r‖ ≤ `tolerance` ‖r‖.
    pub fn solve(
        &mut self,
        jacobian: SparseColMatRef<'_, usize, f64>,
        residual: &[f64],
        delta: &mut [f64],
        tolerance: f64,
        par: Par,
    ) -> Result<LinearOutcome, String> {
        let mut outcome = LinearOutcome::default();
        for (b, r) in self.rhs.iter_mut().zip(residual) {
            *b = -r;
        }
        if self.gmres.max_iterations() != self.settings.max_krylov_iterations {
            self.gmres = Gmres::new(delta.len(), self.settings.max_krylov_iterations);
        }
        if self.settings.jacobian_reuse
            && self.lu.factorised().is_some()
            && self.krylov(jacobian, delta, tolerance, par, &mut outcome)
        {
            return Ok(outcome);
        }
        self.factorise(jacobian, self.settings.factor_precision, par, &mut outcome)?;
        if self.settings.factor_precision == FactorPrecision::Single {
            if self.krylov(jacobian, delta, tolerance, par, &mut outcome) {
                return Ok(outcome);
            }
            self.factorise(jacobian, FactorPrecision::Double, par, &mut outcome)?;
        }
        let clock = std::time::Instant::now();
        delta.copy_from_slice(&self.rhs);
        self.lu.solve_in_place(delta, par);
        outcome.relative_residual = 0.0;
        outcome.solve_time += clock.elapsed().as_secs_f64();
        Ok(outcome)
    }

    /// GMRES on the LU held; whether it converged.
    fn krylov(
        &mut self,
        jacobian: SparseColMatRef<'_, usize, f64>,
        delta: &mut [f64],
        tolerance: f64,
        par: Par,
        outcome: &mut LinearOutcome,
    ) -> bool {
        let clock = std::time::Instant::now();
        let lu = &mut self.lu;
        let krylov = self.gmres.solve(
            jacobian,
            |x| lu.solve_in_place(x, par),
            &self.rhs,
            delta,
            tolerance,
        );
        outcome.solve_time += clock.elapsed().as_secs_f64();
        outcome.krylov_iterations += krylov.iterations;
        outcome.relative_residual = krylov.relative_residual;
        krylov.converged
    }

    fn factorise(
        &mut self,
        jacobian: SparseColMatRef<'_, usize, f64>,
        precision: FactorPrecision,
        par: Par,
        outcome: &mut LinearOutcome,
    ) -> Result<(), String> {
        let clock = std::time::Instant::now();
        self.lu.factorise(jacobian, precision, par)?;
        outcome.factorisations += 1;
        outcome.factorisation_time += clock.elapsed().as_secs_f64();
        Ok(())
    }
}
