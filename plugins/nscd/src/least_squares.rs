//! The Levenberg–Marquardt step of the Newton solve: min |A x − r|² + |S^½ x|², with
//! S = s diag(AᵀA), solved through the augmented system (Björck 1996, "Numerical Methods
//! for Least Squares Problems", §2.5)
//!   [ I   A ] [y]   [r]
//!   [ Aᵀ −S ] [x] = [0],      y = r − A x,   (AᵀA + S) x = Aᵀ r,
//! which is symmetric quasi-definite, so it has an LDLᵀ factorisation for any symmetric
//! ordering without pivoting (Vanderbei 1995). Its factor keeps the sparsity of A, where
//! AᵀA couples every pair of contacts two grains apart: on the 400 grains of
//! `cases/stress/large_dt.toml` the normal equations had 7× A's entries and their LU
//! was most of the solve's time. The symbolic analysis (AMD ordering, elimination tree)
//! is kept while the pattern of the system does not change: between the Newton
//! iterations and the steps of a bed at rest, the states and contacts stay the same.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LdltRef, SymbolicCholesky, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par, Side};

/// The largest change of an entry, relative to the largest entry, for which the factor
/// of the last matrix serves the next one.
const REUSE: f64 = 1e-6;

/// Workspace of the least-squares solve, kept between solves.
#[derive(Default)]
pub struct LeastSquares {
    triplets: Vec<Triplet<usize, usize, f64>>,
    /// The last augmented matrix, the (row, column) of each of A's entries it was made
    /// from, and the slot of its value.
    assembled: Option<SparseColMat<usize, f64>>,
    keys: Vec<(usize, usize)>,
    slots: Vec<usize>,
    /// The pattern the symbolic analysis was made for (column pointers, row indices).
    pattern: (Vec<usize>, Vec<usize>),
    symbolic: Option<SymbolicCholesky<usize>>,
    factor: Vec<f64>,
    /// The entries of the matrix `factor` is of; empty if none.
    factored: Vec<f64>,
    /// The augmented right-hand side, and a refinement residual (unknowns).
    augmented: Vec<f64>,
    residual: Vec<f64>,
    /// Symbolic analyses and numeric factorisations over all solves.
    pub analyses: u64,
    pub factorisations: u64,
}

/// The augmented matrix's lower triangle (unknowns m..m+n hold x) and the diagonal
/// weights diag(AᵀA), from A's entries (duplicates summed).
fn augmented_matrix(
    triplets: &mut Vec<Triplet<usize, usize, f64>>,
    a: &[Triplet<usize, usize, f64>],
    n: usize,
) -> Option<SparseColMat<usize, f64>> {
    triplets.clear();
    triplets.extend((0..n).map(|i| Triplet::new(i, i, 1.0)));
    // Aᵀ's block, below the diagonal: A(i, j) at (n + j, i).
    triplets.extend(a.iter().map(|t| Triplet::new(n + t.col, t.row, t.val)));
    // −S's place, set once the column weights are known.
    triplets.extend((0..n).map(|j| Triplet::new(n + j, n + j, 0.0)));
    SparseColMat::try_new_from_triplets(2 * n, 2 * n, triplets).ok()
}

/// y ← A x (`forward`) or x ← Aᵀ y, through the augmented matrix's Aᵀ block.
fn apply(matrix: &SparseColMat<usize, f64>, n: usize, x: &[f64], y: &mut [f64], forward: bool) {
    y.fill(0.0);
    let (ptr, rows, vals) = (
        matrix.symbolic().col_ptr(),
        matrix.symbolic().row_idx(),
        matrix.val(),
    );
    for i in 0..n {
        for k in ptr[i]..ptr[i + 1] {
            let (r, v) = (rows[k], vals[k]);
            if r >= n {
                match forward {
                    true => y[i] += v * x[r - n],
                    false => y[r - n] += v * x[i],
                }
            }
        }
    }
}

impl LeastSquares {
    /// Solves the shifted least-squares problem of the square system A x = `rhs` (A's
    /// entries `a`, duplicates summed) with S = `shift` diag(AᵀA); `rhs` becomes x, refined
    /// `refinements` times against the unshifted normal equations while that residual
    /// falls fourfold. False if the factorisation fails or x is not finite.
    pub fn solve(
        &mut self,
        a: &[Triplet<usize, usize, f64>],
        rhs: &mut [f64],
        shift: f64,
        refinements: usize,
    ) -> bool {
        let n = rhs.len();
        let Some(mut matrix) = self.assemble(a, n) else {
            return false;
        };
        let mut weights = vec![0.0; n];
        let (ptr, rows) = (matrix.symbolic().col_ptr(), matrix.symbolic().row_idx());
        for (&r, &v) in rows.iter().zip(matrix.val()).take(ptr[n]) {
            if r >= n {
                weights[r - n] += v * v;
            }
        }
        self.set_shift(&mut matrix, &weights, shift, n);
        if !self.analyse(&matrix) || !self.factorise(&matrix) {
            return false;
        }
        let Some(symbolic) = self.symbolic.as_ref() else {
            return false;
        };
        let Ok(mut scratch) =
            MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
        else {
            return false;
        };
        let ldlt = LdltRef::new(symbolic, &self.factor);
        let mut solve = |z: &mut [f64]| {
            ldlt.solve_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(z, 2 * n, 1),
                Par::Seq,
                MemStack::new(&mut scratch),
            )
        };
        let (augmented, residual) = (&mut self.augmented, &mut self.residual);
        augmented.clear();
        augmented.extend_from_slice(rhs);
        augmented.resize(2 * n, 0.0);
        solve(augmented);
        let mut x = augmented[n..].to_vec();
        // Refinement of (AᵀA + S) x = Aᵀ r against AᵀA x = Aᵀ r, as in `polish.rs`: the
        // correction solves K [y; dx] = [0; −g] with g = Aᵀ (r − A x). It also corrects
        // a factor kept from a slightly different K.
        let mut last = f64::INFINITY;
        residual.resize(n, 0.0);
        let mut product = vec![0.0; n];
        for _ in 0..refinements {
            apply(&matrix, n, &x, &mut product, true);
            for (p, r) in product.iter_mut().zip(rhs.iter()) {
                *p = r - *p;
            }
            apply(&matrix, n, &product, residual, false);
            let size = residual.iter().map(|g| g * g).sum::<f64>();
            // A NaN size fails the test too.
            if size.partial_cmp(&(0.25 * last)) != Some(std::cmp::Ordering::Less) {
                break;
            }
            last = size;
            augmented.clear();
            augmented.resize(n, 0.0);
            augmented.extend(residual.iter().map(|g| -g));
            solve(augmented);
            for (xi, dx) in x.iter_mut().zip(&augmented[n..]) {
                *xi += dx;
            }
        }
        rhs.copy_from_slice(&x);
        self.assembled = Some(matrix);
        rhs.iter().all(|v| v.is_finite())
    }

    /// The augmented matrix of A's entries `a`: where they come in the order of the last
    /// matrix's (the same states and contacts), their values are scattered into its
    /// slots, without the sort of a new assembly.
    fn assemble(
        &mut self,
        a: &[Triplet<usize, usize, f64>],
        n: usize,
    ) -> Option<SparseColMat<usize, f64>> {
        let kept = self.assembled.take().filter(|m| m.nrows() == 2 * n);
        let same = self.keys.len() == a.len()
            && a.iter()
                .zip(&self.keys)
                .all(|(t, &key)| (t.row, t.col) == key);
        if let (Some(mut matrix), true) = (kept, same) {
            let values = matrix.val_mut();
            self.slots.iter().for_each(|&slot| values[slot] = 0.0);
            for (t, &slot) in a.iter().zip(&self.slots) {
                values[slot] += t.val;
            }
            return Some(matrix);
        }
        let matrix = augmented_matrix(&mut self.triplets, a, n)?;
        let (ptr, rows) = (matrix.symbolic().col_ptr(), matrix.symbolic().row_idx());
        // A(i, j) sits in column i, at row n + j.
        let slot = |t: &Triplet<usize, usize, f64>| {
            let (start, end) = (ptr[t.row], ptr[t.row + 1]);
            rows[start..end]
                .binary_search(&(n + t.col))
                .ok()
                .map(|k| start + k)
        };
        self.slots = a.iter().map(slot).collect::<Option<Vec<_>>>()?;
        self.keys = a.iter().map(|t| (t.row, t.col)).collect();
        Some(matrix)
    }

    /// The numeric LDLᵀ of `matrix`, unless the kept factor is of a matrix of the same
    /// pattern whose entries all lie within `REUSE` of these (relative to the largest):
    /// at rest, consecutive steps' systems differ by round-off, and the refinement
    /// absorbs the difference.
    fn factorise(&mut self, matrix: &SparseColMat<usize, f64>) -> bool {
        let values = matrix.val();
        let scale = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let close = self.factored.len() == values.len()
            && values
                .iter()
                .zip(&self.factored)
                .all(|(v, w)| (v - w).abs() <= REUSE * scale);
        if close {
            return true;
        }
        self.factored.clear();
        let Some(symbolic) = self.symbolic.as_ref() else {
            return false;
        };
        self.factorisations += 1;
        let requirement =
            symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default());
        let Ok(mut scratch) = MemBuffer::try_new(requirement) else {
            return false;
        };
        self.factor.resize(symbolic.len_val(), 0.0);
        let factored = symbolic.factorize_numeric_ldlt(
            &mut self.factor,
            matrix.as_ref(),
            Side::Lower,
            LdltRegularization::default(),
            Par::Seq,
            MemStack::new(&mut scratch),
            Default::default(),
        );
        if factored.is_ok() {
            self.factored.extend_from_slice(values);
        }
        factored.is_ok()
    }

    /// Writes −`shift` × `weights` on the x block's diagonal (the first entry of each of
    /// its columns, the lower triangle's rows being sorted).
    fn set_shift(
        &self,
        matrix: &mut SparseColMat<usize, f64>,
        weights: &[f64],
        shift: f64,
        n: usize,
    ) {
        let ptr = matrix.symbolic().col_ptr().to_vec();
        let vals = matrix.val_mut();
        for (j, w) in weights.iter().enumerate() {
            vals[ptr[n + j]] = -shift * w;
        }
    }

    /// Makes the symbolic analysis of `matrix`'s pattern unless the kept one is of it.
    fn analyse(&mut self, matrix: &SparseColMat<usize, f64>) -> bool {
        let (ptr, rows) = (matrix.symbolic().col_ptr(), matrix.symbolic().row_idx());
        if self.symbolic.is_some() && self.pattern.0 == ptr && self.pattern.1 == rows {
            return true;
        }
        self.symbolic = None;
        self.factored.clear();
        self.analyses += 1;
        let Ok(symbolic) = factorize_symbolic_cholesky(
            matrix.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        ) else {
            return false;
        };
        self.pattern = (ptr.to_vec(), rows.to_vec());
        self.symbolic = Some(symbolic);
        true
    }
}
