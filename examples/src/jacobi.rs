//! A second contact solver, to show the trait: frictionless projected Jacobi on the
//! normal impulses of rigid, perfectly inelastic contacts.
//!
//! Each contact k with gap g_k and separating normal velocity s_k (after the impulses)
//! must satisfy the velocity-level Signorini condition of the seed's NSCD,
//!   p_k ≥ 0,  g_k + dt s_k ≥ 0,  p_k (g_k + dt s_k) = 0,
//! so that no overlap remains at the end of the step. Every contact is updated from the
//! same velocities (Jacobi, unlike the reference solver's Gauss–Seidel), relaxed by ω:
//!   p_k ← max(0, p_k + ω m_k (−g_k / dt − s_k)),  m_k = 1 / (1/m_i + 1/m_j).
//! Friction is ignored: with μ > 0 in the case, use `nscd`.

use serde::Deserialize;

use sablier_framework::broadphase::CellGrid;
use sablier_framework::check::{self, Interval};
use sablier_framework::config::plugin_params;
use sablier_framework::registry::ContactSetup;
use sablier_framework::{ContactProblem, ContactReport, ContactSolver, InputError, Vec2};

/// `[contact.jacobi]` keys.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JacobiParams {
    /// Largest violation g + dt s of any contact at convergence (m). Default: 1e-4 of
    /// the smallest radius.
    pub tolerance: Option<f64>,
    /// Iteration cap per step. Default: 2000.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    /// Relaxation ω of every update, in (0, 1]. Default: 0.5, which converges on
    /// columns and piles where ω = 1 oscillates.
    #[serde(default = "default_relaxation")]
    pub relaxation: f64,
}

fn default_max_iterations() -> usize {
    2000
}
fn default_relaxation() -> f64 {
    0.5
}

pub fn build(setup: &ContactSetup<'_>) -> Result<Box<dyn ContactSolver>, InputError> {
    let params: JacobiParams = plugin_params(setup.section, setup.params)?;
    let tolerance = params.tolerance.unwrap_or(1e-4 * setup.min_radius);
    let key = |name: &str| format!("{}.{name}", setup.section);
    check::positive(&key("tolerance"), tolerance)?;
    let unit = Interval::open_closed(0.0, 1.0);
    check::within(&key("relaxation"), params.relaxation, unit)?;
    check::at_least(&key("max_iterations"), params.max_iterations, 1)?;
    Ok(Box::new(Jacobi {
        tolerance,
        params,
        grid: CellGrid::default(),
        pairs: Vec::new(),
        contacts: Vec::new(),
        velocity_change: Vec::new(),
    }))
}

/// What a grain touches: another grain, or a wall.
#[derive(Clone, Copy)]
enum Other {
    Grain(usize),
    /// The wall's index and its surface velocity at the contact point.
    Wall(usize, Vec2),
}

struct Contact {
    grain: usize,
    other: Other,
    /// Unit normal from `grain` towards the other body.
    normal: Vec2,
    gap: f64,
    /// m_k = 1 / (1/m_i + 1/m_j).
    effective_mass: f64,
    normal_impulse: f64,
}

pub struct Jacobi {
    params: JacobiParams,
    tolerance: f64,
    grid: CellGrid,
    pairs: Vec<(u32, u32)>,
    contacts: Vec<Contact>,
    velocity_change: Vec<Vec2>,
}

impl Jacobi {
    fn detect(&mut self, problem: &ContactProblem<'_>) {
        let g = &*problem.grains;
        self.contacts.clear();
        let active = |i: usize| !g.lost[i];
        let alert = problem.alert_distance;
        self.grid
            .close_pairs(&g.position, &g.radius, active, alert, &mut self.pairs);
        for &(i, j) in &self.pairs {
            let (i, j) = (i as usize, j as usize);
            let inverse = g.inv_mass[i] + g.inv_mass[j];
            let between = g.position[j] - g.position[i];
            let distance = between.norm();
            if inverse > 0.0 && distance > 0.0 {
                self.contacts.push(Contact {
                    grain: i,
                    other: Other::Grain(j),
                    normal: between / distance,
                    gap: distance - g.radius[i] - g.radius[j],
                    effective_mass: 1.0 / inverse,
                    normal_impulse: 0.0,
                });
            }
        }
        for i in (0..g.len()).filter(|&i| active(i) && g.inv_mass[i] > 0.0) {
            for (k, wall) in problem.walls.iter().enumerate() {
                let near = wall.proximity(g.position[i], g.radius[i]);
                if near.gap < alert {
                    self.contacts.push(Contact {
                        grain: i,
                        other: Other::Wall(k, wall.surface_velocity(near.point)),
                        normal: near.normal,
                        gap: near.gap,
                        effective_mass: g.mass[i],
                        normal_impulse: 0.0,
                    });
                }
            }
        }
    }

    /// g/dt + s at the current velocities: negative where the contact would overlap.
    fn separation_rate(contact: &Contact, velocity: &[Vec2], dt: f64) -> f64 {
        let other = match contact.other {
            Other::Grain(j) => velocity[j],
            Other::Wall(_, surface) => surface,
        };
        contact.gap / dt + (other - velocity[contact.grain]).dot(&contact.normal)
    }

    /// The largest violation of the Signorini condition, as a length (m).
    fn residual(&self, velocity: &[Vec2], dt: f64) -> f64 {
        let violation = |c: &Contact| {
            let rate = Self::separation_rate(c, velocity, dt);
            match c.normal_impulse > 0.0 {
                true => rate.abs(),
                false => (-rate).max(0.0),
            }
        };
        self.contacts.iter().map(violation).fold(0.0, f64::max) * dt
    }

    /// One Jacobi sweep: every impulse from the same velocities, then all applied.
    fn sweep(&mut self, problem: &mut ContactProblem<'_>) {
        let g = &mut *problem.grains;
        self.velocity_change.clear();
        self.velocity_change.resize(g.len(), Vec2::zeros());
        let omega = self.params.relaxation;
        for c in &mut self.contacts {
            let rate = Self::separation_rate(c, &g.velocity, problem.dt);
            let impulse = (c.normal_impulse - omega * c.effective_mass * rate).max(0.0);
            let change = (impulse - c.normal_impulse) * c.normal;
            c.normal_impulse = impulse;
            self.velocity_change[c.grain] -= g.inv_mass[c.grain] * change;
            if let Other::Grain(j) = c.other {
                self.velocity_change[j] += g.inv_mass[j] * change;
            }
        }
        for (v, dv) in g.velocity.iter_mut().zip(&self.velocity_change) {
            *v += dv;
        }
    }

    fn finish(&self, report: &mut ContactReport) {
        for c in self.contacts.iter().filter(|c| c.normal_impulse > 0.0) {
            report.active_contacts += 1;
            report.contacts_per_grain[c.grain] += 1;
            match c.other {
                Other::Grain(j) => report.contacts_per_grain[j] += 1,
                // The grain pushes the wall along +n.
                Other::Wall(k, _) => report.wall_impulse[k] += c.normal_impulse * c.normal,
            }
        }
    }
}

impl ContactSolver for Jacobi {
    fn solve(&mut self, mut problem: ContactProblem<'_>, report: &mut ContactReport) {
        report.reset(problem.grains.len(), problem.walls.len());
        report.tolerance = Some(self.tolerance);
        self.detect(&problem);
        report.contacts = self.contacts.len();
        let mut sweeps = 0;
        let mut residual = self.residual(&problem.grains.velocity, problem.dt);
        while residual > self.tolerance && sweeps < self.params.max_iterations {
            self.sweep(&mut problem);
            sweeps += 1;
            residual = self.residual(&problem.grains.velocity, problem.dt);
        }
        report.iterations = sweeps as f64;
        report.updates = (sweeps * self.contacts.len()) as u64;
        report.residual = Some(residual);
        report.converged = residual <= self.tolerance;
        self.finish(report);
    }
}
