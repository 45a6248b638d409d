//! The framework's own columns of `series.csv` and `steps.csv`. Each list pairs a
//! column's name with how its value is computed, so that the header and every row come
//! from one place and cannot fall out of order.

use crate::Vec2;
use crate::plugin::Observation;
use crate::setup::Simulation;
use crate::state::State;
use crate::step::StepWorkspace;

use super::Interval;

/// A column: its name in the header, and `value`, a function that computes its cell.
pub(super) struct Column<F> {
    pub name: &'static str,
    pub value: F,
}

/// A cell of `series.csv`.
pub(super) type SeriesValue = fn(&FrameRow<'_>) -> Observation;

/// A cell of `steps.csv`.
pub(super) type StepValue = fn(&StepRow<'_>) -> Observation;

/// What a row of `series.csv` is computed from: the state at the output time and the
/// sums over the interval that ends there.
pub(super) struct FrameRow<'a> {
    pub state: &'a State,
    pub interval: &'a Interval,
    pub max_penetration: f64,
}

impl FrameRow<'_> {
    /// `sum` per step of the interval; 0 for the first row, which follows no step.
    fn per_step(&self, sum: f64) -> f64 {
        match self.interval.steps {
            0 => 0.0,
            steps => sum / steps as f64,
        }
    }
}

fn number(value: f64) -> Observation {
    Observation::Number(value)
}

/// A residual's cell: empty where the solver measures none, never NaN.
fn measured(residual: Option<f64>) -> Observation {
    residual.map_or(Observation::Text(String::new()), Observation::Number)
}

/// The columns of `series.csv` before the walls', the scenario's and the fluid's.
pub(super) const SERIES: [Column<SeriesValue>; 10] = [
    Column {
        name: "t",
        value: |r| number(r.state.time),
    },
    Column {
        name: "steps",
        value: |r| number(r.state.steps as f64),
    },
    Column {
        name: "dt",
        value: |r| number(r.per_step(r.interval.duration)),
    },
    Column {
        name: "kinetic_energy",
        value: |r| number(r.state.grains.kinetic_energy()),
    },
    Column {
        name: "grains",
        value: |r| number((r.state.grains.len() - r.state.grains.lost_count()) as f64),
    },
    Column {
        name: "grains_lost",
        value: |r| number(r.state.grains.lost_count() as f64),
    },
    Column {
        name: "max_penetration",
        value: |r| number(r.max_penetration),
    },
    Column {
        name: "contacts",
        value: |r| number(r.per_step(r.interval.contacts as f64)),
    },
    Column {
        name: "iterations",
        value: |r| number(r.per_step(r.interval.iterations)),
    },
    Column {
        name: "residual",
        // No step in the interval (the first row): no correction was made.
        value: |r| match r.interval.steps {
            0 => number(0.0),
            _ => measured(r.interval.residual),
        },
    },
];

/// A wall column's suffix and the component of the wall's mean force it holds.
type WallComponent = (&'static str, fn(Vec2) -> f64);

/// The two columns of each wall, `wall.NAME.fx` and `.fy`: the mean force over the
/// interval.
pub(super) const WALL: [WallComponent; 2] = [("fx", |f| f.x), ("fy", |f| f.y)];

/// What a row of `steps.csv` is computed from: one accepted step.
pub(super) struct StepRow<'a> {
    pub time: f64,
    pub dt: f64,
    pub ws: &'a StepWorkspace,
}

/// The columns of `steps.csv`.
pub(super) const STEPS: [Column<StepValue>; 8] = [
    Column {
        name: "t",
        value: |r| number(r.time),
    },
    Column {
        name: "dt",
        value: |r| number(r.dt),
    },
    Column {
        name: "contacts",
        value: |r| number(r.ws.report.contacts as f64),
    },
    Column {
        name: "active_contacts",
        value: |r| number(r.ws.report.active_contacts as f64),
    },
    Column {
        name: "iterations",
        value: |r| number(r.ws.report.iterations),
    },
    Column {
        name: "updates",
        value: |r| number(r.ws.report.updates as f64),
    },
    Column {
        name: "residual",
        value: |r| measured(r.ws.report.residual),
    },
    Column {
        name: "retries",
        value: |r| number(r.ws.retries as f64),
    },
];

/// The names of `columns`.
pub(super) fn names<F>(columns: &[Column<F>]) -> impl Iterator<Item = String> + '_ {
    columns.iter().map(|c| c.name.to_string())
}

/// Column names of `series.csv` for this simulation.
pub fn column_names(sim: &Simulation) -> Vec<String> {
    let mut names: Vec<String> = names(&SERIES).collect();
    for wall in &sim.state.walls {
        names.extend(
            WALL.iter()
                .map(|(axis, _)| format!("wall.{}.{axis}", wall.name)),
        );
    }
    names.extend(sim.scenario.observable_names());
    if let Some(fluid) = &sim.fluid {
        names.extend(fluid.observable_names());
    }
    names
}
