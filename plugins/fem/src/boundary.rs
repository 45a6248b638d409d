//! Boundary conditions per tagged boundary, resolved to conditions per node.
//!
//! A node on several boundaries takes the strongest condition: wall, then imposed
//! velocity, then slip, then open (pressure). A node where slip boundaries of different
//! directions meet (a corner) has both components fixed at zero.

use std::collections::HashMap;

use sablier_framework::{InputError, Vec2};
use sablier_mesh::Mesh;

use crate::expr::Expression;
use crate::params::{BoundarySpec, Profile};

/// What constrains the velocity of one node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VelocityCondition {
    Free,
    /// u = value.
    Fixed(Vec2),
    /// u·n = 0 with n the unit outward normal.
    Slip(Vec2),
}

/// A boundary edge, its tag and its outward normal times its length.
#[derive(Clone, Copy, Debug)]
pub struct TaggedEdge {
    pub nodes: [usize; 2],
    pub tag: usize,
    pub normal_length: Vec2,
}

/// Node conditions and the natural (traction) terms of one mesh.
#[derive(Clone, Debug)]
pub struct Conditions {
    pub velocity: Vec<VelocityCondition>,
    /// The boundary tag whose condition a constrained node takes (for reaction forces).
    pub owner: Vec<Option<usize>>,
    /// Every boundary edge with its outward normal.
    pub edges: Vec<TaggedEdge>,
    /// The imposed pressure of each tag that is an open boundary.
    pub open_pressure: Vec<Option<f64>>,
    /// The node whose pressure is fixed at 0 when no boundary imposes a pressure.
    pub pressure_pin: Option<usize>,
}

fn rank(c: &BoundarySpec) -> u8 {
    match c {
        BoundarySpec::Wall {} => 3,
        BoundarySpec::Velocity { .. } => 2,
        BoundarySpec::Slip {} => 1,
        BoundarySpec::Pressure { .. } => 0,
    }
}

/// Imposed velocity at a point, from one of the three forms.
enum Imposed {
    Value(Vec2),
    Expression(Expression, Expression),
    Profile(usize, Vec<[f64; 3]>),
}

impl Imposed {
    fn parse(spec: &BoundarySpec, key: &str) -> Result<Option<Imposed>, InputError> {
        let BoundarySpec::Velocity {
            value,
            expression,
            profile,
        } = spec
        else {
            return Ok(None);
        };
        let given = [value.is_some(), expression.is_some(), profile.is_some()];
        if given.iter().filter(|g| **g).count() != 1 {
            return Err(InputError::at(
                key,
                "an imposed velocity needs exactly one of `value`, `expression`, `profile`",
            ));
        }
        if let Some(v) = value {
            return Ok(Some(Imposed::Value(Vec2::from(*v))));
        }
        if let Some([ex, ey]) = expression {
            let parse = |text: &str, c: &str| {
                Expression::parse(text)
                    .map_err(|m| InputError::at(format!("{key}.expression"), format!("{c}: {m}")))
            };
            return Ok(Some(Imposed::Expression(
                parse(ex, "ux")?,
                parse(ey, "uy")?,
            )));
        }
        let Profile { along, points } = profile.as_ref().expect("one form is given");
        let axis = match along.as_str() {
            "x" => 0,
            "y" => 1,
            other => {
                return Err(InputError::at(
                    format!("{key}.profile.along"),
                    format!("\"x\" or \"y\", got \"{other}\""),
                ));
            }
        };
        if points.len() < 2
            || points
                .windows(2)
                .any(|w| w[1][0].partial_cmp(&w[0][0]) != Some(std::cmp::Ordering::Greater))
        {
            return Err(InputError::at(
                format!("{key}.profile.points"),
                "at least two rows [s, ux, uy] with s strictly increasing",
            ));
        }
        Ok(Some(Imposed::Profile(axis, points.clone())))
    }

    fn at(&self, point: Vec2) -> Vec2 {
        match self {
            Imposed::Value(v) => *v,
            Imposed::Expression(ex, ey) => {
                Vec2::new(ex.eval(point.x, point.y), ey.eval(point.x, point.y))
            }
            Imposed::Profile(axis, rows) => {
                let s = point[*axis].clamp(rows[0][0], rows[rows.len() - 1][0]);
                let k = rows.partition_point(|r| r[0] <= s).clamp(1, rows.len() - 1);
                let (a, b) = (rows[k - 1], rows[k]);
                let w = (s - a[0]) / (b[0] - a[0]);
                Vec2::new(a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]))
            }
        }
    }
}

/// Resolves the case's boundary conditions on `mesh`. `section` is the key of the
/// `[fluid]` table, for messages.
pub fn resolve(
    mesh: &Mesh,
    specs: &std::collections::BTreeMap<String, BoundarySpec>,
    section: &str,
) -> Result<Conditions, InputError> {
    let tags = mesh.tags();
    for name in specs.keys() {
        if mesh.tag_index(name).is_none() {
            return Err(InputError::at(
                format!("{section}.boundaries.{name}"),
                format!(
                    "names no boundary of the mesh (its boundaries: {})",
                    tags.join(", ")
                ),
            ));
        }
    }
    let mut per_tag = Vec::with_capacity(tags.len());
    for name in tags {
        let key = format!("{section}.boundaries.{name}");
        let spec = specs.get(name).ok_or_else(|| {
            InputError::at(
                &key,
                format!(
                    "the mesh boundary `{name}` has no condition (wall, velocity, pressure or slip)"
                ),
            )
        })?;
        if let BoundarySpec::Pressure { value } = spec
            && !value.is_finite()
        {
            return Err(InputError::at(format!("{key}.value"), "must be finite"));
        }
        per_tag.push((spec, Imposed::parse(spec, &key)?));
    }
    let nodes = mesh.nodes();
    let n = nodes.len();
    let mut best: Vec<Option<(u8, usize)>> = vec![None; n];
    let mut slip_normals: Vec<Vec<Vec2>> = vec![Vec::new(); n];
    let mut edges = Vec::with_capacity(mesh.boundary().len());
    let directed = directed_boundary_edges(mesh);
    for edge in mesh.boundary() {
        let (spec, _) = &per_tag[edge.tag];
        let [a, b] = edge.nodes;
        let [from, to] = directed[&(a.min(b), a.max(b))];
        let along = nodes[to] - nodes[from];
        let normal_length = Vec2::new(along.y, -along.x);
        edges.push(TaggedEdge {
            nodes: [a, b],
            tag: edge.tag,
            normal_length,
        });
        if let BoundarySpec::Slip {} = spec {
            let unit = normal_length.normalize();
            slip_normals[a].push(unit);
            slip_normals[b].push(unit);
        }
        for node in [a, b] {
            let candidate = (rank(spec), edge.tag);
            if best[node].is_none_or(|(r, _)| candidate.0 > r) {
                best[node] = Some(candidate);
            }
        }
    }
    let mut velocity = vec![VelocityCondition::Free; n];
    let mut owner = vec![None; n];
    for node in 0..n {
        let Some((_, tag)) = best[node] else { continue };
        let (spec, imposed) = &per_tag[tag];
        velocity[node] = match spec {
            BoundarySpec::Wall {} => VelocityCondition::Fixed(Vec2::zeros()),
            BoundarySpec::Velocity { .. } => {
                VelocityCondition::Fixed(imposed.as_ref().expect("parsed").at(nodes[node]))
            }
            BoundarySpec::Slip {} => slip_condition(&slip_normals[node]),
            BoundarySpec::Pressure { .. } => continue,
        };
        owner[node] = Some(tag);
    }
    let open_pressure: Vec<Option<f64>> = per_tag
        .iter()
        .map(|(spec, _)| match spec {
            BoundarySpec::Pressure { value } => Some(*value),
            _ => None,
        })
        .collect();
    let pressure_pin = open_pressure
        .iter()
        .all(Option::is_none)
        .then(|| nearest_to_centroid(nodes));
    Ok(Conditions {
        velocity,
        owner,
        edges,
        open_pressure,
        pressure_pin,
    })
}

/// Each boundary edge as its triangle runs it (counter-clockwise): the outward normal of
/// a directed edge a → b is (b − a) turned clockwise.
fn directed_boundary_edges(mesh: &Mesh) -> HashMap<(usize, usize), [usize; 2]> {
    let mut directed = HashMap::with_capacity(mesh.boundary().len());
    let wanted: std::collections::HashSet<(usize, usize)> = mesh
        .boundary()
        .iter()
        .map(|e| (e.nodes[0].min(e.nodes[1]), e.nodes[0].max(e.nodes[1])))
        .collect();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let key = (a.min(b), a.max(b));
            if wanted.contains(&key) {
                directed.insert(key, [a, b]);
            }
        }
    }
    directed
}

fn slip_condition(normals: &[Vec2]) -> VelocityCondition {
    let first = normals[0];
    if normals.iter().all(|n| n.dot(&first) > 1.0 - 1e-9) {
        VelocityCondition::Slip(normals.iter().sum::<Vec2>().normalize())
    } else {
        VelocityCondition::Fixed(Vec2::zeros())
    }
}

fn nearest_to_centroid(nodes: &[Vec2]) -> usize {
    let centroid = nodes.iter().sum::<Vec2>() / nodes.len() as f64;
    (0..nodes.len())
        .min_by(|&i, &j| {
            (nodes[i] - centroid)
                .norm_squared()
                .total_cmp(&(nodes[j] - centroid).norm_squared())
        })
        .expect("a mesh has nodes")
}
