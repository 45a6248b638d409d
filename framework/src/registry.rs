//! TOML names to plugin constructors. Built-in plugins register statically at start-up;
//! the framework itself knows none of them.

use std::collections::BTreeMap;

use crate::InputError;
use crate::plugin::{ContactSolver, DragLaw, FluidSolver, Scenario};
use crate::state::State;

/// What a contact solver is built from.
pub struct ContactSetup<'a> {
    /// The solver's own table, `[contact.NAME]` (empty when the case has none).
    pub params: &'a toml::Table,
    /// Key path of that table, `contact.NAME`, for error messages.
    pub section: &'a str,
    /// Smallest grain radius of the scene (m), for length defaults.
    pub min_radius: f64,
}

/// What a fluid solver is built from.
pub struct FluidSetup<'a> {
    /// The `[fluid]` table, `solver` key removed.
    pub params: &'a toml::Table,
    pub state: &'a State,
    /// The `[drag]` law; `None` when the case has no `[drag]` table.
    pub drag: Option<Box<dyn DragLaw>>,
    /// Folder of the case file: relative paths in `[fluid]` (a mesh file) start here.
    pub case_dir: &'a std::path::Path,
}

/// What a drag law is built from: `[drag]` with `law = "NAME"` (a registered law, its
/// parameters the table's other keys) or `law = { library = "...", name = "...",
/// params = { ... } }` (a shared library, built by the law registered as
/// [`DRAG_LIBRARY`]).
pub struct DragSetup<'a> {
    /// The `[drag]` table without `law`.
    pub params: &'a toml::Table,
    /// The `law` table of a library law; `None` for a built-in name.
    pub library: Option<&'a toml::Table>,
    /// Folder of the case file: a relative library path starts here.
    pub case_dir: &'a std::path::Path,
}

/// The registered drag name that loads `law = { library = ... }` tables.
pub const DRAG_LIBRARY: &str = "library";

pub type ContactFactory = fn(&ContactSetup<'_>) -> Result<Box<dyn ContactSolver>, InputError>;
pub type FluidFactory = fn(FluidSetup<'_>) -> Result<Box<dyn FluidSolver>, InputError>;
pub type DragFactory = fn(&DragSetup<'_>) -> Result<Box<dyn DragLaw>, InputError>;
pub type ScenarioFactory = fn(&toml::Table) -> Result<Box<dyn Scenario>, InputError>;

pub struct Entry<F> {
    pub description: &'static str,
    pub factory: F,
}

/// One plugin's constructor, tagged with its family.
pub enum Factory {
    Contact(ContactFactory),
    Fluid(FluidFactory),
    Drag(DragFactory),
    Scenario(ScenarioFactory),
}

/// The plugins a binary offers, by family, and the ones a case gets when it names none.
#[derive(Default)]
pub struct Registry {
    pub contact: BTreeMap<&'static str, Entry<ContactFactory>>,
    pub fluid: BTreeMap<&'static str, Entry<FluidFactory>>,
    pub drag: BTreeMap<&'static str, Entry<DragFactory>>,
    pub scenario: BTreeMap<&'static str, Entry<ScenarioFactory>>,
    /// The contact solver of a case without `contact.solver`. Default: none, the key is
    /// then required.
    pub default_contact: Option<&'static str>,
    /// The scenario of a case without `scenario.kind`. Default: none, the key is then
    /// required.
    pub default_scenario: Option<&'static str>,
}

/// The fluid name that builds nothing: a dry scene pays nothing for the fluid.
pub const NO_FLUID: &str = "none";

impl Registry {
    /// Registers `factory` under `name` in its family (a later one of the same name
    /// replaces it).
    pub fn add(&mut self, name: &'static str, description: &'static str, factory: Factory) {
        match factory {
            Factory::Contact(factory) => {
                self.contact.insert(
                    name,
                    Entry {
                        description,
                        factory,
                    },
                );
            }
            Factory::Fluid(factory) => {
                self.fluid.insert(
                    name,
                    Entry {
                        description,
                        factory,
                    },
                );
            }
            Factory::Drag(factory) => {
                self.drag.insert(
                    name,
                    Entry {
                        description,
                        factory,
                    },
                );
            }
            Factory::Scenario(factory) => {
                self.scenario.insert(
                    name,
                    Entry {
                        description,
                        factory,
                    },
                );
            }
        }
    }
}

/// Looks `name` up in one family; the error lists what is registered.
pub fn lookup<'r, F>(
    family: &'r BTreeMap<&'static str, Entry<F>>,
    key: &str,
    name: &str,
) -> Result<&'r Entry<F>, InputError> {
    family.get(name).ok_or_else(|| {
        let known: Vec<&str> = family.keys().copied().collect();
        InputError::at(
            key,
            format!("unknown plugin `{name}`; registered: {}", known.join(", ")),
        )
    })
}
