//! Rotating drum (seed section 3; Mellmann 2001): polydisperse grains filling a fraction
//! of a drum of radius R that turns at Fr = ω² R / g. The regime is decided from
//! measured quantities (see `regime`).

mod regime;

use sablier_framework::checkpoint::codec::{Decoder, Encoder};

use serde::Deserialize;

use sablier_framework::check::{self, Interval};
use sablier_framework::config::plugin_params;
use sablier_framework::generate::{MAX_GRAINS, hex_lattice, jitter, lattice_candidates};
use sablier_framework::model::{CircleSide, GrainSpec, WallMotion, WallShape};
use sablier_framework::rng::SplitMix64;
use sablier_framework::{
    ContactReport, Domain, InputError, Observation, Scenario, SceneBuilder, State, Vec2, WallSpec,
};

use regime::RegimeMeter;

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrumParams {
    /// Drum radius R (m). Default: 0.11 (the seed's drum).
    #[serde(default = "default_radius")]
    pub radius: f64,
    /// Fraction of the drum's area below the initial bed surface. Default: 0.5.
    #[serde(default = "default_fill")]
    pub fill: f64,
    /// Mean grain radius (m). Default: 1.5e-3.
    #[serde(default = "default_grain_radius")]
    pub grain_radius: f64,
    /// Standard deviation of the grain radius (m), normal law truncated at ±3σ.
    /// Default: 7.5e-5.
    #[serde(default = "default_grain_radius_std")]
    pub grain_radius_std: f64,
    /// Seed of the radius draw. Default: 1.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Grain density (kg/m³). Default: 2500.
    #[serde(default = "default_density")]
    pub density: f64,
    /// Froude number ω² R / g; give this or `angular_velocity`.
    pub froude: Option<f64>,
    /// Drum rotation rate (rad/s, counter-clockwise); give this or `froude`.
    pub angular_velocity: Option<f64>,
    /// μ between grains. Default: 1 (the seed's).
    #[serde(default = "default_mu")]
    pub mu_grain: f64,
    /// μ between grains and the drum. Default: 1 (the seed's).
    #[serde(default = "default_mu")]
    pub mu_wall: f64,
    /// Relative clearance between lattice neighbours at the start. Default: 0.02.
    #[serde(default = "default_gap")]
    pub gap: f64,
    /// A grain co-rotates when its velocity is within this fraction of ω R of the
    /// drum's rigid rotation. Default: 0.05.
    #[serde(default = "default_corotation_tolerance")]
    pub corotation_tolerance: f64,
}

fn default_radius() -> f64 {
    0.11
}
fn default_fill() -> f64 {
    0.5
}
fn default_grain_radius() -> f64 {
    1.5e-3
}
fn default_grain_radius_std() -> f64 {
    7.5e-5
}
fn default_seed() -> u64 {
    1
}
fn default_density() -> f64 {
    2500.0
}
fn default_mu() -> f64 {
    1.0
}
fn default_gap() -> f64 {
    0.02
}
fn default_corotation_tolerance() -> f64 {
    0.05
}

pub struct Drum {
    params: DrumParams,
    omega: f64,
    meter: RegimeMeter,
}

fn require(ok: bool, key: &str, message: String) -> Result<(), InputError> {
    if ok {
        Ok(())
    } else {
        Err(InputError::at(format!("scenario.{key}"), message))
    }
}

pub fn build(table: &toml::Table) -> Result<Box<dyn Scenario>, InputError> {
    let p: DrumParams = plugin_params("scenario", table)?;
    check::positive("scenario.radius", p.radius)?;
    check::within("scenario.fill", p.fill, Interval::open(0.0, 1.0))?;
    require(
        p.grain_radius > 0.0 && p.grain_radius < 0.1 * p.radius,
        "grain_radius",
        format!("must be positive and below R/10, got {}", p.grain_radius),
    )?;
    require(
        p.grain_radius_std >= 0.0 && 3.0 * p.grain_radius_std < p.grain_radius,
        "grain_radius_std",
        format!("must be in [0, grain_radius/3), got {}", p.grain_radius_std),
    )?;
    check::positive("scenario.density", p.density)?;
    check::non_negative("scenario.mu_grain", p.mu_grain)?;
    check::non_negative("scenario.mu_wall", p.mu_wall)?;
    check::positive("scenario.corotation_tolerance", p.corotation_tolerance)?;
    require(
        p.froude.is_some() != p.angular_velocity.is_some(),
        "froude",
        "give exactly one of `froude` and `angular_velocity`".into(),
    )?;
    if let Some(fr) = p.froude {
        check::non_negative("scenario.froude", fr)?;
    }
    Ok(Box::new(Drum {
        params: p,
        omega: 0.0,
        meter: RegimeMeter::default(),
    }))
}

/// Height s R of the chord below which a fraction `fill` of the disk lies:
/// area(s) = R² (asin s + s √(1 − s²) + π/2) = fill π R², solved by bisection.
fn fill_height(fill: f64) -> f64 {
    let area = |s: f64| s.asin() + s * (1.0 - s * s).sqrt() + std::f64::consts::FRAC_PI_2;
    let (mut lo, mut hi) = (-1.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if area(mid) < fill * std::f64::consts::PI {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

impl Scenario for Drum {
    fn build(&mut self, case_gravity: Vec2, scene: &mut SceneBuilder) -> Result<(), InputError> {
        let p = &self.params;
        let g = case_gravity.norm();
        self.omega = match (p.froude, p.angular_velocity) {
            (Some(fr), _) => (fr * g / p.radius).sqrt(),
            (_, Some(w)) => w,
            _ => unreachable!("checked at build"),
        };
        scene.walls.push(WallSpec {
            name: "drum".into(),
            shape: WallShape::Circle {
                centre: Vec2::zeros(),
                radius: p.radius,
                side: CircleSide::Inside,
            },
            material: "wall".into(),
            motion: WallMotion {
                velocity: Vec2::zeros(),
                angular_velocity: self.omega,
                pivot: Vec2::zeros(),
            },
        });
        let r_bound = p.grain_radius + 3.0 * p.grain_radius_std;
        let spacing = 2.0 * r_bound * (1.0 + p.gap);
        let inner = p.radius - r_bound * (1.0 + p.gap);
        let surface = fill_height(p.fill) * p.radius;
        let (lo, hi) = (Vec2::repeat(-inner), Vec2::new(inner, surface.min(inner)));
        let candidates = lattice_candidates(lo, hi, spacing);
        if candidates.is_nan() || candidates > MAX_GRAINS as f64 {
            return Err(InputError::at(
                "scenario.radius",
                format!(
                    "the drum holds about {candidates:.2e} lattice sites of its grains, more than the {MAX_GRAINS} grains a run can hold"
                ),
            ));
        }
        let mut sites = hex_lattice(lo, hi, spacing, |x| x.norm() <= inner, usize::MAX);
        let mut rng = SplitMix64::new(p.seed);
        jitter(&mut sites, 0.5 * (spacing - 2.0 * r_bound), &mut rng);
        scene
            .grains
            .extend(sites.into_iter().map(|position| GrainSpec {
                position,
                velocity: Vec2::zeros(),
                omega: 0.0,
                radius: rng.truncated_normal(p.grain_radius, p.grain_radius_std),
                density: p.density,
                material: "grain".into(),
                fixed: false,
            }));
        scene
            .friction
            .push(("grain".into(), "grain".into(), p.mu_grain));
        scene
            .friction
            .push(("grain".into(), "wall".into(), p.mu_wall));
        let margin = 1.05 * p.radius;
        scene.domain = Some(Domain {
            min: Vec2::repeat(-margin),
            max: Vec2::repeat(margin),
        });
        self.meter = RegimeMeter::new(
            scene.grains.len(),
            self.omega,
            p.radius,
            g,
            p.corotation_tolerance,
        );
        Ok(())
    }

    fn after_step(&mut self, state: &State, report: &ContactReport, dt: f64) {
        self.meter.record(state, report, dt);
    }

    fn observable_names(&self) -> Vec<String> {
        let mut names: Vec<String> = ["froude", "omega"].map(String::from).to_vec();
        names.extend(RegimeMeter::names());
        names
    }

    fn observe(&mut self, state: &State, values: &mut Vec<Observation>) {
        let g = state.gravity.norm();
        values.push(Observation::Number(
            self.omega * self.omega * self.params.radius / g,
        ));
        values.push(Observation::Number(self.omega));
        self.meter.observe(state, values);
    }

    /// The regime meter's turn angles and flight times (ω and the walls' motion are in
    /// the framework's part).
    fn save_state(&self) -> Option<Vec<u8>> {
        let mut e = Encoder::default();
        e.f64(self.omega);
        self.meter.save(&mut e);
        Some(e.bytes)
    }

    fn load_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut d = Decoder::new(bytes);
        self.omega = d.f64()?;
        self.meter.load(&mut d)?;
        d.finish()
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn fill_height_leaves_the_asked_area_below() {
        assert!(super::fill_height(0.5).abs() < 1e-12);
        for fill in [0.1, 0.25, 0.7] {
            let s = super::fill_height(fill);
            // Midpoint rule of ∫_{−1}^{s} 2 √(1 − y²) dy, independent of the closed form.
            let n = 200_000;
            let h = (s + 1.0) / n as f64;
            let area: f64 = (0..n)
                .map(|k| {
                    let y = -1.0 + (k as f64 + 0.5) * h;
                    2.0 * (1.0 - y * y).sqrt() * h
                })
                .sum();
            assert!(
                (area - fill * std::f64::consts::PI).abs() < 1e-6,
                "fill {fill}: area {area}"
            );
        }
    }
}
