//! gmsh MSH 4.1 import: the hand-written unit square (ASCII), the same square written
//! here in binary, and the files it must refuse.

use std::path::{Path, PathBuf};

mod common;

use sablier_mesh::gmsh::{self, GmshError};
use sablier_mesh::{Mesh, MeshError};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn square_text() -> String {
    std::fs::read_to_string(data("square.msh")).unwrap()
}

/// Edges of `tag` as sorted coordinate pairs, to compare meshes numbered differently.
fn tagged(mesh: &Mesh, tag: &str) -> Vec<[[f64; 2]; 2]> {
    let index = mesh.tag_index(tag).unwrap();
    let mut edges: Vec<_> = mesh
        .boundary()
        .iter()
        .filter(|e| e.tag == index)
        .map(|e| {
            let mut ends = e.nodes.map(|n| [mesh.nodes()[n].x, mesh.nodes()[n].y]);
            ends.sort_by(|a, b| a.partial_cmp(b).unwrap());
            ends
        })
        .collect();
    edges.sort_by(|a, b| a.partial_cmp(b).unwrap());
    edges
}

fn check_square(mesh: &Mesh) {
    assert!(common::domain_is_on_the_left(mesh));
    assert_eq!(mesh.nodes().len(), 5);
    assert_eq!(mesh.triangles().len(), 4);
    let area: f64 = (0..4).map(|t| mesh.area(t)).sum();
    assert_eq!(area, 1.0);
    assert!((0..4).all(|t| mesh.area(t) == 0.25));
    // Groups in number order; group 3 has no name.
    assert_eq!(mesh.tags(), ["wall", "inlet", "3"]);
    assert_eq!(
        tagged(mesh, "wall"),
        [[[0.0, 0.0], [1.0, 0.0]], [[0.0, 1.0], [1.0, 1.0]]]
    );
    assert_eq!(tagged(mesh, "inlet"), [[[0.0, 0.0], [0.0, 1.0]]]);
    assert_eq!(tagged(mesh, "3"), [[[1.0, 0.0], [1.0, 1.0]]]);
}

#[test]
fn ascii_square_imports_with_its_physical_groups() {
    let mesh = gmsh::read(&data("square.msh")).unwrap();
    check_square(&mesh);
    // Lines run either way in files; the import directs them with the mesh on the left.
    let reversed = square_text().replace("1 3 1 1\n3 3 4", "1 3 1 1\n3 4 3");
    let mesh = gmsh::from_bytes(reversed.as_bytes(), Path::new("reversed.msh")).unwrap();
    check_square(&mesh);
    // Nodes keep gmsh's order (tags 1..5).
    assert_eq!(mesh.nodes()[4], sablier_framework::Vec2::new(0.5, 0.5));
}

/// The square of `square.msh` in binary MSH 4.1, with sparse node tags (the centre is
/// node 50) and a node that no triangle uses (tag 7), which the import drops.
fn binary_square() -> Vec<u8> {
    let mut b: Vec<u8> = Vec::new();
    let size = |b: &mut Vec<u8>, v: u64| b.extend(v.to_le_bytes());
    let int = |b: &mut Vec<u8>, v: i32| b.extend(v.to_le_bytes());
    let float = |b: &mut Vec<u8>, v: f64| b.extend(v.to_le_bytes());
    b.extend(b"$MeshFormat\n4.1 1 8\n");
    int(&mut b, 1);
    b.extend(
        b"\n$EndMeshFormat\n$PhysicalNames\n2\n1 1 \"wall\"\n1 2 \"inlet\"\n$EndPhysicalNames\n",
    );
    b.extend(b"$Entities\n");
    for count in [4, 4, 1, 0] {
        size(&mut b, count);
    }
    let corners = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    for (k, [x, y]) in corners.iter().enumerate() {
        int(&mut b, k as i32 + 1);
        [*x, *y, 0.0].into_iter().for_each(|v| float(&mut b, v));
        size(&mut b, 0);
    }
    for (k, group) in [1, 3, 1, 2].iter().enumerate() {
        int(&mut b, k as i32 + 1);
        [0.0, 0.0, 0.0, 1.0, 1.0, 0.0]
            .into_iter()
            .for_each(|v| float(&mut b, v));
        size(&mut b, 1);
        int(&mut b, *group);
        size(&mut b, 2);
        int(&mut b, k as i32 + 1);
        int(&mut b, -((k as i32 + 1) % 4 + 1));
    }
    int(&mut b, 1);
    [0.0, 0.0, 0.0, 1.0, 1.0, 0.0]
        .into_iter()
        .for_each(|v| float(&mut b, v));
    size(&mut b, 0);
    size(&mut b, 4);
    (1..=4).for_each(|c| int(&mut b, c));
    b.extend(b"\n$EndEntities\n$Nodes\n");
    [5, 6, 1, 50].into_iter().for_each(|v| size(&mut b, v));
    for (k, [x, y]) in corners.iter().enumerate() {
        [0, k as i32 + 1, 0]
            .into_iter()
            .for_each(|v| int(&mut b, v));
        size(&mut b, 1);
        size(&mut b, k as u64 + 1);
        [*x, *y, 0.0].into_iter().for_each(|v| float(&mut b, v));
    }
    [2, 1, 0].into_iter().for_each(|v| int(&mut b, v));
    size(&mut b, 2);
    [50, 7].into_iter().for_each(|v| size(&mut b, v));
    [0.5, 0.5, 0.0, 5.0, 5.0, 0.0]
        .into_iter()
        .for_each(|v| float(&mut b, v));
    b.extend(b"\n$EndNodes\n$Elements\n");
    [5, 8, 1, 8].into_iter().for_each(|v| size(&mut b, v));
    for k in 0..4u64 {
        [1, k as i32 + 1, 1]
            .into_iter()
            .for_each(|v| int(&mut b, v));
        size(&mut b, 1);
        [k + 1, k + 1, (k + 1) % 4 + 1]
            .into_iter()
            .for_each(|v| size(&mut b, v));
    }
    [2, 1, 2].into_iter().for_each(|v| int(&mut b, v));
    size(&mut b, 4);
    for k in 0..4u64 {
        [k + 5, k + 1, (k + 1) % 4 + 1, 50]
            .into_iter()
            .for_each(|v| size(&mut b, v));
    }
    b.extend(b"\n$EndElements\n");
    b
}

#[test]
fn binary_square_imports_like_the_ascii_one() {
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join("square_binary.msh");
    std::fs::write(&path, binary_square()).unwrap();
    let mesh = gmsh::read(&path).unwrap();
    check_square(&mesh);
    let ascii = gmsh::read(&data("square.msh")).unwrap();
    assert_eq!(mesh.nodes(), ascii.nodes());
    assert_eq!(mesh.triangles(), ascii.triangles());
}

fn refused(text: &str) -> GmshError {
    gmsh::from_bytes(text.as_bytes(), Path::new("case/mesh.msh")).unwrap_err()
}

#[test]
fn an_untagged_side_is_named_with_its_coordinates() {
    let path = data("square_untagged_side.msh");
    let error = gmsh::read(&path).unwrap_err();
    match &error {
        GmshError::Mesh {
            source: MeshError::Untagged { a, b, x, y },
            ..
        } => {
            // gmsh's node tags, not the mesh's indices.
            assert_eq!([*a, *b], [2, 3]);
            assert_eq!([*x, *y], [1.0, 0.5]);
        }
        other => panic!("expected an untagged edge, got {other:?}"),
    }
    let message = error.to_string();
    assert!(
        message.contains("square_untagged_side.msh")
            && message.contains("(1.000000e0, 5.000000e-1)"),
        "{message}"
    );
}

#[test]
fn a_version_2_file_is_refused_by_name() {
    let error = gmsh::read(&data("square_v22.msh")).unwrap_err();
    assert!(
        matches!(&error, GmshError::Version { version, .. } if version == "2.2"),
        "{error:?}"
    );
    assert!(
        error.to_string().contains("gmsh MSH 4.1 expected"),
        "{error}"
    );
}

#[test]
fn quadrangles_and_quadratic_triangles_are_named() {
    let quads = square_text().replace(
        "2 1 2 4\n5 1 2 5\n6 2 3 5\n7 3 4 5\n8 4 1 5\n",
        "2 1 3 1\n5 1 2 3 4\n",
    );
    let error = refused(&quads.replace("6 9 1 9", "6 6 1 9"));
    assert!(
        matches!(&error, GmshError::Unsupported { code: 3, .. }),
        "{error:?}"
    );
    assert!(error.to_string().contains("quadrangle"), "{error}");
    let quadratic = square_text().replace(
        "2 1 2 4\n5 1 2 5\n6 2 3 5\n7 3 4 5\n8 4 1 5\n",
        "2 1 9 1\n5 1 2 3 4 5 1\n",
    );
    let error = refused(&quadratic.replace("6 9 1 9", "6 6 1 9"));
    assert!(
        error.to_string().contains("quadratic triangle (Tri6)"),
        "{error}"
    );
}

#[test]
fn files_without_triangles_or_unreadable_are_refused() {
    let lines_only = square_text()
        .replace("2 1 2 4\n5 1 2 5\n6 2 3 5\n7 3 4 5\n8 4 1 5\n", "")
        .replace("6 9 1 9", "5 5 1 9");
    assert!(matches!(
        refused(&lines_only),
        GmshError::NoTriangles { .. }
    ));
    let missing = gmsh::read(Path::new("no/such/mesh.msh")).unwrap_err();
    assert!(matches!(missing, GmshError::Io { .. }));
    assert!(
        missing
            .to_string()
            .starts_with("no/such/mesh.msh: cannot read"),
        "{missing}"
    );
    assert!(matches!(
        refused("solid cube\nendsolid\n"),
        GmshError::Parse { .. }
    ));
    let truncated = square_text().replace("$EndNodes", "");
    let error = refused(&truncated);
    assert!(matches!(error, GmshError::Parse { .. }), "{error:?}");
    let interior = square_text().replace("1 3 1 1\n3 3 4", "1 3 1 1\n3 3 5");
    let error = refused(&interior);
    assert!(
        matches!(error, GmshError::NotOnBoundary { element: 3, .. }),
        "{error:?}"
    );
    let raised = square_text().replace("0.5 0.5 0\n", "0.5 0.5 0.1\n");
    assert!(matches!(
        refused(&raised),
        GmshError::NotPlanar { node: 5, .. }
    ));
}
