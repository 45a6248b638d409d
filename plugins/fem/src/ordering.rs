//! Nested dissection of the node graph by recursive coordinate bisection, for the
//! column ordering of the LU (George 1973; the separator rule for AᵀA below).

use faer::sparse::SymbolicSparseColMatRef;

/// Subgraphs of at most this many nodes are not split further.
const LEAF_NODES: usize = 24;

/// The nodes (pattern columns 3 n .. 3 n + 2 are node n) in elimination order: each
/// half before the separator between them. A separator is two layers, the nodes of
/// each half with a neighbour in the other, so that the halves are three edges apart
/// and stay uncoupled in AᵀA, the graph the LU's column elimination tree follows.
pub fn nested_dissection(
    pattern: SymbolicSparseColMatRef<'_, usize>,
    coordinates: &[[f64; 2]],
) -> Vec<usize> {
    let nodes = coordinates.len();
    assert_eq!(pattern.ncols(), 3 * nodes, "three unknowns per node");
    let neighbours: Vec<Vec<usize>> = (0..nodes)
        .map(|b| {
            let rows = pattern.row_idx_of_col_raw(3 * b);
            let mut list: Vec<usize> = rows.iter().map(|&i| i / 3).collect();
            list.dedup();
            list.retain(|&a| a != b);
            list
        })
        .collect();
    let mut dissection = Dissection {
        neighbours: &neighbours,
        coordinates,
        label: vec![0; nodes],
        next_label: 0,
        order: Vec::with_capacity(nodes),
    };
    dissection.split((0..nodes).collect());
    debug_assert_eq!(dissection.order.len(), nodes);
    dissection.order
}

struct Dissection<'a> {
    neighbours: &'a [Vec<usize>],
    coordinates: &'a [[f64; 2]],
    /// Which half of the current split a node is in (labels are never reused).
    label: Vec<usize>,
    next_label: usize,
    order: Vec<usize>,
}

impl Dissection<'_> {
    fn split(&mut self, mut part: Vec<usize>) {
        if part.len() <= LEAF_NODES {
            self.order.extend(part);
            return;
        }
        let extent = |axis: usize| {
            let values = part.iter().map(|&n| self.coordinates[n][axis]);
            values.clone().fold(f64::MIN, f64::max) - values.fold(f64::MAX, f64::min)
        };
        let axis = usize::from(extent(1) > extent(0));
        part.sort_by(|&a, &b| {
            let (ca, cb) = (self.coordinates[a][axis], self.coordinates[b][axis]);
            ca.total_cmp(&cb).then(a.cmp(&b))
        });
        let right = part.split_off(part.len() / 2);
        let (left_label, right_label) = (self.next_label + 1, self.next_label + 2);
        self.next_label += 2;
        for &n in &part {
            self.label[n] = left_label;
        }
        for &n in &right {
            self.label[n] = right_label;
        }
        let touches = |n: usize, other: usize, label: &[usize]| {
            self.neighbours[n].iter().any(|&m| label[m] == other)
        };
        let mut separator = Vec::new();
        let mut halves = [Vec::new(), Vec::new()];
        for (half, (nodes, other)) in [(&part, right_label), (&right, left_label)]
            .into_iter()
            .enumerate()
        {
            for &n in nodes {
                match touches(n, other, &self.label) {
                    true => separator.push(n),
                    false => halves[half].push(n),
                }
            }
        }
        let [left, right] = halves;
        self.split(left);
        self.split(right);
        self.order.extend(separator);
    }
}
