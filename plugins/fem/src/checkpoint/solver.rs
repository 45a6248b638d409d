//! The FEM solver's state carried from one step to the next: the fields, the porosity
//! and dt the last step ended with, the last Newton correction (GMRES's first guess,
//! `crate::krylov`) and the factors held for Jacobian reuse. The factors are saved as
//! the matrix they were computed from, in their precision (f32 factors: f32 values,
//! widened exactly on load, narrowed back by the factorisation). The numeric LU of the
//! same values on the same symbolic analysis is the same bits, so the resumed run's
//! GMRES is preconditioned as the uninterrupted run's, and refactorises where it would.

use faer::sparse::SparseColMatRef;
use sablier_framework::checkpoint::codec::{Decoded, Decoder, Encoder};

use crate::FemSolver;
use crate::lu::{FactorPrecision, HeldValues};

pub fn encode(solver: &FemSolver, e: &mut Encoder) {
    let f = &solver.fields;
    e.vec2s(&f.velocity);
    e.f64s(&f.pressure);
    e.f64s(&f.porosity);
    e.vec2s(&f.force);
    e.f64s(&solver.previous_porosity);
    e.f64(solver.last_dt);
    e.f64s(&solver.correction);
    // Without reuse every solve factorises first: the factors held are never used.
    let reused = solver.linear.settings.jacobian_reuse;
    match solver.linear.lu.held().filter(|_| reused) {
        None => e.u64(0),
        Some(HeldValues::Single(values)) => {
            e.u64(1);
            e.f32s(values);
        }
        Some(HeldValues::Double(values)) => {
            e.u64(2);
            e.f64s(values);
        }
    }
}

/// Sets `solver`'s state (on the mesh the state was saved on) and factorises the held
/// matrix again.
pub fn decode(solver: &mut FemSolver, d: &mut Decoder) -> Decoded<()> {
    let n = solver.mesh.nodes().len();
    let (velocity, pressure, porosity, force) = (d.vec2s()?, d.f64s()?, d.f64s()?, d.vec2s()?);
    let previous_porosity = d.f64s()?;
    let last_dt = d.f64()?;
    let correction = d.f64s()?;
    let lengths = [
        velocity.len(),
        pressure.len(),
        porosity.len(),
        force.len(),
        previous_porosity.len(),
    ];
    if lengths != [n; 5] || correction.len() != 3 * n {
        return Err(format!(
            "its fluid fields are not on this case's mesh of {n} nodes"
        ));
    }
    let f = &mut solver.fields;
    (f.velocity, f.pressure, f.porosity, f.force) = (velocity, pressure, porosity, force);
    solver.previous_porosity = previous_porosity;
    solver.last_dt = last_dt;
    solver.correction = correction;
    let (precision, values) = match d.u64()? {
        0 => (None, Vec::new()),
        1 => (
            Some(FactorPrecision::Single),
            d.f32s()?.into_iter().map(f64::from).collect(),
        ),
        2 => (Some(FactorPrecision::Double), d.f64s()?),
        other => return Err(format!("its LU precision {other} is unknown")),
    };
    let Some(precision) = precision else {
        solver.linear.lu.forget();
        return Ok(());
    };
    let pattern = solver.pattern.symbolic.as_ref();
    if values.len() != pattern.row_idx().len() {
        return Err("its held LU is not of this mesh's matrix pattern".into());
    }
    let matrix = SparseColMatRef::new(pattern, &values);
    let par = solver.lu_threads.par();
    solver.linear.lu.factorise(matrix, precision, par)
}
