//! GMRES with right preconditioning (Saad & Schultz 1986; Saad, Iterative Methods for
//! Sparse Linear Systems, 2003, §9.3.2), for J δ = b with the LU of an earlier
//! Jacobian as the preconditioner M. Right preconditioning minimises the true residual
//! ‖b − J δ‖ over the Krylov space, so the stopping test is on the residual the
//! Newton step cares about. No restart: the basis holds `max_iterations` vectors.
//! Sequential, modified Gram–Schmidt, fixed order of operations: the same bits for the
//! same input.

use faer::sparse::SparseColMatRef;

/// How a solve ended.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KrylovOutcome {
    /// Preconditioned products taken.
    pub iterations: usize,
    /// ‖b − J δ‖ / ‖b‖, recomputed from δ (not GMRES's running estimate).
    pub relative_residual: f64,
    /// Whether `relative_residual` reached the tolerance.
    pub converged: bool,
}

/// GMRES workspace for systems of one size: no allocation per solve.
pub struct Gmres {
    max_iterations: usize,
    /// v₀ … v_m, each of length n, the orthonormal Krylov basis.
    basis: Vec<f64>,
    /// z_k = M⁻¹ v_k, so that δ = Σ y_k z_k needs no further preconditioner solve.
    preconditioned: Vec<f64>,
    /// Column k holds h₀ₖ … h₍ₖ₊₁₎ₖ, rotated into R as the iteration goes.
    hessenberg: Vec<f64>,
    cosines: Vec<f64>,
    sines: Vec<f64>,
    /// β e₁ under the rotations; |g_{k+1}| is the residual norm after step k.
    rotated_rhs: Vec<f64>,
    coefficients: Vec<f64>,
    residual: Vec<f64>,
    /// The row indices last checked by `node_blocks` (address, length) and the answer:
    /// a Newton step's Jacobians share one pattern.
    blocks: Option<(usize, usize, bool)>,
}

impl Gmres {
    pub fn new(n: usize, max_iterations: usize) -> Self {
        let m = max_iterations.max(1);
        Gmres {
            max_iterations: m,
            basis: vec![0.0; n * (m + 1)],
            preconditioned: vec![0.0; n * m],
            hessenberg: vec![0.0; (m + 1) * m],
            cosines: vec![0.0; m],
            sines: vec![0.0; m],
            rotated_rhs: vec![0.0; m + 1],
            coefficients: vec![0.0; m],
            residual: vec![0.0; n],
            blocks: None,
        }
    }

    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// δ with ‖b − J δ‖ ≤ `tolerance` ‖b‖; `precondition` applies M⁻¹ in place. The
    /// iteration starts from `delta`'s content where that leaves a smaller residual
    /// than δ₀ = 0 (the last Newton correction is close to the next one when the time
    /// steps are one Newton step each), else from 0.
    pub fn solve(
        &mut self,
        jacobian: SparseColMatRef<'_, usize, f64>,
        mut precondition: impl FnMut(&mut [f64]),
        b: &[f64],
        delta: &mut [f64],
        tolerance: f64,
    ) -> KrylovOutcome {
        let n = b.len();
        let m = self.max_iterations;
        let rows = jacobian.row_idx();
        let key = (rows.as_ptr() as usize, rows.len());
        let blocked = match self.blocks {
            Some((address, len, blocked)) if (address, len) == key => blocked,
            _ => {
                let blocked = node_blocks(jacobian);
                self.blocks = Some((key.0, key.1, blocked));
                blocked
            }
        };
        let beta = norm(b);
        if beta == 0.0 {
            delta.fill(0.0);
            return KrylovOutcome {
                iterations: 0,
                relative_residual: 0.0,
                converged: true,
            };
        }
        multiply(jacobian, blocked, delta, &mut self.residual);
        for (r, &bi) in self.residual.iter_mut().zip(b) {
            *r = bi - *r;
        }
        let mut start = norm(&self.residual);
        if start.is_nan() || start >= beta {
            delta.fill(0.0);
            self.residual.copy_from_slice(b);
            start = beta;
        }
        if start <= tolerance * beta {
            return KrylovOutcome {
                iterations: 0,
                relative_residual: start / beta,
                converged: true,
            };
        }
        for (v, &r) in self.basis[..n].iter_mut().zip(&self.residual) {
            *v = r / start;
        }
        self.rotated_rhs.fill(0.0);
        self.rotated_rhs[0] = start;
        let mut steps = 0;
        for k in 0..m {
            steps = k + 1;
            let (done, rest) = self.basis.split_at_mut((k + 1) * n);
            let z = &mut self.preconditioned[k * n..(k + 1) * n];
            z.copy_from_slice(&done[k * n..]);
            precondition(z);
            let w = &mut rest[..n];
            multiply(jacobian, blocked, z, w);
            let h = &mut self.hessenberg[k * (m + 1)..(k + 1) * (m + 1)];
            for (i, v) in done.chunks_exact(n).enumerate() {
                h[i] = dot(w, v);
                for (wj, vj) in w.iter_mut().zip(v) {
                    *wj -= h[i] * vj;
                }
            }
            let h_next = norm(w);
            h[k + 1] = h_next;
            if h_next > 0.0 {
                for wj in w.iter_mut() {
                    *wj /= h_next;
                }
            }
            for i in 0..k {
                let (c, s) = (self.cosines[i], self.sines[i]);
                let (a, b) = (h[i], h[i + 1]);
                h[i] = c * a + s * b;
                h[i + 1] = -s * a + c * b;
            }
            let radius = h[k].hypot(h[k + 1]);
            let (c, s) = match radius > 0.0 {
                true => (h[k] / radius, h[k + 1] / radius),
                false => (1.0, 0.0),
            };
            self.cosines[k] = c;
            self.sines[k] = s;
            h[k] = radius;
            h[k + 1] = 0.0;
            self.rotated_rhs[k + 1] = -s * self.rotated_rhs[k];
            self.rotated_rhs[k] *= c;
            if self.rotated_rhs[k + 1].abs() <= tolerance * beta || h_next == 0.0 {
                break;
            }
        }
        self.combine(steps, n, delta);
        multiply(jacobian, blocked, delta, &mut self.residual);
        for (r, &bi) in self.residual.iter_mut().zip(b) {
            *r = bi - *r;
        }
        let relative_residual = norm(&self.residual) / beta;
        KrylovOutcome {
            iterations: steps,
            relative_residual,
            converged: relative_residual <= tolerance,
        }
    }

    /// δ = Σ y_k z_k with R y = g (back substitution on the rotated Hessenberg matrix).
    fn combine(&mut self, steps: usize, n: usize, delta: &mut [f64]) {
        let m = self.max_iterations;
        for k in (0..steps).rev() {
            let mut sum = self.rotated_rhs[k];
            for j in k + 1..steps {
                sum -= self.hessenberg[j * (m + 1) + k] * self.coefficients[j];
            }
            let diagonal = self.hessenberg[k * (m + 1) + k];
            self.coefficients[k] = if diagonal != 0.0 { sum / diagonal } else { 0.0 };
        }
        for (k, z) in self.preconditioned.chunks_exact(n).take(steps).enumerate() {
            let y = self.coefficients[k];
            for (d, zj) in delta.iter_mut().zip(z) {
                *d += y * zj;
            }
        }
    }
}

/// y = A x with each y_i summed over its columns in increasing order, one product
/// added at a time: the order of operations of faer's `sparse_dense_matmul` (column by
/// column, each column's entries in storage order), so the same bits. With node blocks
/// (`node_blocks`) one row index serves nine entries and three columns go through y
/// together; a row's terms still come in column order.
fn multiply(a: SparseColMatRef<'_, usize, f64>, blocked: bool, x: &[f64], y: &mut [f64]) {
    assert!(a.ncols() == x.len() && a.nrows() == y.len());
    y.fill(0.0);
    if !blocked {
        for (j, &xj) in x.iter().enumerate() {
            let (rows, values) = (a.row_idx_of_col_raw(j), a.val_of_col(j));
            for (&i, &v) in rows.iter().zip(values) {
                y[i] += v * xj;
            }
        }
        return;
    }
    for (b, xb) in x.chunks_exact(3).enumerate() {
        let rows = a.row_idx_of_col_raw(3 * b);
        let (v0, v1, v2) = (
            a.val_of_col(3 * b),
            a.val_of_col(3 * b + 1),
            a.val_of_col(3 * b + 2),
        );
        let blocks = v0.chunks_exact(3).zip(v1.chunks_exact(3));
        for ((r, (v0, v1)), v2) in rows.chunks_exact(3).zip(blocks).zip(v2.chunks_exact(3)) {
            let y = &mut y[r[0]..r[0] + 3];
            for i in 0..3 {
                y[i] += v0[i] * xb[0];
                y[i] += v1[i] * xb[1];
                y[i] += v2[i] * xb[2];
            }
        }
    }
}

/// Whether `a` is made of 3 × 3 node blocks (`crate::pattern`'s layout): every column's
/// rows come in triples 3 a, 3 a + 1, 3 a + 2, and columns 3 b, 3 b + 1, 3 b + 2 hold
/// the same rows.
fn node_blocks(a: SparseColMatRef<'_, usize, f64>) -> bool {
    let triples = a.nrows() % 3 == 0
        && (0..a.ncols()).all(|j| {
            let rows = a.row_idx_of_col_raw(j);
            rows.len() % 3 == 0
                && rows
                    .chunks_exact(3)
                    .all(|r| r[0] % 3 == 0 && r[1] == r[0] + 1 && r[2] == r[0] + 2)
        });
    triples
        && a.ncols() % 3 == 0
        && (0..a.ncols() / 3).all(|b| {
            let rows = a.row_idx_of_col_raw(3 * b);
            (1..3).all(|k| a.row_idx_of_col_raw(3 * b + k) == rows)
        })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    /// A nonsymmetric tridiagonal system, preconditioned by its own diagonal, solved
    /// to 1e-12; restarted from its solution (nothing to do); from 0 with a cap too
    /// small to converge.
    #[test]
    fn gmres_reaches_its_tolerance_and_reports_a_cap() {
        let n = 50;
        let mut triplets = Vec::new();
        for i in 0..n {
            triplets.push(Triplet::new(i, i, 4.0 + i as f64 * 0.1));
            if i + 1 < n {
                triplets.push(Triplet::new(i, i + 1, -1.5));
                triplets.push(Triplet::new(i + 1, i, -0.5));
            }
        }
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets).unwrap();
        let diagonal: Vec<f64> = (0..n).map(|i| 4.0 + i as f64 * 0.1).collect();
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 1.0).collect();
        let jacobi = |x: &mut [f64]| x.iter_mut().zip(&diagonal).for_each(|(v, d)| *v /= d);
        let mut delta = vec![0.0; n];
        let outcome = Gmres::new(n, 40).solve(a.as_ref(), jacobi, &b, &mut delta, 1e-12);
        assert!(
            outcome.converged && outcome.relative_residual <= 1e-12,
            "{outcome:?}"
        );
        assert!(
            outcome.iterations > 3 && outcome.iterations < 40,
            "{outcome:?}"
        );
        let solution = delta.clone();
        let outcome = Gmres::new(n, 40).solve(a.as_ref(), jacobi, &b, &mut delta, 1e-12);
        assert!(outcome.converged && outcome.iterations == 0, "{outcome:?}");
        assert_eq!(delta, solution);
        delta.fill(0.0);
        let outcome = Gmres::new(n, 3).solve(a.as_ref(), jacobi, &b, &mut delta, 1e-12);
        assert!(!outcome.converged && outcome.iterations == 3, "{outcome:?}");
        assert!(outcome.relative_residual > 1e-6, "{outcome:?}");
    }

    /// The node-block product against faer's, bit for bit, on a matrix of 3 × 3 blocks
    /// (two nodes coupled, one alone) with values of all magnitudes.
    #[test]
    fn the_block_product_has_faers_bits() {
        use faer::sparse::linalg::matmul::sparse_dense_matmul;
        use faer::{Accum, MatMut, MatRef, Par};
        let blocks = [(0, 0), (0, 1), (1, 0), (1, 1), (2, 2)];
        let mut triplets = Vec::new();
        for (k, &(a, b)) in blocks.iter().enumerate() {
            for i in 0..3 {
                for j in 0..3 {
                    let v = ((k * 9 + i * 3 + j) as f64 * 0.37).sin()
                        * 10f64.powi((i + j) as i32 * 3 - 6);
                    triplets.push(Triplet::new(3 * a + i, 3 * b + j, v));
                }
            }
        }
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(9, 9, &triplets).unwrap();
        assert!(node_blocks(a.as_ref()));
        let x: Vec<f64> = (0..9).map(|i| (i as f64 * 1.3).cos() * 1e3).collect();
        let (mut ours, mut theirs) = (vec![0.0; 9], vec![0.0; 9]);
        multiply(a.as_ref(), true, &x, &mut ours);
        sparse_dense_matmul(
            MatMut::from_column_major_slice_mut(&mut theirs, 9, 1),
            Accum::Replace,
            a.as_ref(),
            MatRef::from_column_major_slice(&x, 9, 1),
            1.0,
            Par::Seq,
        );
        assert!(
            ours.iter()
                .zip(&theirs)
                .all(|(p, q)| p.to_bits() == q.to_bits())
        );
        multiply(a.as_ref(), false, &x, &mut ours);
        assert!(
            ours.iter()
                .zip(&theirs)
                .all(|(p, q)| p.to_bits() == q.to_bits())
        );
    }
}
