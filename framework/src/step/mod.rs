//! The coupled step as an explicit sequence of stages (DESIGN.md, "The coupled step").
//! Each stage takes the state explicitly; a step whose contact solve fails or whose
//! grains would move farther than the alert distance allows is rolled back and retried.

use std::time::Instant;

use crate::plugin::{ContactProblem, ContactReport, FluidCoupling, FluidTimes};
use crate::setup::Simulation;
use crate::state::State;
use crate::{RunError, Vec2};

mod bound;
mod motion;
use bound::checked_speed;
pub use bound::stable_dt;
use motion::{check_fluid_force, check_velocities, free_velocity, integrate};

/// Seconds spent in each stage over a run.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct StageTimes {
    pub scenario: f64,
    pub fluid: f64,
    pub free_velocity: f64,
    pub contact: f64,
    pub integrate: f64,
    pub output: f64,
    /// The fluid's own split of `fluid` (its solver's timers).
    pub fluid_parts: FluidTimes,
}

/// Buffers reused by every step.
#[derive(Default)]
pub struct StepWorkspace {
    saved_velocity: Vec<Vec2>,
    saved_omega: Vec<f64>,
    pub report: ContactReport,
    pub coupling: FluidCoupling,
    pub fluid: FluidStep,
    pub times: StageTimes,
    /// Steps retried with a smaller dt.
    pub retries: u64,
    /// Contact updates of rejected attempts (their time is in `times.contact`).
    pub rejected_updates: u64,
    /// With `case.retry_dt_growth`: the longest dt the contact solve is trusted with,
    /// the dt of the last step it converged on only after a retry, grown by that
    /// factor per step since. None until a solve fails.
    pub(crate) converged_dt: Option<f64>,
}

/// Where the grains are within the current fluid step.
#[derive(Default)]
pub struct FluidStep {
    /// Length of the current fluid step (s); 0 before the first.
    pub dt: f64,
    /// Its part not yet covered by grain sub-steps (s); 0: the next grain step starts a
    /// new fluid step.
    pub(crate) left: f64,
    /// The fluid step ends on the next output time.
    pub(crate) ends_at_output: bool,
    /// Contact impulse on each grain over the fluid step so far (N s per unit depth).
    pub(crate) contact_impulse: Vec<Vec2>,
    /// Fluid steps retried with dt / 2.
    pub retries: u64,
    /// Fluid steps taken.
    pub steps: u64,
}

/// Why a step attempt was rejected.
enum Rejection {
    NotConverged,
    TooFast { max_speed: f64 },
}

fn lap(clock: &mut Instant) -> f64 {
    let now = Instant::now();
    let seconds = (now - *clock).as_secs_f64();
    *clock = now;
    seconds
}

/// The step towards an output `remaining` seconds away: the stable `dt`, or the whole
/// remainder when it fits, or half of it when two steps would otherwise end on a sliver.
/// (A sliver step is not harmless: the solve's velocity tolerance is δ/dt, so a step of
/// 0.15 ms after steps of 9.8 ms let a pile at rest show 40 times its kinetic energy in
/// the output row.)
fn toward_output(dt: f64, remaining: f64) -> f64 {
    if remaining <= dt * (1.0 + 1e-9) {
        remaining
    } else if remaining < 2.0 * dt {
        0.5 * remaining
    } else {
        dt
    }
}

/// Advances `sim` by one accepted grain step towards the next output, `remaining`
/// seconds away; returns the dt taken (`remaining` itself when the step reaches the
/// output). With a fluid, a grain step that starts a fluid step advances the fluid first
/// (stage 3 of the coupled step), and grain steps are sub-steps within it.
pub fn step(sim: &mut Simulation, ws: &mut StepWorkspace, remaining: f64) -> Result<f64, RunError> {
    let mut clock = Instant::now();
    let dt_limit = sim.settings.dt_max.min(remaining);
    sim.scenario.act(&mut sim.state, dt_limit);
    ws.times.scenario += lap(&mut clock);
    let span = match sim.fluid.is_some() {
        false => remaining,
        true => {
            if ws.fluid.left <= 0.0 {
                let advanced = advance_fluid(sim, ws, remaining);
                if let Some(fluid) = &sim.fluid {
                    ws.times.fluid_parts = fluid.times();
                }
                advanced?;
                ws.times.fluid += lap(&mut clock);
                if let (true, Some(fluid)) = (ws.fluid.ends_at_output, sim.fluid.as_deref_mut()) {
                    sim.scenario.see_fluid(fluid);
                    ws.times.scenario += lap(&mut clock);
                }
            }
            if ws.fluid.ends_at_output {
                remaining
            } else {
                ws.fluid.left
            }
        }
    };
    let mut dt = toward_output(
        stable_dt(
            &sim.state,
            dt_limit.min(span),
            sim.settings.relative_displacement,
            sim.fluid.is_some().then_some(&ws.coupling),
        )
        .min(ws.converged_dt.unwrap_or(f64::INFINITY)),
        span,
    );
    let mut retries = 0;
    let mut unconverged = false;
    loop {
        match attempt(sim, ws, dt, &mut clock)? {
            Ok(()) => break,
            Err(rejection) if retries < sim.settings.max_step_retries => {
                retries += 1;
                ws.retries += 1;
                unconverged |= matches!(rejection, Rejection::NotConverged);
                ws.rejected_updates += ws.report.updates;
                dt = match rejection {
                    Rejection::NotConverged => 0.5 * dt,
                    Rejection::TooFast { max_speed } => (0.5 * dt)
                        .max(0.45 * sim.state.alert_distance / max_speed)
                        .min(0.9 * dt),
                };
            }
            Err(rejection) => return Err(give_up(sim, ws, rejection, retries, dt)),
        }
    }
    // Opt-in: on the 2d_mill spin-up it halves the work of failed solves, but any change
    // of the dt sequence changes round-off, and the polished stack of 100 (an unstable
    // equilibrium, exact only while no round-off tilts it) then buckles.
    if let Some(growth) = sim.settings.retry_dt_growth {
        ws.converged_dt = if unconverged {
            Some(dt)
        } else {
            ws.converged_dt.map(|cap| cap * growth)
        };
    }
    if sim.fluid.is_some() {
        add_contact_impulse(&sim.state, ws, dt);
        ws.fluid.left = if dt == span { 0.0 } else { ws.fluid.left - dt };
    }
    if let Err(e) = check_velocities(&sim.state) {
        // The frame the run leaves is the last good state, not the broken solve's.
        sim.state.grains.velocity.clone_from(&ws.saved_velocity);
        sim.state.grains.omega.clone_from(&ws.saved_omega);
        return Err(e);
    }
    integrate(&mut sim.state, dt)?;
    ws.times.integrate += lap(&mut clock);
    sim.scenario.after_step(&sim.state, &ws.report, dt);
    ws.times.scenario += lap(&mut clock);
    Ok(dt)
}

/// The run stops: a contact solve that never converged, or grains too fast for any dt.
fn give_up(
    sim: &Simulation,
    ws: &StepWorkspace,
    rejection: Rejection,
    retries: u32,
    dt: f64,
) -> RunError {
    match rejection {
        Rejection::NotConverged => {
            let why = sim.contact.unconverged();
            RunError::NotConverged {
                solver: sim.plugins.contact.clone(),
                time: sim.state.time,
                step: sim.state.steps,
                retries,
                dt,
                // A solver that can miss its tolerance measures both.
                residual: ws.report.residual.unwrap_or(f64::INFINITY),
                tolerance: ws.report.tolerance.unwrap_or(0.0),
                detail: why
                    .as_ref()
                    .map_or(String::new(), |w| format!("; {}", w.detail)),
                more_work_may_help: why.is_none_or(|w| w.more_work_may_help),
            }
        }
        Rejection::TooFast { max_speed } => RunError::Stage {
            stage: "time step",
            message: format!(
                "a grain reaches {max_speed:.3e} m/s: even after {retries} retries it would move more than half the alert distance ({:.3e} m) in one step at t = {:.6e} s",
                sim.state.alert_distance, sim.state.time
            ),
        },
    }
}

/// Stage 3: one fluid step of `case.fluid_dt` (less towards the output), from the grains
/// at its start and the mean contact force of the previous fluid step. A failed fluid
/// step is restored and retried with dt / 2, up to `case.max_step_retries` times.
fn advance_fluid(
    sim: &mut Simulation,
    ws: &mut StepWorkspace,
    remaining: f64,
) -> Result<(), RunError> {
    let fluid = sim.fluid.as_mut().expect("a fluid step needs a fluid");
    let n = sim.state.grains.len();
    let previous = ws.fluid.dt;
    let impulse = &mut ws.fluid.contact_impulse;
    impulse.resize(n, Vec2::zeros());
    ws.coupling.other_force.clear();
    ws.coupling.other_force.extend(impulse.iter().map(|p| {
        if previous > 0.0 {
            p / previous
        } else {
            Vec2::zeros()
        }
    }));
    impulse.fill(Vec2::zeros());
    ws.coupling.force.clear();
    ws.coupling.force.resize(n, Vec2::zeros());
    let mut dt = toward_output(sim.settings.fluid_dt, remaining);
    let retries = sim.settings.max_step_retries;
    fluid.save();
    dt = solve_fluid(
        fluid.as_mut(),
        &sim.state,
        &mut ws.coupling,
        dt,
        retries,
        &mut ws.fluid,
    )?;
    if previous == 0.0 && n > 0 {
        // The first fluid step knows no contact force: a probing contact solve with the
        // fluid's force gives it, and the step is solved again from it (a bed at rest
        // then starts at rest instead of pushing the fluid with a fall it never makes).
        probe_contact_force(sim, ws, dt);
        let fluid = sim.fluid.as_mut().expect("a fluid step needs a fluid");
        fluid.restore();
        dt = solve_fluid(
            fluid.as_mut(),
            &sim.state,
            &mut ws.coupling,
            dt,
            retries,
            &mut ws.fluid,
        )?;
    }
    check_fluid_force(&sim.state, &ws.coupling.force)?;
    ws.fluid.dt = dt;
    ws.fluid.left = dt;
    ws.fluid.ends_at_output = dt == remaining;
    ws.fluid.steps += 1;
    Ok(())
}

/// One fluid step of `dt`, restored and retried with dt / 2 up to `retries` times;
/// returns the dt taken.
fn solve_fluid(
    fluid: &mut dyn crate::plugin::FluidSolver,
    state: &State,
    coupling: &mut FluidCoupling,
    mut dt: f64,
    retries: u32,
    counts: &mut FluidStep,
) -> Result<f64, RunError> {
    let mut tries = 0;
    loop {
        match fluid.advance(state, dt, coupling) {
            Ok(()) => return Ok(dt),
            Err(_) if tries < retries => {
                fluid.restore();
                tries += 1;
                counts.retries += 1;
                dt *= 0.5;
            }
            Err(e) => {
                fluid.restore();
                return Err(e);
            }
        }
    }
}

/// One contact solve of `dt` with gravity and the fluid's force, undone: its impulse less
/// theirs is the contact force the first fluid step's elimination takes. Its updates
/// count as rejected work.
fn probe_contact_force(sim: &mut Simulation, ws: &mut StepWorkspace, dt: f64) {
    let state = &mut sim.state;
    ws.saved_velocity.clone_from(&state.grains.velocity);
    ws.saved_omega.clone_from(&state.grains.omega);
    free_velocity(state, dt, Some(&ws.coupling));
    solve_contacts(sim.contact.as_mut(), state, dt, &mut ws.report);
    ws.rejected_updates += ws.report.updates;
    let grains = &mut state.grains;
    for i in 0..grains.len() {
        let inv_mass = grains.inv_mass[i];
        ws.coupling.other_force[i] = if inv_mass > 0.0 {
            (grains.velocity[i] - ws.saved_velocity[i]) / (inv_mass * dt)
                - (state.gravity / inv_mass + ws.coupling.force[i])
        } else {
            Vec2::zeros()
        };
    }
    grains.velocity.clone_from(&ws.saved_velocity);
    grains.omega.clone_from(&ws.saved_omega);
    sim.contact.reject_step();
}

/// The contact solve of `state`'s grains from their free velocities.
fn solve_contacts(
    contact: &mut dyn crate::plugin::ContactSolver,
    state: &mut State,
    dt: f64,
    report: &mut ContactReport,
) {
    contact.solve(
        ContactProblem {
            grains: &mut state.grains,
            walls: &state.walls,
            materials: &state.materials,
            dt,
            alert_distance: state.alert_distance,
        },
        report,
    );
}

/// Adds the contact impulse of an accepted grain step, m Δv less gravity's and the
/// fluid's impulse: the contact force the next fluid step's elimination takes.
fn add_contact_impulse(state: &State, ws: &mut StepWorkspace, dt: f64) {
    let grains = &state.grains;
    for i in 0..grains.len() {
        let inv_mass = grains.inv_mass[i];
        if inv_mass > 0.0 {
            let dv = grains.velocity[i] - ws.saved_velocity[i];
            ws.fluid.contact_impulse[i] +=
                dv / inv_mass - dt * (state.gravity / inv_mass + ws.coupling.force[i]);
        }
    }
}

fn attempt(
    sim: &mut Simulation,
    ws: &mut StepWorkspace,
    dt: f64,
    clock: &mut Instant,
) -> Result<Result<(), Rejection>, RunError> {
    let state = &mut sim.state;
    // The start-of-step velocities, restored if the attempt is rejected.
    ws.saved_velocity.clone_from(&state.grains.velocity);
    ws.saved_omega.clone_from(&state.grains.omega);
    free_velocity(state, dt, sim.fluid.is_some().then_some(&ws.coupling));
    ws.times.free_velocity += lap(clock);
    solve_contacts(sim.contact.as_mut(), state, dt, &mut ws.report);
    ws.times.contact += lap(clock);
    let max_speed = checked_speed(state, sim.settings.relative_displacement);
    let rejection = if !ws.report.converged {
        Some(Rejection::NotConverged)
    } else if max_speed * dt > 0.5 * state.alert_distance * (1.0 + 1e-9) {
        Some(Rejection::TooFast { max_speed })
    } else {
        None
    };
    Ok(match rejection {
        None => Ok(()),
        Some(r) => {
            state.grains.velocity.clone_from(&ws.saved_velocity);
            state.grains.omega.clone_from(&ws.saved_omega);
            sim.contact.reject_step();
            Err(r)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::toward_output;

    #[test]
    fn the_approach_to_an_output_never_ends_on_a_sliver() {
        let dt = 9.8e-3;
        assert_eq!(toward_output(dt, 0.5), dt);
        assert_eq!(toward_output(dt, 2.0 * dt), dt);
        // 0.15 ms would be left after a full step: two equal steps instead.
        let remaining = dt + 1.5e-4;
        let first = toward_output(dt, remaining);
        assert_eq!(first, 0.5 * remaining);
        assert_eq!(toward_output(dt, remaining - first), remaining - first);
        assert_eq!(toward_output(dt, 3e-3), 3e-3);
    }
}
