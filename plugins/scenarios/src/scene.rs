//! `scene`: walls and grains from the case file only.

use serde::Deserialize;

use sablier_framework::config::plugin_params;
use sablier_framework::{InputError, Scenario, SceneBuilder, Vec2};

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
}
