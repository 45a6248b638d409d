//! `series.csv`: a header row, then one row per output time. Each row goes to the file
//! in one write, so a run that stops midway (killed included) leaves whole rows.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::RunError;
use crate::plugin::Observation;

pub struct SeriesWriter {
    path: PathBuf,
    file: File,
    columns: usize,
    /// Bytes written so far, header included: where a resumed run cuts the file.
    pub length: u64,
}

impl SeriesWriter {
    pub fn create(path: &Path, names: &[String]) -> Result<Self, RunError> {
        let file = File::create(path).map_err(|e| RunError::io(path, e))?;
        let mut writer = SeriesWriter {
            path: path.to_owned(),
            file,
            columns: names.len(),
            length: 0,
        };
        let header = names.join(",");
        writer.line(&header)?;
        Ok(writer)
    }

    /// Opens `path` to append after its first `length` bytes (the rows up to a
    /// checkpoint); rows written after them are cut.
    pub fn resume(path: &Path, columns: usize, length: u64) -> Result<Self, RunError> {
        let file = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| RunError::io(path, e))?;
        let io = |e| RunError::io(path, e);
        if file.metadata().map_err(io)?.len() < length {
            return Err(RunError::Stage {
                stage: "resume",
                message: format!(
                    "{} is shorter than at the checkpoint ({length} bytes)",
                    path.display()
                ),
            });
        }
        file.set_len(length).map_err(io)?;
        let mut file = file;
        std::io::Seek::seek(&mut file, std::io::SeekFrom::End(0)).map_err(io)?;
        Ok(SeriesWriter {
            path: path.to_owned(),
            file,
            columns,
            length,
        })
    }

    fn line(&mut self, text: &str) -> Result<(), RunError> {
        let line = format!("{text}\n");
        self.file
            .write_all(line.as_bytes())
            .map_err(|e| RunError::io(&self.path, e))?;
        self.length += line.len() as u64;
        Ok(())
    }

    /// Writes one row; numbers in Rust's shortest round-trip form.
    pub fn row(&mut self, values: &[Observation]) -> Result<(), RunError> {
        assert_eq!(
            values.len(),
            self.columns,
            "series row does not match its header"
        );
        let cells: Vec<String> = values
            .iter()
            .map(|v| match v {
                Observation::Number(x) => format!("{x}"),
                Observation::Text(s) => s.clone(),
            })
            .collect();
        self.line(&cells.join(","))
    }
}
