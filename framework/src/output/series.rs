//! `series.csv`: a header row, then one row per output time. Each row is flushed so a
//! run that stops midway leaves a readable file.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::RunError;
use crate::plugin::Observation;

pub struct SeriesWriter {
    path: PathBuf,
    file: BufWriter<File>,
    columns: usize,
}

impl SeriesWriter {
    pub fn create(path: &Path, names: &[String]) -> Result<Self, RunError> {
        let file = File::create(path).map_err(|e| RunError::io(path, e))?;
        let mut writer = SeriesWriter {
            path: path.to_owned(),
            file: BufWriter::new(file),
            columns: names.len(),
        };
        let header = names.join(",");
        writer.line(&header)?;
        Ok(writer)
    }

    fn line(&mut self, text: &str) -> Result<(), RunError> {
        writeln!(self.file, "{text}")
            .and_then(|_| self.file.flush())
            .map_err(|e| RunError::io(&self.path, e))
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
