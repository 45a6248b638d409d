//! The grains' motion within a step: the free velocity, the checks that nothing
//! non-finite or runaway goes on, and the integration of positions.

use crate::plugin::FluidCoupling;
use crate::state::State;
use crate::{RunError, Vec2};

/// v* = v + dt (g + F/m), F the fluid's force held over the fluid step (its implicit
/// part came from the fluid's elimination of the grain velocity).
pub(super) fn free_velocity(state: &mut State, dt: f64, coupling: Option<&FluidCoupling>) {
    let g = state.gravity;
    let grains = &mut state.grains;
    match coupling {
        None => {
            for (v, inv_mass) in grains.velocity.iter_mut().zip(&grains.inv_mass) {
                if *inv_mass > 0.0 {
                    *v += dt * g;
                }
            }
        }
        Some(c) => {
            for ((v, inv_mass), force) in grains
                .velocity
                .iter_mut()
                .zip(&grains.inv_mass)
                .zip(&c.force)
            {
                if *inv_mass > 0.0 {
                    *v += dt * (g + *inv_mass * force);
                }
            }
        }
    }
}

/// The fluid's force on each grain must be finite (a drag law or a fluid field gone
/// non-finite shows here first): the run stops naming the grain.
pub(super) fn check_fluid_force(state: &State, force: &[Vec2]) -> Result<(), RunError> {
    match force
        .iter()
        .position(|f| !(f.x.is_finite() && f.y.is_finite()))
    {
        None => Ok(()),
        Some(i) => Err(RunError::NonFinite {
            stage: "fluid step",
            grain: i,
            field: "fluid force",
            time: state.time,
            step: state.steps,
        }),
    }
}

/// Every grain still in the domain leaves the contact solve with a finite velocity and
/// spin, checked before any moves so that the state left behind is whole.
pub(super) fn check_velocities(state: &State) -> Result<(), RunError> {
    let grains = &state.grains;
    for i in (0..grains.len()).filter(|&i| !grains.lost[i]) {
        let (v, w) = (grains.velocity[i], grains.omega[i]);
        if !(v.x.is_finite() && v.y.is_finite() && w.is_finite()) {
            return Err(RunError::NonFinite {
                stage: "contact solve",
                grain: i,
                field: if w.is_finite() {
                    "velocity"
                } else {
                    "angular velocity"
                },
                time: state.time,
                step: state.steps,
            });
        }
    }
    Ok(())
}

/// Positions and walls advance; grains leaving the domain are counted lost.
pub(super) fn integrate(state: &mut State, dt: f64) -> Result<(), RunError> {
    let grains = &mut state.grains;
    for i in 0..grains.len() {
        if grains.lost[i] {
            continue;
        }
        let v = grains.velocity[i];
        let w = grains.omega[i];
        grains.position[i] += dt * v;
        grains.angle[i] += dt * w;
        if !state.domain.contains(grains.position[i]) {
            grains.mark_lost(i);
        }
    }
    for wall in &mut state.walls {
        wall.advance(dt);
    }
    if let Some(wall) = state.walls.iter().position(|w| {
        crate::fingerprint::wall_pose(w)
            .iter()
            .any(|x| !x.is_finite())
    }) {
        return Err(RunError::Stage {
            stage: "walls",
            message: format!(
                "wall `{}` has a non-finite position or motion at t = {:.6e} s (step {})",
                state.walls[wall].name, state.time, state.steps
            ),
        });
    }
    state.time += dt;
    state.steps += 1;
    Ok(())
}
