//! Checks of a scene before it runs: every grain is a physical grain, inside the domain,
//! and overlaps neither another grain nor a wall.

use crate::broadphase::CellGrid;
use crate::model::GrainSpec;
use crate::setup::{GrainOrigin, WallSpec};
use crate::state::Domain;
use crate::{InputError, Vec2};

/// Overlap below this fraction of the radii is contact, not overlap (round-off of
/// generated lattices).
const OVERLAP_TOLERANCE: f64 = 1e-9;

fn describe(index: usize, origin: &GrainOrigin) -> String {
    match origin {
        // Grains from the scenario come first, so the k-th listed grain may be grain i > k.
        GrainOrigin::Listed(k) if *k == index => format!("grain {index}"),
        GrainOrigin::Listed(k) => format!("grain {index} (grains[{k}])"),
        GrainOrigin::Generated(_) => format!("grain {index} (generated)"),
        GrainOrigin::Scenario => format!("grain {index} (from the scenario)"),
    }
}

fn field_key(origin: &GrainOrigin, field: &str) -> String {
    match origin {
        GrainOrigin::Listed(_) => format!("{}.{field}", origin.key()),
        _ => origin.key(),
    }
}

pub fn validate_scene(
    grains: &[(GrainSpec, GrainOrigin)],
    walls: &[WallSpec],
    domain: &Domain,
) -> Result<(), InputError> {
    for (a, wall) in walls.iter().enumerate() {
        if wall.name.is_empty() || walls[..a].iter().any(|w| w.name == wall.name) {
            return Err(InputError::at(
                format!("walls[{a}].name"),
                format!(
                    "wall names must be unique and non-empty, got `{}`",
                    wall.name
                ),
            ));
        }
    }
    for (i, (g, origin)) in grains.iter().enumerate() {
        let who = describe(i, origin);
        if !(g.radius > 0.0 && g.radius.is_finite()) {
            return Err(InputError::at(
                field_key(origin, "radius"),
                format!("{who}: radius must be positive, got {}", g.radius),
            ));
        }
        if !(g.density > 0.0 && g.density.is_finite()) {
            return Err(InputError::at(
                field_key(origin, "density"),
                format!("{who}: density must be positive, got {}", g.density),
            ));
        }
        let finite = |v: Vec2| v.iter().all(|c| c.is_finite());
        if !finite(g.position) || !finite(g.velocity) || !g.omega.is_finite() {
            return Err(InputError::at(
                field_key(origin, "position"),
                format!("{who}: position and velocity must be finite"),
            ));
        }
        if !domain.contains(g.position) {
            return Err(InputError::at(
                field_key(origin, "position"),
                format!(
                    "{who} at ({}, {}) is outside the domain [{}, {}] × [{}, {}]",
                    g.position.x,
                    g.position.y,
                    domain.min.x,
                    domain.max.x,
                    domain.min.y,
                    domain.max.y
                ),
            ));
        }
        for wall in walls {
            let proximity = wall.shape.proximity(g.position, g.radius);
            if proximity.gap < -OVERLAP_TOLERANCE * g.radius {
                return Err(InputError::at(
                    field_key(origin, "position"),
                    format!(
                        "{who} overlaps wall `{}` by {:.3e} m",
                        wall.name, -proximity.gap
                    ),
                ));
            }
        }
    }
    check_overlaps(grains)
}

fn check_overlaps(grains: &[(GrainSpec, GrainOrigin)]) -> Result<(), InputError> {
    let position: Vec<Vec2> = grains.iter().map(|(g, _)| g.position).collect();
    let radius: Vec<f64> = grains.iter().map(|(g, _)| g.radius).collect();
    let mut pairs = Vec::new();
    CellGrid::default().close_pairs(&position, &radius, |_| true, 0.0, &mut pairs);
    pairs.sort_unstable();
    for (i, j) in pairs {
        let (i, j) = (i as usize, j as usize);
        let overlap = radius[i] + radius[j] - (position[j] - position[i]).norm();
        if overlap > OVERLAP_TOLERANCE * (radius[i] + radius[j]) {
            let (_, origin) = &grains[j];
            return Err(InputError::at(
                field_key(origin, "position"),
                format!(
                    "{} and {} overlap by {overlap:.3e} m",
                    describe(i, &grains[i].1),
                    describe(j, origin)
                ),
            ));
        }
    }
    Ok(())
}
