//! The sparsity pattern of the coupled (u_x, u_y, p) system and the colouring of the
//! triangles that lets threads scatter element contributions without conflict.
//!
//! Unknowns are interleaved per node, dof 3 n + c. Every node's three columns hold the
//! same rows: the three dofs of each neighbour node, neighbours in increasing order. So
//! entry (3 a + i, 3 b + k) sits at col_ptr[3 b + k] + 3 · (rank of a among b's
//! neighbours) + i, and one rank per (a, b) node pair of a triangle locates all nine.

use faer::sparse::SymbolicSparseColMat;

/// The pattern and, per triangle, the rank of node a among the neighbours of node b.
pub struct Pattern {
    pub symbolic: SymbolicSparseColMat<usize>,
    /// rank[t][3 a + b].
    pub rank: Vec<[u32; 9]>,
    /// Position of each node's own 3×3 block in its columns (rank of b among its own).
    pub self_rank: Vec<u32>,
    /// Triangles grouped so that no two triangles of a group share a node.
    pub colours: Vec<Vec<usize>>,
}

impl Pattern {
    pub fn new(nodes: usize, triangles: &[[usize; 3]]) -> Self {
        let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); nodes];
        for t in triangles {
            for &a in t {
                for &b in t {
                    neighbours[b].push(a as u32);
                }
            }
        }
        for list in &mut neighbours {
            list.sort_unstable();
            list.dedup();
        }
        let mut col_ptr = Vec::with_capacity(3 * nodes + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for list in &neighbours {
            for _ in 0..3 {
                for &a in list {
                    row_idx.extend([3 * a as usize, 3 * a as usize + 1, 3 * a as usize + 2]);
                }
                col_ptr.push(row_idx.len());
            }
        }
        let rank_of = |a: usize, b: usize| {
            neighbours[b]
                .binary_search(&(a as u32))
                .expect("a and b share a triangle") as u32
        };
        let rank = triangles
            .iter()
            .map(|t| std::array::from_fn(|ab| rank_of(t[ab / 3], t[ab % 3])))
            .collect();
        let self_rank = (0..nodes).map(|b| rank_of(b, b)).collect();
        let symbolic =
            SymbolicSparseColMat::new_checked(3 * nodes, 3 * nodes, col_ptr, None, row_idx);
        Pattern {
            symbolic,
            rank,
            self_rank,
            colours: colour(nodes, triangles),
        }
    }

    /// Index in the value array of entry (3 a + i, 3 b + k), given the rank of a in b.
    #[inline]
    pub fn position(&self, b: usize, k: usize, rank: u32, i: usize) -> usize {
        self.symbolic.col_ptr()[3 * b + k] + 3 * rank as usize + i
    }
}

/// Greedy colouring: each triangle takes the first colour none of its nodes has yet.
fn colour(nodes: usize, triangles: &[[usize; 3]]) -> Vec<Vec<usize>> {
    let mut used: Vec<u128> = vec![0; nodes];
    let mut colours: Vec<Vec<usize>> = Vec::new();
    for (t, tri) in triangles.iter().enumerate() {
        let taken = used[tri[0]] | used[tri[1]] | used[tri[2]];
        let c = (!taken).trailing_zeros() as usize;
        assert!(
            c < 128,
            "more than 128 colours: a node with over 127 triangles"
        );
        if c == colours.len() {
            colours.push(Vec::new());
        }
        colours[c].push(t);
        for &n in tri {
            used[n] |= 1 << c;
        }
    }
    colours
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_never_share_a_node_and_positions_hit_the_right_rows() {
        let triangles = [[0, 1, 2], [1, 3, 2], [2, 3, 4], [0, 2, 4]];
        let pattern = Pattern::new(5, &triangles);
        for group in &pattern.colours {
            let mut seen = [false; 5];
            for &t in group {
                for &n in &triangles[t] {
                    assert!(!seen[n], "node {n} twice in one colour");
                    seen[n] = true;
                }
            }
        }
        let rows = pattern.symbolic.row_idx();
        for (t, tri) in triangles.iter().enumerate() {
            for ab in 0..9 {
                let (a, b) = (tri[ab / 3], tri[ab % 3]);
                for k in 0..3 {
                    for i in 0..3 {
                        let at = pattern.position(b, k, pattern.rank[t][ab], i);
                        assert_eq!(rows[at], 3 * a + i);
                    }
                }
            }
        }
    }
}
