//! The output folder: Sablier writes only into an empty folder or one it wrote itself,
//! which it recognises by a marker file listing every file it wrote there. A new run
//! into its own folder removes exactly those files (no stale frame of a longer run stays
//! behind) and nothing else: a file it did not write is never deleted.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::{InputError, RunError};

/// The marker's name. Its first line is [`MARKER_HEADER`]; each further line names a
/// file of the folder that Sablier wrote (listed before the file is created, so that a
/// run killed while writing it still owns it).
pub const MARKER: &str = ".sablier-output";
const MARKER_HEADER: &str = "sablier output folder: the files below were written by sablier";

/// How a run takes its output folder.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum FolderMode {
    /// Empty, absent or Sablier's own (cleared first); anything else is refused.
    #[default]
    Fresh,
    /// As `Fresh`, but a foreign non-empty folder is used as it is (`--force`): its
    /// files stay, those the run writes replace theirs.
    Force,
    /// Sablier's own folder, kept as it is: a resumed run appends to it.
    Resume,
}

/// A prepared output folder; every file written into it is recorded in its marker.
#[derive(Debug)]
pub struct OutputFolder {
    pub path: PathBuf,
    listed: Vec<String>,
}

impl OutputFolder {
    /// Takes `path` as the run's output folder, created if needed.
    pub fn prepare(path: &Path, mode: FolderMode) -> Result<OutputFolder, InputError> {
        let refuse = |message: String| InputError::at("--out", message);
        let marker = path.join(MARKER);
        let listed = match std::fs::read_to_string(&marker) {
            Ok(text) if text.starts_with(MARKER_HEADER) => Some(parse_listing(&text)),
            Ok(_) => {
                return Err(refuse(format!(
                    "{} is not Sablier's marker",
                    marker.display()
                )));
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(refuse(format!("cannot read {}: {e}", marker.display()))),
        };
        if mode == FolderMode::Resume {
            let listed = listed.ok_or_else(|| {
                refuse(format!(
                    "{} holds no Sablier output ({MARKER} missing): nothing to resume",
                    path.display()
                ))
            })?;
            return Ok(OutputFolder {
                path: path.to_owned(),
                listed,
            });
        }
        match listed {
            Some(names) => remove_listed(path, &names).map_err(refuse)?,
            None if mode == FolderMode::Fresh && !is_empty(path).map_err(refuse)? => {
                return Err(refuse(format!(
                    "{} is not empty and Sablier did not write it: choose another folder, empty it, or pass --force",
                    path.display()
                )));
            }
            None => {}
        }
        std::fs::create_dir_all(path)
            .map_err(|e| refuse(format!("cannot create {}: {e}", path.display())))?;
        std::fs::write(&marker, format!("{MARKER_HEADER}\n"))
            .map_err(|e| refuse(format!("cannot write {}: {e}", marker.display())))?;
        Ok(OutputFolder {
            path: path.to_owned(),
            listed: Vec::new(),
        })
    }

    /// The path of `name` in the folder, recorded in the marker first.
    pub fn file(&mut self, name: &str) -> Result<PathBuf, RunError> {
        if !self.listed.iter().any(|n| n == name) {
            let marker = self.path.join(MARKER);
            OpenOptions::new()
                .append(true)
                .open(&marker)
                .and_then(|mut f| writeln!(f, "{name}"))
                .map_err(|e| RunError::io(&marker, e))?;
            self.listed.push(name.to_owned());
        }
        Ok(self.path.join(name))
    }
}

/// The file names of a marker: plain names only (never a path out of the folder).
fn parse_listing(text: &str) -> Vec<String> {
    text.lines()
        .skip(1)
        .filter(|n| !n.is_empty() && *n != MARKER && !n.contains(['/', '\\']) && *n != "..")
        .map(String::from)
        .collect()
}

fn is_empty(path: &Path) -> Result<bool, String> {
    match std::fs::read_dir(path) {
        Ok(mut entries) => Ok(entries.next().is_none()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(true),
        Err(e) => Err(format!("cannot read {}: {e}", path.display())),
    }
}

/// Removes the files a marker lists (those already gone are skipped).
fn remove_listed(path: &Path, names: &[String]) -> Result<(), String> {
    for name in names {
        let file = path.join(name);
        match std::fs::remove_file(&file) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(format!("cannot remove {}: {e}", file.display())),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(label: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("sablier-folder-{label}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn a_rerun_removes_its_own_files_and_keeps_the_users() {
        let dir = scratch("own");
        let mut folder = OutputFolder::prepare(&dir, FolderMode::Fresh).unwrap();
        for name in ["series.csv", "grains_00000.vtu", "grains_00001.vtu"] {
            std::fs::write(folder.file(name).unwrap(), "x").unwrap();
        }
        std::fs::write(dir.join("mine.txt"), "the user's").unwrap();
        let mut again = OutputFolder::prepare(&dir, FolderMode::Fresh).unwrap();
        assert!(!dir.join("grains_00001.vtu").exists());
        assert!(!dir.join("series.csv").exists());
        assert_eq!(
            std::fs::read_to_string(dir.join("mine.txt")).unwrap(),
            "the user's"
        );
        std::fs::write(again.file("series.csv").unwrap(), "y").unwrap();
        let resumed = OutputFolder::prepare(&dir, FolderMode::Resume).unwrap();
        assert_eq!(resumed.listed, ["series.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_foreign_folder_is_refused_unless_forced() {
        let dir = scratch("foreign");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("mine.txt"), "x").unwrap();
        let e = OutputFolder::prepare(&dir, FolderMode::Fresh).unwrap_err();
        assert!(e.to_string().contains("--force"), "{e}");
        let e = OutputFolder::prepare(&dir, FolderMode::Resume).unwrap_err();
        assert!(e.to_string().contains("nothing to resume"), "{e}");
        OutputFolder::prepare(&dir, FolderMode::Force).unwrap();
        assert!(dir.join("mine.txt").exists());
        // A marker naming a path outside the folder removes nothing there.
        std::fs::write(
            dir.join(MARKER),
            format!("{MARKER_HEADER}\n../mine.txt\nmine.txt/\n"),
        )
        .unwrap();
        OutputFolder::prepare(&dir, FolderMode::Fresh).unwrap();
        assert!(dir.join("mine.txt").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
