//! The FEM fluid solver: one implicit Euler step of the volume-averaged equations,
//! Newton iterations on the coupled (u, p) system, each correction solved through a
//! sparse LU whose symbolic factorisation is computed once per mesh (`linear.rs`:
//! a fresh LU per iteration, or GMRES on a reused one).

use std::time::Instant;

use faer::Par;
use faer::sparse::{SparseColMat, SparseColMatRef};
use sablier_framework::{RunError, Vec2};
use sablier_mesh::Mesh;

use crate::assembly::{Fields, Iterate, Previous, System, assemble};
use crate::boundary::Conditions;
use crate::coupling::ElementCoupling;
use crate::element::P1Triangle;
use crate::kernel::StepConstants;
use crate::linear::{LinearSettings, LinearSolver};
use crate::lu::{ColumnOrdering, SparseLu};
use crate::pattern::Pattern;

/// Newton refreshes τ from its iterate while the relative correction is above this,
/// then holds it: the held system's Jacobian is exact, so the last iterations converge
/// quadratically, while τ still follows the solution of the step.
const STABILISATION_HELD_BELOW: f64 = 1e-3;

/// Fluid constants.
#[derive(Clone, Copy, Debug)]
pub struct FluidConstants {
    pub density: f64,
    pub viscosity: f64,
    pub gravity: Vec2,
    /// Grain diameter of a fixed bed (Ergun drag where φ < 1); `None`: no bed.
    pub bed_grain_diameter: Option<f64>,
}

/// Newton iteration control.
#[derive(Clone, Copy, Debug)]
pub struct NewtonSettings {
    /// Iterations per step; 1 is one Newton step per time step, unchecked. Default 10.
    pub max_iterations: usize,
    /// Largest velocity (pressure) correction relative to the largest velocity
    /// (pressure). Default 1e-8.
    pub tolerance: f64,
    /// Also stop once the error left in the iterate, estimated from the last two
    /// corrections (`contraction_error`), is below `tolerance`: one iteration less than
    /// waiting for a correction that small, the answer the same to about tolerance²
    /// when convergence is quadratic. Default true.
    pub error_estimate: bool,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        NewtonSettings {
            max_iterations: 10,
            tolerance: 1e-8,
            error_estimate: true,
        }
    }
}

/// What the last step did, and where its time went (s).
#[derive(Clone, Copy, Debug, Default)]
pub struct StepReport {
    pub iterations: usize,
    /// Relative size of the last velocity correction.
    pub correction: f64,
    /// Numeric LU factorisations (one per iteration without Jacobian reuse).
    pub factorisations: usize,
    /// GMRES iterations (preconditioner solves) over the step.
    pub krylov_iterations: usize,
    /// Largest ‖J δ + r‖ / ‖r‖ of the step's accepted GMRES solves (0: all direct).
    pub linear_residual: f64,
    pub assembly_time: f64,
    pub factorisation_time: f64,
    /// Triangular solves, GMRES included.
    pub solve_time: f64,
}

/// Threads of the numeric LU and its solve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LuThreads {
    /// faer's global parallelism (rayon's pool unless the program set it).
    Global,
    /// One thread, default: on the 2-core machine, benches/fem.rs measured the numeric
    /// LU 7-30 % faster this way than on rayon from 7 k to 600 k unknowns (25 % slower
    /// at 3 k), and the factors' bits then depend on no pool size.
    #[default]
    Sequential,
}

impl LuThreads {
    pub(crate) fn par(self) -> Par {
        match self {
            LuThreads::Global => faer::get_global_parallelism(),
            LuThreads::Sequential => Par::Seq,
        }
    }
}

pub struct FemSolver {
    pub mesh: Mesh,
    pub triangles: Vec<P1Triangle>,
    pub conditions: Conditions,
    pub constants: FluidConstants,
    pub newton: NewtonSettings,
    pub fields: Fields,
    pub(crate) pattern: Pattern,
    pub lu_threads: LuThreads,
    /// LU, GMRES and their workspace, kept between solves: no allocation per Newton
    /// iteration.
    pub linear: LinearSolver,
    matrix: SparseColMat<usize, f64>,
    system: System,
    previous_velocity: Vec<Vec2>,
    pub(crate) previous_porosity: Vec<f64>,
    /// The last Newton correction: GMRES's first guess for the next (`krylov.rs`).
    pub(crate) correction: Vec<f64>,
    pub last: StepReport,
    /// dt of the last step (0 before the first).
    pub(crate) last_dt: f64,
    /// The fields and porosity of the last `save`.
    saved: Option<(Fields, Vec<f64>)>,
    /// Wall time of this solver's symbolic LU analysis (s).
    pub symbolic_time: f64,
}

impl FemSolver {
    /// A fluid at rest (or at `fields`' values) on `mesh`, with the default linear
    /// settings.
    pub fn new(
        mesh: Mesh,
        conditions: Conditions,
        constants: FluidConstants,
        newton: NewtonSettings,
        fields: Fields,
    ) -> Result<Self, String> {
        let linear = LinearSettings::default();
        Self::with_linear(mesh, conditions, constants, newton, fields, linear)
    }

    /// As `new`, the LU's symbolic analysis done once, under `linear.column_ordering`.
    pub fn with_linear(
        mesh: Mesh,
        conditions: Conditions,
        constants: FluidConstants,
        newton: NewtonSettings,
        fields: Fields,
        linear: LinearSettings,
    ) -> Result<Self, String> {
        let triangles: Vec<P1Triangle> = mesh
            .triangles()
            .iter()
            .map(|&t| P1Triangle::new(mesh.nodes(), t))
            .collect();
        let pattern = Pattern::new(mesh.nodes().len(), mesh.triangles());
        let coordinates = node_coordinates(&mesh);
        let clock = Instant::now();
        let lu = SparseLu::new(
            pattern.symbolic.as_ref(),
            linear.column_ordering,
            &coordinates,
        )?;
        let symbolic_time = clock.elapsed().as_secs_f64();
        let linear = LinearSolver::new(lu, 3 * mesh.nodes().len(), linear);
        let matrix = SparseColMat::new(
            pattern.symbolic.clone(),
            vec![0.0; pattern.symbolic.row_idx().len()],
        );
        let system = System::new(&pattern);
        Ok(FemSolver {
            previous_velocity: fields.velocity.clone(),
            previous_porosity: fields.porosity.clone(),
            correction: vec![0.0; 3 * mesh.nodes().len()],
            mesh,
            triangles,
            conditions,
            constants,
            newton,
            fields,
            pattern,
            lu_threads: LuThreads::default(),
            linear,
            matrix,
            system,
            last: StepReport::default(),
            last_dt: 0.0,
            saved: None,
            symbolic_time,
        })
    }

    /// One implicit Euler step of `dt` from the current fields.
    pub fn step(&mut self, dt: f64) -> Result<StepReport, RunError> {
        self.step_with(dt, None)
    }

    /// Keeps the fields, for `restore`.
    pub fn save(&mut self) {
        match &mut self.saved {
            Some((fields, porosity)) => {
                fields.clone_from(&self.fields);
                porosity.clone_from(&self.previous_porosity);
            }
            None => self.saved = Some((self.fields.clone(), self.previous_porosity.clone())),
        }
    }

    /// Back to the fields of the last `save` (a no-op before any).
    pub fn restore(&mut self) {
        if let Some((fields, porosity)) = &self.saved {
            self.fields.clone_from(fields);
            self.previous_porosity.clone_from(porosity);
        }
    }

    /// One implicit Euler step, with the grains' terms per triangle when `grains` is
    /// given. Then ∂ε/∂t enters continuity as the grains' solid flux (`crate::coupling`),
    /// not as a porosity difference: the porosity of the step is the one at its start.
    pub fn step_with(
        &mut self,
        dt: f64,
        grains: Option<&[ElementCoupling]>,
    ) -> Result<StepReport, RunError> {
        // Without grains the porosity may have been changed since the last step:
        // `previous_porosity` is the one the last step ended with.
        if grains.is_some() {
            self.previous_porosity.clone_from(&self.fields.porosity);
        }
        self.previous_velocity.clone_from(&self.fields.velocity);
        let constants = self.step_constants(dt);
        self.last_dt = dt;
        let mut report = StepReport::default();
        let converged = self.newton(&constants, grains, &mut report);
        // A failed step's report too: its time was spent (`FemFluid`'s timers).
        self.last = report;
        converged?;
        self.previous_porosity.clone_from(&self.fields.porosity);
        Ok(report)
    }

    /// Newton iterations from the current fields until the correction is below the
    /// tolerance; fills `report`.
    fn newton(
        &mut self,
        constants: &StepConstants,
        grains: Option<&[ElementCoupling]>,
        report: &mut StepReport,
    ) -> Result<(), RunError> {
        for iteration in 1..=self.newton.max_iterations {
            let clock = Instant::now();
            let refresh = iteration == 1 || report.correction > STABILISATION_HELD_BELOW;
            let jacobian = assembles_jacobian(iteration, refresh);
            self.assemble_at(constants, refresh, jacobian, grains);
            report.assembly_time += clock.elapsed().as_secs_f64();
            let settings = &self.linear.settings;
            let tolerance = match iteration {
                1 if self.newton.max_iterations > 1 => settings.first_krylov_tolerance,
                _ => settings.krylov_tolerance,
            };
            let linear = self
                .linear
                .solve(
                    self.matrix.as_ref(),
                    &self.system.residual,
                    &mut self.correction,
                    tolerance,
                    self.lu_threads.par(),
                )
                .map_err(stage)?;
            report.factorisations += linear.factorisations;
            report.krylov_iterations += linear.krylov_iterations;
            report.linear_residual = report.linear_residual.max(linear.relative_residual);
            report.factorisation_time += linear.factorisation_time;
            report.solve_time += linear.solve_time;
            report.iterations = iteration;
            let last = report.correction;
            report.correction = self.apply_correction()?;
            if report.correction <= self.newton.tolerance {
                break;
            }
            // With τ held since the last iteration both corrections belong to one map.
            if self.newton.error_estimate
                && iteration > 1
                && !refresh
                && contraction_error(last, report.correction) <= self.newton.tolerance
            {
                break;
            }
            if iteration == self.newton.max_iterations && self.newton.max_iterations > 1 {
                return Err(stage(format!(
                    "Newton did not converge in {iteration} iterations: relative correction {:.3e} > tolerance {:.3e}; raise fluid.newton_iterations or lower case.dt_max",
                    report.correction, self.newton.tolerance
                )));
            }
        }
        Ok(())
    }

    /// Adds the Newton correction; returns its size relative to the fields.
    fn apply_correction(&mut self) -> Result<f64, RunError> {
        let (mut du, mut dp, mut u, mut p) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for (node, d) in self.correction.chunks_exact(3).enumerate() {
            if !d.iter().all(|v| v.is_finite()) {
                return Err(stage(format!(
                    "the Newton correction is not finite at node {node}"
                )));
            }
            self.fields.velocity[node] += Vec2::new(d[0], d[1]);
            self.fields.pressure[node] += d[2];
            du = du.max(d[0].abs().max(d[1].abs()));
            dp = dp.max(d[2].abs());
            u = u.max(self.fields.velocity[node].abs().max());
            p = p.max(self.fields.pressure[node].abs());
        }
        // Each relative to its own size or to the other's through the dynamic pressure
        // p = ρ u², whichever is larger: a uniform stream has p ≈ 0, a fluid at rest
        // under a force has u ≈ 0, and neither must make round-off look like a change.
        let rho = self.constants.density;
        let (u, p) = (u.max((p / rho).sqrt()), p.max(rho * u * u));
        let relative = |d: f64, scale: f64| {
            if d == 0.0 {
                0.0
            } else {
                d / scale.max(f64::MIN_POSITIVE)
            }
        };
        Ok(relative(du, u).max(relative(dp, p)))
    }

    /// Sets the LU's column ordering: a new symbolic analysis, no factors held.
    pub fn set_column_ordering(&mut self, ordering: ColumnOrdering) -> Result<(), String> {
        let coordinates = node_coordinates(&self.mesh);
        self.linear.lu = SparseLu::new(self.pattern.symbolic.as_ref(), ordering, &coordinates)?;
        self.linear.settings.column_ordering = ordering;
        Ok(())
    }

    /// Replaces the linear solver's settings; the column ordering applies from the next
    /// symbolic analysis (a new mesh, or [`Self::set_column_ordering`]).
    pub fn set_linear_settings(&mut self, settings: LinearSettings) {
        self.linear.settings = settings;
    }

    /// The Jacobian last assembled (constrained rows replaced): a residual-only assembly
    /// (`assembles_jacobian`, `refresh_reactions`) leaves it.
    pub fn jacobian(&self) -> SparseColMatRef<'_, usize, f64> {
        self.matrix.as_ref()
    }

    /// Node coordinates as the LU's nested dissection takes them.
    pub fn node_coordinates(&self) -> Vec<[f64; 2]> {
        node_coordinates(&self.mesh)
    }

    /// Per tag, the outward flux ∫ u·n over its edges (m²/s per unit depth; exact for P1).
    pub fn boundary_fluxes(&self) -> Vec<f64> {
        let mut flux = vec![0.0; self.mesh.tags().len()];
        for edge in &self.conditions.edges {
            let [a, b] = edge.nodes;
            let mean = 0.5 * (self.fields.velocity[a] + self.fields.velocity[b]);
            flux[edge.tag] += mean.dot(&edge.normal_length);
        }
        flux
    }

    fn step_constants(&self, dt: f64) -> StepConstants {
        StepConstants {
            density: self.constants.density,
            viscosity: self.constants.viscosity,
            gravity: self.constants.gravity,
            dt,
            bed_grain_diameter: self.constants.bed_grain_diameter,
        }
    }

    /// Assembles the last step's residual once more at the current fields, with the
    /// stabilisation held: the reactions (boundary forces) are then those of the state
    /// the step ended on, not of Newton's last iterate before its last correction. The
    /// Jacobian is not needed: the next step assembles its own.
    pub fn refresh_reactions(&mut self, grains: Option<&[ElementCoupling]>) {
        if self.last_dt <= 0.0 {
            return;
        }
        let constants = self.step_constants(self.last_dt);
        self.assemble_at(&constants, false, false, grains);
    }

    /// Assembles the residual, and the Jacobian if `jacobian`, at the current fields.
    fn assemble_at(
        &mut self,
        constants: &StepConstants,
        refresh_stabilisation: bool,
        jacobian: bool,
        grains: Option<&[ElementCoupling]>,
    ) {
        assemble(
            &self.pattern,
            &self.triangles,
            &Iterate {
                fields: &self.fields,
                previous: Previous {
                    velocity: &self.previous_velocity,
                    porosity: &self.previous_porosity,
                },
                constants,
                conditions: &self.conditions,
                refresh_stabilisation,
                grains,
                jacobian,
            },
            self.matrix.val_mut(),
            &mut self.system,
        );
    }

    /// The fluid's momentum ρ ∫ u = ρ Σ_n V_n u_n (per unit depth; u superficial): the
    /// quantity the discrete momentum equations balance.
    pub fn momentum(&self) -> Vec2 {
        let mut momentum = Vec2::zeros();
        for tri in &self.triangles {
            for &n in &tri.nodes {
                momentum += tri.area / 3.0 * self.fields.velocity[n];
            }
        }
        self.constants.density * momentum
    }

    /// Per tag, the traction the fluid exerts on the boundary nodes the tag owns, summed
    /// (N per unit depth): minus the reactions of the last assembly.
    pub fn reaction_forces(&self) -> Vec<Vec2> {
        let mut force = vec![Vec2::zeros(); self.mesh.tags().len()];
        for (node, owner) in self.conditions.owner.iter().enumerate() {
            if let Some(tag) = owner {
                force[*tag] -= self.system.reaction[node];
            }
        }
        force
    }
}

/// Whether Newton's `iteration` assembles the Jacobian. The second one, when τ is held
/// (the first correction was below `STABILISATION_HELD_BELOW`), keeps the first one's: a
/// chord step J(u₀)⁻¹ r(u₁), which differs from Newton's correction by O(‖u₁ − u₀‖)
/// relative, so its size answers the stopping test as Newton's does, and the error
/// estimate holds for any contraction. Its residual is exact, so the solution is
/// Newton's to the tolerance. Every later iteration is Newton's again.
fn assembles_jacobian(iteration: usize, refresh: bool) -> bool {
    iteration != 2 || refresh
}

/// The error left after a correction of relative size `current` that followed one of
/// size `last`: with the contraction rate θ = current / last, ‖u* − u_k‖ ≤ θ / (1 − θ)
/// ‖u_k − u_{k−1}‖ (the a posteriori bound of a contraction; Deuflhard, Newton Methods
/// for Nonlinear Problems, 2004, §2.1). For quadratic convergence θ itself shrinks, so
/// this overestimates. Infinite unless the corrections contract.
fn contraction_error(last: f64, current: f64) -> f64 {
    let theta = current / last;
    if theta < 1.0 {
        theta / (1.0 - theta) * current
    } else {
        f64::INFINITY
    }
}

fn node_coordinates(mesh: &Mesh) -> Vec<[f64; 2]> {
    mesh.nodes().iter().map(|p| [p.x, p.y]).collect()
}

fn stage(message: String) -> RunError {
    RunError::Stage {
        stage: "fluid step",
        message,
    }
}
