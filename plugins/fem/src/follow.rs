//! A mesh that follows the grains (`[fluid.remesh]`): every N fluid steps the rectangle
//! is meshed again to a size field of the distance to the grains (`sablier_mesh::size`),
//! on a quadtree or by Delaunay refinement (`sablier_mesh::quadtree`,
//! `sablier_mesh::GradedRectangle`), the fluid is interpolated onto
//! it (`crate::remesh::NodeMap`) and projected onto the divergence it had
//! (`crate::remesh::carried_divergence`); the grains' terms are made anew on the new mesh.

use std::collections::BTreeMap;

use sablier_framework::{InputError, RunError, State, Vec2};
use sablier_mesh::size::{GrainDistance, GrainSizeField};
use sablier_mesh::{GradedRectangle, Mesh};

use crate::FemSolver;
use crate::boundary::{Conditions, resolve};
use crate::coupling::{GrainCoupling, StepGrains};
use crate::params::{BoundarySpec, RemeshSpec};
use crate::plugin::positive;
use crate::projection::locate::TriangleGrid;
use crate::remesh::transfer;

/// What a remesh needs besides the solver: the size field's parameters, the rectangle,
/// the boundary conditions to resolve on each new mesh.
pub struct MeshFollower {
    pub spec: RemeshSpec,
    pub rectangle: GradedRectangle,
    /// Whether the mesher is the quadtree (`fluid.remesh.mesher`).
    pub quadtree: bool,
    pub boundaries: BTreeMap<String, BoundarySpec>,
}

impl MeshFollower {
    /// Checks `[fluid.remesh]` against a rectangle mesh `min`–`max`.
    pub fn new(
        spec: RemeshSpec,
        min: Vec2,
        max: Vec2,
        boundaries: BTreeMap<String, BoundarySpec>,
    ) -> Result<MeshFollower, InputError> {
        for (value, key) in [
            (spec.fine, "remesh.fine"),
            (spec.coarse, "remesh.coarse"),
            (spec.band, "remesh.band"),
            (spec.grading, "remesh.grading"),
        ] {
            positive(value, key)?;
        }
        if spec.fine > spec.coarse {
            return Err(InputError::at(
                "fluid.remesh.fine",
                "must not exceed fluid.remesh.coarse",
            ));
        }
        sablier_framework::check::at_least("fluid.remesh.every", spec.every, 1)?;
        let quadtree = match spec.mesher.as_str() {
            "quadtree" => true,
            "delaunay" => false,
            other => {
                return Err(InputError::at(
                    "fluid.remesh.mesher",
                    format!("must be \"quadtree\" or \"delaunay\", got {other:?}"),
                ));
            }
        };
        let rectangle = GradedRectangle {
            min,
            max,
            h_min: spec.fine,
            h_max: spec.coarse,
        };
        rectangle
            .check()
            .map_err(|e| InputError::at("fluid.remesh", e.to_string()))?;
        Ok(MeshFollower {
            spec,
            rectangle,
            quadtree,
            boundaries,
        })
    }

    /// The rectangle meshed around the grains of `state`, with its conditions.
    fn mesh(&self, state: &State) -> Result<(Mesh, Conditions), RunError> {
        let g = &state.grains;
        let field = GrainSizeField {
            distance: GrainDistance::new(&g.position, &g.radius),
            fine: self.spec.fine,
            coarse: self.spec.coarse,
            band: self.spec.band,
            grading: self.spec.grading,
        };
        let size = |x| field.size(x);
        let mesh = if self.quadtree {
            self.rectangle.quadtree_mesh(&size)
        } else {
            self.rectangle.mesh(&size)
        };
        let mesh = mesh.map_err(|e| stage(format!("meshing around the grains: {e}")))?;
        let conditions = resolve(&mesh, &self.boundaries, "fluid")
            .map_err(|e| stage(format!("boundary conditions on the new mesh: {e}")))?;
        Ok((mesh, conditions))
    }

    /// Moves `solver` and `grains` onto a new mesh around the grains, the fluid carried
    /// over with its divergence, and the grains' terms of `step` made on the new mesh; the
    /// new solver is saved (a retried step restores the new mesh's state).
    pub fn remesh(
        &self,
        solver: &mut FemSolver,
        grains: &mut GrainCoupling,
        step: &StepGrains<'_>,
    ) -> Result<(), RunError> {
        let (mesh, conditions) = self.mesh(step.state)?;
        let (mut fields, _) = transfer(solver, &mesh, &conditions)
            .map_err(|e| stage(format!("projecting the fluid onto the new mesh: {e}")))?;
        grains.move_to_mesh(mesh.nodes(), mesh.triangles());
        grains.prepare(step, &fields.velocity, &mut fields.porosity)?;
        *solver = solver
            .on_new_mesh(mesh, conditions, fields)
            .map_err(|e| stage(format!("the solver on the new mesh: {e}")))?;
        solver.save();
        Ok(())
    }
}

/// A probe's triangle and weights on the current mesh.
pub fn locate_probe(
    grid: &TriangleGrid,
    solver: &FemSolver,
    point: Vec2,
) -> Option<crate::observe::Probe> {
    let triangle = grid.locate(point)?;
    Some(crate::observe::Probe {
        triangle,
        weights: solver.triangles[triangle].barycentric(solver.mesh.nodes(), point),
    })
}

fn stage(message: String) -> RunError {
    RunError::Stage {
        stage: "fluid remesh",
        message,
    }
}
