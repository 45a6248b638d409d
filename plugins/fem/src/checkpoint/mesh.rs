//! A remeshed fluid's mesh in a checkpoint: nodes, triangles, boundary edges and tags,
//! checked again by `Mesh::new` on load.

use sablier_framework::checkpoint::codec::{Decoded, Decoder, Encoder};
use sablier_mesh::{BoundaryEdge, Mesh};

pub fn encode(mesh: &Mesh, e: &mut Encoder) {
    e.vec2s(mesh.nodes());
    e.u64(mesh.triangles().len() as u64);
    for t in mesh.triangles() {
        t.iter().for_each(|&n| e.u64(n as u64));
    }
    e.u64(mesh.boundary().len() as u64);
    for edge in mesh.boundary() {
        e.u64(edge.nodes[0] as u64);
        e.u64(edge.nodes[1] as u64);
        e.u64(edge.tag as u64);
    }
    e.u64(mesh.tags().len() as u64);
    mesh.tags().iter().for_each(|t| e.text(t));
}

pub fn decode(d: &mut Decoder) -> Decoded<Mesh> {
    let nodes = d.vec2s()?;
    let count = index(d)?;
    let mut triangles = Vec::new();
    for _ in 0..count {
        triangles.push([index(d)?, index(d)?, index(d)?]);
    }
    let count = index(d)?;
    let mut boundary = Vec::new();
    for _ in 0..count {
        let nodes = [index(d)?, index(d)?];
        boundary.push(BoundaryEdge {
            nodes,
            tag: index(d)?,
        });
    }
    let count = index(d)?;
    let mut tags = Vec::new();
    for _ in 0..count {
        tags.push(d.text()?);
    }
    Mesh::new(nodes, triangles, boundary, tags).map_err(|e| format!("its fluid mesh: {e}"))
}

fn index(d: &mut Decoder) -> Decoded<usize> {
    usize::try_from(d.u64()?).map_err(|_| "a mesh index is out of range".to_string())
}
