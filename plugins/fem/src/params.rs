//! The `[fluid]` table of `solver = "fem"`.

use std::collections::BTreeMap;

use serde::Deserialize;

/// `[fluid]` with `solver = "fem"`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FemParams {
    /// Fluid density ρ (kg/m³). Required.
    pub density: f64,
    /// Dynamic viscosity μ (Pa s). Required.
    pub viscosity: f64,
    /// The mesh: `[fluid.mesh]`, see sablier-mesh.
    pub mesh: toml::Table,
    /// One condition per boundary tag of the mesh: `[fluid.boundaries]`.
    pub boundaries: BTreeMap<String, BoundarySpec>,
    /// Newton iterations per time step. Default 10; 1 is one Newton step per time step
    /// (no convergence test).
    #[serde(default = "default_newton_iterations")]
    pub newton_iterations: usize,
    /// Newton stops when the largest velocity correction is below this fraction of the
    /// largest velocity (or of 1 m/s when the fluid is at rest). Default 1e-8.
    #[serde(default = "default_newton_tolerance")]
    pub newton_tolerance: f64,
    /// Newton also stops once the error its last two corrections leave, θ / (1 − θ)
    /// times the last (θ their ratio), is below `newton_tolerance`. Default true.
    #[serde(default = "yes")]
    pub newton_error_estimate: bool,
    /// Solve each Newton correction by GMRES preconditioned with the LU of an earlier
    /// Jacobian, refactorising only when GMRES does not converge; false: a new LU per
    /// Newton iteration and a direct solve. Default true.
    #[serde(default = "yes")]
    pub jacobian_reuse: bool,
    /// GMRES stops when ‖J δ + r‖ ≤ this × ‖r‖, in (0, 1). Default 1e-10.
    #[serde(default = "default_krylov_tolerance")]
    pub krylov_tolerance: f64,
    /// The same for the first Newton correction of each step (the next iteration
    /// corrects its error; with `newton_iterations = 1`, `krylov_tolerance` holds), in
    /// (0, 1). Default 1e-6.
    #[serde(default = "default_first_krylov_tolerance")]
    pub first_krylov_tolerance: f64,
    /// GMRES iterations before the LU is refreshed, 1 to 1000. Default 10.
    #[serde(default = "default_max_krylov_iterations")]
    pub max_krylov_iterations: usize,
    /// `"single"` (f32 factors, a preconditioner only: every solve goes through GMRES)
    /// or `"double"`. Default `"single"`.
    #[serde(default = "default_lu_precision")]
    pub lu_precision: String,
    /// The LU's fill-reducing column ordering: `"node-colamd"` (COLAMD on the node
    /// graph), `"colamd"` (on the scalar matrix) or `"nested-dissection"`. Default
    /// `"node-colamd"`.
    #[serde(default = "default_lu_ordering")]
    pub lu_ordering: String,
    /// A fixed porosity field (this fluid side of the coupling).
    #[serde(default)]
    pub porosity: PorositySpec,
    /// Points where velocity and pressure are written to `series.csv`
    /// (`fluid.probe.K.ux`, `.uy`, `.p`). Default none.
    #[serde(default)]
    pub probes: Vec<[f64; 2]>,
    /// Initial velocity, uniform. Default [0, 0].
    #[serde(default)]
    pub initial_velocity: [f64; 2],
    /// How grains are cut into pieces on the mesh: `"exact"` (each disk cut by the
    /// triangles it overlaps) or `"centroid"` (its whole area at its centre, MigFlow's
    /// cheap mode, which overfills nodes near walls). Default `"exact"`.
    #[serde(default = "default_projection")]
    pub projection: String,
    /// Lower clamp of the porosity where it enters the fluid's terms (they divide by ε)
    /// and the drag law. Default 0.1.
    #[serde(default = "default_min_porosity")]
    pub min_porosity: f64,
    /// Fraction of each grain's area that the fluid sees as solid (porosity, solid flux,
    /// −V ∇p and γ = β V); MigFlow's 2D cases use 0.7. Default 1 (off).
    #[serde(default = "one")]
    pub solid_volume_factor: f64,
    /// A grain whose centre leaves the mesh: `"error"` stops the run naming it; `"dry"`
    /// lets it feel no fluid (`fluid.dry_grains` counts them). Default `"error"`.
    #[serde(default = "default_outside")]
    pub outside: String,
    /// A mesh that follows the grains (`[fluid.remesh]`); default none (a fixed mesh).
    pub remesh: Option<RemeshSpec>,
}

/// `[fluid.remesh]`: every `every` fluid steps the rectangle is meshed again, edge length
/// `fine` within `band` of the grains, growing by `grading` per unit distance beyond, up
/// to `coarse`; the fluid is carried over with the divergence it had (`crate::remesh`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RemeshSpec {
    /// Fluid steps between two meshes. Default 10 (MigFlow's cloud).
    #[serde(default = "default_remesh_every")]
    pub every: usize,
    /// Edge length near the grains (m). Required.
    pub fine: f64,
    /// Largest edge length (m). Required.
    pub coarse: f64,
    /// Distance from the grains' surfaces within which the edges are `fine` (m). Required.
    pub band: f64,
    /// Growth of the edge length per unit distance beyond the band. Default 0.3.
    #[serde(default = "default_remesh_grading")]
    pub grading: f64,
    /// `"quadtree"` (default): a balanced quadtree whose kept nodes do not move, so the
    /// transfer is exact wherever the refinement stayed; `"delaunay"`: Delaunay refinement
    /// to the field, every node new at each remesh (`sablier_mesh::quadtree`).
    #[serde(default = "default_remesh_mesher")]
    pub mesher: String,
}

fn default_remesh_mesher() -> String {
    "quadtree".into()
}

fn default_remesh_every() -> usize {
    10
}

fn default_remesh_grading() -> f64 {
    0.3
}

fn default_projection() -> String {
    "exact".into()
}

fn default_min_porosity() -> f64 {
    0.1
}

fn default_outside() -> String {
    "error".into()
}

fn default_newton_iterations() -> usize {
    10
}

fn default_newton_tolerance() -> f64 {
    1e-8
}

fn yes() -> bool {
    true
}

fn default_krylov_tolerance() -> f64 {
    1e-10
}

fn default_first_krylov_tolerance() -> f64 {
    1e-10
}

fn default_max_krylov_iterations() -> usize {
    10
}

fn default_lu_precision() -> String {
    "single".into()
}

fn default_lu_ordering() -> String {
    "node-colamd".into()
}

/// A boundary condition.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum BoundarySpec {
    /// No-slip wall, u = 0.
    Wall {},
    /// Imposed velocity: exactly one of `value`, `expression`, `profile`.
    Velocity {
        value: Option<[f64; 2]>,
        /// Two expressions of x and y, e.g. `["6 * y * (1 - y)", "0"]`.
        expression: Option<[String; 2]>,
        profile: Option<Profile>,
    },
    /// Open boundary with imposed pressure (traction −p n). Default 0.
    Pressure {
        #[serde(default)]
        value: f64,
    },
    /// Slip/symmetry: u·n = 0, no tangential traction.
    Slip {},
}

/// A velocity table along one coordinate, linearly interpolated.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// `"x"` or `"y"`.
    pub along: String,
    /// Rows [s, ux, uy], s increasing.
    pub points: Vec<[f64; 3]>,
}

/// Porosity: `default` everywhere except in `regions`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PorositySpec {
    /// Default 1 (clear fluid).
    #[serde(default = "one")]
    pub default: f64,
    #[serde(default)]
    pub regions: Vec<PorousRegion>,
    /// Grain diameter (m) of a fixed bed: where φ < 1 the fluid feels the Ergun drag
    /// (ORACLES.md §5). Default none: porosity without a bed drag.
    pub bed_grain_diameter: Option<f64>,
}

impl Default for PorositySpec {
    fn default() -> Self {
        PorositySpec {
            default: 1.0,
            regions: Vec::new(),
            bed_grain_diameter: None,
        }
    }
}

fn one() -> f64 {
    1.0
}

/// A rectangle of uniform porosity; nodes on its edges belong to it.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PorousRegion {
    pub min: [f64; 2],
    pub max: [f64; 2],
    pub porosity: f64,
}
