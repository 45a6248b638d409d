//! A rectangle meshed to a size field on a balanced quadtree: the mesh a moving refinement
//! can be rebuilt on without moving the nodes it keeps.
//!
//! The rectangle is cut into root cells of side at most `h_max`; a cell is split into four
//! while its side exceeds [`SPLIT_FACTOR`] · h at its centre and it is coarser than the
//! finest level (see `Lattice::new`). The sizes are powers of two of the finest: the
//! field decides where each size ends, not the size itself. The tree is then 2:1 balanced: two leaves that
//! share an edge differ by at most one level. Every node lies on one lattice fixed by the
//! rectangle and the two limits alone, and its coordinates are computed from its lattice
//! index the same way on every mesh: two meshes of the same generator share the nodes of
//! the leaves they share, bit for bit. Carrying a P1 field from one to the other is then
//! exact at every shared node (`sablier_fem::remesh::NodeMap`), and the transfer's
//! interpolation error is confined to where the refinement moved.
//!
//! Each leaf is triangulated on its own, the same way whatever its surroundings: a leaf
//! with no finer neighbour is cut along a diagonal that alternates with the parity of its
//! index (a symmetric pattern, no preferred direction over two cells); a leaf with a finer
//! neighbour, whose edge carries that neighbour's corner as a hanging node, is fanned from
//! a node at its centre. The smallest angle is 45° (the fan's) and the largest 90°.

use std::collections::{BTreeMap, HashSet};

use sablier_framework::Vec2;

use crate::graded::GradedRectangle;
use crate::rectangle::RECTANGLE_TAGS;
use crate::{BoundaryEdge, GenerateError, Mesh};

/// The side s of a leaf that stands for an edge length h: two right triangles of legs s
/// cover s², an equilateral triangle of edge h covers √3/4 h², so s = 0.93 h gives the
/// same number of triangles per area as `GradedRectangle::mesh` at the same field.
pub const SIDE_PER_SIZE: f64 = 0.93;

/// A leaf is split while its side exceeds this times h at its centre: √2 · SIDE_PER_SIZE,
/// the sides rounded to the nearest power of two of the finest in the logarithm, so that
/// the leaves between two levels are on average as large as the field asks.
pub const SPLIT_FACTOR: f64 = std::f64::consts::SQRT_2 * SIDE_PER_SIZE;

/// A cell: its level (0 for the roots) and its index (i, j) among the cells of that level.
type Cell = (u32, u64, u64);

/// The lattice: root cells, finest level, and the points (indices in units of half the
/// finest cell side, so that the centres of the finest cells are on it too).
struct Lattice {
    min: Vec2,
    max: Vec2,
    roots: [u64; 2],
    depth: u32,
}

impl Lattice {
    /// The finest side is at most [`SIDE_PER_SIZE`] · `h_min`, the roots are that side
    /// times the largest power of two that keeps them within `h_max`, as many as tile the
    /// rectangle.
    fn new(rectangle: &GradedRectangle) -> Lattice {
        let extent = rectangle.max - rectangle.min;
        let finest = SIDE_PER_SIZE * rectangle.h_min;
        let depth = (rectangle.h_max / finest).log2().floor().max(0.0) as u32;
        let root = finest * f64::from(1u32 << depth);
        let roots = [extent.x, extent.y].map(|l| (l / root).ceil().max(1.0) as u64);
        Lattice {
            min: rectangle.min,
            max: rectangle.max,
            roots,
            depth,
        }
    }

    /// The number of half-finest units across the rectangle in x and y.
    fn span(&self) -> [u64; 2] {
        self.roots.map(|r| r << (self.depth + 1))
    }

    /// A cell's lower-left point and its side, in half-finest units.
    fn corner_and_side(&self, (level, i, j): Cell) -> ([u64; 2], u64) {
        let side = 2u64 << (self.depth - level);
        ([i * side, j * side], side)
    }

    /// A lattice point's coordinates: the same bits for the same index on every mesh, the
    /// rectangle's own sides exactly on its edges.
    fn position(&self, point: [u64; 2]) -> Vec2 {
        let span = self.span();
        let at = |c: usize| {
            if point[c] == span[c] {
                self.max[c]
            } else {
                self.min[c] + (self.max[c] - self.min[c]) * (point[c] as f64 / span[c] as f64)
            }
        };
        Vec2::new(at(0), at(1))
    }

    fn centre(&self, cell: Cell) -> Vec2 {
        let ([x, y], side) = self.corner_and_side(cell);
        self.position([x + side / 2, y + side / 2])
    }

    fn side_length(&self, level: u32) -> f64 {
        let extent = self.max - self.min;
        (extent.x / self.roots[0] as f64).max(extent.y / self.roots[1] as f64)
            / f64::from(1 << level)
    }

    /// Cells of `level` per row and column.
    fn cells(&self, level: u32) -> [u64; 2] {
        self.roots.map(|r| r << level)
    }
}

impl GradedRectangle {
    /// The rectangle meshed on a balanced quadtree to `size` (clamped to
    /// [`h_min`, `h_max`]); see the module's description.
    pub fn quadtree_mesh(&self, size: &dyn Fn(Vec2) -> f64) -> Result<Mesh, GenerateError> {
        self.check_field(size)?;
        let lattice = Lattice::new(self);
        let mut leaves = refined_leaves(&lattice, &|p| self.clamped(size, p));
        balance(&lattice, &mut leaves);
        triangulate(&lattice, &leaves)
    }
}

/// The leaves of the size criterion alone, before balancing.
fn refined_leaves(lattice: &Lattice, h: &dyn Fn(Vec2) -> f64) -> HashSet<Cell> {
    let mut leaves = HashSet::new();
    let [nx, ny] = lattice.roots;
    let mut stack: Vec<Cell> = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (0, i, j)))
        .collect();
    while let Some(cell @ (level, i, j)) = stack.pop() {
        let split = level < lattice.depth
            && lattice.side_length(level) > SPLIT_FACTOR * h(lattice.centre(cell));
        if split {
            stack.extend(children(level, i, j));
        } else {
            leaves.insert(cell);
        }
    }
    leaves
}

fn children(level: u32, i: u64, j: u64) -> [Cell; 4] {
    let (i, j) = (2 * i, 2 * j);
    [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)].map(|(a, b)| (level + 1, a, b))
}

/// The leaf that covers `cell` (itself or an ancestor), if any; `None` where `cell` is
/// split further, or outside the rectangle.
fn covering(lattice: &Lattice, leaves: &HashSet<Cell>, (level, i, j): Cell) -> Option<Cell> {
    let [nx, ny] = lattice.cells(level);
    if i >= nx || j >= ny {
        return None;
    }
    (0..=level)
        .rev()
        .map(|up| (up, i >> (level - up), j >> (level - up)))
        .find(|c| leaves.contains(c))
}

/// The four cells of a cell's own level across its edges (bottom, right, top, left), where
/// inside the rectangle.
fn neighbours((level, i, j): Cell) -> [Option<Cell>; 4] {
    [
        j.checked_sub(1).map(|j| (level, i, j)),
        Some((level, i + 1, j)),
        Some((level, i, j + 1)),
        i.checked_sub(1).map(|i| (level, i, j)),
    ]
}

/// Splits leaves until no two leaves sharing an edge differ by more than one level. The
/// balanced refinement of a tree is unique, so the order of the splits does not matter.
fn balance(lattice: &Lattice, leaves: &mut HashSet<Cell>) {
    let mut pending: Vec<Cell> = leaves.iter().copied().collect();
    while let Some(cell @ (level, i, j)) = pending.pop() {
        if level < 2 || !leaves.contains(&cell) {
            continue;
        }
        // The cells of the parent's level across the parent's edges must be leaves or
        // split: a coarser leaf there is split, and its children checked in turn.
        for across in neighbours((level - 1, i / 2, j / 2)).into_iter().flatten() {
            if let Some(coarse @ (l, ci, cj)) = covering(lattice, leaves, across)
                && l + 1 < level
            {
                leaves.remove(&coarse);
                let split = children(l, ci, cj);
                leaves.extend(split);
                pending.extend(split);
            }
        }
    }
}

/// Whether the edge of `cell` towards `across` carries a hanging node: the cell across
/// is split further than `cell`.
fn hanging(lattice: &Lattice, leaves: &HashSet<Cell>, across: Option<Cell>) -> bool {
    across.is_some_and(|c| {
        let [nx, ny] = lattice.cells(c.0);
        c.1 < nx && c.2 < ny && covering(lattice, leaves, c).is_none()
    })
}

/// The mesh of the balanced leaves, nodes numbered in the order the leaves (sorted by
/// level, row, column) first reach them.
fn triangulate(lattice: &Lattice, leaves: &HashSet<Cell>) -> Result<Mesh, GenerateError> {
    let mut sorted: Vec<Cell> = leaves.iter().copied().collect();
    sorted.sort_unstable_by_key(|&(level, i, j)| (level, j, i));
    let mut index: BTreeMap<[u64; 2], usize> = BTreeMap::new();
    let mut nodes = Vec::new();
    let mut node = |point: [u64; 2]| {
        *index.entry(point).or_insert_with(|| {
            nodes.push(lattice.position(point));
            nodes.len() - 1
        })
    };
    let mut triangles = Vec::with_capacity(2 * sorted.len());
    let mut boundary = Vec::new();
    let span = lattice.span();
    for &cell in &sorted {
        let ([x, y], s) = lattice.corner_and_side(cell);
        let corners = [[x, y], [x + s, y], [x + s, y + s], [x, y + s]];
        let midpoints = [
            [x + s / 2, y],
            [x + s, y + s / 2],
            [x + s / 2, y + s],
            [x, y + s / 2],
        ];
        let across = neighbours(cell);
        let hangs = across.map(|c| hanging(lattice, leaves, c));
        let c = corners.map(&mut node);
        if !hangs.contains(&true) {
            if (cell.1 + cell.2) % 2 == 0 {
                triangles.extend([[c[0], c[1], c[2]], [c[0], c[2], c[3]]]);
            } else {
                triangles.extend([[c[0], c[1], c[3]], [c[1], c[2], c[3]]]);
            }
        } else {
            let centre = node([x + s / 2, y + s / 2]);
            let mut ring = Vec::with_capacity(8);
            for side in 0..4 {
                ring.push(c[side]);
                if hangs[side] {
                    ring.push(node(midpoints[side]));
                }
            }
            for k in 0..ring.len() {
                triangles.push([centre, ring[k], ring[(k + 1) % ring.len()]]);
            }
        }
        // The rectangle's sides: bottom, right, top, left, as `RECTANGLE_TAGS`.
        let on_side = [y == 0, x + s == span[0], y + s == span[1], x == 0];
        for side in (0..4).filter(|&k| on_side[k]) {
            boundary.push(BoundaryEdge {
                nodes: [c[side], c[(side + 1) % 4]],
                tag: side,
            });
        }
    }
    let tags = RECTANGLE_TAGS.iter().map(|t| t.to_string()).collect();
    Ok(Mesh::new(nodes, triangles, boundary, tags)?)
}
