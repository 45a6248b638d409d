//! The rapier world kept across steps: grains are dynamic balls, walls kinematic bodies,
//! gravity zero (the framework has applied it to the free velocities).
//!
//! Velocity handed back. rapier's soft contacts push overlaps out with a bias velocity
//! that moves the bodies but is removed from their final velocities (the unbiased
//! stabilisation pass). The framework advances positions itself, x += dt v, so the
//! velocity handed back is the mean velocity over the step, v = (x_rapier − x_start) / dt
//! (and ω = Δθ / dt): the framework's positions are exactly rapier's. The difference
//! between rapier's final velocity and that mean (the bias) is kept per grain and added
//! back to the free velocity of the next step, so that rapier starts each step from its
//! own velocity: the bias corrects positions without becoming momentum.

use rapier2d_f64::dynamics::MassProperties;
use rapier2d_f64::dynamics::{RigidBodyBuilder, RigidBodyHandle, SpringCoefficients};
use rapier2d_f64::geometry::ColliderBuilder;
use rapier2d_f64::math::{Pose, Real, Vector};
use rapier2d_f64::pipeline::{ActiveHooks, PhysicsWorld};

use sablier_framework::model::{Grains, Wall};
use sablier_framework::{ContactProblem, ContactReport, ContactSolver, Vec2};

use crate::hooks::{PairFriction, Tag};
use crate::params::RapierSettings;
use crate::report::fill_report;
use crate::walls::{reference_point, vec2, vector, wall_collider};

/// The baseline contact solver.
pub struct Rapier {
    settings: RapierSettings,
    world: Option<World>,
}

impl Rapier {
    pub fn new(settings: RapierSettings) -> Self {
        Rapier {
            settings,
            world: None,
        }
    }
}

/// A wall's body and its rotation, accumulated from its angular velocity.
struct WallBody {
    body: RigidBodyHandle,
    angle: f64,
    /// The angle after the last solve, committed when the next solve starts (a rejected
    /// step discards it).
    pending_angle: f64,
}

/// `user_data` of the walls' bodies; a grain's body holds its index.
const NOT_A_GRAIN: u128 = u128::MAX;

/// Final minus mean velocity of a grain (linear, angular).
type Bias = (Vector, Real);

pub(crate) struct World {
    physics: PhysicsWorld,
    grain_bodies: Vec<RigidBodyHandle>,
    walls: Vec<WallBody>,
    /// Whether the grain's body still takes part (lost grains are disabled).
    enabled: Vec<bool>,
    bias: Vec<Bias>,
    pending_bias: Vec<Bias>,
    /// Whether the last solve's `pending_*` values stand (its step was accepted).
    pending: bool,
}

impl World {
    fn new(grains: &Grains, walls: &[Wall]) -> World {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::ZERO;
        let min_radius = grains.min_radius().unwrap_or(1.0);
        let mut grain_bodies = Vec::with_capacity(grains.len());
        for i in 0..grains.len() {
            let builder = if grains.fixed[i] {
                RigidBodyBuilder::fixed()
            } else {
                RigidBodyBuilder::dynamic()
            };
            let body = physics.insert_body(
                builder
                    .pose(Pose::new(vector(grains.position[i]), grains.angle[i]))
                    .can_sleep(false)
                    .ccd_enabled(false)
                    .allow_fast_rotation(true)
                    .enabled(!grains.lost[i])
                    .user_data(i as u128),
            );
            let r = grains.radius[i];
            let mass = grains.mass[i];
            // A lost or fixed grain has no inverse inertia; its body never moves.
            let inertia = match grains.inv_inertia[i] {
                inv if inv > 0.0 => 1.0 / inv,
                _ => 0.5 * mass * r * r,
            };
            let tag = Tag {
                material: grains.material[i],
                index: i,
                wall: false,
            };
            let collider = ColliderBuilder::ball(r)
                .mass_properties(MassProperties::new(Vector::ZERO, mass, inertia))
                .friction(0.0)
                .restitution(0.0)
                .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
                .user_data(tag.pack());
            physics.insert_collider(collider, Some(body));
            grain_bodies.push(body);
        }
        let walls = walls
            .iter()
            .enumerate()
            .map(|(k, wall)| {
                let body = physics.insert_body(
                    RigidBodyBuilder::kinematic_velocity_based()
                        .pose(Pose::new(vector(reference_point(wall)), 0.0))
                        .can_sleep(false)
                        .ccd_enabled(false)
                        .user_data(NOT_A_GRAIN),
                );
                let tag = Tag {
                    material: wall.material,
                    index: k,
                    wall: true,
                };
                let collider = wall_collider(wall, min_radius)
                    .density(0.0)
                    .friction(0.0)
                    .restitution(0.0)
                    .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
                    .user_data(tag.pack());
                physics.insert_collider(collider, Some(body));
                WallBody {
                    body,
                    angle: 0.0,
                    pending_angle: 0.0,
                }
            })
            .collect();
        World {
            physics,
            enabled: vec![true; grains.len()],
            bias: vec![(Vector::ZERO, 0.0); grains.len()],
            pending_bias: vec![(Vector::ZERO, 0.0); grains.len()],
            grain_bodies,
            walls,
            pending: false,
        }
    }

    /// The last solve's step was accepted: its bias and wall angles become current.
    fn commit(&mut self) {
        if self.pending {
            std::mem::swap(&mut self.bias, &mut self.pending_bias);
            for wall in &mut self.walls {
                wall.angle = wall.pending_angle;
            }
        }
        self.pending = false;
    }

    fn configure(&mut self, s: &RapierSettings, dt: f64, alert_distance: f64) {
        let p = &mut self.physics.integration_parameters;
        p.dt = dt;
        p.num_solver_iterations = s.substeps;
        p.num_internal_pgs_iterations = s.iterations;
        p.num_internal_stabilization_iterations = s.stabilization_iterations;
        let softness = SpringCoefficients::new(s.natural_frequency, s.damping_ratio);
        p.contact_softness = softness;
        p.static_contact_softness = softness;
        p.warmstart_coefficient = s.warmstart_coefficient;
        p.length_unit = s.length_unit;
        p.normalized_max_corrective_velocity = s.normalized_max_corrective_velocity;
        p.normalized_prediction_distance =
            s.prediction_distance.unwrap_or(alert_distance) / s.length_unit;
        // No speed cap (the framework's adaptive step bounds motion), no CCD (the
        // prediction distance covers a step's motion), no stale recycled contacts.
        p.normalized_max_linear_velocity = Real::MAX;
        p.max_ccd_substeps = 0;
        p.contact_recycling = false;
    }

    /// Poses and velocities from the framework; the walls' prescribed motion.
    fn sync_in(&mut self, grains: &Grains, walls: &[Wall]) {
        let bodies = &mut self.physics.bodies;
        for i in 0..grains.len() {
            let body = &mut bodies[self.grain_bodies[i]];
            if grains.lost[i] {
                if self.enabled[i] {
                    body.set_enabled(false);
                    self.enabled[i] = false;
                }
                continue;
            }
            body.set_position(
                Pose::new(vector(grains.position[i]), grains.angle[i]),
                false,
            );
            if grains.inv_mass[i] > 0.0 {
                let (dv, dw) = self.bias[i];
                body.set_linvel(vector(grains.velocity[i]) + dv, false);
                body.set_angvel(grains.omega[i] + dw, false);
            }
        }
        for (state, wall) in self.walls.iter().zip(walls) {
            let body = &mut bodies[state.body];
            let reference = reference_point(wall);
            body.set_position(Pose::new(vector(reference), state.angle), false);
            // The velocity of the body's origin under V + Ω ẑ × (x − pivot).
            let omega = wall.motion.angular_velocity;
            let arm = reference - wall.motion.pivot;
            let velocity = wall.motion.velocity + omega * Vec2::new(-arm.y, arm.x);
            body.set_linvel(vector(velocity), false);
            body.set_angvel(omega, false);
        }
    }

    /// Mean velocities over the step into the framework; rapier's bias kept aside.
    fn sync_out(&mut self, grains: &mut Grains, walls: &[Wall], dt: f64) {
        let bodies = &self.physics.bodies;
        for i in 0..grains.len() {
            if grains.lost[i] || grains.inv_mass[i] == 0.0 {
                continue;
            }
            let body = &bodies[self.grain_bodies[i]];
            let (v_end, w_end) = (body.linvel(), body.angvel());
            let v_mean = (vec2(body.translation()) - grains.position[i]) / dt;
            let rotation = body.rotation();
            let (sin0, cos0) = grains.angle[i].sin_cos();
            // Rotation over the step, unwrapped around rapier's final ω (|Δθ| may pass π).
            let turned = (rotation.sin() * cos0 - rotation.cos() * sin0)
                .atan2(rotation.cos() * cos0 + rotation.sin() * sin0);
            let estimate = w_end * dt;
            let wrapped = turned - estimate;
            let delta = wrapped - std::f64::consts::TAU * (wrapped / std::f64::consts::TAU).round()
                + estimate;
            let w_mean = delta / dt;
            grains.velocity[i] = v_mean;
            grains.omega[i] = w_mean;
            self.pending_bias[i] = (v_end - vector(v_mean), w_end - w_mean);
        }
        // rapier disables a body whose state went non-finite and puts it back where it
        // was: hand the framework a non-finite velocity instead, so that the run stops.
        for &handle in self.physics.quarantine().bodies() {
            let i = bodies[handle].user_data;
            if i != NOT_A_GRAIN {
                grains.velocity[i as usize] = Vec2::repeat(f64::NAN);
                grains.omega[i as usize] = f64::NAN;
            }
        }
        for (state, wall) in self.walls.iter_mut().zip(walls) {
            state.pending_angle = state.angle + wall.motion.angular_velocity * dt;
        }
        self.pending = true;
    }

    pub(crate) fn physics(&self) -> &PhysicsWorld {
        &self.physics
    }
}

impl ContactSolver for Rapier {
    fn solve(&mut self, problem: ContactProblem<'_>, report: &mut ContactReport) {
        let world = self
            .world
            .get_or_insert_with(|| World::new(problem.grains, problem.walls));
        world.commit();
        world.configure(&self.settings, problem.dt, problem.alert_distance);
        world.sync_in(problem.grains, problem.walls);
        let hooks = PairFriction {
            materials: problem.materials,
        };
        world.physics.step_with_events(&hooks, &());
        world.sync_out(problem.grains, problem.walls, problem.dt);
        fill_report(
            world,
            &self.settings,
            problem.grains.len(),
            problem.walls.len(),
            report,
        );
    }

    fn reject_step(&mut self) {
        if let Some(world) = self.world.as_mut() {
            world.pending = false;
        }
    }
}
