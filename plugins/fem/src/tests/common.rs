//! Shared by the FEM tests: build the solver from a shipped case's `[fluid]` table.

use std::path::{Path, PathBuf};

use crate::plugin::FemFluid;
use sablier_framework::Vec2;

pub fn case_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../cases")
        .join(name)
}

/// The `[fluid]` table of a case, `solver` removed, with `edit` applied.
pub fn fluid_table(case: &str, edit: impl FnOnce(&mut toml::Table)) -> toml::Table {
    let text = std::fs::read_to_string(case_path(case)).expect("case file");
    let doc: toml::Table = text.parse().expect("valid TOML");
    let mut fluid = doc["fluid"].as_table().expect("[fluid]").clone();
    fluid.remove("solver");
    edit(&mut fluid);
    fluid
}

pub fn build(table: &toml::Table, gravity: Vec2) -> FemFluid {
    FemFluid::from_params(table, gravity, &case_path("")).expect("valid fluid")
}

#[allow(dead_code)] // not every test binary edits the mesh
pub fn mesh_table(fluid: &mut toml::Table) -> &mut toml::Table {
    fluid
        .get_mut("mesh")
        .and_then(toml::Value::as_table_mut)
        .expect("[fluid.mesh]")
}

/// `cavity.toml` on a 24 × 24 mesh, without probes, with the given `[fluid]` keys.
#[allow(dead_code)] // not every test binary uses the cavity
pub fn cavity_24(keys: &[(&str, toml::Value)]) -> FemFluid {
    let table = fluid_table("cavity.toml", |fluid| {
        mesh_table(fluid).insert(
            "cells".into(),
            toml::Value::Array(vec![24.into(), 24.into()]),
        );
        fluid.remove("probes");
        for (key, value) in keys {
            fluid.insert((*key).into(), value.clone());
        }
    });
    build(&table, Vec2::zeros())
}
