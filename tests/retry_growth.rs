//! `case.retry_dt_growth`: after a step whose contact solve converged only at a smaller
//! dt, the next steps start from that dt and grow by the factor, instead of failing
//! again from dt_max. A stand-in contact solver converges only at dt ≤ 0.31 ms; with
//! dt_max = 1 ms every step without the growth fails twice (1 ms, 0.5 ms) before 0.25 ms
//! converges.

use std::path::Path;

use sablier::builtin_registry;
use sablier::framework::config::CaseSource;
use sablier::framework::registry::{ContactSetup, Factory};
use sablier::framework::step::{StepWorkspace, step};
use sablier::framework::{ContactProblem, ContactReport, ContactSolver, InputError};

/// The largest dt the stand-in solver converges at.
const CONVERGES_UP_TO: f64 = 3.1e-4;

/// Converges only at small dt, and leaves the (resting, weightless) grain alone.
struct SmallStepsOnly;

impl ContactSolver for SmallStepsOnly {
    fn solve(&mut self, problem: ContactProblem<'_>, report: &mut ContactReport) {
        report.reset(problem.grains.len(), problem.walls.len());
        report.converged = problem.dt <= CONVERGES_UP_TO;
    }
}

fn small_steps_only(_: &ContactSetup<'_>) -> Result<Box<dyn ContactSolver>, InputError> {
    Ok(Box::new(SmallStepsOnly))
}

const CASE: &str = r#"[case]
name = "retries"
end_time = 1.0
dt_max = 1e-3
output_every = 1.0
gravity = [0.0, 0.0]
domain = { min = [-1.0, -1.0], max = [1.0, 1.0] }
[contact]
solver = "small-steps-only"
[scenario]
kind = "scene"
[friction]
"glass/glass" = 0.5
[[grains]]
position = [0.0, 0.0]
radius = 0.01
density = 2500.0
material = "glass"
"#;

/// Retries and accepted dts over `steps` steps, with `growth` if given.
fn run_steps(growth: Option<f64>, steps: usize) -> (u64, Vec<f64>) {
    let mut registry = builtin_registry();
    registry.add(
        "small-steps-only",
        "test stand-in",
        Factory::Contact(small_steps_only),
    );
    let text = match growth {
        Some(g) => CASE.replace(
            "dt_max = 1e-3",
            &format!("dt_max = 1e-3\nretry_dt_growth = {g}"),
        ),
        None => CASE.to_string(),
    };
    let source = CaseSource::from_text(Path::new("retries.toml"), &text, &[]).unwrap();
    let mut sim = sablier::framework::build(&source, &registry).unwrap();
    let mut ws = StepWorkspace::default();
    let accepted = (0..steps)
        .map(|_| step(&mut sim, &mut ws, 1.0).expect("each step converges after retries"))
        .collect();
    (ws.retries, accepted)
}

#[test]
fn the_dt_grows_back_from_the_one_that_converged() {
    let (retries, accepted) = run_steps(None, 30);
    assert_eq!(retries, 60, "without the growth every step fails twice");
    assert!(accepted.iter().all(|&dt| dt == 2.5e-4), "{accepted:?}");

    let (retries, accepted) = run_steps(Some(1.2), 30);
    // 0.25 ms converges, then 0.3 ms, 0.36 fails (0.18 converges), 0.216, 0.259, 0.311
    // fails (0.156), ...: one failure every three or four steps.
    assert!(
        retries <= 12,
        "{retries} retries with the growth: {accepted:?}"
    );
    assert!(accepted.iter().all(|&dt| dt <= CONVERGES_UP_TO));
    let mean = accepted.iter().sum::<f64>() / accepted.len() as f64;
    assert!(mean > 2e-4, "the dt stays near the limit, mean {mean:e}");
}
