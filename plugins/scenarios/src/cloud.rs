//! `cloud`: a cloud of grains released in a fluid (MigFlow's `2d_drop_mono`; Nitsche &
//! Batchelor 1997, Metzger, Nicolas & Guazzelli 2007). The grains fill a disk of radius
//! R at a solid fraction φ, placed by random sequential addition (deterministic for a
//! seed); the cloud falls, leaks grains into a tail and widens.
//!
//! Observables, from the grains' positions and velocities:
//! - `cloud.centroid_y`: the mean height of the grains;
//! - `cloud.fall`: the initial mean height minus the current one;
//! - `cloud.velocity_y`: the mean vertical velocity of the grains;
//! - `cloud.width`: twice the standard deviation of x (R for a uniform disk of radius R);
//! - `cloud.tail_fraction`: the fraction of grains more than R above the centroid (as
//!   `docs/data/migflow_cloud.csv` counts them).

use std::f64::consts::PI;

use serde::Deserialize;

use sablier_framework::check;
use sablier_framework::checkpoint::codec::{Decoder, Encoder};
use sablier_framework::config::plugin_params;
use sablier_framework::model::GrainSpec;
use sablier_framework::rng::SplitMix64;
use sablier_framework::{InputError, Observation, Scenario, SceneBuilder, State, Vec2};

/// `[scenario]` with `kind = "cloud"`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CloudParams {
    /// Centre of the cloud (m). Required.
    centre: [f64; 2],
    /// Radius R of the cloud (m). Required.
    radius: f64,
    /// Solid area fraction φ inside the cloud, in (0, 0.5]. Required.
    solid_fraction: f64,
    /// Grain radius a (m). Required.
    grain_radius: f64,
    /// Grain density (kg/m³). Required.
    density: f64,
    /// Grain material. Default "glass".
    #[serde(default = "glass")]
    material: String,
    /// Seed of the positions. Default 0.
    #[serde(default)]
    seed: u64,
}

fn glass() -> String {
    "glass".into()
}

pub struct Cloud {
    params: CloudParams,
    /// The mean height at the start, for `cloud.fall`.
    initial_height: Option<f64>,
}

pub fn build(table: &toml::Table) -> Result<Box<dyn Scenario>, InputError> {
    let params: CloudParams = plugin_params("scenario", table)?;
    check::positive("scenario.radius", params.radius)?;
    check::positive("scenario.grain_radius", params.grain_radius)?;
    check::positive("scenario.density", params.density)?;
    if !(params.solid_fraction > 0.0 && params.solid_fraction <= 0.5) {
        return Err(InputError::at(
            "scenario.solid_fraction",
            format!(
                "must be in (0, 0.5] (random sequential addition jams near 0.547), got {}",
                params.solid_fraction
            ),
        ));
    }
    if params.grain_radius >= 0.5 * params.radius {
        return Err(InputError::at(
            "scenario.grain_radius",
            "must be below half the cloud's radius",
        ));
    }
    Ok(Box::new(Cloud {
        params,
        initial_height: None,
    }))
}

impl Cloud {
    /// N = φ R² / a² grains, each placed uniformly in the disk of radius R − a, kept if
    /// it overlaps no earlier one (a cell grid of side 2a finds the neighbours).
    fn positions(&self) -> Result<Vec<Vec2>, InputError> {
        let p = &self.params;
        let count = (p.solid_fraction * (p.radius / p.grain_radius).powi(2)).round() as usize;
        let (a, reach) = (p.grain_radius, p.radius - p.grain_radius);
        let cells = (2.0 * p.radius / (2.0 * a)).ceil() as usize + 1;
        let mut grid: Vec<Vec<usize>> = vec![Vec::new(); cells * cells];
        let cell_of = |x: Vec2| {
            let c = |v: f64| ((v + p.radius) / (2.0 * a)).floor().max(0.0) as usize;
            (c(x.x).min(cells - 1), c(x.y).min(cells - 1))
        };
        let mut rng = SplitMix64::new(p.seed);
        let mut placed: Vec<Vec2> = Vec::with_capacity(count);
        let mut attempts = 0usize;
        while placed.len() < count {
            attempts += 1;
            if attempts > 1000 * count {
                return Err(InputError::at(
                    "scenario.solid_fraction",
                    format!("only {} of {count} grains fit", placed.len()),
                ));
            }
            let (r, angle) = (reach * rng.uniform().sqrt(), 2.0 * PI * rng.uniform());
            let x = Vec2::new(r * angle.cos(), r * angle.sin());
            let (cx, cy) = cell_of(x);
            let free = (cx.saturating_sub(1)..=(cx + 1).min(cells - 1)).all(|i| {
                (cy.saturating_sub(1)..=(cy + 1).min(cells - 1)).all(|j| {
                    grid[i * cells + j]
                        .iter()
                        .all(|&k| (placed[k] - x).norm() > 2.0 * a)
                })
            });
            if free {
                grid[cx * cells + cy].push(placed.len());
                placed.push(x);
            }
        }
        let centre = Vec2::from(p.centre);
        Ok(placed.into_iter().map(|x| centre + x).collect())
    }
}

impl Scenario for Cloud {
    fn build(&mut self, _case_gravity: Vec2, scene: &mut SceneBuilder) -> Result<(), InputError> {
        let p = &self.params;
        for position in self.positions()? {
            scene.grains.push(GrainSpec {
                position,
                velocity: Vec2::zeros(),
                omega: 0.0,
                radius: p.grain_radius,
                density: p.density,
                material: p.material.clone(),
                fixed: false,
            });
        }
        Ok(())
    }

    fn observable_names(&self) -> Vec<String> {
        [
            "cloud.centroid_y",
            "cloud.fall",
            "cloud.velocity_y",
            "cloud.width",
            "cloud.tail_fraction",
        ]
        .map(String::from)
        .to_vec()
    }

    fn observe(&mut self, state: &State, values: &mut Vec<Observation>) {
        let g = &state.grains;
        let inside: Vec<usize> = (0..g.len()).filter(|&i| !g.lost[i]).collect();
        let n = inside.len().max(1) as f64;
        let mean = inside.iter().map(|&i| g.position[i]).sum::<Vec2>() / n;
        let velocity = inside.iter().map(|&i| g.velocity[i].y).sum::<f64>() / n;
        let spread = (inside
            .iter()
            .map(|&i| (g.position[i].x - mean.x).powi(2))
            .sum::<f64>()
            / n)
            .sqrt();
        let tail = inside
            .iter()
            .filter(|&&i| g.position[i].y > mean.y + self.params.radius)
            .count() as f64
            / n;
        let start = *self.initial_height.get_or_insert(mean.y);
        values.extend(
            [mean.y, start - mean.y, velocity, 2.0 * spread, tail].map(Observation::Number),
        );
    }

    /// The start height that `cloud.fall` is measured from, once the first output set it.
    fn save_state(&self) -> Option<Vec<u8>> {
        let mut e = Encoder::default();
        e.bool(self.initial_height.is_some());
        e.f64(self.initial_height.unwrap_or(0.0));
        Some(e.bytes)
    }

    fn load_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut d = Decoder::new(bytes);
        let (set, height) = (d.bool()?, d.f64()?);
        d.finish()?;
        self.initial_height = set.then_some(height);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cloud(solid_fraction: f64) -> Cloud {
        let table: toml::Table = toml::from_str(&format!(
            "centre = [0.1, 0.9]\nradius = 3.3e-3\nsolid_fraction = {solid_fraction}\n\
             grain_radius = 2.5e-5\ndensity = 2450.0\n"
        ))
        .unwrap();
        Cloud {
            params: plugin_params("scenario", &table).unwrap(),
            initial_height: None,
        }
    }

    /// MigFlow's cloud: 0.2 (3.3 / 0.025)² = 3485 grains, none overlapping, all inside
    /// the disk; a uniform disk has 2σ_x = R and its centroid at the centre.
    #[test]
    fn the_cloud_fills_its_disk_without_overlaps() {
        let c = cloud(0.2);
        let x = c.positions().unwrap();
        assert_eq!(x.len(), 3485);
        let (centre, r, a) = (Vec2::new(0.1, 0.9), 3.3e-3, 2.5e-5);
        assert!(x.iter().all(|p| (p - centre).norm() <= r - a + 1e-15));
        for (i, p) in x.iter().enumerate() {
            for q in &x[i + 1..] {
                assert!((p - q).norm() > 2.0 * a, "overlap at {p}");
            }
        }
        let mean = x.iter().sum::<Vec2>() / x.len() as f64;
        let sigma = (x.iter().map(|p| (p.x - mean.x).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
        assert!((mean - centre).norm() < 0.05 * r, "centroid {mean}");
        assert!(
            (2.0 * sigma / (r - a) - 1.0).abs() < 0.05,
            "2σ = {}",
            2.0 * sigma
        );
        assert_eq!(
            x,
            cloud(0.2).positions().unwrap(),
            "deterministic for a seed"
        );
    }

    #[test]
    fn a_fraction_beyond_jamming_is_refused() {
        let table: toml::Table = toml::from_str(
            "centre = [0.0, 0.0]\nradius = 1e-3\nsolid_fraction = 0.6\ngrain_radius = 1e-5\ndensity = 2450.0\n",
        )
        .unwrap();
        let error = build(&table).err().expect("refused");
        assert_eq!(error.key.as_deref(), Some("scenario.solid_fraction"));
    }
}
