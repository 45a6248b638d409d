//! Checkpoints: the whole state the next steps depend on, written at an output time
//! (when every output interval's sums are empty) into `checkpoint.bin`, through a
//! temporary file and a rename so that a crash while writing never leaves a corrupt one.
//!
//! Layout: `MAGIC`, the format version, the case hash, the payload's length, the
//! payload, and the payload's FNV-1a hash (a truncated or damaged file is refused).
//! Plugins add their own state as opaque blobs (`save_state` / `load_state` of the
//! plugin traits); a plugin that keeps none writes an empty marker and the resumed run
//! warns that it starts that plugin afresh.

pub mod codec;

use std::path::Path;

use codec::{Decoded, Decoder, Encoder};

use crate::fingerprint::Fingerprint;
use crate::output::{OutputFolder, SolverStatistics};
use crate::setup::Simulation;
use crate::step::StepWorkspace;
use crate::{InputError, RunError};

pub const FILE: &str = "checkpoint.bin";
const MAGIC: &[u8; 12] = b"SABLIER-CKPT";
/// Bumped whenever the payload's layout changes: an older file is refused, not misread.
pub const VERSION: u64 = 3;

/// Where the outputs were at the checkpoint.
#[derive(Clone, Debug, Default)]
pub struct OutputMarks {
    /// Frames written so far, the first at t = 0 included.
    pub frame: u64,
    /// Bytes of `series.csv` and `steps.csv` (0 without it).
    pub series_length: u64,
    pub steps_length: u64,
    /// The frames of grains.pvd, walls.pvd and fluid.pvd: (time, file).
    pub pvd: [Vec<(f64, String)>; 3],
    /// Simulated time of the last checkpoint.
    pub checkpoint_time: f64,
}

/// The hash of the whole case after `--set` (every key, comments and layout aside):
/// `summary.json`'s `case_hash`, by which a sweep knows a point finished as it is now.
pub fn text_hash(text: &str) -> u64 {
    let table: toml::Table = text.parse().unwrap_or_default();
    let mut hash = Fingerprint::default();
    hash.bytes(toml::to_string(&table).unwrap_or_default().as_bytes());
    hash.finish()
}

/// The hash of a case after `--set`, leaving out what a resumed run may change: its end
/// time and its output settings (frames, step log, checkpoint interval).
pub fn case_hash(text: &str) -> u64 {
    let mut table: toml::Table = text.parse().unwrap_or_default();
    if let Some(toml::Value::Table(case)) = table.get_mut("case") {
        for key in ["end_time", "vtk", "step_log", "checkpoint_every"] {
            case.remove(key);
        }
    }
    let mut hash = Fingerprint::default();
    hash.bytes(toml::to_string(&table).unwrap_or_default().as_bytes());
    hash.finish()
}

/// Writes the checkpoint of `sim` at an output time.
pub fn write(
    sim: &Simulation,
    ws: &StepWorkspace,
    stats: &SolverStatistics,
    marks: &OutputMarks,
    folder: &mut OutputFolder,
) -> Result<(), RunError> {
    let mut e = Encoder::default();
    encode_state(sim, ws, &mut e);
    encode_stats(stats, ws, &mut e);
    encode_marks(marks, &mut e);
    for blob in [
        sim.contact.save_state(),
        sim.scenario.save_state(),
        sim.fluid.as_ref().and_then(|f| f.save_state()),
    ] {
        e.bool(blob.is_some());
        e.blob(blob.as_deref().unwrap_or_default());
    }
    let mut file = MAGIC.to_vec();
    file.extend_from_slice(&VERSION.to_le_bytes());
    file.extend_from_slice(&sim.settings.case_hash.to_le_bytes());
    file.extend_from_slice(&(e.bytes.len() as u64).to_le_bytes());
    let mut check = Fingerprint::default();
    check.bytes(&e.bytes);
    file.extend_from_slice(&e.bytes);
    file.extend_from_slice(&check.finish().to_le_bytes());
    let path = folder.file(FILE)?;
    let temporary = folder.file(&format!("{FILE}.tmp"))?;
    std::fs::write(&temporary, &file).map_err(|e| RunError::io(&temporary, e))?;
    std::fs::rename(&temporary, &path).map_err(|e| RunError::io(&path, e))
}

/// What a resumed run starts from.
pub struct Resume {
    pub stats: SolverStatistics,
    pub marks: OutputMarks,
}

/// Reads `folder`'s checkpoint into `sim` (built from the same case): refused with a
/// message saying why when it is of another case, another version, or truncated.
pub fn read(
    path: &Path,
    sim: &mut Simulation,
    ws: &mut StepWorkspace,
) -> Result<Resume, InputError> {
    let file = path.join(FILE);
    let refuse = |why: String| InputError::at("--resume", format!("{}: {why}", file.display()));
    let bytes = std::fs::read(&file).map_err(|e| refuse(format!("cannot read: {e}")))?;
    let header = 12 + 3 * 8;
    if bytes.len() < header || &bytes[..12] != MAGIC {
        return Err(refuse(
            match bytes.starts_with(&MAGIC[..bytes.len().min(12)]) {
                true => "it ends early (truncated)".into(),
                false => "not a Sablier checkpoint".into(),
            },
        ));
    }
    let word = |k: usize| u64::from_le_bytes(bytes[12 + 8 * k..20 + 8 * k].try_into().unwrap());
    if word(0) != VERSION {
        return Err(refuse(format!(
            "checkpoint format version {}, this Sablier reads version {VERSION}",
            word(0)
        )));
    }
    if word(1) != sim.settings.case_hash {
        return Err(refuse(
            "it is of another case (the case or its --set values differ in more than case.end_time and the output settings)".into(),
        ));
    }
    let length = usize::try_from(word(2)).unwrap_or(usize::MAX);
    if bytes.len() != header.saturating_add(length).saturating_add(8) {
        return Err(refuse("it ends early (truncated)".into()));
    }
    let payload = &bytes[header..header + length];
    let mut check = Fingerprint::default();
    check.bytes(payload);
    if check.finish().to_le_bytes() != bytes[header + length..] {
        return Err(refuse(
            "its contents do not match their checksum (damaged)".into(),
        ));
    }
    decode(payload, sim, ws).map_err(refuse)
}

fn decode(payload: &[u8], sim: &mut Simulation, ws: &mut StepWorkspace) -> Decoded<Resume> {
    let mut d = Decoder::new(payload);
    decode_state(sim, ws, &mut d)?;
    let stats = decode_stats(ws, &mut d)?;
    let marks = decode_marks(&mut d)?;
    let mut blobs = Vec::new();
    for _ in 0..3 {
        let present = d.bool()?;
        blobs.push(present.then_some(d.blob()?));
    }
    d.finish()?;
    let plugins = [
        &sim.plugins.contact,
        &sim.plugins.scenario,
        &sim.plugins.fluid,
    ];
    let loaded = [
        blobs[0].map(|b| sim.contact.load_state(b)),
        blobs[1].map(|b| sim.scenario.load_state(b)),
        match (&mut sim.fluid, blobs[2]) {
            (Some(fluid), Some(b)) => Some(fluid.load_state(b)),
            (None, _) => Some(Ok(())),
            _ => None,
        },
    ];
    for (name, result) in plugins.into_iter().zip(loaded) {
        match result {
            Some(Err(why)) => return Err(format!("plugin `{name}`: {why}")),
            Some(Ok(())) => {}
            None => eprintln!(
                "warning: plugin `{name}` keeps no checkpoint state: the resumed run starts it afresh, and may differ from an uninterrupted run"
            ),
        }
    }
    Ok(Resume { stats, marks })
}

mod state;
use state::{decode_marks, decode_state, decode_stats, encode_marks, encode_state, encode_stats};
