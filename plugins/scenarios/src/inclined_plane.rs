//! One grain on a plane inclined at θ (docs/physics.md, seed Table 1). The plane lies
//! along x and gravity is tilted by θ, g = |g| (sin θ, −cos θ), so that the slope
//! coordinate is x exactly and no rotation of coordinates enters the comparison.

use serde::Deserialize;

use sablier_framework::check::{self, Interval};
use sablier_framework::config::plugin_params;
use sablier_framework::model::{GrainSpec, WallMotion, WallShape};
use sablier_framework::{
    Domain, InputError, Observation, Scenario, SceneBuilder, State, Vec2, WallSpec,
};

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InclinedPlaneParams {
    /// Inclination θ in degrees. Default: 25 (seed Table 1).
    #[serde(default = "default_angle")]
    pub angle_degrees: f64,
    /// Coulomb μ between grain and plane. Default: 0.5.
    #[serde(default = "default_mu")]
    pub mu: f64,
    /// Grain radius (m). Default: 0.01.
    #[serde(default = "default_radius")]
    pub radius: f64,
    /// Grain density (kg/m³). Default: 2500.
    #[serde(default = "default_density")]
    pub density: f64,
    /// Initial speed along the slope (m/s). Default: 0.
    #[serde(default)]
    pub velocity: f64,
    /// Initial angular velocity (rad/s, counter-clockwise). Default: 0.
    #[serde(default)]
    pub omega: f64,
    /// Length of the plane (m). Default: 2000.
    #[serde(default = "default_length")]
    pub length: f64,
}

fn default_angle() -> f64 {
    25.0
}
fn default_mu() -> f64 {
    0.5
}
fn default_radius() -> f64 {
    0.01
}
fn default_density() -> f64 {
    2500.0
}
fn default_length() -> f64 {
    2000.0
}

pub struct InclinedPlane {
    params: InclinedPlaneParams,
    /// |g| of the case, set at build.
    gravity: f64,
}

pub fn build(table: &toml::Table) -> Result<Box<dyn Scenario>, InputError> {
    let params: InclinedPlaneParams = plugin_params("scenario", table)?;
    let angles = Interval::closed_open(0.0, 90.0);
    check::within("scenario.angle_degrees", params.angle_degrees, angles)?;
    check::non_negative("scenario.mu", params.mu)?;
    check::positive("scenario.length", params.length)?;
    Ok(Box::new(InclinedPlane {
        params,
        gravity: 0.0,
    }))
}

impl InclinedPlane {
    /// Analytic (v, ω r) along the slope at time `t` for I = a m r² (docs/physics.md), from
    /// the initial `velocity` and `omega`: the slip s = v − ω r changes at
    /// g [sin θ − sign(s) μ cos θ (1 + 1/a)] while the grain slides, and once s = 0 the
    /// grain rolls at g sin θ / (1 + a) if tan θ ≤ μ (1 + 1/a), else slides forward.
    pub fn oracle(&self, a: f64, t: f64) -> (f64, f64) {
        let p = &self.params;
        let theta = p.angle_degrees.to_radians();
        let (along, normal) = (self.gravity * theta.sin(), self.gravity * theta.cos());
        let friction = p.mu * normal;
        let (v0, w0) = (p.velocity, -p.omega * p.radius);
        let slide = |v: f64, w: f64, sign: f64, t: f64| {
            (
                v + (along - sign * friction) * t,
                w + sign * friction / a * t,
            )
        };
        let slip = v0 - w0;
        let rolls = theta.tan() <= p.mu * (1.0 + 1.0 / a);
        if slip == 0.0 {
            return match rolls {
                true => (v0 + along / (1.0 + a) * t, w0 + along / (1.0 + a) * t),
                false => slide(v0, w0, 1.0, t),
            };
        }
        let sign = slip.signum();
        let slip_rate = along - sign * friction * (1.0 + 1.0 / a);
        // Time at which the slip reaches zero, if it decays.
        let stops = -slip / slip_rate;
        if !(stops > 0.0 && stops < t) {
            return slide(v0, w0, sign, t);
        }
        let (v, w) = slide(v0, w0, sign, stops);
        match rolls {
            true => {
                let v = v + along / (1.0 + a) * (t - stops);
                (v, v)
            }
            false => slide(v, w, 1.0, t - stops),
        }
    }
}

impl Scenario for InclinedPlane {
    fn build(&mut self, case_gravity: Vec2, scene: &mut SceneBuilder) -> Result<(), InputError> {
        let p = &self.params;
        let theta = p.angle_degrees.to_radians();
        self.gravity = case_gravity.norm();
        scene.gravity = Some(case_gravity.norm() * Vec2::new(theta.sin(), -theta.cos()));
        scene.walls.push(WallSpec {
            name: "plane".into(),
            shape: WallShape::Segment {
                from: Vec2::new(-1.0, 0.0),
                to: Vec2::new(p.length, 0.0),
            },
            material: "plane".into(),
            motion: WallMotion {
                velocity: Vec2::zeros(),
                angular_velocity: 0.0,
                pivot: Vec2::zeros(),
            },
        });
        scene.grains.push(GrainSpec {
            position: Vec2::new(0.0, p.radius),
            velocity: Vec2::new(p.velocity, 0.0),
            omega: p.omega,
            radius: p.radius,
            density: p.density,
            material: "grain".into(),
            fixed: false,
        });
        scene.friction.push(("grain".into(), "plane".into(), p.mu));
        scene.friction.push(("grain".into(), "grain".into(), p.mu));
        scene.domain = Some(Domain {
            min: Vec2::new(-2.0, -1.0),
            max: Vec2::new(p.length + 1.0, 1.0 + 100.0 * p.radius),
        });
        Ok(())
    }

    fn observable_names(&self) -> Vec<String> {
        ["x", "v_slope", "omega_r", "slip", "v_theory", "error_v"]
            .map(String::from)
            .to_vec()
    }

    /// `omega_r` = −ω r, positive for rolling towards +x, so rolling means omega_r = v_slope.
    /// `v_theory` is the analytic speed (docs/physics.md) and `error_v` the relative error
    /// (v_slope − v_theory) / |v_theory| (0 where both are 0).
    fn observe(&mut self, state: &State, values: &mut Vec<Observation>) {
        let g = &state.grains;
        let v_slope = g.velocity[0].x;
        let omega_r = -g.omega[0] * g.radius[0];
        let a = 1.0 / (g.inv_inertia[0] * g.mass[0] * g.radius[0] * g.radius[0]);
        let v_theory = self.oracle(a, state.time).0;
        let error_v = match v_slope - v_theory {
            0.0 => 0.0,
            difference => difference / v_theory.abs(),
        };
        values.extend(
            [
                g.position[0].x,
                v_slope,
                omega_r,
                v_slope - omega_r,
                v_theory,
                error_v,
            ]
            .map(Observation::Number),
        );
    }

    /// Nothing carries between steps: |g| is set again when the resumed case is built.
    fn save_state(&self) -> Option<Vec<u8>> {
        Some(Vec::new())
    }

    fn load_state(&mut self, _bytes: &[u8]) -> Result<(), String> {
        Ok(())
    }
}
