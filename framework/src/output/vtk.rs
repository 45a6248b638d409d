//! ParaView output: one `.vtu` per frame (uncompressed XML, which every VTK version
//! reads) and a `.pvd` collection rewritten after each frame so that it is always
//! complete.

use std::fmt::Write as _;
use std::path::Path;

use super::OutputFolder;
use crate::RunError;
use crate::model::{Grains, Wall, WallShape};
use crate::plugin::FluidFrame;

fn write_file(path: &Path, text: &str) -> Result<(), RunError> {
    std::fs::write(path, text).map_err(|e| RunError::io(path, e))
}

fn data_array(xml: &mut String, name: &str, components: usize, values: impl Iterator<Item = f64>) {
    let _ = write!(
        xml,
        "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">"
    );
    for v in values {
        let _ = write!(xml, "{v} ");
    }
    xml.push_str("</DataArray>\n");
}

/// Grains as vertices with radius, velocity, ω, rotation angle, material, active
/// contacts and the lost flag.
pub fn grains_vtu(grains: &Grains, contacts_per_grain: &[u16]) -> String {
    let n = grains.len();
    let mut xml = String::with_capacity(200 * n + 1000);
    let _ = writeln!(
        xml,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    );
    xml.push_str("<Points>\n");
    data_array(
        &mut xml,
        "Points",
        3,
        grains.position.iter().flat_map(|p| [p.x, p.y, 0.0]),
    );
    xml.push_str(
        "</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">",
    );
    (0..n).for_each(|i| {
        let _ = write!(xml, "{i} ");
    });
    xml.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">");
    (1..=n).for_each(|i| {
        let _ = write!(xml, "{i} ");
    });
    xml.push_str("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">");
    (0..n).for_each(|_| xml.push_str("1 "));
    xml.push_str("</DataArray>\n</Cells>\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n");
    data_array(&mut xml, "radius", 1, grains.radius.iter().copied());
    data_array(
        &mut xml,
        "velocity",
        3,
        grains.velocity.iter().flat_map(|v| [v.x, v.y, 0.0]),
    );
    data_array(&mut xml, "omega", 1, grains.omega.iter().copied());
    data_array(&mut xml, "angle", 1, grains.angle.iter().copied());
    data_array(
        &mut xml,
        "material",
        1,
        grains.material.iter().map(|&m| m as f64),
    );
    data_array(
        &mut xml,
        "contacts",
        1,
        (0..n).map(|i| contacts_per_grain.get(i).copied().unwrap_or(0) as f64),
    );
    data_array(
        &mut xml,
        "lost",
        1,
        grains.lost.iter().map(|&l| l as u8 as f64),
    );
    xml.push_str("</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    xml
}

/// Walls as polylines (circles as 128-gons).
pub fn walls_vtu(walls: &[Wall]) -> String {
    let mut points = Vec::new();
    let mut cells = Vec::new();
    for wall in walls {
        let start = points.len();
        match wall.shape {
            WallShape::Segment { from, to } => points.extend([from, to]),
            WallShape::Circle { centre, radius, .. } => {
                for k in 0..=128 {
                    let a = std::f64::consts::TAU * k as f64 / 128.0;
                    points.push(centre + radius * crate::Vec2::new(a.cos(), a.sin()));
                }
            }
        }
        cells.push(start..points.len());
    }
    let mut xml = String::new();
    let _ = writeln!(
        xml,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n<Points>",
        points.len(),
        cells.len()
    );
    data_array(
        &mut xml,
        "Points",
        3,
        points.iter().flat_map(|p| [p.x, p.y, 0.0]),
    );
    xml.push_str(
        "</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">",
    );
    for i in 0..points.len() {
        let _ = write!(xml, "{i} ");
    }
    xml.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">");
    for c in &cells {
        let _ = write!(xml, "{} ", c.end);
    }
    xml.push_str("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">");
    cells.iter().for_each(|_| xml.push_str("4 "));
    xml.push_str("</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    xml
}

/// The fluid mesh as triangles with its nodal fields (vectors padded to 3 components).
pub fn fluid_vtu(frame: &FluidFrame<'_>) -> String {
    let (n, cells) = (frame.nodes.len(), frame.triangles.len());
    let mut xml = String::with_capacity(60 * (n + cells) * (2 + frame.fields.len()) + 1000);
    let _ = writeln!(
        xml,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{cells}\">"
    );
    xml.push_str("<Points>\n");
    data_array(
        &mut xml,
        "Points",
        3,
        frame.nodes.iter().flat_map(|p| [p.x, p.y, 0.0]),
    );
    xml.push_str(
        "</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">",
    );
    for t in frame.triangles {
        let _ = write!(xml, "{} {} {} ", t[0], t[1], t[2]);
    }
    xml.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">");
    (1..=cells).for_each(|c| {
        let _ = write!(xml, "{} ", 3 * c);
    });
    xml.push_str("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">");
    (0..cells).for_each(|_| xml.push_str("5 "));
    xml.push_str("</DataArray>\n</Cells>\n<PointData>\n");
    for field in &frame.fields {
        let c = field.components;
        let padded = if c == 2 { 3 } else { c };
        let values = field
            .values
            .chunks(c)
            .flat_map(|v| (0..padded).map(move |k| v.get(k).copied().unwrap_or(0.0)));
        data_array(&mut xml, field.name, padded, values);
    }
    xml.push_str("</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    xml
}

/// A ParaView collection of frames `{stem}_NNNNN.vtu`, rewritten after each frame
/// through a temporary file and a rename: after a kill at any moment it names only
/// frames written in full.
pub struct PvdCollection {
    stem: String,
    pub frames: Vec<(f64, String)>,
}

impl PvdCollection {
    /// The collection `{stem}.pvd`.
    pub fn new(stem: &str) -> Self {
        PvdCollection {
            stem: stem.to_owned(),
            frames: Vec::new(),
        }
    }

    /// The collection `{stem}.pvd` as a checkpoint left it.
    pub fn resumed(stem: &str, frames: Vec<(f64, String)>) -> Self {
        PvdCollection {
            stem: stem.to_owned(),
            frames,
        }
    }

    /// Writes `contents` as `{stem}_{index}.vtu` in `folder` and lists it at `time`.
    pub fn add(
        &mut self,
        folder: &mut OutputFolder,
        time: f64,
        contents: &str,
    ) -> Result<(), RunError> {
        let name = format!("{}_{:05}.vtu", self.stem, self.frames.len());
        write_file(&folder.file(&name)?, contents)?;
        self.frames.push((time, name));
        self.write_index(folder)
    }

    /// Rewrites `{stem}.pvd` from `frames`.
    pub fn write_index(&self, folder: &mut OutputFolder) -> Result<(), RunError> {
        let mut xml = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
        );
        for (t, file) in &self.frames {
            let _ = writeln!(
                xml,
                "<DataSet timestep=\"{t}\" part=\"0\" file=\"{file}\"/>"
            );
        }
        xml.push_str("</Collection>\n</VTKFile>\n");
        let path = folder.file(&format!("{}.pvd", self.stem))?;
        let temporary = folder.file(&format!("{}.pvd.tmp", self.stem))?;
        write_file(&temporary, &xml)?;
        std::fs::rename(&temporary, &path).map_err(|e| RunError::io(&path, e))
    }
}
