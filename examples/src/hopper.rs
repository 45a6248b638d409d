//! A flat-bottomed hopper: grains on a square lattice fill a box whose floor has a
//! central outlet, and fall through it into a bin below. Its observables are the
//! number of grains discharged and the discharge rate, whose steady value Beverloo's
//! law relates to the outlet width (W − k d)^{3/2} in 2D.

use serde::Deserialize;

use sablier_framework::check;
use sablier_framework::config::plugin_params;
use sablier_framework::model::{GrainSpec, WallMotion, WallShape};
use sablier_framework::{InputError, Observation, Scenario, SceneBuilder, State, Vec2, WallSpec};

/// `[scenario]` keys of `kind = "hopper"`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HopperParams {
    /// Inner width of the hopper and of the bin (m). Default: 0.1.
    #[serde(default = "default_width")]
    pub width: f64,
    /// Width of the outlet at the centre of the hopper's floor (m). Default: 0.03.
    #[serde(default = "default_outlet")]
    pub outlet: f64,
    /// Height of the hopper's floor above the bin's floor (m). Default: 0.1.
    #[serde(default = "default_drop")]
    pub drop: f64,
    /// Grain radius (m). Default: 2e-3.
    #[serde(default = "default_radius")]
    pub radius: f64,
    /// Grain density (kg/m³). Default: 2500.
    #[serde(default = "default_density")]
    pub density: f64,
    /// Rows of grains in the lattice. Default: 10.
    #[serde(default = "default_rows")]
    pub rows: usize,
    /// Coulomb μ between grains and against the walls. Default: 0.3.
    #[serde(default = "default_mu")]
    pub mu: f64,
}

fn default_width() -> f64 {
    0.1
}
fn default_outlet() -> f64 {
    0.03
}
fn default_drop() -> f64 {
    0.1
}
fn default_radius() -> f64 {
    2e-3
}
fn default_density() -> f64 {
    2500.0
}
fn default_rows() -> usize {
    10
}
fn default_mu() -> f64 {
    0.3
}

/// Lattice spacing over the diameter: the grains start apart, not touching.
const SPACING: f64 = 1.05;

pub struct Hopper {
    params: HopperParams,
    /// Discharged count and time at the last output, for the rate.
    last_output: (usize, f64),
}

pub fn build(table: &toml::Table) -> Result<Box<dyn Scenario>, InputError> {
    let params: HopperParams = plugin_params("scenario", table)?;
    for (key, value) in [
        ("width", params.width),
        ("outlet", params.outlet),
        ("drop", params.drop),
        ("radius", params.radius),
        ("density", params.density),
    ] {
        // The framework's checks word every plugin's errors alike, naming the key.
        check::positive(&format!("scenario.{key}"), value)?;
    }
    if params.outlet >= params.width {
        return Err(InputError::at(
            "scenario.outlet",
            format!("must be narrower than the width {} m", params.width),
        ));
    }
    if params.width < 2.0 * SPACING * params.radius || params.rows == 0 {
        return Err(InputError::at(
            "scenario.rows",
            "the hopper must hold at least one grain: rows ≥ 1 and width ≥ one diameter",
        ));
    }
    check::non_negative("scenario.mu", params.mu)?;
    Ok(Box::new(Hopper {
        params,
        last_output: (0, 0.0),
    }))
}

fn segment(name: &str, from: [f64; 2], to: [f64; 2]) -> WallSpec {
    WallSpec {
        name: name.into(),
        shape: WallShape::Segment {
            from: Vec2::new(from[0], from[1]),
            to: Vec2::new(to[0], to[1]),
        },
        material: "wall".into(),
        motion: WallMotion {
            velocity: Vec2::zeros(),
            angular_velocity: 0.0,
            pivot: Vec2::zeros(),
        },
    }
}

impl Hopper {
    /// Grains whose centre is below the hopper's floor (y = 0).
    fn discharged(state: &State) -> usize {
        let g = &state.grains;
        (0..g.len())
            .filter(|&i| !g.lost[i] && g.position[i].y < 0.0)
            .count()
    }
}

impl Scenario for Hopper {
    fn build(&mut self, _gravity: Vec2, scene: &mut SceneBuilder) -> Result<(), InputError> {
        let p = &self.params;
        let (half, gate) = (0.5 * p.width, 0.5 * p.outlet);
        let pitch = 2.0 * SPACING * p.radius;
        let columns = (p.width / pitch).floor() as usize;
        let top = (p.rows as f64 + 1.0) * pitch;
        scene
            .walls
            .push(segment("left", [-half, -p.drop], [-half, top]));
        scene
            .walls
            .push(segment("right", [half, -p.drop], [half, top]));
        scene
            .walls
            .push(segment("floor_left", [-half, 0.0], [-gate, 0.0]));
        scene
            .walls
            .push(segment("floor_right", [gate, 0.0], [half, 0.0]));
        scene
            .walls
            .push(segment("bin", [-half, -p.drop], [half, -p.drop]));
        let first = -0.5 * (columns as f64 - 1.0) * pitch;
        for row in 0..p.rows {
            for column in 0..columns {
                scene.grains.push(GrainSpec {
                    position: Vec2::new(first + column as f64 * pitch, (row as f64 + 0.5) * pitch),
                    velocity: Vec2::zeros(),
                    omega: 0.0,
                    radius: p.radius,
                    density: p.density,
                    material: "grain".into(),
                    fixed: false,
                });
            }
        }
        for pair in [("grain", "grain"), ("grain", "wall")] {
            scene.friction.push((pair.0.into(), pair.1.into(), p.mu));
        }
        Ok(())
    }

    fn observable_names(&self) -> Vec<String> {
        vec!["hopper.discharged".into(), "hopper.discharge_rate".into()]
    }

    fn observe(&mut self, state: &State, values: &mut Vec<Observation>) {
        let count = Self::discharged(state);
        let (last_count, last_time) = self.last_output;
        let interval = state.time - last_time;
        let rate = match interval > 0.0 {
            true => (count as f64 - last_count as f64) / interval,
            false => 0.0,
        };
        values.push(Observation::Number(count as f64));
        values.push(Observation::Number(rate));
        self.last_output = (count, state.time);
    }

    fn save_state(&self) -> Option<Vec<u8>> {
        let (count, time) = self.last_output;
        let mut bytes = (count as u64).to_le_bytes().to_vec();
        bytes.extend_from_slice(&time.to_le_bytes());
        Some(bytes)
    }

    fn load_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let words: [u8; 16] = bytes.try_into().map_err(|_| "hopper state: 16 bytes")?;
        let (count, time) = words.split_at(8);
        self.last_output = (
            u64::from_le_bytes(count.try_into().expect("8 bytes")) as usize,
            f64::from_le_bytes(time.try_into().expect("8 bytes")),
        );
        Ok(())
    }
}
