//! Regime of a rotating drum from measured quantities (docs/physics.md):
//! - `co_rotating`: fraction of grains whose angle about the drum's centre advanced by
//!   one turn, within `tolerance`, over the last whole turn of the drum (a centrifuged
//!   grain does; a grain circulating in a bed does not);
//! - `free_flight`: fraction of grains that have had no active contact for longer than
//!   the time to fall R/8 from rest, √(R / 4g) (a ballistic flight, not the short gaps
//!   between collisions of a flowing layer), averaged over the output interval;
//! - `flowing_min`: smallest fraction, over the interval, of grains whose velocity
//!   differs from the drum's rigid rotation by more than `tolerance` ω R, or ten times
//!   the contact solver's velocity resolution if larger (zero when the bed comes to
//!   rest in the drum's frame between avalanches: slumping);
//! - `angle_of_repose`: angle from the vertical of the bed's centroid seen from the
//!   drum's centre, which for a flat free surface equals the surface's slope.

use sablier_framework::checkpoint::codec::{Decoder, Encoder};
use sablier_framework::model::perp;
use sablier_framework::{ContactReport, Observation, State, Vec2};

/// Fraction of grains turning with the drum above which it centrifuges.
const CENTRIFUGING_FRACTION: f64 = 0.8;
/// Mean fraction of grains in ballistic flight above which the drum cataracts.
const CATARACTING_FREE_FLIGHT: f64 = 0.01;
/// A bed whose flowing fraction drops below this between avalanches slumps.
const SLUMPING_FLOWING: f64 = 0.005;

#[derive(Default)]
pub struct RegimeMeter {
    omega: f64,
    radius: f64,
    tolerance: f64,
    period: f64,
    flight_time: f64,
    /// Unwrapped angle of each grain about the centre, advanced since the turn began.
    turn_angle: Vec<f64>,
    /// Whether each grain turned with the drum over the last completed turn.
    turned_with_drum: Vec<bool>,
    turn_elapsed: f64,
    flight: Vec<f64>,
    interval: f64,
    free_flight_time: f64,
    flowing_min: f64,
}

impl RegimeMeter {
    /// What the meter carries across outputs, for a checkpoint.
    pub fn save(&self, e: &mut Encoder) {
        e.f64(self.period);
        e.f64s(&self.turn_angle);
        e.bools(&self.turned_with_drum);
        e.f64(self.turn_elapsed);
        e.f64s(&self.flight);
        e.f64(self.interval);
        e.f64(self.free_flight_time);
        e.f64(self.flight_time);
        e.f64(self.flowing_min);
    }

    pub fn load(&mut self, d: &mut Decoder) -> Result<(), String> {
        self.period = d.f64()?;
        self.turn_angle = d.f64s()?;
        self.turned_with_drum = d.bools()?;
        self.turn_elapsed = d.f64()?;
        self.flight = d.f64s()?;
        self.interval = d.f64()?;
        self.free_flight_time = d.f64()?;
        self.flight_time = d.f64()?;
        self.flowing_min = d.f64()?;
        Ok(())
    }

    pub fn new(grains: usize, omega: f64, radius: f64, gravity: f64, tolerance: f64) -> Self {
        RegimeMeter {
            omega,
            radius,
            tolerance,
            period: if omega != 0.0 {
                std::f64::consts::TAU / omega.abs()
            } else {
                f64::INFINITY
            },
            flight_time: (radius / (4.0 * gravity)).sqrt(),
            turn_angle: vec![0.0; grains],
            turned_with_drum: vec![false; grains],
            turn_elapsed: 0.0,
            flight: vec![0.0; grains],
            interval: 0.0,
            free_flight_time: 0.0,
            flowing_min: 1.0,
        }
    }

    pub fn names() -> Vec<String> {
        [
            "co_rotating",
            "free_flight",
            "flowing_min",
            "angle_of_repose",
            "regime_code",
            "regime",
        ]
        .map(String::from)
        .to_vec()
    }

    pub fn record(&mut self, state: &State, report: &ContactReport, dt: f64) {
        let g = &state.grains;
        // Velocity differences within ten times what the contact tolerance leaves
        // (tolerance / dt) are solver jitter, not flow: this matters for slow drums. A
        // solver without a tolerance leaves only the drum's own bound.
        let jitter = 10.0 * report.tolerance.unwrap_or(0.0) / dt;
        let bound = (self.tolerance * self.omega.abs() * self.radius).max(jitter);
        let (mut active, mut free, mut flowing) = (0usize, 0usize, 0usize);
        for i in 0..g.len() {
            if g.lost[i] {
                continue;
            }
            active += 1;
            let x = g.position[i];
            // dθ = (x × v) / |x|² dt about the centre.
            self.turn_angle[i] +=
                dt * (x.x * g.velocity[i].y - x.y * g.velocity[i].x) / x.norm_squared().max(1e-300);
            if (g.velocity[i] - self.omega * perp(x)).norm() > bound {
                flowing += 1;
            }
            if report.contacts_per_grain.get(i).copied().unwrap_or(0) == 0 {
                self.flight[i] += dt;
                if self.flight[i] >= self.flight_time {
                    free += 1;
                }
            } else {
                self.flight[i] = 0.0;
            }
        }
        self.turn_elapsed += dt;
        if self.turn_elapsed >= self.period {
            let expected = self.omega * self.turn_elapsed;
            for (turned, angle) in self.turned_with_drum.iter_mut().zip(&mut self.turn_angle) {
                *turned = (*angle - expected).abs() <= self.tolerance * expected.abs();
                *angle = 0.0;
            }
            self.turn_elapsed = 0.0;
        }
        if active == 0 {
            return;
        }
        self.interval += dt;
        self.free_flight_time += dt * free as f64 / active as f64;
        self.flowing_min = self.flowing_min.min(flowing as f64 / active as f64);
    }

    pub fn observe(&mut self, state: &State, values: &mut Vec<Observation>) {
        let g = &state.grains;
        let active = || (0..g.len()).filter(|&i| !g.lost[i]);
        let count = active().count().max(1) as f64;
        let co_rotating = active().filter(|&i| self.turned_with_drum[i]).count() as f64 / count;
        let free_flight = if self.interval > 0.0 {
            self.free_flight_time / self.interval
        } else {
            0.0
        };
        let flowing_min = if self.interval > 0.0 {
            self.flowing_min
        } else {
            1.0
        };
        let centroid = active().map(|i| g.position[i]).sum::<Vec2>() / count;
        // Counter-clockwise rotation lifts the bed on the +x side: the angle is positive.
        let angle = centroid.x.atan2(-centroid.y).to_degrees() * self.omega.signum();
        let (code, regime) = if self.interval == 0.0 {
            (0.0, "undetermined")
        } else if co_rotating >= CENTRIFUGING_FRACTION {
            (5.0, "centrifuging")
        } else if free_flight >= CATARACTING_FREE_FLIGHT {
            (4.0, "cataracting")
        } else if flowing_min <= SLUMPING_FLOWING {
            (1.0, "slumping")
        } else {
            (2.0, "rolling")
        };
        values
            .extend([co_rotating, free_flight, flowing_min, angle, code].map(Observation::Number));
        values.push(Observation::Text(regime.into()));
        self.interval = 0.0;
        self.free_flight_time = 0.0;
        self.flowing_min = 1.0;
    }
}
