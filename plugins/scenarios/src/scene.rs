//! `scene`: walls and grains from the case file only.
//!
//! Observables: `potential_energy`, −Σ m g·x over the grains that are not fixed (J per
//! unit depth, zero at the origin), so that kinetic + potential energy can be checked
//! for growth where nothing feeds the scene; `max_speed`, the largest grain speed (m/s),
//! which a kinetic-energy sum hides when one grain jitters in a large pile.

use serde::Deserialize;

use sablier_framework::config::plugin_params;
use sablier_framework::{InputError, Observation, Scenario, SceneBuilder, State, Vec2};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneParams {}

pub struct Scene;

pub fn build(table: &toml::Table) -> Result<Box<dyn Scenario>, InputError> {
    let _: SceneParams = plugin_params("scenario", table)?;
    Ok(Box::new(Scene))
}

impl Scenario for Scene {
    fn build(&mut self, _case_gravity: Vec2, _scene: &mut SceneBuilder) -> Result<(), InputError> {
        Ok(())
    }

    fn observable_names(&self) -> Vec<String> {
        ["potential_energy", "max_speed"].map(String::from).to_vec()
    }

    fn observe(&mut self, state: &State, values: &mut Vec<Observation>) {
        let grains = &state.grains;
        let mobile = || (0..grains.len()).filter(|&i| !grains.fixed[i]);
        let potential: f64 = mobile()
            .map(|i| -grains.mass[i] * state.gravity.dot(&grains.position[i]))
            .sum();
        let max_speed = mobile()
            .map(|i| grains.velocity[i].norm())
            .fold(0.0, f64::max);
        values.push(Observation::Number(potential));
        values.push(Observation::Number(max_speed));
    }

    /// A scene keeps no state between steps.
    fn save_state(&self) -> Option<Vec<u8>> {
        Some(Vec::new())
    }

    fn load_state(&mut self, _bytes: &[u8]) -> Result<(), String> {
        Ok(())
    }
}
