//! From a case file to a ready state and plugins. Every check on the input happens here,
//! before anything is written.

use crate::check;
use crate::config::{CaseFile, CaseSource, WallEntry, WallKind};
use crate::generate::generate;
use crate::model::{CircleSide, GrainSpec, Grains, Materials, Wall, WallMotion, WallShape};
use crate::plugin::{ContactSolver, FluidSolver, Scenario, SceneBuilder};
use crate::registry::{
    ContactSetup, DRAG_LIBRARY, DragSetup, FluidSetup, NO_FLUID, Registry, lookup,
};
use crate::state::{Domain, State};
use crate::validate::validate_scene;
use crate::{InputError, Vec2};

/// A wall before its material is resolved.
#[derive(Clone, Debug)]
pub struct WallSpec {
    pub name: String,
    pub shape: WallShape,
    pub material: String,
    pub motion: WallMotion,
}

/// Where a grain came from, to name it in errors.
#[derive(Clone, Debug, PartialEq)]
pub enum GrainOrigin {
    Scenario,
    Listed(usize),
    Generated(usize),
}

impl GrainOrigin {
    /// The key of the case file the grain comes from.
    pub fn key(&self) -> String {
        match self {
            GrainOrigin::Scenario => "scenario".into(),
            GrainOrigin::Listed(k) => format!("grains[{k}]"),
            GrainOrigin::Generated(k) => format!("generate[{k}]"),
        }
    }
}

/// Run settings from `[case]`.
#[derive(Clone, Debug)]
pub struct RunSettings {
    pub name: String,
    pub end_time: f64,
    pub dt_max: f64,
    /// The fluid's step (s): `case.fluid_dt`, default `dt_max`.
    pub fluid_dt: f64,
    pub output_every: f64,
    pub max_step_retries: u32,
    /// `case.retry_dt_growth`: None when off.
    pub retry_dt_growth: Option<f64>,
    pub vtk: bool,
    pub step_log: bool,
    /// `case.checkpoint_every` (s); None when off.
    pub checkpoint_every: Option<f64>,
    /// The case's hash after `--set`, less its end time and output settings
    /// (`crate::checkpoint::case_hash`): a checkpoint of another case is refused.
    pub case_hash: u64,
    /// The whole case's hash after `--set` (`crate::checkpoint::text_hash`).
    pub text_hash: u64,
}

/// Names of the chosen plugins, for the summary.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PluginChoice {
    pub contact: String,
    pub fluid: String,
    pub scenario: String,
}

pub struct Simulation {
    pub state: State,
    pub settings: RunSettings,
    pub contact: Box<dyn ContactSolver>,
    pub fluid: Option<Box<dyn FluidSolver>>,
    pub scenario: Box<dyn Scenario>,
    pub plugins: PluginChoice,
}

/// Removes the plugin-name key from a section; `default` when the section is absent.
fn plugin_name(
    table: &mut toml::Table,
    section: &str,
    key: &str,
    default: Option<&str>,
) -> Result<String, InputError> {
    match table.remove(key) {
        Some(toml::Value::String(name)) => Ok(name),
        Some(other) => Err(InputError::at(
            format!("{section}.{key}"),
            format!(
                "expected a plugin name (a string), got {}",
                other.type_str()
            ),
        )),
        None => default.map(str::to_owned).ok_or_else(|| {
            InputError::at(
                format!("{section}.{key}"),
                "missing: name the plugin to use",
            )
        }),
    }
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

/// Reads, checks and assembles a case. Errors carry the file and the key's line.
pub fn build(source: &CaseSource, registry: &Registry) -> Result<Simulation, InputError> {
    let case = source.parse()?;
    let case_dir = source.path.parent().unwrap_or(std::path::Path::new("."));
    let mut sim = assemble(case, registry, case_dir).map_err(|e| source.locate_error(e))?;
    sim.settings.case_hash = crate::checkpoint::case_hash(&source.text);
    sim.settings.text_hash = crate::checkpoint::text_hash(&source.text);
    Ok(sim)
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

fn assemble(
    case: CaseFile,
    registry: &Registry,
    case_dir: &std::path::Path,
) -> Result<Simulation, InputError> {
    let section = &case.case;
    let settings = RunSettings {
        name: section.name.clone(),
        end_time: check::positive("case.end_time", section.end_time)?,
        dt_max: check::positive("case.dt_max", section.dt_max)?,
        fluid_dt: fluid_dt(section.fluid_dt, section.dt_max)?,
        output_every: check::positive("case.output_every", section.output_every)?,
        max_step_retries: section.max_step_retries,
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
    };
    let mut scenario_table = case.scenario.clone().unwrap_or_default();
    let scenario_name = plugin_name(
        &mut scenario_table,
        "scenario",
        "kind",
        registry.default_scenario,
    )?;
    let entry = lookup(&registry.scenario, "scenario.kind", &scenario_name)?;
    let mut scenario = (entry.factory)(&scenario_table)?;
    let case_gravity = Vec2::from(section.gravity);
    let mut scene = SceneBuilder::default();
    scenario.build(case_gravity, &mut scene)?;

    let mut walls = std::mem::take(&mut scene.walls);
    for (k, w) in case.walls.iter().enumerate() {
        walls.push(wall_spec(w, &format!("walls[{k}]"))?);
    }
    let mut grain_specs: Vec<(GrainSpec, GrainOrigin)> = std::mem::take(&mut scene.grains)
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
        grain_specs.push((spec, GrainOrigin::Listed(k)));
    }
    for (k, entry) in case.generate.iter().enumerate() {
        for g in generate(entry, &format!("generate[{k}]"))? {
            grain_specs.push((g, GrainOrigin::Generated(k)));
        }
    }
    let domain = match section.domain {
        Some(d) => Domain {
            min: Vec2::from(d.min),
            max: Vec2::from(d.max),
        },
        None => scene.domain.ok_or_else(|| {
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
    let gravity = scene.gravity.unwrap_or(case_gravity);
    if !(gravity.x.is_finite() && gravity.y.is_finite()) {
        return Err(InputError::at("case.gravity", "must be finite"));
    }
    let mut materials = Materials::default();
    for (a, b, mu) in &scene.friction {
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
    let min_radius = grains.min_radius().unwrap_or(1.0);
    let alert_distance = match section.alert_distance {
        Some(a) => check::positive("case.alert_distance", a)?,
        None => min_radius,
    };
    let state = State {
        time: 0.0,
        steps: 0,
        grains,
        walls,
        materials,
        gravity,
        domain,
        inertia: section.inertia,
        alert_distance,
    };

    let (contact, contact_name) = build_contact(&case, registry, min_radius)?;
    let (fluid, fluid_name) = build_fluid(&case, &state, registry, case_dir)?;
    Ok(Simulation {
        state,
        settings,
        contact,
        fluid,
        scenario,
        plugins: PluginChoice {
            contact: contact_name,
            fluid: fluid_name,
            scenario: scenario_name,
        },
    })
}

/// Builds the chosen contact solver from `[contact.NAME]`. The tables of the solvers not
/// chosen are checked too, so that switching `contact.solver` is the only edit a case
/// needs and a typo in either table is still caught.
fn build_contact(
    case: &CaseFile,
    registry: &Registry,
    min_radius: f64,
) -> Result<(Box<dyn ContactSolver>, String), InputError> {
    let mut contact_table = case.contact.clone().unwrap_or_default();
    let contact_name = plugin_name(
        &mut contact_table,
        "contact",
        "solver",
        registry.default_contact,
    )?;
    let chosen = lookup(&registry.contact, "contact.solver", &contact_name)?;
    for (key, value) in &contact_table {
        if !(registry.contact.contains_key(key.as_str()) && value.is_table()) {
            return Err(InputError::at(
                format!("contact.{key}"),
                format!(
                    "not a key of [contact]: a solver's parameters go in its own table, \
                     [contact.{contact_name}] (solvers: {})",
                    registry
                        .contact
                        .keys()
                        .copied()
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
    }
    let empty = toml::Table::new();
    let params_of = |name: &str| {
        contact_table
            .get(name)
            .and_then(toml::Value::as_table)
            .unwrap_or(&empty)
    };
    for (name, entry) in &registry.contact {
        if *name != contact_name && contact_table.contains_key(*name) {
            let section = format!("contact.{name}");
            (entry.factory)(&ContactSetup {
                params: params_of(name),
                section: &section,
                min_radius,
            })?;
        }
    }
    let section = format!("contact.{contact_name}");
    let contact = (chosen.factory)(&ContactSetup {
        params: params_of(&contact_name),
        section: &section,
        min_radius,
    })?;
    Ok((contact, contact_name))
}

/// With the fluid switched off (`--set fluid.solver="none"` on an immersed case, as a
/// sweep between dry and immersed does), its keys and the drag law are not used: said
/// once on stderr, not refused.
fn warn_unused_fluid_keys(fluid_table: &toml::Table, drag: bool) {
    let mut unused: Vec<String> = fluid_table.keys().map(|k| format!("fluid.{k}")).collect();
    if drag {
        unused.push("[drag]".into());
    }
    if !unused.is_empty() {
        eprintln!(
            "warning: fluid.solver = \"none\": no fluid is solved, so {} {} not used",
            unused.join(", "),
            if unused.len() == 1 { "is" } else { "are" }
        );
    }
}

fn build_fluid(
    case: &CaseFile,
    state: &State,
    registry: &Registry,
    case_dir: &std::path::Path,
) -> Result<(Option<Box<dyn FluidSolver>>, String), InputError> {
    let mut fluid_table = case.fluid.clone().unwrap_or_default();
    let fluid_name = plugin_name(&mut fluid_table, "fluid", "solver", Some(NO_FLUID))?;
    if fluid_name == NO_FLUID {
        warn_unused_fluid_keys(&fluid_table, case.drag.is_some());
        return Ok((None, fluid_name));
    }
    let fluid_entry = lookup(&registry.fluid, "fluid.solver", &fluid_name)?;
    let drag = match &case.drag {
        Some(table) => {
            let mut params = table.clone();
            let (name, library) = match params.remove("law") {
                Some(toml::Value::Table(library)) => (DRAG_LIBRARY.to_string(), Some(library)),
                Some(toml::Value::String(name)) => (name, None),
                Some(other) => {
                    return Err(InputError::at(
                        "drag.law",
                        format!(
                            "a law name (\"di-felice\") or a library table ({{ library = \"path.so\", name = \"...\" }}), got a {}",
                            other.type_str()
                        ),
                    ));
                }
                None => return Err(InputError::at("drag.law", "missing")),
            };
            let entry = lookup(&registry.drag, "drag.law", &name)?;
            Some((entry.factory)(&DragSetup {
                params: &params,
                library: library.as_ref(),
                case_dir,
            })?)
        }
        None => None,
    };
    let fluid = (fluid_entry.factory)(FluidSetup {
        params: &fluid_table,
        state,
        drag,
        case_dir,
    })?;
    Ok((Some(fluid), fluid_name))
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
