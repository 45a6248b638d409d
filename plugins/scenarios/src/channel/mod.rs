//! `obstacle-channel`: a dense granular stream past a fixed disk in a vertical channel,
//! the experiment of the seed's section 4 (its figure 3) with MigFlow 1.4's `2d_drag` as
//! the default geometry (ORACLES.md §7).
//!
//! From the bottom up: grains below `recycle_below` are recycled; grains below
//! `hold_below` are held at the stream velocity (inverse mass 0: the moving floor that
//! carries the column, as MigFlow's); the flow zone holds the obstacle; in the buffer
//! zone [`buffer_min`, `inject_min`) the velocity is reset to v_e with zero transverse
//! velocity and spin (the seed's); recycled grains re-enter the reinjection zone
//! [`inject_min`, `inject_max`] at seeded random positions overlapping no grain, moving
//! down at `inject_speed` > v_e, so that they deposit on the stream. A grain finds no
//! room within `inject_attempts` draws waits, immobile, in a parking slot beside the
//! channel and is tried again at the next step: no grain vanishes. The channel walls are
//! frictionless; the obstacle is the circle wall `obstacle` (material `obstacle`).
//!
//! Observables (`channel.*`), forces per unit depth (N/m):
//! - `drag`, `lift`: the force on the obstacle along the stream (−y) and across it (x),
//!   the sum of the two parts below (MigFlow's `2d_drag` drag);
//! - `contact_drag`, `contact_lift`: the grains' contact force, averaged over the output
//!   interval;
//! - `fluid_drag`, `fluid_lift`: the fluid's force on the mesh boundary tagged
//!   `obstacle` (pressure plus viscous, its hydrostatic buoyancy ρ_f g π R² included) at
//!   the output time, as `fluid.obstacle.fx/fy`; 0 without a fluid;
//! - `obstacle_contacts`: grains within 0.01 r of the obstacle, at the output time;
//! - `solid_fraction_upstream`: Σ π r² of the grains centred in the band of height
//!   `upstream_length` just above the obstacle (y from R + r), over the band's area;
//! - `stream_speed`: the mean downward velocity of the mobile grains in the flow zone;
//! - `recycled`: grains that passed `recycle_below` during the interval;
//! - `parked`: grains waiting for room; `in_channel`: the other grains not lost.

mod params;
mod recycle;
#[cfg(test)]
mod tests;

use std::f64::consts::PI;

use sablier_framework::checkpoint::codec::{Decoder, Encoder};
use sablier_framework::config::plugin_params;
use sablier_framework::model::{CircleSide, GrainSpec, WallMotion, WallShape};
use sablier_framework::rng::SplitMix64;
use sablier_framework::{
    ContactReport, Domain, FluidSolver, InputError, Observation, Scenario, SceneBuilder, State,
    Vec2, WallSpec,
};

pub use params::{ChannelParams, Zones};
use recycle::{Injector, Parking, initial_sites};

/// Material names: the grains, the obstacle, the frictionless channel walls.
pub const GRAIN: &str = "grain";
pub const OBSTACLE: &str = "obstacle";
pub const WALL: &str = "channel_wall";

/// Column names, in the order `observe` writes them.
const NAMES: [&str; 12] = [
    "channel.drag",
    "channel.lift",
    "channel.contact_drag",
    "channel.contact_lift",
    "channel.fluid_drag",
    "channel.fluid_lift",
    "channel.obstacle_contacts",
    "channel.solid_fraction_upstream",
    "channel.stream_speed",
    "channel.recycled",
    "channel.parked",
    "channel.in_channel",
];

pub struct ObstacleChannel {
    pub params: ChannelParams,
    zones: Zones,
    parking: Parking,
    /// The stream has started (after `settle_time`).
    started: bool,
    /// Index of the obstacle among the walls, found at the first step.
    obstacle: Option<usize>,
    /// Over the current output interval: contact impulse on the obstacle, duration,
    /// grains recycled.
    impulse: Vec2,
    duration: f64,
    recycled: u64,
    /// The fluid's force on the obstacle at the coming output time (`see_fluid`).
    fluid_force: Vec2,
}

pub fn build(table: &toml::Table) -> Result<Box<dyn Scenario>, InputError> {
    Ok(Box::new(ObstacleChannel::new(plugin_params(
        "scenario", table,
    )?)?))
}

impl ObstacleChannel {
    pub fn new(params: ChannelParams) -> Result<ObstacleChannel, InputError> {
        params.check()?;
        Ok(ObstacleChannel {
            zones: params.zones(),
            parking: Parking::new(&params),
            params,
            started: false,
            obstacle: None,
            impulse: Vec2::zeros(),
            duration: 0.0,
            recycled: 0,
            fluid_force: Vec2::zeros(),
        })
    }

    fn parked(&self, x: Vec2) -> bool {
        x.x > 0.5 * self.params.width + self.params.grain_radius
    }

    /// The walls: two frictionless sides and the obstacle at the origin.
    fn walls(&self) -> Vec<WallSpec> {
        let (w, z) = (0.5 * self.params.width, &self.zones);
        let still = WallMotion {
            velocity: Vec2::zeros(),
            angular_velocity: 0.0,
            pivot: Vec2::zeros(),
        };
        let side = |name: &str, x: f64| WallSpec {
            name: name.into(),
            shape: WallShape::Segment {
                from: Vec2::new(x, z.bottom),
                to: Vec2::new(x, z.top),
            },
            material: WALL.into(),
            motion: still,
        };
        let obstacle = WallSpec {
            name: OBSTACLE.into(),
            shape: WallShape::Circle {
                centre: Vec2::zeros(),
                radius: self.params.obstacle_radius,
                side: CircleSide::Outside,
            },
            material: OBSTACLE.into(),
            motion: still,
        };
        vec![side("left", -w), side("right", w), obstacle]
    }

    /// Holds grain `i` immobile at velocity `v`.
    fn hold(state: &mut State, i: usize, v: Vec2) {
        let g = &mut state.grains;
        g.inv_mass[i] = 0.0;
        g.inv_inertia[i] = 0.0;
        g.velocity[i] = v;
        g.omega[i] = 0.0;
    }

    /// Moves grain `i` to `x`, mobile again, at velocity `v`.
    fn release(state: &mut State, i: usize, x: Vec2, v: Vec2) {
        let a = state.inertia.coefficient();
        let g = &mut state.grains;
        g.position[i] = x;
        g.velocity[i] = v;
        g.omega[i] = 0.0;
        g.inv_mass[i] = 1.0 / g.mass[i];
        g.inv_inertia[i] = 1.0 / (a * g.mass[i] * g.radius[i] * g.radius[i]);
    }

    /// Recycles `waiting` (parked grains first, then those past the limit): each goes to
    /// a free spot of the reinjection zone or, failing that, to a parking slot.
    fn reinject(&mut self, state: &mut State, waiting: &[usize]) {
        let mut moving = vec![false; state.grains.len()];
        waiting.iter().for_each(|&i| moving[i] = true);
        let mut injector = Injector::new(state, &self.params, &self.zones, &moving);
        let mut slots: Vec<bool> = Vec::new();
        for &i in waiting {
            let x = state.grains.position[i];
            if self.parked(x) {
                let k = self.parking.index_of(x);
                slots.resize(slots.len().max(k + 1), false);
                slots[k] = true;
            }
        }
        // Seeded by the step: the same case and seed give the same positions, and a
        // resumed run draws what the uninterrupted one drew.
        let mut rng = SplitMix64::new(self.params.seed ^ state.steps.wrapping_mul(0x9E37_79B9));
        let down = Vec2::new(0.0, -self.params.inject_speed());
        for &i in waiting {
            let was_parked = self.parked(state.grains.position[i]);
            let r = state.grains.radius[i];
            match injector.place(r, self.params.inject_attempts, &mut rng) {
                Some(x) => {
                    if was_parked {
                        slots[self.parking.index_of(state.grains.position[i])] = false;
                    }
                    Self::release(state, i, x, down);
                }
                None if was_parked => Self::hold(state, i, Vec2::zeros()),
                None => {
                    let k = slots.iter().position(|used| !used).unwrap_or(slots.len());
                    slots.resize(slots.len().max(k + 1), false);
                    slots[k] = true;
                    state.grains.position[i] = self.parking.slot(k);
                    Self::hold(state, i, Vec2::zeros());
                }
            }
        }
    }

    /// Σ π r² of the grains centred in the band above the obstacle, over its area.
    fn upstream_fraction(&self, state: &State) -> f64 {
        let g = &state.grains;
        let p = &self.params;
        let low = p.obstacle_radius + p.grain_radius;
        let high = low + p.upstream_length();
        let area: f64 = (0..g.len())
            .filter(|&i| !g.lost[i] && !self.parked(g.position[i]))
            .filter(|&i| (low..high).contains(&g.position[i].y))
            .map(|i| PI * g.radius[i] * g.radius[i])
            .sum();
        area / (p.width * p.upstream_length())
    }
}

impl Scenario for ObstacleChannel {
    fn build(&mut self, _case_gravity: Vec2, scene: &mut SceneBuilder) -> Result<(), InputError> {
        let p = &self.params;
        scene.walls.extend(self.walls());
        let v0 = match p.settle_time > 0.0 {
            true => Vec2::zeros(),
            false => Vec2::new(0.0, -p.speed),
        };
        scene.grains.extend(
            initial_sites(p, &self.zones)?
                .into_iter()
                .map(|position| GrainSpec {
                    position,
                    velocity: v0,
                    omega: 0.0,
                    radius: p.grain_radius,
                    density: p.density,
                    material: GRAIN.into(),
                    fixed: false,
                }),
        );
        scene.friction.extend([
            (GRAIN.into(), GRAIN.into(), p.mu_grain),
            (GRAIN.into(), OBSTACLE.into(), p.mu_obstacle),
            (GRAIN.into(), WALL.into(), 0.0),
        ]);
        let margin = 4.0 * p.grain_radius;
        scene.domain = Some(Domain {
            min: Vec2::new(-0.5 * p.width - margin, self.zones.bottom - margin),
            max: Vec2::new(
                self.parking.extent(p.count) + margin,
                self.zones.top + 0.25 * p.height,
            ),
        });
        Ok(())
    }

    fn act(&mut self, state: &mut State, _dt: f64) {
        let streaming = state.time >= self.params.settle_time;
        let speed = if streaming { self.params.speed } else { 0.0 };
        let stream = Vec2::new(0.0, -speed);
        let z = self.zones;
        let mut waiting = Vec::new();
        for i in 0..state.grains.len() {
            let g = &state.grains;
            if g.lost[i] || g.fixed[i] {
                continue;
            }
            let x = g.position[i];
            if !self.started && streaming && g.inv_mass[i] > 0.0 {
                state.grains.velocity[i] = stream;
                state.grains.omega[i] = 0.0;
            }
            if self.parked(x) {
                if streaming {
                    waiting.push(i);
                }
            } else if x.y < z.recycle_below && streaming {
                self.recycled += 1;
                waiting.push(i);
            } else if x.y < z.hold_below {
                Self::hold(state, i, stream);
            } else if streaming && (z.buffer_min..z.inject_min).contains(&x.y) {
                state.grains.velocity[i] = stream;
                state.grains.omega[i] = 0.0;
            }
        }
        self.started |= streaming;
        // Parked grains first: they have waited longest.
        waiting.sort_by_key(|&i| !self.parked(state.grains.position[i]));
        if !waiting.is_empty() {
            self.reinject(state, &waiting);
        }
    }

    fn after_step(&mut self, state: &State, report: &ContactReport, dt: f64) {
        let obstacle = *self.obstacle.get_or_insert_with(|| {
            state
                .walls
                .iter()
                .position(|w| w.name == OBSTACLE)
                .expect("the scenario's obstacle wall")
        });
        if let Some(impulse) = report.wall_impulse.get(obstacle) {
            self.impulse += impulse;
        }
        self.duration += dt;
    }

    fn observable_names(&self) -> Vec<String> {
        NAMES.map(String::from).to_vec()
    }

    /// The mesh's hole carries the obstacle's tag (`rectangle-with-hole`, `channel`).
    /// MigFlow's `2d_drag` conditions at the stream speed: the sides and the bottom (the
    /// outlet) move down at v_e (the superficial velocity, the FEM's unknown), the top is
    /// open at p = 0, and the hole is a wall. A case's own `[fluid.boundaries]` entry wins
    /// (the seed's variant: zero velocity on the sides).
    fn fluid_boundaries(&self) -> toml::Table {
        let stream = || {
            let mut condition = toml::Table::new();
            condition.insert("kind".into(), "velocity".into());
            let down = toml::Value::Array(vec![0.0.into(), (-self.params.speed).into()]);
            condition.insert("value".into(), down);
            toml::Value::Table(condition)
        };
        let mut open = toml::Table::new();
        open.insert("kind".into(), "pressure".into());
        open.insert("value".into(), 0.0.into());
        let mut wall = toml::Table::new();
        wall.insert("kind".into(), "wall".into());
        let mut conditions = toml::Table::new();
        for side in ["left", "right", "bottom"] {
            conditions.insert(side.into(), stream());
        }
        conditions.insert("top".into(), toml::Value::Table(open));
        conditions.insert(OBSTACLE.into(), toml::Value::Table(wall));
        conditions
    }

    fn see_fluid(&mut self, fluid: &mut dyn FluidSolver) {
        self.fluid_force = fluid.boundary_force(OBSTACLE).unwrap_or_default();
    }

    fn observe(&mut self, state: &State, values: &mut Vec<Observation>) {
        let g = &state.grains;
        let contact = match self.duration > 0.0 {
            true => self.impulse / self.duration,
            false => Vec2::zeros(),
        };
        let (fluid, total) = (self.fluid_force, contact + self.fluid_force);
        let live = || (0..g.len()).filter(|&i| !g.lost[i]);
        let parked = live().filter(|&i| self.parked(g.position[i])).count();
        let obstacle = WallShape::Circle {
            centre: Vec2::zeros(),
            radius: self.params.obstacle_radius,
            side: CircleSide::Outside,
        };
        let touching = live()
            .filter(|&i| obstacle.proximity(g.position[i], g.radius[i]).gap < 0.01 * g.radius[i])
            .count();
        let z = self.zones;
        let flowing: Vec<f64> = live()
            .filter(|&i| {
                g.inv_mass[i] > 0.0 && (z.hold_below..z.buffer_min).contains(&g.position[i].y)
            })
            .map(|i| -g.velocity[i].y)
            .collect();
        let stream_speed = flowing.iter().sum::<f64>() / flowing.len().max(1) as f64;
        values.extend(
            [
                -total.y,
                total.x,
                -contact.y,
                contact.x,
                -fluid.y,
                fluid.x,
                touching as f64,
                self.upstream_fraction(state),
                stream_speed,
                self.recycled as f64,
                parked as f64,
                (live().count() - parked) as f64,
            ]
            .map(Observation::Number),
        );
        (self.impulse, self.duration, self.recycled) = (Vec2::zeros(), 0.0, 0);
        self.fluid_force = Vec2::zeros();
    }

    /// The interval's sums and whether the stream has started; held and parked grains
    /// are found again from their positions at the next step.
    fn save_state(&self) -> Option<Vec<u8>> {
        let mut e = Encoder::default();
        e.bool(self.started);
        e.vec2s(&[self.impulse, self.fluid_force]);
        e.f64(self.duration);
        e.u64(self.recycled);
        Some(e.bytes)
    }

    fn load_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut d = Decoder::new(bytes);
        self.started = d.bool()?;
        let [impulse, fluid] = d.vec2s()?[..] else {
            return Err("the impulse and the fluid force".into());
        };
        (self.impulse, self.fluid_force) = (impulse, fluid);
        self.duration = d.f64()?;
        self.recycled = d.u64()?;
        d.finish()
    }
}
