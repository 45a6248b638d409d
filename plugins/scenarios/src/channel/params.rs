//! The `[scenario]` table of `obstacle-channel` and its checks. Defaults: MigFlow 1.4's
//! `2d_drag` case (ORACLES.md §7), with the seed's buffer zone added.

use serde::Deserialize;

use sablier_framework::InputError;
use sablier_framework::check::{self, Interval};

/// `[scenario]` with `kind = "obstacle-channel"`. The channel spans x ∈ [−w/2, w/2],
/// y ∈ [−h/2, h/2]; the obstacle sits at the origin; the stream moves down (−y).
/// Zone heights not given scale with `height` as MigFlow's do with 1.4 m.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChannelParams {
    /// Channel width w (m). Default 0.3.
    pub width: f64,
    /// Channel height h (m). Default 1.4.
    pub height: f64,
    /// Obstacle radius R (m). Default 0.025.
    pub obstacle_radius: f64,
    /// Grain radius r (m). Default 3e-3.
    pub grain_radius: f64,
    /// Grain density (kg/m³). Default 2500.
    pub density: f64,
    /// Number of grains N (0: the fluid alone), conserved by the recycling. Default 9500 (the lattice holds
    /// 9586; MigFlow's `2d_drag` holds about 9,500 once its first step removes the grains
    /// below −0.55 m). Too few, and the dense column no longer reaches the buffer: the
    /// grains fall freely in between and the stream above the obstacle thins.
    pub count: usize,
    /// Stream speed v_e (m/s, downward). Default 0.05.
    pub speed: f64,
    /// Speed of a reinjected grain (m/s, downward), above `speed`. Default 2 `speed`.
    pub inject_speed: Option<f64>,
    /// μ between grains. Default 0.2.
    pub mu_grain: f64,
    /// μ between grains and the obstacle. Default 0.2 (the channel walls: 0).
    pub mu_obstacle: f64,
    /// Grains below this height are held at the stream velocity (m). Default −h/2 + h/7
    /// (MigFlow's −0.5).
    pub hold_below: Option<f64>,
    /// Grains below this height are recycled (m). Default −h/2 + 0.15 h/1.4 (−0.55).
    pub recycle_below: Option<f64>,
    /// Bottom of the buffer zone (m); it reaches up to `inject_min`. Default
    /// `inject_min` − h/14 (0.4).
    pub buffer_min: Option<f64>,
    /// Bottom of the reinjection zone (m). Default h/2 − h/7 (0.5).
    pub inject_min: Option<f64>,
    /// Top of the reinjection zone (m). Default h/2 − 0.05 h/1.4 (0.65).
    pub inject_max: Option<f64>,
    /// Random positions tried per reinjected grain and step before it waits. Default 100.
    pub inject_attempts: usize,
    /// The grains deposit at rest (the held zone a floor) until this time (s); the
    /// stream then starts with every grain at v_e. Default 0 (MigFlow's start).
    pub settle_time: f64,
    /// Relative clearance of the initial square lattice (pitch 2 r (1 + gap)). Default
    /// 0.01.
    pub gap: f64,
    /// Height of the band above the obstacle whose solid fraction is written (m).
    /// Default 4 R.
    pub upstream_length: Option<f64>,
    /// Seed of the reinjection positions. Default 0.
    pub seed: u64,
}

impl Default for ChannelParams {
    fn default() -> Self {
        ChannelParams {
            width: 0.3,
            height: 1.4,
            obstacle_radius: 0.025,
            grain_radius: 3e-3,
            density: 2500.0,
            count: 9500,
            speed: 0.05,
            inject_speed: None,
            mu_grain: 0.2,
            mu_obstacle: 0.2,
            hold_below: None,
            recycle_below: None,
            buffer_min: None,
            inject_min: None,
            inject_max: None,
            inject_attempts: 100,
            settle_time: 0.0,
            gap: 0.01,
            upstream_length: None,
            seed: 0,
        }
    }
}

/// The zone limits (m), from the bottom up, with every default resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Zones {
    pub bottom: f64,
    pub recycle_below: f64,
    pub hold_below: f64,
    pub buffer_min: f64,
    pub inject_min: f64,
    pub inject_max: f64,
    pub top: f64,
}

fn at(key: &str, message: String) -> InputError {
    InputError::at(format!("scenario.{key}"), message)
}

impl ChannelParams {
    pub fn inject_speed(&self) -> f64 {
        self.inject_speed.unwrap_or(2.0 * self.speed)
    }

    pub fn upstream_length(&self) -> f64 {
        self.upstream_length.unwrap_or(4.0 * self.obstacle_radius)
    }

    pub fn zones(&self) -> Zones {
        let h = self.height;
        let inject_min = self.inject_min.unwrap_or(0.5 * h - h / 7.0);
        Zones {
            bottom: -0.5 * h,
            recycle_below: self.recycle_below.unwrap_or(-0.5 * h + 0.15 * h / 1.4),
            hold_below: self.hold_below.unwrap_or(-0.5 * h + h / 7.0),
            buffer_min: self.buffer_min.unwrap_or(inject_min - h / 14.0),
            inject_min,
            inject_max: self.inject_max.unwrap_or(0.5 * h - 0.05 * h / 1.4),
            top: 0.5 * h,
        }
    }

    /// Every value in range; the error names the first key at fault.
    pub fn check(&self) -> Result<(), InputError> {
        for (value, key) in [
            (self.width, "width"),
            (self.height, "height"),
            (self.obstacle_radius, "obstacle_radius"),
            (self.grain_radius, "grain_radius"),
            (self.density, "density"),
            (self.speed, "speed"),
            (self.upstream_length(), "upstream_length"),
        ] {
            check::positive(&format!("scenario.{key}"), value)?;
        }
        let v = self.inject_speed();
        if !(v > self.speed && v.is_finite()) {
            return Err(at(
                "inject_speed",
                format!("must exceed speed ({}), got {v}", self.speed),
            ));
        }
        check::non_negative("scenario.mu_grain", self.mu_grain)?;
        check::non_negative("scenario.mu_obstacle", self.mu_obstacle)?;
        check::within("scenario.gap", self.gap, Interval::closed_open(0.0, 1.0))?;
        check::non_negative("scenario.settle_time", self.settle_time)?;
        // count = 0 is the fluid alone past the obstacle (the grain-free drag checks).
        check::at_least("scenario.inject_attempts", self.inject_attempts, 1)?;
        if self.width < 2.0 * self.obstacle_radius + 4.0 * self.grain_radius {
            return Err(at(
                "width",
                format!(
                    "must leave two grain diameters beside the obstacle: at least 2 R + 4 r = {}, got {}",
                    2.0 * self.obstacle_radius + 4.0 * self.grain_radius,
                    self.width
                ),
            ));
        }
        self.check_zones()
    }

    /// bottom < recycle_below < hold_below < obstacle < buffer_min < inject_min <
    /// inject_max ≤ top, the reinjection zone at least one grain diameter tall.
    fn check_zones(&self) -> Result<(), InputError> {
        let z = self.zones();
        let (r, obstacle) = (self.grain_radius, self.obstacle_radius + self.grain_radius);
        let order = [
            (
                "recycle_below",
                z.bottom,
                z.recycle_below,
                "above the channel's bottom",
            ),
            (
                "hold_below",
                z.recycle_below,
                z.hold_below,
                "above recycle_below",
            ),
            (
                "hold_below",
                z.hold_below,
                -obstacle,
                "below the obstacle (−R − r)",
            ),
            (
                "buffer_min",
                obstacle,
                z.buffer_min,
                "above the obstacle (R + r)",
            ),
            ("inject_min", z.buffer_min, z.inject_min, "above buffer_min"),
            (
                "inject_max",
                z.inject_min + 2.0 * r,
                z.inject_max,
                "at least 2 r above inject_min",
            ),
            (
                "inject_max",
                z.inject_max,
                z.top + 1e-12 * self.height,
                "within the channel (h/2)",
            ),
        ];
        for (key, below, above, rule) in order {
            if below.partial_cmp(&above) != Some(std::cmp::Ordering::Less) {
                let value = match key {
                    "recycle_below" => z.recycle_below,
                    "hold_below" => z.hold_below,
                    "buffer_min" => z.buffer_min,
                    "inject_min" => z.inject_min,
                    _ => z.inject_max,
                };
                return Err(at(key, format!("must lie {rule}, got {value}")));
            }
        }
        Ok(())
    }
}
