//! A non-finite value stops the run: a stand-in drag law that turns NaN after a few
//! fluid steps, and a stand-in contact solver that returns a NaN velocity. The message
//! names the stage, the grain and the time; the last good frame and `summary.json`
//! ("status": "failed") stay readable.

mod common;

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use sablier::framework::config::{CaseSource, Override};
use sablier::framework::registry::{ContactSetup, DragSetup, Factory};
use sablier::framework::{
    ContactProblem, ContactReport, ContactSolver, DragError, DragInput, DragLaw, InputError,
    RunError,
};

/// Calls of the stand-in drag law, over the whole test binary.
static DRAG_CALLS: AtomicUsize = AtomicUsize::new(0);
/// The stand-in drag law's first call that returns NaN: the first fluid step calls it
/// twice (its contact probe), so this is the third fluid step, from t = 2 ms.
const NAN_FROM_CALL: usize = 4;

struct NanAfter;

impl DragLaw for NanAfter {
    fn coefficients(&self, inputs: &[DragInput], beta: &mut [f64]) -> Result<(), DragError> {
        let call = DRAG_CALLS.fetch_add(1, Ordering::SeqCst) + 1;
        for (b, x) in beta.iter_mut().zip(inputs) {
            *b = 18.0 * x.fluid_viscosity / (x.diameter * x.diameter);
        }
        if call >= NAN_FROM_CALL {
            beta[beta.len() - 1] = f64::NAN;
        }
        Ok(())
    }
}

fn nan_drag(_: &DragSetup<'_>) -> Result<Box<dyn DragLaw>, InputError> {
    Ok(Box::new(NanAfter))
}

/// NSCD, then a NaN spin for grain 2 from the 6th solve on.
struct NanContact {
    inner: Box<dyn ContactSolver>,
    solves: usize,
}

impl ContactSolver for NanContact {
    fn solve(&mut self, problem: ContactProblem<'_>, report: &mut ContactReport) {
        self.solves += 1;
        let nan = self.solves >= 6;
        let grains = problem.grains;
        let inner = ContactProblem {
            grains: &mut *grains,
            ..problem
        };
        self.inner.solve(inner, report);
        if nan {
            grains.omega[2] = f64::NAN;
        }
    }
}

fn nan_contact(setup: &ContactSetup<'_>) -> Result<Box<dyn ContactSolver>, InputError> {
    let registry = sablier::builtin_registry();
    let inner = (registry.contact["nscd"].factory)(setup)?;
    Ok(Box::new(NanContact { inner, solves: 0 }))
}

/// Runs `case` with `sets` and the stand-ins registered; the error and the folder.
fn run_failing(case: &str, sets: &[&str], label: &str) -> (RunError, std::path::PathBuf) {
    let mut registry = sablier::builtin_registry();
    registry.add("nan-after", "test stand-in", Factory::Drag(nan_drag));
    registry.add(
        "nan-contact",
        "test stand-in",
        Factory::Contact(nan_contact),
    );
    let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    let source = CaseSource::read(&common::case(case), &overrides).unwrap();
    let mut sim = sablier::framework::build(&source, &registry).unwrap();
    let out = common::scratch(label);
    let error = sablier::framework::run::run(&mut sim, &out, Path::new(case), &mut |_| {})
        .expect_err("a NaN stops the run");
    (error, out)
}

/// `summary.json` says failed with `error`; every frame of grains.pvd exists and its
/// positions are finite (the last is the last good state).
fn assert_failed_readably(out: &Path, error: &RunError) {
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    assert_eq!(summary["error"].as_str().unwrap(), error.to_string());
    let pvd = std::fs::read_to_string(out.join("grains.pvd")).unwrap();
    let frames: Vec<&str> = pvd
        .split("file=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap())
        .collect();
    assert!(frames.len() >= 2, "{pvd}");
    for frame in frames {
        let positions = common::frame_positions(&out.join(frame));
        assert!(positions.iter().flatten().all(|x| x.is_finite()), "{frame}");
        let text = std::fs::read_to_string(out.join(frame)).unwrap();
        assert!(
            !text.contains("NaN"),
            "{frame} holds a NaN: not a good state"
        );
    }
    let series = common::Series::read(&out.join("series.csv"));
    assert!(
        series
            .numbers("kinetic_energy")
            .iter()
            .all(|e| e.is_finite())
    );
}

#[test]
fn a_nan_drag_coefficient_stops_the_run_naming_the_grain_and_time() {
    let (error, out) = run_failing(
        "hindered_box.toml",
        &[
            "drag.law=\"nan-after\"",
            "case.end_time=0.02",
            "case.max_step_retries=1",
            "case.vtk=true",
        ],
        "non_finite_drag",
    );
    let message = error.to_string();
    assert!(message.contains("drag law gave β = NaN"), "{message}");
    let grains = common::Series::read(&out.join("series.csv")).numbers("grains")[0];
    assert!(
        message.contains(&format!("grain {}", grains as usize - 1)),
        "{message}"
    );
    assert!(message.contains("at t = 2.000000e-3 s"), "{message}");
    assert_failed_readably(&out, &error);
}

#[test]
fn a_nan_spin_from_the_contact_solve_stops_the_run_with_a_whole_last_frame() {
    let (error, out) = run_failing(
        "box_pile.toml",
        &[
            "contact.solver=\"nan-contact\"",
            "case.end_time=0.1",
            "case.output_every=0.002",
        ],
        "non_finite_contact",
    );
    let message = error.to_string();
    assert!(
        message.starts_with(
            "contact solve: grain 2 has a non-finite angular velocity at t = 5.000000e-3 s"
        ),
        "{message}"
    );
    assert_failed_readably(&out, &error);
}
