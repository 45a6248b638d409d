//! The FEM fluid's state for the framework's determinism hash and checkpoints: the mesh
//! and the nodal fields, as bits.

use sablier_framework::fingerprint::Fingerprint;

use crate::FemSolver;

/// Hashes the mesh (nodes, triangles) and the fields (velocity, pressure, porosity,
/// force) of `solver`.
pub fn fingerprint(solver: &FemSolver, hash: &mut Fingerprint) {
    let mesh = &solver.mesh;
    hash.u64(mesh.nodes().len() as u64);
    hash.f64s(mesh.nodes().iter().flat_map(|x| [x.x, x.y]));
    for t in mesh.triangles() {
        t.iter().for_each(|&n| hash.u64(n as u64));
    }
    let f = &solver.fields;
    hash.f64s(f.velocity.iter().flat_map(|u| [u.x, u.y]));
    hash.f64s(f.pressure.iter().copied());
    hash.f64s(f.porosity.iter().copied());
    hash.f64s(f.force.iter().flat_map(|u| [u.x, u.y]));
}
