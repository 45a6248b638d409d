//! `[fluid.mesh]`: every kind builds, every bad key or value is refused naming the key.

use std::path::Path;

use sablier_mesh::spec::mesh_from_table;

const SECTION: &str = "fluid.mesh";

fn data_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data"))
}

fn table(text: &str) -> toml::Table {
    text.parse().unwrap_or_else(|e| panic!("{text}: {e}"))
}

#[test]
fn every_kind_builds_its_mesh() {
    let cases = [
        (
            "kind = \"rectangle\"\nmin = [0, 0]\nmax = [2, 1]\ncells = [4, 2]",
            16,
            vec!["bottom", "right", "top", "left"],
        ),
        (
            "kind = \"rectangle\"\nmin = [0, 0]\nmax = [2, 1]\ncells = [4, 2]\ngrading = [1.5, 0]",
            16,
            vec!["bottom", "right", "top", "left"],
        ),
        (
            "kind = \"channel\"\nsize = 0.04\nobstacle_size = 0.01",
            0,
            vec!["inlet", "outlet", "bottom", "top", "obstacle"],
        ),
        ("kind = \"disk\"\nradius = 0.5\nsize = 0.1", 0, vec!["wall"]),
        (
            "kind = \"gmsh\"\nfile = \"square.msh\"",
            4,
            vec!["wall", "inlet", "3"],
        ),
    ];
    for (text, triangles, tags) in cases {
        let mesh = mesh_from_table(&table(text), SECTION, data_dir())
            .unwrap_or_else(|e| panic!("{text}: {e}"));
        if triangles > 0 {
            assert_eq!(mesh.triangles().len(), triangles, "{text}");
        }
        assert_eq!(mesh.tags(), tags, "{text}");
    }
    let default_channel =
        mesh_from_table(&table("kind = \"channel\""), SECTION, data_dir()).unwrap();
    let direct = sablier_mesh::Channel::default().mesh().unwrap();
    assert_eq!(default_channel.nodes(), direct.nodes());
}

/// (table, key the error must name, words its message must hold).
const BAD: &[(&str, &str, &str)] = &[
    ("min = [0, 0]", "kind", "missing"),
    ("kind = \"sphere\"", "kind", "\"channel\""),
    ("kind = 3", "kind", "string"),
    (
        "kind = \"rectangle\"\nmin = [0, 0]\nmax = [1, 1]\ncells = [4, 2]\nspeed = 1",
        "speed",
        "unknown field",
    ),
    (
        "kind = \"rectangle\"\nmin = [0, 0]\nmax = [1, 1]",
        "cells",
        "missing",
    ),
    (
        "kind = \"rectangle\"\nmin = [0, 0]\nmax = [1, 1]\ncells = [0, 2]",
        "cells",
        "at least 1",
    ),
    (
        "kind = \"rectangle\"\nmin = [0, 0]\nmax = [1, 1]\ncells = [-1, 2]",
        "cells",
        "-1",
    ),
    (
        "kind = \"rectangle\"\nmin = [0, 0]\nmax = [1, 1]\ncells = [4]",
        "cells",
        "2",
    ),
    (
        "kind = \"rectangle\"\nmin = [0, 0]\nmax = [1, 1]\ncells = [100000, 100000]",
        "cells",
        "triangles",
    ),
    (
        "kind = \"rectangle\"\nmin = [0, 0]\nmax = [0, 1]\ncells = [4, 2]",
        "max",
        "exceed min",
    ),
    (
        "kind = \"rectangle\"\nmin = \"origin\"\nmax = [1, 1]\ncells = [4, 2]",
        "min",
        "string",
    ),
    (
        "kind = \"rectangle\"\nmin = [0, 0]\nmax = [1, 1]\ncells = [4, 2]\ngrading = [-1, 0]",
        "grading",
        "non-negative",
    ),
    ("kind = \"channel\"\nradius = -0.05", "radius", "positive"),
    ("kind = \"channel\"\nsize = \"fine\"", "size", "string"),
    (
        "kind = \"channel\"\nsize = 1e-6\nobstacle_size = 1e-6",
        "size",
        "triangles",
    ),
    (
        "kind = \"channel\"\nobstacle_size = 0.03",
        "obstacle_size",
        "at most size",
    ),
    ("kind = \"channel\"\ngrowth = 5", "growth", "[1, 1.5]"),
    (
        "kind = \"channel\"\ncentre = [3.0, 0.2]",
        "centre",
        "inside the channel",
    ),
    (
        "kind = \"channel\"\ncentre = [0.2, 0.38]",
        "centre",
        "from every wall",
    ),
    ("kind = \"channel\"\nmax = [-1, 0.41]", "max", "exceed min"),
    (
        "kind = \"channel\"\nfile = \"a.msh\"",
        "file",
        "unknown field",
    ),
    ("kind = \"disk\"\nsize = 0", "size", "positive"),
    ("kind = \"disk\"\nradius = \"big\"", "radius", "string"),
    ("kind = \"disk\"\nsize = 2", "size", "at most radius"),
    ("kind = \"disk\"\nwall = 1", "wall", "unknown field"),
    ("kind = \"gmsh\"", "file", "missing"),
    ("kind = \"gmsh\"\nfile = 3", "file", "string"),
    (
        "kind = \"gmsh\"\nfile = \"no_such.msh\"",
        "file",
        "no_such.msh: cannot read",
    ),
    (
        "kind = \"gmsh\"\nfile = \"square_v22.msh\"",
        "file",
        "gmsh MSH 4.1 expected",
    ),
    (
        "kind = \"gmsh\"\nfile = \"square_untagged_side.msh\"",
        "file",
        "(1.000000e0, 5.000000e-1) has no boundary tag",
    ),
    (
        "kind = \"gmsh\"\nfile = \"square.msh\"\nsize = 0.1",
        "size",
        "unknown field",
    ),
];

#[test]
fn every_bad_key_or_value_names_the_key() {
    for &(text, key, words) in BAD {
        let error = mesh_from_table(&table(text), SECTION, data_dir()).unwrap_err();
        let full = format!("{SECTION}.{key}");
        let named = error.key.as_deref().unwrap_or("");
        assert!(
            named == full || named.starts_with(&format!("{full}[")),
            "{text}:\n  key {named:?}, expected {full}: {error}"
        );
        assert!(
            error.message.contains(words),
            "{text}:\n  message `{}` lacks `{words}`",
            error.message
        );
        println!("{error}");
    }
}
