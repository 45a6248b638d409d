//! The FEM fluid's state for the framework's determinism hash and checkpoints: the mesh
//! and the nodal fields, as bits.

use sablier_framework::checkpoint::codec::{Decoder, Encoder};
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

/// The fields and the fluid step count of a fixed-mesh fluid, for a checkpoint. The LU
/// held for Jacobian reuse is not saved: a resumed run with `fluid.jacobian_reuse`
/// refactors at its first Newton iteration and differs from an uninterrupted run in
/// round-off (docs/case-file.md says so).
pub fn save(solver: &FemSolver, steps: u64) -> Vec<u8> {
    let mut e = Encoder::default();
    e.u64(steps);
    let f = &solver.fields;
    e.vec2s(&f.velocity);
    e.f64s(&f.pressure);
    e.f64s(&f.porosity);
    e.vec2s(&f.force);
    e.bytes
}

/// Loads [`save`]'s bytes into a solver built from the same case; returns the step count.
pub fn load(solver: &mut FemSolver, bytes: &[u8]) -> Result<u64, String> {
    let mut d = Decoder::new(bytes);
    let steps = d.u64()?;
    let n = solver.mesh.nodes().len();
    let f = &mut solver.fields;
    let (velocity, pressure, porosity, force) = (d.vec2s()?, d.f64s()?, d.f64s()?, d.vec2s()?);
    d.finish()?;
    if [velocity.len(), pressure.len(), porosity.len(), force.len()] != [n; 4] {
        return Err(format!(
            "its fluid fields are not on this case's mesh of {n} nodes"
        ));
    }
    (f.velocity, f.pressure, f.porosity, f.force) = (velocity, pressure, porosity, force);
    solver.save();
    Ok(steps)
}
