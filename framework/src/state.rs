//! The state of a run, passed explicitly to every stage of the step.

use crate::Vec2;
use crate::model::{Grains, InertiaModel, Materials, Wall};

/// Axis-aligned region; a grain whose centre leaves it is counted lost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    pub min: Vec2,
    pub max: Vec2,
}

impl Domain {
    pub fn contains(&self, x: Vec2) -> bool {
        x.x >= self.min.x && x.x <= self.max.x && x.y >= self.min.y && x.y <= self.max.y
    }
}

#[derive(Clone, Debug)]
pub struct State {
    /// Simulated time (s).
    pub time: f64,
    /// Accepted steps so far.
    pub steps: u64,
    pub grains: Grains,
    pub walls: Vec<Wall>,
    pub materials: Materials,
    pub gravity: Vec2,
    pub domain: Domain,
    pub inertia: InertiaModel,
    /// Contact detection range (m); the step keeps every grain's displacement below half.
    pub alert_distance: f64,
}
