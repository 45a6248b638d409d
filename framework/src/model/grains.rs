//! Grains as a structure of arrays (Box2D v3 style): one vector per physical field,
//! indexed by grain. Grains are never removed: a grain that leaves the domain is
//! flagged `lost`, frozen and excluded from contacts, so indices stay stable and no
//! grain vanishes silently.

use crate::Vec2;

/// Moment of inertia model, I = a m r².
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum InertiaModel {
    /// I = m r² / 2 (a = 1/2).
    Disk,
    /// I = 2 m r² / 5 (a = 2/5), the seed's Table 1 value, used in 2D by MigFlow.
    Sphere,
}

impl InertiaModel {
    /// The coefficient a of I = a m r².
    pub fn coefficient(self) -> f64 {
        match self {
            InertiaModel::Disk => 0.5,
            InertiaModel::Sphere => 0.4,
        }
    }
}

/// One grain as given by a case file or a scenario, before it joins the arrays.
#[derive(Clone, Debug)]
pub struct GrainSpec {
    pub position: Vec2,
    pub velocity: Vec2,
    pub omega: f64,
    pub radius: f64,
    pub density: f64,
    pub material: String,
    pub fixed: bool,
}

/// All grains of a run.
#[derive(Clone, Debug, Default)]
pub struct Grains {
    pub position: Vec<Vec2>,
    pub velocity: Vec<Vec2>,
    /// Angular velocity, counter-clockwise positive (rad/s).
    pub omega: Vec<f64>,
    /// Rotation angle accumulated from ω (rad), for visualisation.
    pub angle: Vec<f64>,
    pub radius: Vec<f64>,
    /// Mass per unit depth in 2D: m = ρ π r².
    pub mass: Vec<f64>,
    /// 1/m, zero for fixed or lost grains.
    pub inv_mass: Vec<f64>,
    /// 1/I, zero for fixed or lost grains.
    pub inv_inertia: Vec<f64>,
    pub material: Vec<u16>,
    pub fixed: Vec<bool>,
    pub lost: Vec<bool>,
}

impl Grains {
    pub fn len(&self) -> usize {
        self.position.len()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Appends a grain; `material` is the index into the run's material table.
    pub fn push(&mut self, spec: &GrainSpec, material: u16, inertia: InertiaModel) {
        let mass = spec.density * std::f64::consts::PI * spec.radius * spec.radius;
        let inertia_moment = inertia.coefficient() * mass * spec.radius * spec.radius;
        self.position.push(spec.position);
        self.velocity.push(spec.velocity);
        self.omega.push(spec.omega);
        self.angle.push(0.0);
        self.radius.push(spec.radius);
        self.mass.push(mass);
        let mobile = !spec.fixed;
        self.inv_mass.push(if mobile { 1.0 / mass } else { 0.0 });
        self.inv_inertia
            .push(if mobile { 1.0 / inertia_moment } else { 0.0 });
        self.material.push(material);
        self.fixed.push(spec.fixed);
        self.lost.push(false);
    }

    /// Number of grains that left the domain.
    pub fn lost_count(&self) -> usize {
        self.lost.iter().filter(|lost| **lost).count()
    }

    /// Freezes grain `i` out of the simulation; it keeps its last position.
    pub fn mark_lost(&mut self, i: usize) {
        self.lost[i] = true;
        self.velocity[i] = Vec2::zeros();
        self.omega[i] = 0.0;
        self.inv_mass[i] = 0.0;
        self.inv_inertia[i] = 0.0;
    }

    /// Total kinetic energy (translation + rotation) of the grains that move.
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .filter(|&i| self.inv_mass[i] > 0.0)
            .map(|i| {
                let inertia = 1.0 / self.inv_inertia[i];
                0.5 * self.mass[i] * self.velocity[i].norm_squared()
                    + 0.5 * inertia * self.omega[i] * self.omega[i]
            })
            .sum()
    }

    pub fn min_radius(&self) -> Option<f64> {
        self.radius.iter().copied().reduce(f64::min)
    }

    pub fn max_radius(&self) -> Option<f64> {
        self.radius.iter().copied().reduce(f64::max)
    }
}
