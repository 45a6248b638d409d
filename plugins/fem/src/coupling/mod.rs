//! The grains as the fluid sees them: their pieces on the mesh (`crate::projection`), the
//! porosity and the drag those pieces give, and the terms they add to the fluid's
//! equations (`element`).
//!
//! Once per fluid step, from the grains at its start:
//! 1. the grains are cut into pieces; ε_n = 1 − f Σ_j φ_n(ξ_j) S_j / V_n (f the
//!    solid-volume factor), clamped below at `min_porosity` where it enters the fluid;
//! 2. each grain's β comes from the drag law at its start-of-step slip |w − v| and its
//!    porosity, both averaged over its pieces with the weights S_j, and is held over the
//!    step (as MigFlow does); γ = β V, V = f π r²;
//! 3. each piece's coefficients (`PieceTerms`) are summed per triangle (`ElementCoupling`);
//! 4. after the fluid's Newton solve, the force on each grain is Σ_j f_j at the new
//!    (u, p): the same terms the fluid received, so momentum balances to round-off.

pub mod element;

use std::f64::consts::PI;
use std::time::Instant;

use sablier_framework::checkpoint::codec::{Decoded, Decoder, Encoder};
use sablier_framework::{DragInput, DragLaw, RunError, State, Vec2};

pub use element::{ElementCoupling, PieceTerms};

use crate::projection::{GrainPieces, PieceBasis, Projection, ProjectionMode};

/// What to do with a grain whose centre lies outside the fluid mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outside {
    /// Stop with an error naming the grain (default).
    Error,
    /// The grain feels no fluid; `fluid.dry_grains` counts such grains.
    Dry,
}

/// The `[fluid]` keys of the coupling.
#[derive(Clone, Copy, Debug)]
pub struct CouplingSettings {
    /// `fluid.projection`: `exact` (default) or `centroid`.
    pub mode: ProjectionMode,
    /// `fluid.min_porosity`: the clamp of ε where it enters the fluid's terms (they divide
    /// by ε) and the drag law. Default 0.1.
    pub min_porosity: f64,
    /// `fluid.solid_volume_factor`: the fraction of each grain's area the fluid sees as
    /// solid volume (MigFlow's 2D cases use 0.7). Default 1 (off).
    pub solid_volume_factor: f64,
    /// `fluid.outside`. Default `Error`.
    pub outside: Outside,
}

/// The fluid's view of the grains, rebuilt every fluid step.
pub struct GrainCoupling {
    pub settings: CouplingSettings,
    drag: Box<dyn DragLaw>,
    projection: Projection,
    /// The mesh's triangles (node triples).
    triangles: Vec<[usize; 3]>,
    pieces: GrainPieces,
    /// ε_n before the clamp.
    raw_porosity: Vec<f64>,
    /// Per piece, aligned with `pieces.pieces()`: its triangle's shape functions at its
    /// centroid, ε there (clamped), and its terms.
    bases: Vec<PieceBasis>,
    piece_porosity: Vec<f64>,
    terms: Vec<PieceTerms>,
    /// Per triangle.
    pub elements: Vec<ElementCoupling>,
    inputs: Vec<DragInput>,
    beta: Vec<f64>,
    /// Means over the grains the fluid sees at the last step, for `observe`.
    means: GrainMeans,
    warned: bool,
    /// Grains whose centre lies outside the mesh, at the last step.
    pub dry_grains: usize,
    /// Wall time of `prepare` so far (s), for `FluidSolver::times`.
    pub times: CouplingTimes,
}

/// Seconds spent preparing the grains' terms over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CouplingTimes {
    /// Pieces, porosity and the pieces' shape functions.
    pub projection: f64,
    /// Drag inputs, the law and the element terms.
    pub drag: f64,
}

/// What one fluid step's coupling is prepared from.
pub struct StepGrains<'a> {
    pub state: &'a State,
    pub other_force: &'a [Vec2],
    pub dt: f64,
    pub fluid_density: f64,
    pub fluid_viscosity: f64,
}

impl GrainCoupling {
    pub fn new(
        settings: CouplingSettings,
        drag: Box<dyn DragLaw>,
        nodes: &[Vec2],
        triangles: &[[usize; 3]],
    ) -> Self {
        GrainCoupling {
            settings,
            drag,
            projection: Projection::new(nodes, triangles),
            triangles: triangles.to_vec(),
            pieces: GrainPieces::new(),
            raw_porosity: Vec::new(),
            bases: Vec::new(),
            piece_porosity: Vec::new(),
            terms: Vec::new(),
            elements: vec![ElementCoupling::default(); triangles.len()],
            inputs: Vec::new(),
            beta: Vec::new(),
            means: GrainMeans::default(),
            warned: false,
            dry_grains: 0,
            times: CouplingTimes::default(),
        }
    }

    /// The same coupling (settings, drag law, warning state) on a new mesh.
    pub fn move_to_mesh(&mut self, nodes: &[Vec2], triangles: &[[usize; 3]]) {
        self.projection = Projection::new(nodes, triangles);
        self.triangles = triangles.to_vec();
        self.elements = vec![ElementCoupling::default(); triangles.len()];
    }

    /// Grains whose centre lies outside the mesh, for a check at load.
    pub fn outside_grains(&mut self, state: &State) -> Vec<usize> {
        let g = &state.grains;
        self.projection
            .project(&g.position, &g.radius, self.settings.mode, &mut self.pieces);
        self.pieces
            .outside()
            .iter()
            .copied()
            .filter(|&i| !g.lost[i])
            .collect()
    }

    /// The pieces and the nodal porosity of the grains of `state`: unclamped in
    /// `raw_porosity`, clamped into `porosity`.
    pub fn porosity(&mut self, state: &State, porosity: &mut [f64]) {
        let grains = &state.grains;
        self.projection.project(
            &grains.position,
            &grains.radius,
            self.settings.mode,
            &mut self.pieces,
        );
        let factor = self.settings.solid_volume_factor;
        let raw = &mut self.raw_porosity;
        raw.resize(porosity.len(), 0.0);
        self.projection.nodal_solid_volume(&self.pieces, raw);
        let volumes = self.projection.nodal_volume();
        for ((eps, clamped), &v) in raw.iter_mut().zip(porosity.iter_mut()).zip(volumes) {
            *eps = 1.0 - factor * *eps / v;
            *clamped = eps.max(self.settings.min_porosity);
        }
    }

    /// Steps 1–3: pieces, the clamped porosity (into `porosity`), drag and the element
    /// terms, from the grains at the start of the step and the fluid's `velocity` then.
    pub fn prepare(
        &mut self,
        step: &StepGrains<'_>,
        velocity: &[Vec2],
        porosity: &mut [f64],
    ) -> Result<(), RunError> {
        let clock = Instant::now();
        self.porosity(step.state, porosity);
        self.check_outside(step.state)?;
        self.locate_pieces(porosity);
        let located = Instant::now();
        self.times.projection += (located - clock).as_secs_f64();
        self.drag_inputs(step, velocity);
        self.beta.resize(self.inputs.len(), 0.0);
        self.drag
            .coefficients(&self.inputs, &mut self.beta)
            .map_err(|e| stage(format!("the drag law failed: {e}")))?;
        self.check_drag()?;
        self.element_terms(step);
        self.times.drag += located.elapsed().as_secs_f64();
        Ok(())
    }

    fn check_outside(&mut self, state: &State) -> Result<(), RunError> {
        let outside = self.pieces.outside();
        let lost = &state.grains.lost;
        self.dry_grains = outside.iter().filter(|&&i| !lost[i]).count();
        if self.settings.outside == Outside::Error
            && let Some(&i) = outside.iter().find(|&&i| !lost[i])
        {
            let x = state.grains.position[i];
            return Err(stage(format!(
                "grain {i} at ({:.6e}, {:.6e}) m lies outside the fluid mesh at t = {:.6e} s; \
                 set fluid.outside = \"dry\" to let grains outside the mesh feel no fluid",
                x.x, x.y, state.time
            )));
        }
        Ok(())
    }

    /// Each piece's shape functions at its centroid and the (clamped) porosity there,
    /// once per step for the drag inputs, the element terms and the forces.
    fn locate_pieces(&mut self, porosity: &[f64]) {
        self.bases.clear();
        self.piece_porosity.clear();
        for piece in self.pieces.pieces() {
            let basis = self.projection.piece_basis(piece);
            let e = (0..3)
                .map(|a| basis.values[a] * porosity[basis.nodes[a]])
                .sum();
            self.bases.push(basis);
            self.piece_porosity.push(e);
        }
    }

    /// Each grain's porosity and interstitial slip, averaged over its pieces (S_j weights).
    fn drag_inputs(&mut self, step: &StepGrains<'_>, velocity: &[Vec2]) {
        let grains = &step.state.grains;
        self.inputs.clear();
        let mut sums = GrainMeans::default();
        let offsets = self.pieces.offsets();
        for i in 0..grains.len() {
            let (mut area, mut eps, mut w) = (0.0, 0.0, Vec2::zeros());
            for j in offsets[i]..offsets[i + 1] {
                let (piece, basis, e) = (
                    &self.pieces.pieces()[j],
                    &self.bases[j],
                    self.piece_porosity[j],
                );
                let u: Vec2 = (0..3)
                    .map(|a| basis.values[a] * velocity[basis.nodes[a]])
                    .sum();
                area += piece.area;
                eps += piece.area * e;
                w += piece.area * u / e;
            }
            let (eps, slip) = if area > 0.0 {
                let slip = w / area - grains.velocity[i];
                sums.add(eps / area, slip);
                (eps / area, slip.norm())
            } else {
                (1.0, 0.0)
            };
            self.inputs.push(DragInput {
                porosity: eps,
                slip_speed: slip,
                diameter: 2.0 * grains.radius[i],
                fluid_density: step.fluid_density,
                fluid_viscosity: step.fluid_viscosity,
            });
        }
        self.means = sums.mean();
    }

    /// A non-finite or negative β stops the run; outside its fitted range, a law warns
    /// once per run.
    fn check_drag(&mut self) -> Result<(), RunError> {
        for (i, (&beta, input)) in self.beta.iter().zip(&self.inputs).enumerate() {
            if !(beta.is_finite() && beta >= 0.0) {
                return Err(stage(format!(
                    "the drag law gave β = {beta} for grain {i} (porosity {}, slip {} m/s)",
                    input.porosity, input.slip_speed
                )));
            }
            if !self.warned
                && let Some(why) = self.drag.outside_range(input)
            {
                self.warned = true;
                eprintln!("warning: drag law used outside its range (grain {i}): {why}");
            }
        }
        Ok(())
    }

    fn element_terms(&mut self, step: &StepGrains<'_>) {
        let grains = &step.state.grains;
        let factor = self.settings.solid_volume_factor;
        for (element, nodes) in self.elements.iter_mut().zip(&self.triangles) {
            *element = ElementCoupling {
                node_porosity: nodes.map(|n| self.raw_porosity[n]),
                ..ElementCoupling::default()
            };
        }
        self.terms.clear();
        for (j, piece) in self.pieces.pieces().iter().enumerate() {
            let i = piece.grain;
            let volume = factor * PI * grains.radius[i] * grains.radius[i];
            let inv_mass = grains.inv_mass[i];
            let free_velocity = match inv_mass > 0.0 {
                true => {
                    grains.velocity[i]
                        + step.dt * (step.state.gravity + inv_mass * step.other_force[i])
                }
                false => grains.velocity[i],
            };
            let terms = PieceTerms {
                weights: self.bases[j].values,
                porosity: self.piece_porosity[j],
                area: factor * piece.area,
                volume,
                gamma: self.beta[i] * volume,
                inv_mass,
                free_velocity,
            };
            self.elements[piece.triangle].add(&terms, step.dt);
            self.terms.push(terms);
        }
    }

    /// Step 4: the fluid's force on each grain at the new (u, p), into `force`.
    pub fn forces(&self, velocity: &[Vec2], pressure: &[f64], dt: f64, force: &mut [Vec2]) {
        force.fill(Vec2::zeros());
        let pieces = self.pieces.pieces().iter().zip(&self.bases);
        for ((piece, basis), terms) in pieces.zip(&self.terms) {
            let u = basis.nodes.map(|n| velocity[n]);
            let grad_p: Vec2 = (0..3)
                .map(|a| pressure[basis.nodes[a]] * basis.gradients[a])
                .sum();
            force[piece.grain] += terms.force(dt, &u, grad_p);
        }
    }
}

/// The coupling's columns of `series.csv`, in the order of `GrainCoupling::observe`.
pub const GRAIN_OBSERVABLES: [&str; 4] = [
    "fluid.dry_grains",
    "fluid.grain_porosity",
    "fluid.grain_slip",
    "fluid.grain_slip_y",
];

/// Sums, then means, over the grains the fluid sees: the porosity and slip w − v the
/// drag law was given.
#[derive(Clone, Copy, Debug, Default)]
struct GrainMeans {
    count: usize,
    porosity: f64,
    slip_speed: f64,
    slip_y: f64,
}

impl GrainMeans {
    fn add(&mut self, porosity: f64, slip: Vec2) {
        self.count += 1;
        self.porosity += porosity;
        self.slip_speed += slip.norm();
        self.slip_y += slip.y;
    }

    /// The means; porosity 1 and slips 0 when no grain is seen.
    fn mean(self) -> GrainMeans {
        match self.count {
            0 => GrainMeans {
                porosity: 1.0,
                ..self
            },
            n => GrainMeans {
                count: n,
                porosity: self.porosity / n as f64,
                slip_speed: self.slip_speed / n as f64,
                slip_y: self.slip_y / n as f64,
            },
        }
    }
}

impl GrainCoupling {
    /// Grains outside the mesh; the mean porosity, interstitial slip speed and vertical
    /// slip (w − v)_y the drag law took at the last step, over the grains the fluid sees.
    pub fn observe(&self) -> [f64; 4] {
        let m = &self.means;
        [self.dry_grains as f64, m.porosity, m.slip_speed, m.slip_y]
    }
}

fn stage(message: String) -> RunError {
    RunError::Stage {
        stage: "fluid coupling",
        message,
    }
}

impl GrainCoupling {
    /// What carries over from one fluid step to the next besides what `prepare` makes
    /// anew from the grains at every step (the dry grains and means `observe` reads
    /// among it): whether the drag law's range warning was given, so that a resumed run
    /// does not give it again.
    pub(crate) fn encode(&self, e: &mut Encoder) {
        e.bool(self.warned);
    }

    pub(crate) fn decode(&mut self, d: &mut Decoder) -> Decoded<()> {
        self.warned = d.bool()?;
        Ok(())
    }
}
