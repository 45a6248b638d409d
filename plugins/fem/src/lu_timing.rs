//! The sparse LU timed on the solver's current Jacobian under a given column ordering
//! and precision: what `benches/fem.rs` compares, without reaching into the LU.

use std::time::Instant;

use faer::Par;
use faer::sparse::SparseColMatRef;

use crate::FemSolver;
use crate::lu::{ColumnOrdering, FactorPrecision, SparseLu};

/// Medians of one LU on one Jacobian (seconds), and the solve's relative residual.
#[derive(Clone, Copy, Debug)]
pub struct LuTiming {
    pub unknowns: usize,
    pub symbolic: f64,
    pub factorisation: f64,
    pub solve: f64,
    /// ‖J x − b‖ / ‖b‖ of the last solve.
    pub relative_residual: f64,
}

impl FemSolver {
    /// Analyses, factorises (median of `factorisations`) and solves (median of `solves`,
    /// a fixed right-hand side) the Jacobian of the last assembly, on one thread.
    pub fn time_lu(
        &self,
        ordering: ColumnOrdering,
        precision: FactorPrecision,
        (factorisations, solves): (usize, usize),
    ) -> Result<LuTiming, String> {
        let jacobian = self.jacobian();
        let unknowns = jacobian.ncols();
        let b: Vec<f64> = (0..unknowns).map(|i| (0.37 * i as f64).sin()).collect();
        let start = Instant::now();
        let mut lu = SparseLu::new(jacobian.symbolic(), ordering, &self.node_coordinates())?;
        let symbolic = start.elapsed().as_secs_f64();
        let mut factorisation_times = Vec::with_capacity(factorisations);
        for _ in 0..factorisations.max(1) {
            let start = Instant::now();
            lu.factorise(jacobian, precision, Par::Seq)?;
            factorisation_times.push(start.elapsed().as_secs_f64());
        }
        let mut x = b.clone();
        let mut solve_times = Vec::with_capacity(solves);
        for _ in 0..solves.max(1) {
            x.copy_from_slice(&b);
            let start = Instant::now();
            lu.solve_in_place(&mut x, Par::Seq);
            solve_times.push(start.elapsed().as_secs_f64());
        }
        Ok(LuTiming {
            unknowns,
            symbolic,
            factorisation: median(&mut factorisation_times),
            solve: median(&mut solve_times),
            relative_residual: relative_residual(jacobian, &x, &b),
        })
    }
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n % 2 {
        1 => values[n / 2],
        _ => 0.5 * (values[n / 2 - 1] + values[n / 2]),
    }
}

/// ‖A x − b‖ / ‖b‖.
fn relative_residual(a: SparseColMatRef<'_, usize, f64>, x: &[f64], b: &[f64]) -> f64 {
    let mut r: Vec<f64> = b.iter().map(|v| -v).collect();
    let (col_ptr, row_idx) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    for (j, &xj) in x.iter().enumerate() {
        for k in col_ptr[j]..col_ptr[j + 1] {
            r[row_idx[k]] += a.val()[k] * xj;
        }
    }
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    norm(&r) / norm(b)
}
