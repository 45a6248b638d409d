//! From a case file to a ready state and plugins. Every check on the input happens here,
//! before anything is written.

use crate::config::{CaseFile, CaseSource};
use crate::model::{WallMotion, WallShape};
use crate::plugin::{ContactSolver, FluidSolver, Scenario, SceneBuilder};
use crate::registry::{
    ContactSetup, DRAG_LIBRARY, DragSetup, FluidSetup, NO_FLUID, Registry, lookup,
};
use crate::state::State;
use crate::{InputError, Vec2};

mod scene;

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
    /// `case.relative_displacement`: bound the grains' displacements per step relative
    /// to one another and to the walls. Default false.
    pub relative_displacement: bool,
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

/// Reads, checks and assembles a case. Errors carry the file and the key's line.
pub fn build(source: &CaseSource, registry: &Registry) -> Result<Simulation, InputError> {
    let case = source.parse()?;
    let case_dir = source.path.parent().unwrap_or(std::path::Path::new("."));
    let mut sim = assemble(case, registry, case_dir).map_err(|e| source.locate_error(e))?;
    sim.settings.case_hash = crate::checkpoint::case_hash(&source.text);
    sim.settings.text_hash = crate::checkpoint::text_hash(&source.text);
    Ok(sim)
}

fn assemble(
    case: CaseFile,
    registry: &Registry,
    case_dir: &std::path::Path,
) -> Result<Simulation, InputError> {
    let section = &case.case;
    let settings = scene::run_settings(section)?;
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
    let state = scene::initial_state(&case, scene, case_gravity)?;
    let min_radius = state.grains.min_radius().unwrap_or(1.0);
    let (contact, contact_name) = build_contact(&case, registry, min_radius)?;
    let implied = scenario.fluid_boundaries();
    let (fluid, fluid_name) = build_fluid(&case, implied, &state, registry, case_dir)?;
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
    implied_boundaries: toml::Table,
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
    add_implied_boundaries(&mut fluid_table, implied_boundaries);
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

/// Adds the scenario's implied boundary conditions for the tags `[fluid.boundaries]`
/// leaves out; a case's own entry wins. A `boundaries` key that is not a table is left
/// for the fluid to refuse.
fn add_implied_boundaries(fluid_table: &mut toml::Table, implied: toml::Table) {
    if implied.is_empty() {
        return;
    }
    let boundaries = fluid_table
        .entry("boundaries")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if let toml::Value::Table(given) = boundaries {
        for (tag, condition) in implied {
            given.entry(tag).or_insert(condition);
        }
    }
}
