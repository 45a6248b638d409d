//! Import of gmsh MSH 4.1 meshes, ASCII or binary (parsed by mshio 0.4).
//!
//! Linear triangles (element type 2) form the mesh; linear lines (type 1) of curves in a
//! physical group of dimension 1 give the boundary tags, named by `$PhysicalNames` (which
//! mshio skips, so it is read here) or by the group's number when unnamed. Only the nodes
//! that triangles use are kept, in increasing gmsh tag order. Boundary edges are directed
//! with the mesh on their left, whatever the file's line orientation. Points (type 15)
//! are ignored; every other element type is refused by name.

use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};
use std::path::{Path, PathBuf};

use mshio::{ElementType, MshFile};
use sablier_framework::Vec2;

use crate::{BoundaryEdge, Mesh, MeshError};

/// Why a gmsh file gave no mesh; every variant names the file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GmshError {
    #[error("{}: cannot read the file: {message}", path.display())]
    Io { path: PathBuf, message: String },
    #[error(
        "{}: gmsh MSH 4.1 expected, the file is MSH {version} (re-export it: gmsh -save -format msh41, or Mesh.MshFileVersion = 4.1)",
        path.display()
    )]
    Version { path: PathBuf, version: String },
    #[error("{}: not a valid gmsh MSH 4.1 file: {message}", path.display())]
    Parse { path: PathBuf, message: String },
    #[error("{}: the file has no linear triangles (gmsh element type 2)", path.display())]
    NoTriangles { path: PathBuf },
    #[error(
        "{}: {count} {name} element(s) (gmsh type {code}) in entity of dimension {dimension}; only linear triangles (type 2) and lines (type 1) are supported",
        path.display()
    )]
    Unsupported {
        path: PathBuf,
        name: String,
        code: i32,
        dimension: i32,
        count: usize,
    },
    #[error("{}: element {element} names node {node}, which $Nodes does not define", path.display())]
    MissingNode {
        path: PathBuf,
        element: u64,
        node: u64,
    },
    #[error("{}: node {node} has z = {z:e}; a mesh in the plane z = 0 expected", path.display())]
    NotPlanar { path: PathBuf, node: u64, z: f64 },
    #[error(
        "{}: curve {curve} is in several physical groups of dimension 1 ({groups:?}); one boundary tag per curve expected",
        path.display()
    )]
    SeveralGroups {
        path: PathBuf,
        curve: i32,
        groups: Vec<i32>,
    },
    #[error(
        "{}: line element {element} of physical group `{tag}` near ({x:.6e}, {y:.6e}) is not on the boundary of the triangles",
        path.display()
    )]
    NotOnBoundary {
        path: PathBuf,
        element: u64,
        tag: String,
        x: f64,
        y: f64,
    },
    /// Node and triangle numbers in `source` are gmsh's node and element tags.
    #[error("{}: {source}", path.display())]
    Mesh { path: PathBuf, source: MeshError },
}

/// Reads and checks the mesh in the gmsh MSH 4.1 file `path`.
pub fn read(path: &Path) -> Result<Mesh, GmshError> {
    let bytes = std::fs::read(path).map_err(|e| GmshError::Io {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    from_bytes(&bytes, path)
}

/// The mesh in the bytes of a gmsh MSH 4.1 file; `path` names it in errors.
pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Mesh, GmshError> {
    let parse_error = |message: String| GmshError::Parse {
        path: path.to_owned(),
        message,
    };
    let version = format_version(bytes)
        .ok_or_else(|| parse_error("no `$MeshFormat` section at its start".into()))?;
    if version != "4.1" {
        return Err(GmshError::Version {
            path: path.to_owned(),
            version,
        });
    }
    let names = physical_names(bytes).map_err(parse_error)?;
    let msh = mshio::parse_msh_bytes(bytes).map_err(|e| parse_error(describe(&e, bytes)))?;
    Import {
        path,
        msh: &msh,
        names,
    }
    .mesh()
}

/// The version field of the `$MeshFormat` line.
fn format_version(bytes: &[u8]) -> Option<String> {
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(256)]).into_owned();
    let rest = head.trim_start().strip_prefix("$MeshFormat")?;
    rest.split_whitespace().next().map(str::to_owned)
}

/// `$PhysicalNames`: (dimension, tag) → name. gmsh writes it as text in binary files too.
fn physical_names(bytes: &[u8]) -> Result<HashMap<(i32, i32), String>, String> {
    let find = |needle: &[u8]| bytes.windows(needle.len()).position(|w| w == needle);
    let (Some(start), Some(end)) = (find(b"$PhysicalNames"), find(b"$EndPhysicalNames")) else {
        return Ok(HashMap::new());
    };
    let text = String::from_utf8_lossy(&bytes[start + "$PhysicalNames".len()..end.max(start)]);
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let count: usize = lines
        .next()
        .and_then(|l| l.parse().ok())
        .ok_or("$PhysicalNames: a count expected on its first line")?;
    let mut names = HashMap::new();
    for line in lines.take(count) {
        let bad = || format!("$PhysicalNames: `dimension tag \"name\"` expected, got `{line}`");
        let mut fields = line.splitn(3, char::is_whitespace);
        let dimension = fields.next().and_then(|f| f.parse().ok()).ok_or_else(bad)?;
        let tag = fields.next().and_then(|f| f.parse().ok()).ok_or_else(bad)?;
        let name = fields.next().unwrap_or("").trim().trim_matches('"');
        names.insert((dimension, tag), name.to_owned());
    }
    Ok(names)
}

/// mshio's backtrace in one line, with the line (or byte) where it failed.
fn describe(error: &mshio::MshParserError<&[u8]>, bytes: &[u8]) -> String {
    let trace = error.filtered_backtrace();
    let Some(&(rest, _)) = trace.first() else {
        return "a section is malformed, unclosed or truncated (mshio gives no detail)".into();
    };
    // `rest` points into `bytes` (mshio parses sub-slices of the file).
    let offset = (rest.as_ptr() as usize)
        .saturating_sub(bytes.as_ptr() as usize)
        .min(bytes.len());
    let line = bytes[..offset].iter().filter(|&&b| b == b'\n').count() + 1;
    let steps: Vec<String> = trace
        .iter()
        .rev()
        .map(|(_, kind)| kind.context().map_or(kind.to_string(), str::to_owned))
        .collect();
    format!("{} (line {line}, byte {offset})", steps.join(": "))
}

/// One file being imported.
struct Import<'a> {
    path: &'a Path,
    msh: &'a MshFile<u64, i32, f64>,
    names: HashMap<(i32, i32), String>,
}

impl Import<'_> {
    fn mesh(&self) -> Result<Mesh, GmshError> {
        let coordinates = self.nodes()?;
        let mut triangles = Vec::new();
        let mut lines = Vec::new();
        for block in self
            .msh
            .data
            .elements
            .iter()
            .flat_map(|e| &e.element_blocks)
        {
            match block.element_type {
                ElementType::Tri3 => triangles.extend(block.elements.iter()),
                ElementType::Lin2 => {
                    lines.extend(block.elements.iter().map(|e| (block.entity_tag, e)))
                }
                ElementType::Pnt => {}
                other => {
                    return Err(GmshError::Unsupported {
                        path: self.path.to_owned(),
                        name: element_name(other),
                        code: other as i32,
                        dimension: block.entity_dim,
                        count: block.elements.len(),
                    });
                }
            }
        }
        if triangles.is_empty() {
            return Err(GmshError::NoTriangles {
                path: self.path.to_owned(),
            });
        }
        let used: BTreeSet<u64> = triangles
            .iter()
            .flat_map(|e| e.nodes.iter().copied())
            .collect();
        let mut index = HashMap::with_capacity(used.len());
        let mut nodes = Vec::with_capacity(used.len());
        for &tag in &used {
            let &[x, y, z] = coordinates
                .get(&tag)
                .ok_or_else(|| GmshError::MissingNode {
                    path: self.path.to_owned(),
                    element: triangles
                        .iter()
                        .find(|e| e.nodes.contains(&tag))
                        .map_or(0, |e| e.element_tag),
                    node: tag,
                })?;
            if z.abs() > 1e-12 * x.abs().max(y.abs()).max(1.0) {
                return Err(GmshError::NotPlanar {
                    path: self.path.to_owned(),
                    node: tag,
                    z,
                });
            }
            index.insert(tag, nodes.len());
            nodes.push(Vec2::new(x, y));
        }
        let node_tags: Vec<u64> = used.iter().copied().collect();
        let element_tags: Vec<u64> = triangles.iter().map(|e| e.element_tag).collect();
        let triangles: Vec<[usize; 3]> = triangles
            .iter()
            .map(|e| [0, 1, 2].map(|k| index[&e.nodes[k]]))
            .collect();
        let (mut boundary, tags, origin) = self.boundary(&lines, &index, &nodes)?;
        domain_on_the_left(&mut boundary, &triangles, &nodes);
        Mesh::new(nodes.clone(), triangles, boundary.clone(), tags.clone()).map_err(|source| {
            match source {
                MeshError::NotOnBoundary { a, b } => {
                    let k = boundary.iter().position(|e| e.nodes == [a, b]).unwrap_or(0);
                    let mid = 0.5 * (nodes[a] + nodes[b]);
                    GmshError::NotOnBoundary {
                        path: self.path.to_owned(),
                        element: origin[k],
                        tag: tags[boundary[k].tag].clone(),
                        x: mid.x,
                        y: mid.y,
                    }
                }
                source => GmshError::Mesh {
                    path: self.path.to_owned(),
                    source: gmsh_numbering(source, &node_tags, &element_tags),
                },
            }
        })
    }

    /// Node tag → coordinates. mshio drops the tags of a block whose tags are dense
    /// (max − min + 1 = count): they are then numbered in file order from the smallest,
    /// as gmsh writes them.
    fn nodes(&self) -> Result<HashMap<u64, [f64; 3]>, GmshError> {
        let Some(section) = &self.msh.data.nodes else {
            return Ok(HashMap::new());
        };
        let mut coordinates = HashMap::new();
        let mut next = section.min_node_tag;
        for block in &section.node_blocks {
            let tags: Vec<u64> = match &block.node_tags {
                Some(map) => {
                    let mut tags = vec![0; block.nodes.len()];
                    for (&tag, &i) in map {
                        tags[i] = tag;
                    }
                    tags
                }
                None => (next..next + block.nodes.len() as u64).collect(),
            };
            next += block.nodes.len() as u64;
            for (tag, node) in tags.into_iter().zip(&block.nodes) {
                coordinates.insert(tag, [node.x, node.y, node.z]);
            }
        }
        Ok(coordinates)
    }

    /// Boundary edges from the lines of curves in a physical group, the tag names (by
    /// group number) and the gmsh element of each edge. Lines of curves in no group are
    /// left out: [`Mesh::new`] then reports their edges untagged.
    #[allow(clippy::type_complexity)]
    fn boundary(
        &self,
        lines: &[(i32, &mshio::Element<u64>)],
        index: &HashMap<u64, usize>,
        nodes: &[Vec2],
    ) -> Result<(Vec<BoundaryEdge>, Vec<String>, Vec<u64>), GmshError> {
        let mut group_of_curve = HashMap::new();
        for curve in self.msh.data.entities.iter().flat_map(|e| &e.curves) {
            match curve.physical_tags.as_slice() {
                [] => {}
                [group] => {
                    group_of_curve.insert(curve.tag, *group);
                }
                groups => {
                    return Err(GmshError::SeveralGroups {
                        path: self.path.to_owned(),
                        curve: curve.tag,
                        groups: groups.to_vec(),
                    });
                }
            }
        }
        let groups: BTreeSet<i32> = lines
            .iter()
            .filter_map(|(curve, _)| group_of_curve.get(curve).copied())
            .collect();
        let tag_of: BTreeMap<i32, usize> =
            groups.iter().enumerate().map(|(k, &g)| (g, k)).collect();
        let tags = groups
            .iter()
            .map(|&g| {
                self.names
                    .get(&(1, g))
                    .cloned()
                    .unwrap_or_else(|| g.to_string())
            })
            .collect();
        let mut boundary = Vec::new();
        let mut origin = Vec::new();
        for (curve, element) in lines {
            let Some(group) = group_of_curve.get(curve) else {
                continue;
            };
            let ends = [0, 1].map(|k| index.get(&element.nodes[k]).copied());
            let [Some(a), Some(b)] = ends else {
                let tagged = element.nodes.iter().find(|n| index.contains_key(n));
                let at = tagged.map_or(Vec2::new(f64::NAN, f64::NAN), |n| nodes[index[n]]);
                return Err(GmshError::NotOnBoundary {
                    path: self.path.to_owned(),
                    element: element.element_tag,
                    tag: self
                        .names
                        .get(&(1, *group))
                        .cloned()
                        .unwrap_or_else(|| group.to_string()),
                    x: at.x,
                    y: at.y,
                });
            };
            boundary.push(BoundaryEdge {
                nodes: [a, b],
                tag: tag_of[group],
            });
            origin.push(element.element_tag);
        }
        Ok((boundary, tags, origin))
    }
}

/// Directs each boundary edge with its triangle on its left (as the generators do), so
/// that (dy, −dx) / length is the outward normal whichever way the file runs its lines.
fn domain_on_the_left(boundary: &mut [BoundaryEdge], triangles: &[[usize; 3]], nodes: &[Vec2]) {
    let mut counter_clockwise = HashSet::with_capacity(3 * triangles.len());
    for &[a, b, c] in triangles {
        let tri = if crate::triangle_area(nodes, [a, b, c]) >= 0.0 {
            [a, b, c]
        } else {
            [a, c, b]
        };
        counter_clockwise.extend((0..3).map(|k| (tri[k], tri[(k + 1) % 3])));
    }
    for edge in boundary {
        let [a, b] = edge.nodes;
        if !counter_clockwise.contains(&(a, b)) && counter_clockwise.contains(&(b, a)) {
            edge.nodes = [b, a];
        }
    }
}

/// `error` with gmsh's node and element tags in place of the mesh's indices.
fn gmsh_numbering(error: MeshError, node_tags: &[u64], element_tags: &[u64]) -> MeshError {
    let node = |i: usize| node_tags.get(i).map_or(i, |&t| t as usize);
    let element = |i: usize| element_tags.get(i).map_or(i, |&t| t as usize);
    match error {
        MeshError::Degenerate {
            triangle,
            x,
            y,
            area,
        } => MeshError::Degenerate {
            triangle: element(triangle),
            x,
            y,
            area,
        },
        MeshError::Inverted { triangle, x, y } => MeshError::Inverted {
            triangle: element(triangle),
            x,
            y,
        },
        MeshError::NonManifold { a, b, x, y } => MeshError::NonManifold {
            a: node(a),
            b: node(b),
            x,
            y,
        },
        MeshError::Untagged { a, b, x, y } => MeshError::Untagged {
            a: node(a),
            b: node(b),
            x,
            y,
        },
        other => other,
    }
}

/// A readable name for an unsupported gmsh element type.
fn element_name(kind: ElementType) -> String {
    match kind {
        ElementType::Qua4 => "quadrangle (Qua4)".into(),
        ElementType::Tri6 => "quadratic triangle (Tri6)".into(),
        ElementType::Lin3 => "quadratic line (Lin3)".into(),
        ElementType::Qua8 | ElementType::Qua9 => format!("quadratic quadrangle ({kind:?})"),
        ElementType::Tet4 | ElementType::Hex8 | ElementType::Pri6 | ElementType::Pyr5 => {
            format!("3D ({kind:?})")
        }
        other => format!("{other:?}"),
    }
}
