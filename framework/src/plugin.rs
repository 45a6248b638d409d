//! The four plugin traits. The framework calls them; it depends on no implementation.

use crate::fingerprint::Fingerprint;
use crate::model::{Grains, Materials, Wall};
use crate::state::State;
use crate::{InputError, RunError, Vec2};

/// One contact solve: velocities in `grains` are the free (unconstrained) velocities on
/// entry and must satisfy non-penetration and Coulomb friction on exit.
pub struct ContactProblem<'a> {
    pub grains: &'a mut Grains,
    pub walls: &'a [Wall],
    pub materials: &'a Materials,
    pub dt: f64,
    pub alert_distance: f64,
}

/// What a contact solve reports. Buffers are reused from step to step.
#[derive(Clone, Debug, Default)]
pub struct ContactReport {
    /// Potential contacts (pairs within the alert distance, grain–grain and grain–wall).
    pub contacts: usize,
    /// Contacts that carry a positive normal impulse.
    pub active_contacts: usize,
    /// Iterations, in equivalent sweeps over all contacts.
    pub iterations: f64,
    /// Single-contact updates performed.
    pub updates: u64,
    /// Largest length correction (m) of the last update of any contact; `None` for a
    /// solver that measures no residual (rapier runs a fixed number of iterations).
    pub residual: Option<f64>,
    /// Whether the residual fell below the solver's tolerance within its iteration cap.
    pub converged: bool,
    /// The solver's convergence tolerance (m); `None` for a solver that has none.
    pub tolerance: Option<f64>,
    /// Impulse of the grains on each wall over the step (N s per unit depth).
    pub wall_impulse: Vec<Vec2>,
    /// Active contacts per grain.
    pub contacts_per_grain: Vec<u16>,
}

impl ContactReport {
    /// Clears the report for a new solve over `grains` grains and `walls` walls.
    pub fn reset(&mut self, grains: usize, walls: usize) {
        self.contacts = 0;
        self.active_contacts = 0;
        self.iterations = 0.0;
        self.updates = 0;
        self.residual = Some(0.0);
        self.tolerance = None;
        self.converged = true;
        self.wall_impulse.clear();
        self.wall_impulse.resize(walls, Vec2::zeros());
        self.contacts_per_grain.clear();
        self.contacts_per_grain.resize(grains, 0);
    }
}

/// Why the last solve missed its tolerance, for the error that stops a run.
#[derive(Clone, Debug, Default)]
pub struct Unconverged {
    /// The contacts left unsettled, named with their residuals, in the solver's words.
    pub detail: String,
    /// Whether a larger iteration cap or a smaller dt may help: false where the solve
    /// stopped on contacts that more sweeps do not settle.
    pub more_work_may_help: bool,
}

pub trait ContactSolver: Send {
    /// Corrects the velocities of `problem.grains`; fills `report`.
    fn solve(&mut self, problem: ContactProblem<'_>, report: &mut ContactReport);

    /// The step just solved was rejected and will be solved again with a smaller dt:
    /// forget what it would have carried to the next step (warm start).
    fn reject_step(&mut self) {}

    /// Why the last solve did not converge, if it did not; `None` (the default): the
    /// solver says nothing more than its residual.
    fn unconverged(&self) -> Option<Unconverged> {
        None
    }

    /// Counts of the solver's own work (its polishes, factorisations, why solves
    /// stopped unconverged), for `summary.json`'s `solver.contact_counters`. They cover
    /// the run since this plugin was built (after a resume, the resumed part). Default:
    /// none.
    fn counters(&self) -> Vec<(&'static str, u64)> {
        Vec::new()
    }

    /// The state this plugin carries from step to step, for a checkpoint taken at an
    /// output time; `None` (the default): it keeps none it can save, and a resumed run
    /// starts it afresh (and warns that bits may then differ).
    fn save_state(&self) -> Option<Vec<u8>> {
        None
    }

    /// Sets the state from `save_state`'s bytes, in a plugin built from the same case.
    fn load_state(&mut self, _bytes: &[u8]) -> Result<(), String> {
        Err("this plugin cannot load a checkpoint".into())
    }
}

/// What the grains and the fluid exchange over one fluid step.
#[derive(Clone, Debug, Default)]
pub struct FluidCoupling {
    /// In: the forces on each grain other than gravity and the fluid's, as the fluid's
    /// elimination of the grain velocity takes them (N per unit depth): the mean contact
    /// force of the previous fluid step (zero before the first).
    pub other_force: Vec<Vec2>,
    /// Out: the fluid's force F_i on each grain at the new fluid state (N per unit
    /// depth). The fluid received exactly −F_i; the grains hold F_i over their sub-steps
    /// of the fluid step. Zero for a grain the fluid does not see.
    pub force: Vec<Vec2>,
}

/// A nodal field of a fluid frame: `components` values per node (1 scalar, 2 vector).
#[derive(Clone, Debug)]
pub struct NodalField {
    pub name: &'static str,
    pub components: usize,
    pub values: Vec<f64>,
}

/// What the fluid shows in ParaView: its triangle mesh and nodal fields.
#[derive(Clone, Debug)]
pub struct FluidFrame<'a> {
    pub nodes: &'a [Vec2],
    /// Counter-clockwise node triples.
    pub triangles: &'a [[usize; 3]],
    pub fields: Vec<NodalField>,
}

/// Where a fluid solver's wall time went over a run (s), with the counts that explain
/// it: `summary.json`'s `stage_time.fluid_parts`, never `series.csv` (whose bits are
/// deterministic). Each part is exclusive of the others.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct FluidTimes {
    /// The grains cut onto the mesh: pieces, porosity, their shape functions.
    pub projection: f64,
    /// Drag inputs, the drag law, the grains' element terms and forces.
    pub drag: f64,
    /// The Newton system's assembly.
    pub assembly: f64,
    /// Numeric LU factorisations.
    pub factorisation: f64,
    /// Triangular solves and the Krylov iterations around them.
    pub solve: f64,
    /// A new mesh around the grains: meshing, transfer, projection onto continuity and
    /// the new solver (its symbolic LU included, also given alone in `symbolic`).
    pub remesh: f64,
    /// Symbolic LU analyses (part of `remesh` after the first).
    pub symbolic: f64,
    pub newton_iterations: u64,
    pub krylov_iterations: u64,
    pub factorisations: u64,
    pub remeshes: u64,
}

pub trait FluidSolver: Send {
    /// Advances the fluid one implicit step of `dt` with the grains of `state` at the
    /// start of the step, and writes `coupling.force`.
    fn advance(
        &mut self,
        state: &State,
        dt: f64,
        coupling: &mut FluidCoupling,
    ) -> Result<(), RunError>;

    /// Keeps the fluid's state, for `restore`.
    fn save(&mut self);

    /// Goes back to the state of the last `save`: a fluid step that failed is retried
    /// from there with a smaller dt, and never advances the fluid twice.
    fn restore(&mut self);

    /// Names of the observables this solver adds to `series.csv`.
    fn observable_names(&self) -> Vec<String> {
        Vec::new()
    }

    fn observe(&mut self, _state: &State, _values: &mut Vec<Observation>) {}

    /// The force of the fluid on the boundary tagged `tag` at its current state (N per
    /// unit depth), the one its own columns report; `None` (the default) for a solver
    /// without such a boundary.
    fn boundary_force(&mut self, _tag: &str) -> Option<Vec2> {
        None
    }

    /// Where the solver's time went so far (zero if it keeps no timers).
    fn times(&self) -> FluidTimes {
        FluidTimes::default()
    }

    /// The mesh and fields for a `fluid.pvd` frame; `None` writes no fluid frames.
    fn frame(&self) -> Option<FluidFrame<'_>> {
        None
    }

    /// Adds the fluid's state (its mesh and fields, as bits) to the final state's hash in
    /// `summary.json`. Default: nothing, for a solver without state.
    fn fingerprint(&self, _hash: &mut Fingerprint) {}

    /// The state this plugin carries from step to step, for a checkpoint taken at an
    /// output time; `None` (the default): it keeps none it can save, and a resumed run
    /// starts it afresh (and warns that bits may then differ).
    fn save_state(&self) -> Option<Vec<u8>> {
        None
    }

    /// Sets the state from `save_state`'s bytes, in a plugin built from the same case.
    fn load_state(&mut self, _bytes: &[u8]) -> Result<(), String> {
        Err("this plugin cannot load a checkpoint".into())
    }
}

/// The state of one grain in the fluid, for a drag law. `#[repr(C)]`: it is also the
/// row a drag-law shared library reads (the C ABI of `sablier-drag`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct DragInput {
    /// Fluid volume fraction ε around the grain, as the fluid sees it (clamped where the
    /// fluid clamps it).
    pub porosity: f64,
    /// |w − v_p|: the interstitial slip speed (m/s), w = u / ε the interstitial fluid
    /// velocity at the grain. A law whose Reynolds number uses the superficial slip
    /// multiplies by ε itself.
    pub slip_speed: f64,
    /// Grain diameter d (m).
    pub diameter: f64,
    /// Fluid density ρ_f (kg/m³).
    pub fluid_density: f64,
    /// Dynamic viscosity μ_f (Pa s).
    pub fluid_viscosity: f64,
}

/// A drag law failed: its message is shown with the law's name.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct DragError {
    pub message: String,
}

/// The drag of one grain per unit grain volume and unit slip.
///
/// Convention, for every law: the fluid's drag on grain i is F_i = β_i V_i (w − v_i),
/// with w the interstitial fluid velocity at the grain and V_i the grain's volume (in
/// 2D, per unit depth, V_i = π r_i²). In these units Stokes is β = 18 μ / d² in 2D as in
/// 3D, so the Stokes settling speed (ρ_p − ρ_f) g d² / (18 μ) holds in both.
pub trait DragLaw: Send + Sync {
    /// Writes β (kg m⁻³ s⁻¹) for each input into `beta` (same length). A non-finite or
    /// negative β is an error of the law, reported by the caller.
    fn coefficients(&self, inputs: &[DragInput], beta: &mut [f64]) -> Result<(), DragError>;

    /// Why `input` lies outside the range the law was fitted on, or `None` inside it.
    /// The fluid warns once per run with this message.
    fn outside_range(&self, _input: &DragInput) -> Option<String> {
        None
    }
}

/// A value in `series.csv`.
#[derive(Clone, Debug, PartialEq)]
pub enum Observation {
    Number(f64),
    Text(String),
}

/// Walls, grains, friction and domain a scenario contributes before the case's own.
#[derive(Clone, Debug, Default)]
pub struct SceneBuilder {
    pub walls: Vec<crate::setup::WallSpec>,
    pub grains: Vec<crate::model::GrainSpec>,
    /// (material a, material b, μ).
    pub friction: Vec<(String, String, f64)>,
    /// Replaces the case's gravity (an inclined plane tilts it).
    pub gravity: Option<Vec2>,
    /// Used when the case gives no domain.
    pub domain: Option<crate::state::Domain>,
}

pub trait Scenario: Send {
    /// Adds the scenario's walls and grains. `case_gravity` is the case's gravity.
    fn build(&mut self, case_gravity: Vec2, scene: &mut SceneBuilder) -> Result<(), InputError>;

    /// Acts on the state before each step (boundary motion, recycling, buffer zones).
    fn act(&mut self, _state: &mut State, _dt: f64) {}

    /// Sees each accepted step, for observables averaged over an output interval.
    fn after_step(&mut self, _state: &State, _report: &ContactReport, _dt: f64) {}

    /// Names of the observables this scenario adds to `series.csv`.
    fn observable_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// One value per name, at an output time.
    fn observe(&mut self, _state: &State, _values: &mut Vec<Observation>) {}

    /// Fluid boundary conditions the scenario implies, by boundary tag, each an entry as
    /// `[fluid.boundaries]` takes it (`{ kind = "velocity", value = [0.0, -0.05] }`). They
    /// fill in the tags the case's `[fluid.boundaries]` leaves out, so that a scenario
    /// parameter (the channel's stream speed) moves the conditions tied to it, in a sweep
    /// too. Default: none.
    fn fluid_boundaries(&self) -> toml::Table {
        toml::Table::new()
    }

    /// Sees the fluid once per output interval, after the fluid step that ends on the
    /// output time (its state is then the one `observe` will write): for observables that
    /// add the fluid's part, as the obstacle channel's total drag.
    fn see_fluid(&mut self, _fluid: &mut dyn FluidSolver) {}

    /// The state this plugin carries from step to step, for a checkpoint taken at an
    /// output time; `None` (the default): it keeps none it can save, and a resumed run
    /// starts it afresh (and warns that bits may then differ).
    fn save_state(&self) -> Option<Vec<u8>> {
        None
    }

    /// Sets the state from `save_state`'s bytes, in a plugin built from the same case.
    fn load_state(&mut self, _bytes: &[u8]) -> Result<(), String> {
        Err("this plugin cannot load a checkpoint".into())
    }
}
