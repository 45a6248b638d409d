//! `fluid.solver = "fem"`: the case-file side of the solver and the `FluidSolver` trait.

use sablier_framework::check::{self, Interval};
use sablier_framework::config::plugin_params;
use sablier_framework::fingerprint::Fingerprint;
use sablier_framework::registry::FluidSetup;
use sablier_framework::{
    FluidCoupling, FluidFrame, FluidSolver, FluidTimes, InputError, NodalField, Observation,
    RunError, State, Vec2,
};

use crate::assembly::Fields;
use crate::boundary::resolve;
use crate::coupling::{CouplingSettings, GRAIN_OBSERVABLES, GrainCoupling, Outside, StepGrains};
use crate::follow::{MeshFollower, locate_probe};
use crate::linear::LinearSettings;
use crate::lu::{ColumnOrdering, FactorPrecision};
use crate::observe::{Probe, boundary_forces, observable_names, observe};
use crate::params::{FemParams, PorositySpec};
use crate::projection::ProjectionMode;
use crate::projection::locate::TriangleGrid;
use crate::{FemSolver, FluidConstants, NewtonSettings, StepReport};
use sablier_mesh::spec::{MeshSpec, spec_from_table};

use std::time::Instant;

const SECTION: &str = "fluid";

/// The FEM solver as the framework sees it.
pub struct FemFluid {
    pub solver: FemSolver,
    pub(crate) probes: Vec<Probe>,
    /// Where the probes are, to find them again on a new mesh.
    pub(crate) probe_points: Vec<Vec2>,
    /// The grains' coupling; `None` for a fluid without grains.
    pub grains: Option<GrainCoupling>,
    /// `[fluid.remesh]`: a mesh that follows the grains; `None`: a fixed mesh.
    pub(crate) follower: Option<MeshFollower>,
    /// Fluid steps taken.
    pub(crate) steps: u64,
    /// The solver's timers over the run; projection and drag come from `grains`.
    times: FluidTimes,
    /// Whether the boundary reactions are those of the current state: the scenario's
    /// drag and the fluid's own columns then share one assembly per output.
    reactions_fresh: bool,
}

pub fn build(setup: FluidSetup<'_>) -> Result<Box<dyn FluidSolver>, InputError> {
    let params: FemParams = plugin_params(SECTION, setup.params)?;
    let mut fluid = FemFluid::from_parsed(&params, setup.state.gravity, setup.case_dir)?;
    sablier_mesh::holed::check_hole_walls(&params.mesh, "fluid.mesh", setup.state)?;
    if !setup.state.grains.is_empty() {
        let drag = setup.drag.ok_or_else(|| {
            InputError::at(
                "drag",
                "a fluid with grains needs a drag law: [drag] law = \"di-felice\" (or another)",
            )
        })?;
        if params.porosity.default != 1.0 || !params.porosity.regions.is_empty() {
            return Err(InputError::at(
                "fluid.porosity",
                "with grains the porosity comes from the grains: a fixed porosity field is for a fluid without grains",
            ));
        }
        let mut grains = GrainCoupling::new(
            coupling_settings(&params)?,
            drag,
            fluid.solver.mesh.nodes(),
            fluid.solver.mesh.triangles(),
        );
        if grains.settings.outside == Outside::Error
            && let Some(&i) = grains.outside_grains(setup.state).first()
        {
            let x = setup.state.grains.position[i];
            return Err(InputError::at(
                "fluid.mesh",
                format!(
                    "grain {i} at ({}, {}) lies outside the fluid mesh; set fluid.outside = \"dry\" to let grains outside the mesh feel no fluid",
                    x.x, x.y
                ),
            ));
        }
        grains.porosity(setup.state, &mut fluid.solver.fields.porosity);
        fluid.grains = Some(grains);
        fluid.follower = follower(&params)?;
    } else if params.remesh.is_some() {
        return Err(InputError::at(
            "fluid.remesh",
            "a mesh that follows the grains needs grains",
        ));
    }
    Ok(Box::new(fluid))
}

/// The probes on the solver's current mesh.
pub(crate) fn relocate(solver: &FemSolver, points: &[Vec2]) -> Result<Vec<Probe>, RunError> {
    let grid = TriangleGrid::new(solver.mesh.nodes(), solver.mesh.triangles());
    points
        .iter()
        .enumerate()
        .map(|(k, &p)| {
            locate_probe(&grid, solver, p).ok_or_else(|| RunError::Stage {
                stage: "fluid remesh",
                message: format!("probe {k} lies outside the new mesh"),
            })
        })
        .collect()
}

/// The fluid's momentum ρ ∫ u and the grains' Σ m v, after the coupling's columns.
const MOMENTUM_OBSERVABLES: [&str; 4] = [
    "fluid.momentum.x",
    "fluid.momentum.y",
    "fluid.grain_momentum.x",
    "fluid.grain_momentum.y",
];

/// Σ m v over the grains that move (lost grains keep their last velocity out of it).
fn grain_momentum(state: &State) -> Vec2 {
    let g = &state.grains;
    (0..g.len())
        .filter(|&i| g.inv_mass[i] > 0.0 && !g.lost[i])
        .map(|i| g.mass[i] * g.velocity[i])
        .sum()
}

/// `[fluid.remesh]` on a rectangle mesh.
fn follower(params: &FemParams) -> Result<Option<MeshFollower>, InputError> {
    let Some(spec) = params.remesh.clone() else {
        return Ok(None);
    };
    let MeshSpec::Rectangle(rectangle) = spec_from_table(&params.mesh, "fluid.mesh")? else {
        return Err(InputError::at(
            "fluid.remesh",
            "a mesh that follows the grains is built for fluid.mesh.kind = \"rectangle\"",
        ));
    };
    let (min, max) = (Vec2::from(rectangle.min), Vec2::from(rectangle.max));
    MeshFollower::new(spec, min, max, params.boundaries.clone()).map(Some)
}

fn coupling_settings(params: &FemParams) -> Result<CouplingSettings, InputError> {
    let mode = match params.projection.as_str() {
        "exact" => ProjectionMode::Exact,
        "centroid" => ProjectionMode::Centroid,
        other => {
            return Err(InputError::at(
                "fluid.projection",
                format!("must be \"exact\" or \"centroid\", got {other:?}"),
            ));
        }
    };
    let outside = match params.outside.as_str() {
        "error" => Outside::Error,
        "dry" => Outside::Dry,
        other => {
            return Err(InputError::at(
                "fluid.outside",
                format!("must be \"error\" or \"dry\", got {other:?}"),
            ));
        }
    };
    let in_unit = |value: f64, key: &str| {
        check::within(
            &format!("{SECTION}.{key}"),
            value,
            Interval::open_closed(0.0, 1.0),
        )
    };
    Ok(CouplingSettings {
        mode,
        min_porosity: in_unit(params.min_porosity, "min_porosity")?,
        solid_volume_factor: in_unit(params.solid_volume_factor, "solid_volume_factor")?,
        outside,
    })
}

/// `value`, or an error at `fluid.KEY` unless it is positive and finite.
pub(crate) fn positive(value: f64, key: &str) -> Result<f64, InputError> {
    check::positive(&format!("{SECTION}.{key}"), value)
}

impl FemFluid {
    /// The boundary reactions of the current state, assembled once per state.
    fn refresh_reactions(&mut self) {
        if !self.reactions_fresh {
            let elements = self.grains.as_ref().map(|g| g.elements.as_slice());
            self.solver.refresh_reactions(elements);
            self.reactions_fresh = true;
        }
    }

    pub fn from_params(
        table: &toml::Table,
        gravity: Vec2,
        case_dir: &std::path::Path,
    ) -> Result<FemFluid, InputError> {
        Self::from_parsed(&plugin_params(SECTION, table)?, gravity, case_dir)
    }

    fn from_parsed(
        params: &FemParams,
        gravity: Vec2,
        case_dir: &std::path::Path,
    ) -> Result<FemFluid, InputError> {
        let density = positive(params.density, "density")?;
        let viscosity = positive(params.viscosity, "viscosity")?;
        let newton_tolerance = positive(params.newton_tolerance, "newton_tolerance")?;
        check::at_least("fluid.newton_iterations", params.newton_iterations, 1)?;
        let mesh = sablier_mesh::mesh_from_table(&params.mesh, "fluid.mesh", case_dir)?;
        let conditions = resolve(&mesh, &params.boundaries, SECTION)?;
        let porosity = porosity_field(&params.porosity, mesh.nodes())?;
        let n = mesh.nodes().len();
        let fields = Fields {
            velocity: vec![Vec2::from(params.initial_velocity); n],
            pressure: vec![0.0; n],
            porosity,
            force: vec![Vec2::zeros(); n],
        };
        let constants = FluidConstants {
            density,
            viscosity,
            gravity,
            bed_grain_diameter: match params.porosity.bed_grain_diameter {
                Some(d) => Some(positive(d, "porosity.bed_grain_diameter")?),
                None => None,
            },
        };
        let newton = NewtonSettings {
            max_iterations: params.newton_iterations,
            tolerance: newton_tolerance,
            error_estimate: params.newton_error_estimate,
        };
        let linear = linear_settings(params)?;
        let solver = FemSolver::with_linear(mesh, conditions, constants, newton, fields, linear)
            .map_err(|m| InputError::at("fluid.mesh", m))?;
        let probes = params
            .probes
            .iter()
            .enumerate()
            .map(|(k, p)| {
                Probe::locate(&solver.triangles, solver.mesh.nodes(), Vec2::from(*p)).ok_or_else(
                    || InputError::at(format!("fluid.probes[{k}]"), "outside the fluid mesh"),
                )
            })
            .collect::<Result<_, _>>()?;
        let symbolic = solver.symbolic_time;
        Ok(FemFluid {
            solver,
            probes,
            probe_points: params.probes.iter().map(|p| Vec2::from(*p)).collect(),
            grains: None,
            follower: None,
            steps: 0,
            reactions_fresh: false,
            times: FluidTimes {
                symbolic,
                ..FluidTimes::default()
            },
        })
    }
}

/// Adds the last Newton solve's timers and counts to `t` (a failed one's too: its time
/// was spent).
fn add_step_times(r: &StepReport, t: &mut FluidTimes) {
    t.assembly += r.assembly_time;
    t.factorisation += r.factorisation_time;
    t.solve += r.solve_time;
    t.newton_iterations += r.iterations as u64;
    t.krylov_iterations += r.krylov_iterations as u64;
    t.factorisations += r.factorisations as u64;
}

fn linear_settings(params: &FemParams) -> Result<LinearSettings, InputError> {
    for (tolerance, key) in [
        (params.krylov_tolerance, "krylov_tolerance"),
        (params.first_krylov_tolerance, "first_krylov_tolerance"),
    ] {
        check::within(&format!("fluid.{key}"), tolerance, Interval::open(0.0, 1.0))?;
    }
    let cap = params.max_krylov_iterations;
    if !(1..=1000).contains(&cap) {
        return Err(InputError::at(
            "fluid.max_krylov_iterations",
            format!("must be from 1 to 1000, got {cap}"),
        ));
    }
    let factor_precision = match params.lu_precision.as_str() {
        "single" => FactorPrecision::Single,
        "double" => FactorPrecision::Double,
        other => {
            return Err(InputError::at(
                "fluid.lu_precision",
                format!("must be \"single\" or \"double\", got {other:?}"),
            ));
        }
    };
    let column_ordering = match params.lu_ordering.as_str() {
        "node-colamd" => ColumnOrdering::NodeColamd,
        "colamd" => ColumnOrdering::Colamd,
        "nested-dissection" => ColumnOrdering::NestedDissection,
        other => {
            return Err(InputError::at(
                "fluid.lu_ordering",
                format!(
                    "must be \"node-colamd\", \"colamd\" or \"nested-dissection\", got {other:?}"
                ),
            ));
        }
    };
    Ok(LinearSettings {
        jacobian_reuse: params.jacobian_reuse,
        krylov_tolerance: params.krylov_tolerance,
        first_krylov_tolerance: params.first_krylov_tolerance,
        max_krylov_iterations: cap,
        factor_precision,
        column_ordering,
    })
}

fn porosity_field(spec: &PorositySpec, nodes: &[Vec2]) -> Result<Vec<f64>, InputError> {
    let valid = |phi: f64, key: String| {
        if phi > 0.0 && phi <= 1.0 {
            Ok(phi)
        } else {
            Err(InputError::at(
                key,
                format!("a porosity is in (0, 1], got {phi}"),
            ))
        }
    };
    let default = valid(spec.default, "fluid.porosity.default".into())?;
    for (k, region) in spec.regions.iter().enumerate() {
        valid(
            region.porosity,
            format!("fluid.porosity.regions[{k}].porosity"),
        )?;
        if !(region.min[0] < region.max[0] && region.min[1] < region.max[1]) {
            return Err(InputError::at(
                format!("fluid.porosity.regions[{k}]"),
                "min must be below max on both axes",
            ));
        }
    }
    Ok(nodes
        .iter()
        .map(|x| {
            // The last region holding the node wins; the edges of a region belong to it.
            let tol = 1e-12 * (1.0 + x.norm());
            spec.regions
                .iter()
                .rev()
                .find(|r| (0..2).all(|c| x[c] >= r.min[c] - tol && x[c] <= r.max[c] + tol))
                .map_or(default, |r| r.porosity)
        })
        .collect())
}

impl FluidSolver for FemFluid {
    fn advance(
        &mut self,
        state: &State,
        dt: f64,
        coupling: &mut FluidCoupling,
    ) -> Result<(), RunError> {
        self.reactions_fresh = false;
        let Some(grains) = self.grains.as_mut() else {
            let report = self.solver.step(dt);
            add_step_times(&self.solver.last, &mut self.times);
            return report.map(|_| ());
        };
        let fields = &mut self.solver.fields;
        let step = StepGrains {
            state,
            other_force: &coupling.other_force,
            dt,
            fluid_density: self.solver.constants.density,
            fluid_viscosity: self.solver.constants.viscosity,
        };
        match &self.follower {
            Some(follower) if self.steps.is_multiple_of(follower.spec.every as u64) => {
                let (clock, before) = (Instant::now(), grains.times);
                follower.remesh(&mut self.solver, grains, &step)?;
                self.probes = relocate(&self.solver, &self.probe_points)?;
                let inside =
                    grains.times.projection + grains.times.drag - (before.projection + before.drag);
                self.times.remesh += clock.elapsed().as_secs_f64() - inside;
                self.times.symbolic += self.solver.symbolic_time;
                self.times.remeshes += 1;
            }
            _ => grains.prepare(&step, &fields.velocity, &mut fields.porosity)?,
        }
        let stepped = self.solver.step_with(dt, Some(&grains.elements));
        add_step_times(&self.solver.last, &mut self.times);
        stepped?;
        self.steps += 1;
        let clock = Instant::now();
        let fields = &self.solver.fields;
        grains.forces(&fields.velocity, &fields.pressure, dt, &mut coupling.force);
        grains.times.drag += clock.elapsed().as_secs_f64();
        Ok(())
    }

    fn save(&mut self) {
        self.solver.save();
    }

    fn times(&self) -> FluidTimes {
        let grains = self.grains.as_ref().map(|g| g.times).unwrap_or_default();
        FluidTimes {
            projection: grains.projection,
            drag: grains.drag,
            ..self.times
        }
    }

    fn restore(&mut self) {
        self.reactions_fresh = false;
        self.solver.restore();
    }

    fn observable_names(&self) -> Vec<String> {
        let mut names = observable_names(self.solver.mesh.tags(), self.probes.len());
        if self.grains.is_some() {
            names.extend(GRAIN_OBSERVABLES.map(String::from));
            names.extend(MOMENTUM_OBSERVABLES.map(String::from));
        }
        names
    }

    fn observe(&mut self, state: &State, values: &mut Vec<Observation>) {
        self.refresh_reactions();
        observe(&self.solver, &self.probes, values);
        if let Some(grains) = &self.grains {
            values.extend(grains.observe().map(Observation::Number));
            let fluid = self.solver.momentum();
            let grains = grain_momentum(state);
            values.extend([fluid.x, fluid.y, grains.x, grains.y].map(Observation::Number));
        }
    }

    /// As `observe`'s `fluid.TAG.fx/fy`: the reactions of the current state, refreshed.
    fn boundary_force(&mut self, tag: &str) -> Option<Vec2> {
        let index = self.solver.mesh.tags().iter().position(|t| t == tag)?;
        self.refresh_reactions();
        boundary_forces(&self.solver).get(index).copied()
    }

    fn fingerprint(&self, hash: &mut Fingerprint) {
        crate::checkpoint::fingerprint(&self.solver, hash);
    }

    fn save_state(&self) -> Option<Vec<u8>> {
        Some(crate::checkpoint::save(self))
    }

    fn load_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.reactions_fresh = false;
        crate::checkpoint::load(self, bytes)
    }

    fn frame(&self) -> Option<FluidFrame<'_>> {
        let f = &self.solver.fields;
        Some(FluidFrame {
            nodes: self.solver.mesh.nodes(),
            triangles: self.solver.mesh.triangles(),
            fields: vec![
                NodalField {
                    name: "velocity",
                    components: 2,
                    values: f.velocity.iter().flat_map(|u| [u.x, u.y]).collect(),
                },
                NodalField {
                    name: "pressure",
                    components: 1,
                    values: f.pressure.clone(),
                },
                NodalField {
                    name: "porosity",
                    components: 1,
                    values: f.porosity.clone(),
                },
            ],
        })
    }
}
