//! Sparse LU of the coupled system: faer's supernodal LU with partial pivoting, called
//! through its lower-level functions so that the fill-reducing column ordering is ours
//! to choose (faer's `factorize_symbolic_lu` hard-wires COLAMD).
//!
//! The symbolic analysis (ordering, column elimination tree, supernodes) is done once
//! per pattern; the factors' storage, the transposed values and the workspace are kept
//! between factorisations (faer grows the factors only where pivoting changes the
//! fill), and a solve allocates nothing.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::perm::PermRef;
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::lu::supernodal::{
    SupernodalLu, SymbolicSupernodalLu, factorize_supernodal_numeric_lu,
    factorize_supernodal_numeric_lu_scratch, factorize_supernodal_symbolic_lu,
    factorize_supernodal_symbolic_lu_scratch, solve_in_place_scratch,
};
use faer::sparse::linalg::{SymbolicSupernodalParams, amd, colamd, qr};
use faer::{Conj, MatMut};
/// faer's types in this module's signatures, for crates that do not depend on faer.
pub use faer::{Par, sparse::SparseColMatRef};

use crate::ordering::nested_dissection;

/// Fill-reducing column ordering of the LU.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColumnOrdering {
    /// COLAMD on A (faer's own choice: minimum degree on AᵀA, whose Cholesky factor
    /// bounds the LU factors under any row pivoting).
    Colamd,
    /// COLAMD on the node graph (the pattern's 3 × 3 blocks), each node's three unknowns
    /// kept together and then postordered: a ninth of the graph to order, and supernodes
    /// that are whole nodes. Default.
    #[default]
    NodeColamd,
    /// AMD on A + Aᵀ.
    Amd,
    /// Nested dissection of the node graph by coordinate bisection, separators of two
    /// node layers (the graph of AᵀA joins nodes two edges apart).
    NestedDissection,
}

/// Arithmetic of the LU factors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FactorPrecision {
    /// f64 factors.
    Double,
    /// f32 factors of the f64 matrix: half the memory traffic in the factorisation and
    /// the solves, enough as a preconditioner (Carson & Higham 2018, SIAM J. Sci.
    /// Comput. 40, A817), not as a direct solve.
    Single,
}

/// The values of the matrix the factors held were computed from ([`SparseLu::held`]).
pub enum HeldValues<'a> {
    Single(&'a [f32]),
    Double(&'a [f64]),
}

/// The pattern's symbolic LU, its factors and everything a factorisation reuses.
pub struct SparseLu {
    pub ordering: ColumnOrdering,
    col_perm_fwd: Vec<usize>,
    col_perm_inv: Vec<usize>,
    symbolic: SymbolicSupernodalLu<usize>,
    row_perm_fwd: Vec<usize>,
    row_perm_inv: Vec<usize>,
    /// Aᵀ's pattern, and for each of its entries the index of the same entry in A.
    transpose_col_ptr: Vec<usize>,
    transpose_row_idx: Vec<usize>,
    transpose_source: Vec<usize>,
    double: Factors<f64>,
    single: Factors<f32>,
    scratch: MemBuffer,
    /// The precision of the factors held, if any.
    factorised: Option<FactorPrecision>,
}

/// Factors in one precision, with A's and Aᵀ's values and a solution vector in it.
struct Factors<T> {
    numeric: SupernodalLu<usize, T>,
    values: Vec<T>,
    transpose_values: Vec<T>,
    solution: Vec<T>,
}

impl<T: Copy + Default> Factors<T> {
    fn new() -> Self {
        Factors {
            numeric: SupernodalLu::new(),
            values: Vec::new(),
            transpose_values: Vec::new(),
            solution: Vec::new(),
        }
    }
}

/// f64 ↔ the factors' type.
trait Precision: faer::traits::ComplexField + Copy + Default {
    fn from_f64(v: f64) -> Self;
    fn to_f64(self) -> f64;
}

impl Precision for f64 {
    fn from_f64(v: f64) -> Self {
        v
    }
    fn to_f64(self) -> f64 {
        self
    }
}

impl Precision for f32 {
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    fn to_f64(self) -> f64 {
        self as f64
    }
}

impl SparseLu {
    /// The symbolic analysis of `pattern` (square) under `ordering`; `coordinates` of
    /// the nodes (3 unknowns each) serve the nested dissection.
    pub fn new(
        pattern: SymbolicSparseColMatRef<'_, usize>,
        ordering: ColumnOrdering,
        coordinates: &[[f64; 2]],
    ) -> Result<Self, String> {
        let n = pattern.ncols();
        assert_eq!(pattern.nrows(), n, "a square pattern");
        let (transpose_col_ptr, transpose_row_idx, transpose_source) = transpose(pattern);
        let at = SymbolicSparseColMatRef::new_checked(
            n,
            n,
            &transpose_col_ptr,
            None,
            &transpose_row_idx,
        );
        let (col_perm_fwd, col_perm_inv) = order(pattern, ordering, coordinates)?;
        // COLAMD postorders its own result (and is then exactly faer's default path).
        let (col_perm_fwd, col_perm_inv) = match ordering {
            ColumnOrdering::Colamd => (col_perm_fwd, col_perm_inv),
            _ => postordered(pattern, col_perm_fwd, &col_perm_inv),
        };
        let symbolic = symbolic_supernodal(pattern, at, &col_perm_fwd, &col_perm_inv)?;
        let req = StackReq::any_of(&[
            factorize_supernodal_numeric_lu_scratch::<usize, f64>(&symbolic, Default::default()),
            factorize_supernodal_numeric_lu_scratch::<usize, f32>(&symbolic, Default::default()),
            solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq),
        ]);
        let scratch = MemBuffer::try_new(req).map_err(|e| format!("LU workspace: {e}"))?;
        Ok(SparseLu {
            ordering,
            col_perm_fwd,
            col_perm_inv,
            symbolic,
            row_perm_fwd: vec![0; n],
            row_perm_inv: vec![0; n],
            transpose_col_ptr,
            transpose_row_idx,
            transpose_source,
            double: Factors::new(),
            single: Factors::new(),
            scratch,
            factorised: None,
        })
    }

    /// Numeric factorisation of `a`, whose pattern is the one given to `new`.
    pub fn factorise(
        &mut self,
        a: SparseColMatRef<'_, usize, f64>,
        precision: FactorPrecision,
        par: Par,
    ) -> Result<(), String> {
        self.factorised = None;
        match precision {
            FactorPrecision::Double => self.factorise_in(a, par, |lu| &mut lu.double),
            FactorPrecision::Single => self.factorise_in(a, par, |lu| &mut lu.single),
        }?;
        self.factorised = Some(precision);
        Ok(())
    }

    fn factorise_in<T: Precision>(
        &mut self,
        a: SparseColMatRef<'_, usize, f64>,
        par: Par,
        factors: impl Fn(&mut Self) -> &mut Factors<T>,
    ) -> Result<(), String> {
        let n = a.ncols();
        let mut f = std::mem::replace(factors(self), Factors::new());
        f.values.clear();
        f.values.extend(a.val().iter().map(|&v| T::from_f64(v)));
        f.transpose_values.clear();
        f.transpose_values
            .extend(self.transpose_source.iter().map(|&k| f.values[k]));
        let result = factorize_supernodal_numeric_lu(
            &mut self.row_perm_fwd,
            &mut self.row_perm_inv,
            &mut f.numeric,
            SparseColMatRef::new(a.symbolic(), &f.values),
            SparseColMatRef::new(
                SymbolicSparseColMatRef::new_checked(
                    n,
                    n,
                    &self.transpose_col_ptr,
                    None,
                    &self.transpose_row_idx,
                ),
                &f.transpose_values,
            ),
            PermRef::new_checked(&self.col_perm_fwd, &self.col_perm_inv, n),
            &self.symbolic,
            par,
            MemStack::new(&mut self.scratch),
            Default::default(),
        );
        *factors(self) = f;
        result.map_err(|e| format!("LU factorisation failed ({e:?}): singular system"))
    }

    /// The precision of the factors held, if any.
    pub fn factorised(&self) -> Option<FactorPrecision> {
        self.factorised
    }

    /// The matrix values the factors held were computed from, in their precision, so
    /// that a resumed run factorises the same matrix again and holds the same factors
    /// (`crate::checkpoint`).
    pub fn held(&self) -> Option<HeldValues<'_>> {
        Some(match self.factorised? {
            FactorPrecision::Double => HeldValues::Double(&self.double.values),
            FactorPrecision::Single => HeldValues::Single(&self.single.values),
        })
    }

    /// Drops the factors held (a resumed run that saved none).
    pub fn forget(&mut self) {
        self.factorised = None;
    }

    /// x ← (LU)⁻¹ x.
    pub fn solve_in_place(&mut self, x: &mut [f64], par: Par) {
        match self.factorised.expect("solve before a factorisation") {
            FactorPrecision::Double => self.solve_in(x, par, |lu| &mut lu.double),
            FactorPrecision::Single => self.solve_in(x, par, |lu| &mut lu.single),
        }
    }

    fn solve_in<T: Precision>(
        &mut self,
        x: &mut [f64],
        par: Par,
        factors: impl Fn(&mut Self) -> &mut Factors<T>,
    ) {
        let n = x.len();
        let mut f = std::mem::replace(factors(self), Factors::new());
        f.solution.clear();
        f.solution.extend(x.iter().map(|&v| T::from_f64(v)));
        f.numeric.solve_in_place_with_conj(
            PermRef::new_checked(&self.row_perm_fwd, &self.row_perm_inv, n),
            PermRef::new_checked(&self.col_perm_fwd, &self.col_perm_inv, n),
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut f.solution, n, 1),
            par,
            MemStack::new(&mut self.scratch),
        );
        for (v, s) in x.iter_mut().zip(&f.solution) {
            *v = s.to_f64();
        }
        *factors(self) = f;
    }
}

/// Aᵀ's column pointers and row indices, and for each of its entries the index of the
/// same entry among A's values (rows come out sorted).
fn transpose(a: SymbolicSparseColMatRef<'_, usize>) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
    let (m, n) = (a.nrows(), a.ncols());
    let mut col_ptr = vec![0usize; m + 1];
    for &i in a.row_idx() {
        col_ptr[i + 1] += 1;
    }
    for i in 0..m {
        col_ptr[i + 1] += col_ptr[i];
    }
    let mut next = col_ptr.clone();
    let nnz = col_ptr[m];
    let (mut row_idx, mut source) = (vec![0usize; nnz], vec![0usize; nnz]);
    for j in 0..n {
        for k in a.col_ptr()[j]..a.col_ptr()[j + 1] {
            let i = a.row_idx()[k];
            row_idx[next[i]] = j;
            source[next[i]] = k;
            next[i] += 1;
        }
    }
    (col_ptr, row_idx, source)
}

/// The column permutation (forward, inverse) of `ordering`.
fn order(
    a: SymbolicSparseColMatRef<'_, usize>,
    ordering: ColumnOrdering,
    coordinates: &[[f64; 2]],
) -> Result<(Vec<usize>, Vec<usize>), String> {
    let n = a.ncols();
    let (mut fwd, mut inv) = (vec![0usize; n], vec![0usize; n]);
    let nnz = a.row_idx().len();
    let fail = |e| format!("{ordering:?} ordering failed: {e:?}");
    match ordering {
        ColumnOrdering::Colamd => {
            let mut mem = MemBuffer::try_new(colamd::order_scratch::<usize>(n, n, nnz))
                .map_err(|e| format!("COLAMD workspace: {e}"))?;
            colamd::order(
                &mut fwd,
                &mut inv,
                a,
                Default::default(),
                MemStack::new(&mut mem),
            )
            .map_err(fail)?;
        }
        ColumnOrdering::Amd => {
            let mut mem = MemBuffer::try_new(amd::order_maybe_unsorted_scratch::<usize>(n, nnz))
                .map_err(|e| format!("AMD workspace: {e}"))?;
            amd::order_maybe_unsorted(
                &mut fwd,
                &mut inv,
                a,
                Default::default(),
                MemStack::new(&mut mem),
            )
            .map_err(fail)?;
        }
        ColumnOrdering::NodeColamd => expand_nodes(&node_colamd(a)?, &mut fwd, &mut inv),
        ColumnOrdering::NestedDissection => {
            expand_nodes(&nested_dissection(a, coordinates), &mut fwd, &mut inv)
        }
    }
    Ok((fwd, inv))
}

/// Node n's columns 3 n .. 3 n + 2 in the order of `nodes`, and the inverse.
fn expand_nodes(nodes: &[usize], fwd: &mut [usize], inv: &mut [usize]) {
    for (k, &node) in nodes.iter().enumerate() {
        for c in 0..3 {
            fwd[3 * k + c] = 3 * node + c;
        }
    }
    for (k, &j) in fwd.iter().enumerate() {
        inv[j] = k;
    }
}

/// COLAMD's order of the node graph: column b holds the nodes of the rows of column 3 b
/// (`crate::pattern`: every node's columns hold whole 3 × 3 blocks).
fn node_colamd(a: SymbolicSparseColMatRef<'_, usize>) -> Result<Vec<usize>, String> {
    let nodes = a.ncols() / 3;
    let mut col_ptr = Vec::with_capacity(nodes + 1);
    let mut row_idx = Vec::with_capacity(a.row_idx().len() / 9);
    col_ptr.push(0);
    for b in 0..nodes {
        row_idx.extend(
            a.row_idx_of_col_raw(3 * b)
                .iter()
                .step_by(3)
                .map(|&i| i / 3),
        );
        col_ptr.push(row_idx.len());
    }
    let graph = SymbolicSparseColMatRef::new_checked(nodes, nodes, &col_ptr, None, &row_idx);
    let (mut fwd, mut inv) = (vec![0usize; nodes], vec![0usize; nodes]);
    let mut mem = MemBuffer::try_new(colamd::order_scratch::<usize>(nodes, nodes, row_idx.len()))
        .map_err(|e| format!("COLAMD workspace: {e}"))?;
    colamd::order(
        &mut fwd,
        &mut inv,
        graph,
        Default::default(),
        MemStack::new(&mut mem),
    )
    .map_err(|e| format!("NodeColamd ordering failed: {e:?}"))?;
    Ok(fwd)
}

/// The permutation followed by a postorder of its column elimination tree, so that
/// every subtree, a supernode's columns among them, is contiguous.
fn postordered(
    a: SymbolicSparseColMatRef<'_, usize>,
    fwd: Vec<usize>,
    inv: &[usize],
) -> (Vec<usize>, Vec<usize>) {
    let (m, n) = (a.nrows(), a.ncols());
    let req = StackReq::all_of(&[
        qr::col_etree_scratch::<usize>(m, n),
        qr::postorder_scratch::<usize>(n),
    ]);
    let mut mem = MemBuffer::new(req);
    let stack = MemStack::new(&mut mem);
    let (mut etree, mut post) = (vec![0usize; n], vec![0usize; n]);
    let etree = qr::col_etree(
        a,
        Some(PermRef::new_checked(&fwd, inv, n)),
        &mut etree,
        stack,
    );
    qr::postorder(&mut post, etree, stack);
    let fwd: Vec<usize> = post.iter().map(|&k| fwd[k]).collect();
    let mut inv = vec![0usize; n];
    for (k, &j) in fwd.iter().enumerate() {
        inv[j] = k;
    }
    (fwd, inv)
}

/// The supernodal symbolic LU of A under the column permutation, as faer's
/// `factorize_symbolic_lu` computes it: column elimination tree, its postorder, the
/// column counts of chol(AᵀA), then the supernodes.
fn symbolic_supernodal(
    a: SymbolicSparseColMatRef<'_, usize>,
    at: SymbolicSparseColMatRef<'_, usize>,
    fwd: &[usize],
    inv: &[usize],
) -> Result<SymbolicSupernodalLu<usize>, String> {
    let (m, n) = (a.nrows(), a.ncols());
    let col_perm = PermRef::new_checked(fwd, inv, n);
    let req = StackReq::all_of(&[
        qr::col_etree_scratch::<usize>(m, n),
        qr::postorder_scratch::<usize>(n),
        qr::column_counts_aat_scratch::<usize>(m, n),
        factorize_supernodal_symbolic_lu_scratch::<usize>(m, n),
    ]);
    let mut mem = MemBuffer::try_new(req).map_err(|e| format!("symbolic LU workspace: {e}"))?;
    let stack = MemStack::new(&mut mem);
    let mut etree = vec![0usize; n];
    let (mut post, mut col_counts, mut min_col) =
        (vec![0usize; n], vec![0usize; n], vec![0usize; m]);
    let etree = qr::col_etree(a, Some(col_perm), &mut etree, stack);
    qr::postorder(&mut post, etree, stack);
    qr::column_counts_ata(
        &mut col_counts,
        &mut min_col,
        at,
        Some(col_perm),
        etree,
        &post,
        stack,
    );
    factorize_supernodal_symbolic_lu(
        a,
        Some(col_perm),
        &min_col,
        etree,
        &col_counts,
        stack,
        SymbolicSupernodalParams::default(),
    )
    .map_err(|e| format!("symbolic LU factorisation failed: {e:?}"))
}
