//! Regime of a rotating drum from measured quantities (ORACLES.md §2):
//! - `co_rotating`: fraction of grains that have moved with the drum's rigid rotation,
//!   within a tolerance, for at least one whole turn;
//! - `free_flight`: fraction of grains without any active contact, averaged over the
//!   output interval;
//! - `flowing_min`: smallest fraction, over the interval, of grains not co-rotating at
//!   that instant (zero when the bed comes to rest in the drum's frame between
//!   avalanches: slumping);
//! - `angle_of_repose`: angle from the vertical of the bed's centroid seen from the
//!   drum's centre, which for a flat free surface equals its slope.

use sablier_framework::model::perp;
use sablier_framework::{ContactReport, Observation, State};

/// Co-rotation over a turn above which the drum centrifuges.
const CENTRIFUGING_FRACTION: f64 = 0.9;
/// Mean fraction of grains in free flight above which the drum cataracts.
const CATARACTING_FREE_FLIGHT: f64 = 0.02;
/// A bed whose flowing fraction drops below this between avalanches slumps.
const SLUMPING_FLOWING: f64 = 0.005;

#[derive(Default)]
pub struct RegimeMeter {
    omega: f64,
    radius: f64,
    tolerance: f64,
    period: f64,
    streak: Vec<f64>,
    interval: f64,
    free_flight_time: f64,
    flowing_min: f64,
}

impl RegimeMeter {
    pub fn new(grains: usize, omega: f64, radius: f64, tolerance: f64) -> Self {
        RegimeMeter {
            omega,
            radius,
            tolerance,
            period: if omega != 0.0 {
                std::f64::consts::TAU / omega.abs()
            } else {
                f64::INFINITY
            },
            streak: vec![0.0; grains],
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
        let bound = self.tolerance * self.omega.abs() * self.radius;
        let (mut active, mut free, mut flowing) = (0usize, 0usize, 0usize);
        for i in 0..g.len() {
            if g.lost[i] {
                continue;
            }
            active += 1;
            let rigid = self.omega * perp(g.position[i]);
            if (g.velocity[i] - rigid).norm() <= bound {
                self.streak[i] += dt;
            } else {
                self.streak[i] = 0.0;
                flowing += 1;
            }
            if report.contacts_per_grain.get(i).copied().unwrap_or(0) == 0 {
                free += 1;
            }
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
        let active: Vec<usize> = (0..g.len()).filter(|&i| !g.lost[i]).collect();
        let count = active.len().max(1) as f64;
        let co_rotating = active
            .iter()
            .filter(|&&i| self.streak[i] >= self.period)
            .count() as f64
            / count;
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
        let centroid = active
            .iter()
            .map(|&i| g.position[i])
            .sum::<sablier_framework::Vec2>()
            / count;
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
