//! The scene of a case: its run settings, grains, walls, domain, gravity and materials,
//! each checked, into the initial [`State`].

use crate::check;
use crate::config::{CaseFile, CaseSection, WallEntry, WallKind};
use crate::generate::generate;
use crate::model::{CircleSide, GrainSpec, Grains, Materials, Wall, WallMotion, WallShape};
use crate::plugin::SceneBuilder;
use crate::state::{Domain, State};
use crate::validate::validate_scene;
use crate::{InputError, Vec2};

use super::{GrainOrigin, RunSettings, WallSpec};

/// The `[case]` section's run settings, each checked.
pub(super) fn run_settings(section: &CaseSection) -> Result<RunSettings, InputError> {
    Ok(RunSettings {
        name: section.name.clone(),
        end_time: check::positive("case.end_time", section.end_time)?,
        dt_max: check::positive("case.dt_max", section.dt_max)?,
        fluid_dt: fluid_dt(section.fluid_dt, section.dt_max)?,
        output_every: check::positive("case.output_every", section.output_every)?,
        max_step_retries: section.max_step_retries,
        relative_displacement: section.relative_displacement,
        retry_dt_growth: section
            .retry_dt_growth
            .map(|growth| above_one(growth, "case.retry_dt_growth"))
            .transpose()?,
        vtk: section.vtk,
        step_log: section.step_log,
        checkpoint_every: section
            .checkpoint_every
            .map(|every| check::positive("case.checkpoint_every", every))
            .transpose()?,
        case_hash: 0,
        text_hash: 0,
    })
}

fn above_one(value: f64, key: &str) -> Result<f64, InputError> {
    match value > 1.0 && value.is_finite() {
        true => Ok(value),
        false => Err(InputError::at(
            key,
            format!("must be a finite growth factor above 1, got {value}"),
        )),
    }
}

fn fluid_dt(fluid_dt: Option<f64>, dt_max: f64) -> Result<f64, InputError> {
    let Some(fluid_dt) = fluid_dt else {
        return Ok(dt_max);
    };
    let fluid_dt = check::positive("case.fluid_dt", fluid_dt)?;
    if fluid_dt < dt_max {
        return Err(InputError::at(
            "case.fluid_dt",
            format!(
                "the fluid step ({fluid_dt:e} s) must be at least case.dt_max ({dt_max:e} s): the grains sub-step within it"
            ),
        ));
    }
    Ok(fluid_dt)
}

/// The state at t = 0: the scenario's grains and walls, then the case's, on the
/// domain, under gravity, with every friction pair that can meet known.
pub(super) fn initial_state(
    case: &CaseFile,
    mut scene: SceneBuilder,
    case_gravity: Vec2,
) -> Result<State, InputError> {
    let section = &case.case;
    let mut walls = std::mem::take(&mut scene.walls);
    for (k, w) in case.walls.iter().enumerate() {
        walls.push(wall_spec(w, &format!("walls[{k}]"))?);
    }
    let grain_specs = grain_specs(case, std::mem::take(&mut scene.grains))?;
    let domain = domain(section, scene.domain)?;
    let gravity = scene.gravity.unwrap_or(case_gravity);
    if !(gravity.x.is_finite() && gravity.y.is_finite()) {
        return Err(InputError::at("case.gravity", "must be finite"));
    }
    let mut materials = materials(case, &scene.friction)?;
    validate_scene(&grain_specs, &walls, &domain)?;
    let mut grains = Grains::default();
    for (spec, _) in &grain_specs {
        let material = materials.intern(&spec.material);
        grains.push(spec, material, section.inertia);
    }
    let walls: Vec<Wall> = walls
        .into_iter()
        .map(|w| Wall {
            material: materials.intern(&w.material),
            name: w.name,
            shape: w.shape,
            motion: w.motion,
        })
        .collect();
    check_friction_pairs(&grains, &walls, &materials)?;
    let alert_distance = match section.alert_distance {
        Some(a) => check::positive("case.alert_distance", a)?,
        None => grains.min_radius().unwrap_or(1.0),
    };
    Ok(State {
        time: 0.0,
        steps: 0,
        grains,
        walls,
        materials,
        gravity,
        domain,
        inertia: section.inertia,
        alert_distance,
    })
}

/// The scenario's grains, then `[[grains]]`, then each `[[generate]]` entry's.
fn grain_specs(
    case: &CaseFile,
    scenario_grains: Vec<GrainSpec>,
) -> Result<Vec<(GrainSpec, GrainOrigin)>, InputError> {
    let mut specs: Vec<(GrainSpec, GrainOrigin)> = scenario_grains
        .into_iter()
        .map(|g| (g, GrainOrigin::Scenario))
        .collect();
    for (k, g) in case.grains.iter().enumerate() {
        let spec = GrainSpec {
            position: Vec2::from(g.position),
            velocity: Vec2::from(g.velocity),
            omega: g.omega,
            radius: g.radius,
            density: g.density,
            material: g.material.clone(),
            fixed: g.fixed,
        };
        specs.push((spec, GrainOrigin::Listed(k)));
    }
    for (k, entry) in case.generate.iter().enumerate() {
        for g in generate(entry, &format!("generate[{k}]"))? {
            specs.push((g, GrainOrigin::Generated(k)));
        }
    }
    Ok(specs)
}

/// `case.domain`, else the scenario's.
fn domain(section: &CaseSection, scenario_domain: Option<Domain>) -> Result<Domain, InputError> {
    let domain = match section.domain {
        Some(d) => Domain {
            min: Vec2::from(d.min),
            max: Vec2::from(d.max),
        },
        None => scenario_domain.ok_or_else(|| {
            InputError::at(
                "case.domain",
                "missing: give { min = [x, y], max = [x, y] }",
            )
        })?,
    };
    if !(domain.min.x < domain.max.x && domain.min.y < domain.max.y) {
        return Err(InputError::at(
            "case.domain",
            "needs min < max in both directions",
        ));
    }
    Ok(domain)
}

/// The friction of the scenario's pairs, then of `[friction]`'s, which may override them.
fn materials(
    case: &CaseFile,
    scenario_friction: &[(String, String, f64)],
) -> Result<Materials, InputError> {
    let mut materials = Materials::default();
    for (a, b, mu) in scenario_friction {
        // A scenario's own keys are checked by it; this guards the solvers all the same.
        if !(*mu >= 0.0 && mu.is_finite()) {
            return Err(InputError::at(
                "scenario",
                format!("μ of the pair \"{a}/{b}\" must be finite and non-negative, got {mu}"),
            ));
        }
        materials.set_friction(a, b, *mu);
    }
    for (pair, mu) in &case.friction {
        let key = format!("friction.\"{pair}\"");
        let (a, b) = pair
            .split_once('/')
            .ok_or_else(|| InputError::at(&key, "a pair is written \"material/material\""))?;
        check::non_negative(&key, *mu)?;
        materials.set_friction(a.trim(), b.trim(), *mu);
    }
    Ok(materials)
}

fn wall_spec(w: &WallEntry, key: &str) -> Result<WallSpec, InputError> {
    let need = |v: Option<[f64; 2]>, field: &str| {
        v.map(Vec2::from).ok_or_else(|| {
            InputError::at(
                format!("{key}.{field}"),
                format!("missing for a {:?} wall", w.kind).to_lowercase(),
            )
        })
    };
    let forbid = |present: bool, field: &str| {
        if present {
            Err(InputError::at(
                format!("{key}.{field}"),
                format!("not a key of a {:?} wall", w.kind).to_lowercase(),
            ))
        } else {
            Ok(())
        }
    };
    let shape = match w.kind {
        WallKind::Segment => {
            forbid(w.centre.is_some(), "centre")?;
            forbid(w.radius.is_some(), "radius")?;
            forbid(w.side.is_some(), "side")?;
            let (from, to) = (need(w.from, "from")?, need(w.to, "to")?);
            if from == to {
                return Err(InputError::at(
                    format!("{key}.to"),
                    "a segment needs from ≠ to",
                ));
            }
            WallShape::Segment { from, to }
        }
        WallKind::Circle => {
            forbid(w.from.is_some(), "from")?;
            forbid(w.to.is_some(), "to")?;
            let centre = need(w.centre, "centre")?;
            let radius = w.radius.ok_or_else(|| {
                InputError::at(format!("{key}.radius"), "missing for a circle wall")
            })?;
            check::positive(&format!("{key}.radius"), radius)?;
            let side = w.side.unwrap_or(CircleSide::Inside);
            WallShape::Circle {
                centre,
                radius,
                side,
            }
        }
    };
    let fields = [
        ("from", w.from),
        ("to", w.to),
        ("centre", w.centre),
        ("velocity", w.velocity),
        ("pivot", w.pivot),
    ];
    let scalars = [
        ("radius", w.radius),
        ("angular_velocity", w.angular_velocity),
    ];
    let bad = fields
        .iter()
        .find(|(_, v)| v.is_some_and(|p| !p.iter().all(|x| x.is_finite())))
        .map(|(name, _)| *name)
        .or_else(|| {
            scalars
                .iter()
                .find(|(_, v)| v.is_some_and(|x| !x.is_finite()))
                .map(|(name, _)| *name)
        });
    if let Some(field) = bad {
        return Err(InputError::at(format!("{key}.{field}"), "must be finite"));
    }
    let pivot = match (w.pivot, shape) {
        (Some(p), _) => Vec2::from(p),
        (None, WallShape::Circle { centre, .. }) => centre,
        (None, WallShape::Segment { from, to }) => 0.5 * (from + to),
    };
    Ok(WallSpec {
        name: w.name.clone(),
        shape,
        material: w.material.clone(),
        motion: WallMotion {
            velocity: w.velocity.map(Vec2::from).unwrap_or_else(Vec2::zeros),
            angular_velocity: w.angular_velocity.unwrap_or(0.0),
            pivot,
        },
    })
}

/// Every material pair that can meet must have a friction coefficient.
fn check_friction_pairs(
    grains: &Grains,
    walls: &[Wall],
    materials: &Materials,
) -> Result<(), InputError> {
    let mut grain_materials: Vec<u16> = grains.material.clone();
    grain_materials.sort_unstable();
    grain_materials.dedup();
    let wall_materials = walls.iter().map(|w| w.material);
    for &a in &grain_materials {
        for b in grain_materials
            .iter()
            .copied()
            .chain(wall_materials.clone())
        {
            if !materials.has_friction(a, b) {
                return Err(InputError::at(
                    "friction",
                    format!(
                        "no friction coefficient for the pair \"{}/{}\"; add it to [friction]",
                        materials.name(a),
                        materials.name(b)
                    ),
                ));
            }
        }
    }
    Ok(())
}
