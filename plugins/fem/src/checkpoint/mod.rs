//! The FEM fluid's state for the framework's determinism hash and checkpoints, as bits:
//! everything the next fluid steps depend on, so that a resumed run takes the same steps
//! as an uninterrupted one.
//!
//! Layout of [`save`]'s blob: the fluid step count; with `[fluid.remesh]` the current
//! mesh (`mesh.rs`); the solver's carried state (`solver.rs`: fields, the last
//! correction GMRES starts from, the matrix the reused LU was factorised from); with
//! grains, whether the drag law's range warning was given (`GrainCoupling::encode`).

mod mesh;
mod solver;

use sablier_framework::checkpoint::codec::{Decoder, Encoder};
use sablier_framework::fingerprint::Fingerprint;

use crate::FemSolver;
use crate::assembly::Fields;
use crate::boundary::resolve;
use crate::plugin::{FemFluid, relocate};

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

/// The state of `fluid` for a checkpoint.
pub fn save(fluid: &FemFluid) -> Vec<u8> {
    let mut e = Encoder::default();
    e.u64(fluid.steps);
    e.bool(fluid.follower.is_some());
    if fluid.follower.is_some() {
        mesh::encode(&fluid.solver.mesh, &mut e);
    }
    solver::encode(&fluid.solver, &mut e);
    e.bool(fluid.grains.is_some());
    if let Some(grains) = &fluid.grains {
        grains.encode(&mut e);
    }
    e.bytes
}

/// Loads [`save`]'s bytes into a fluid built from the same case: a saved mesh replaces
/// the case's (the solver's symbolic analysis, the grains' projection and the probes
/// made anew on it), then the solver's and the coupling's state.
pub fn load(fluid: &mut FemFluid, bytes: &[u8]) -> Result<(), String> {
    let mut d = Decoder::new(bytes);
    let steps = d.u64()?;
    if d.bool()? != fluid.follower.is_some() {
        return Err("it holds a fluid of another remeshing (fluid.remesh) than the case's".into());
    }
    if let Some(follower) = &fluid.follower {
        let mesh = mesh::decode(&mut d)?;
        let conditions =
            resolve(&mesh, &follower.boundaries, "fluid").map_err(|e| e.to_string())?;
        // Placeholders on the new mesh: `solver::decode` sets them.
        let fields = Fields::at_rest(mesh.nodes().len());
        fluid.solver = fluid.solver.on_new_mesh(mesh, conditions, fields)?;
        if let Some(grains) = &mut fluid.grains {
            grains.move_to_mesh(fluid.solver.mesh.nodes(), fluid.solver.mesh.triangles());
        }
        fluid.probes = relocate(&fluid.solver, &fluid.probe_points).map_err(|e| e.to_string())?;
    }
    solver::decode(&mut fluid.solver, &mut d)?;
    if d.bool()? != fluid.grains.is_some() {
        return Err("its fluid has grains where the case's has none, or none where it has".into());
    }
    if let Some(grains) = &mut fluid.grains {
        grains.decode(&mut d)?;
    }
    d.finish()?;
    fluid.steps = steps;
    fluid.solver.save();
    Ok(())
}
