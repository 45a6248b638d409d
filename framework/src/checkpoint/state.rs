//! The framework's part of a checkpoint: grains, walls, the step's carried state, the
//! solver statistics behind `summary.json` and where the outputs were.

use super::OutputMarks;
use super::codec::{Decoded, Decoder, Encoder};
use crate::model::WallShape;
use crate::output::SolverStatistics;
use crate::setup::Simulation;
use crate::step::StepWorkspace;

pub fn encode_state(sim: &Simulation, ws: &StepWorkspace, e: &mut Encoder) {
    let s = &sim.state;
    e.f64(s.time);
    e.u64(s.steps);
    let g = &s.grains;
    e.vec2s(&g.position);
    e.vec2s(&g.velocity);
    e.f64s(&g.omega);
    e.f64s(&g.angle);
    e.bools(&g.lost);
    e.u64(s.walls.len() as u64);
    for wall in &s.walls {
        let m = &wall.motion;
        e.vec2s(&[m.velocity, m.pivot]);
        e.f64(m.angular_velocity);
        match wall.shape {
            WallShape::Segment { from, to } => e.vec2s(&[from, to]),
            WallShape::Circle { centre, radius, .. } => {
                e.vec2s(&[centre]);
                e.f64(radius);
            }
        }
    }
    e.vec2s(&ws.coupling.other_force);
    e.vec2s(&ws.coupling.force);
    let f = &ws.fluid;
    e.f64(f.dt);
    e.f64(f.left);
    e.bool(f.ends_at_output);
    e.vec2s(&f.contact_impulse);
    e.u64(f.retries);
    e.u64(f.steps);
    e.bool(ws.converged_dt.is_some());
    e.f64(ws.converged_dt.unwrap_or(0.0));
    e.u64(ws.retries);
    e.u64(ws.rejected_updates);
}

/// Sets `sim`'s state from the checkpoint; the grain and wall counts must match.
pub fn decode_state(sim: &mut Simulation, ws: &mut StepWorkspace, d: &mut Decoder) -> Decoded<()> {
    let s = &mut sim.state;
    s.time = d.f64()?;
    s.steps = d.u64()?;
    let n = s.grains.len();
    let g = &mut s.grains;
    let same = |len: usize, what: &str| match len == n {
        true => Ok(()),
        false => Err(format!("it holds {len} grains' {what}, the case {n}")),
    };
    g.position = d.vec2s()?;
    same(g.position.len(), "positions")?;
    g.velocity = d.vec2s()?;
    same(g.velocity.len(), "velocities")?;
    g.omega = d.f64s()?;
    same(g.omega.len(), "spins")?;
    g.angle = d.f64s()?;
    same(g.angle.len(), "angles")?;
    let lost = d.bools()?;
    same(lost.len(), "lost flags")?;
    for (i, _) in lost.iter().enumerate().filter(|(_, l)| **l) {
        g.mark_lost(i);
    }
    if d.u64()? != s.walls.len() as u64 {
        return Err(format!(
            "it holds another number of walls than the case's {}",
            s.walls.len()
        ));
    }
    for wall in &mut s.walls {
        let motion = d.vec2s()?;
        let [velocity, pivot] = motion[..] else {
            return Err("a wall's motion is damaged".into());
        };
        wall.motion.velocity = velocity;
        wall.motion.pivot = pivot;
        wall.motion.angular_velocity = d.f64()?;
        wall.shape = match wall.shape {
            WallShape::Segment { .. } => match d.vec2s()?[..] {
                [from, to] => WallShape::Segment { from, to },
                _ => return Err(format!("wall `{}` is damaged", wall.name)),
            },
            WallShape::Circle { side, .. } => match d.vec2s()?[..] {
                [centre] => WallShape::Circle {
                    centre,
                    radius: d.f64()?,
                    side,
                },
                _ => return Err(format!("wall `{}` is damaged", wall.name)),
            },
        };
    }
    ws.coupling.other_force = d.vec2s()?;
    ws.coupling.force = d.vec2s()?;
    let f = &mut ws.fluid;
    f.dt = d.f64()?;
    f.left = d.f64()?;
    f.ends_at_output = d.bool()?;
    f.contact_impulse = d.vec2s()?;
    f.retries = d.u64()?;
    f.steps = d.u64()?;
    let capped = d.bool()?;
    let cap = d.f64()?;
    ws.converged_dt = capped.then_some(cap);
    ws.retries = d.u64()?;
    ws.rejected_updates = d.u64()?;
    Ok(())
}

pub fn encode_stats(stats: &SolverStatistics, _ws: &StepWorkspace, e: &mut Encoder) {
    e.f64(stats.mean_contacts);
    e.u64(stats.max_contacts as u64);
    e.f64(stats.mean_iterations);
    e.f64(stats.max_iterations);
    e.u64(stats.contact_updates);
    encode_measured(stats.max_residual, e);
    encode_measured(stats.tolerance, e);
}

pub fn decode_stats(_ws: &mut StepWorkspace, d: &mut Decoder) -> Decoded<SolverStatistics> {
    Ok(SolverStatistics {
        mean_contacts: d.f64()?,
        max_contacts: d.u64()? as usize,
        mean_iterations: d.f64()?,
        max_iterations: d.f64()?,
        contact_updates: d.u64()?,
        max_residual: decode_measured(d)?,
        tolerance: decode_measured(d)?,
        ..SolverStatistics::default()
    })
}

pub fn encode_marks(marks: &OutputMarks, e: &mut Encoder) {
    e.u64(marks.frame);
    e.u64(marks.series_length);
    e.u64(marks.steps_length);
    for frames in &marks.pvd {
        e.u64(frames.len() as u64);
        for (t, name) in frames {
            e.f64(*t);
            e.text(name);
        }
    }
    e.f64(marks.checkpoint_time);
}

pub fn decode_marks(d: &mut Decoder) -> Decoded<OutputMarks> {
    let mut marks = OutputMarks {
        frame: d.u64()?,
        series_length: d.u64()?,
        steps_length: d.u64()?,
        ..OutputMarks::default()
    };
    for frames in &mut marks.pvd {
        let n = d.u64()?;
        for _ in 0..n {
            let t = d.f64()?;
            let name = d.text()?;
            if name.contains(['/', '\\']) {
                return Err(format!("a frame name {name:?} is not a file name"));
            }
            frames.push((t, name));
        }
    }
    marks.checkpoint_time = d.f64()?;
    Ok(marks)
}

fn encode_measured(value: Option<f64>, e: &mut Encoder) {
    e.bool(value.is_some());
    e.f64(value.unwrap_or(0.0));
}

fn decode_measured(d: &mut Decoder) -> Decoded<Option<f64>> {
    let measured = d.bool()?;
    let value = d.f64()?;
    Ok(measured.then_some(value))
}
