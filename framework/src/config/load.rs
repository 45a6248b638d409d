//! Reading a case file: text, overrides, parse, and the location of errors.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use super::case::CaseFile;
use super::overrides::{self, Override};
use crate::InputError;

/// The case text after overrides, kept to point errors at lines.
#[derive(Debug, Clone)]
pub struct CaseSource {
    pub path: PathBuf,
    pub text: String,
    pub overrides: Vec<Override>,
}

impl CaseSource {
    pub fn read(path: &Path, overrides: &[Override]) -> Result<Self, InputError> {
        let original = std::fs::read_to_string(path)
            .map_err(|e| InputError::new(format!("cannot read case file: {e}")).in_file(path))?;
        Self::from_text(path, &original, overrides)
    }

    pub fn from_text(path: &Path, text: &str, overrides: &[Override]) -> Result<Self, InputError> {
        let text = overrides::apply(text, overrides).map_err(|e| e.in_file(path))?;
        Ok(CaseSource {
            path: path.to_owned(),
            text,
            overrides: overrides.to_vec(),
        })
    }

    /// Parses the framework's sections; unknown keys and wrong types are errors.
    pub fn parse(&self) -> Result<CaseFile, InputError> {
        toml::from_str(&self.text).map_err(|e| {
            let line = e.span().map(|span| line_of_offset(&self.text, span.start));
            let key = field_in_message(e.message())
                .map(
                    |field| match line.and_then(|l| section_at_line(&self.text, l)) {
                        Some(section) => format!("{section}.{field}"),
                        None => field,
                    },
                )
                .or_else(|| line.and_then(|l| key_at_line(&self.text, l)));
            self.error(key, e.message().trim().to_owned()).on_line(line)
        })
    }

    /// An error at `key`, with the line found in the text when it can be.
    pub fn error(&self, key: Option<String>, message: impl Into<String>) -> InputError {
        let line = key.as_deref().and_then(|k| locate(&self.text, k));
        let from_override = key
            .as_deref()
            .is_some_and(|k| self.overrides.iter().any(|o| o.path == k));
        let mut message = message.into();
        if from_override {
            message.push_str(" (value given by --set)");
        }
        InputError {
            file: Some(self.path.clone()),
            key,
            line,
            message,
        }
    }

    /// Attaches this file and the line of the error's key.
    pub fn locate_error(&self, error: InputError) -> InputError {
        let line = error.key.as_deref().and_then(|k| locate(&self.text, k));
        error.in_file(&self.path).on_line(line)
    }
}

/// Parses a plugin's parameters from its section, unknown keys rejected by `T`.
/// `section` names the table (`contact`, `scenario`) for the error's key path.
pub fn plugin_params<T: DeserializeOwned>(
    section: &str,
    table: &toml::Table,
) -> Result<T, InputError> {
    T::deserialize(toml::Value::Table(table.clone())).map_err(|e| {
        let text = e.to_string();
        let (message, path) = match text.rsplit_once("\nin `") {
            Some((message, path)) => (
                message.to_owned(),
                Some(path.trim_end().trim_end_matches('`').to_owned()),
            ),
            None => (text.clone(), field_in_message(&text)),
        };
        let key = match path {
            Some(p) => format!("{section}.{p}"),
            None => section.to_owned(),
        };
        InputError::at(key, message.trim().to_owned())
    })
}

/// The field named in serde's "unknown field `x`" or "missing field `x`".
fn field_in_message(message: &str) -> Option<String> {
    for prefix in ["unknown field `", "missing field `", "duplicate field `"] {
        if let Some(rest) = message.split(prefix).nth(1) {
            return rest.split('`').next().map(str::to_owned);
        }
    }
    None
}

fn line_of_offset(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// A table header line `[a.b]` or `[[a]]`: its name and whether it is an array entry.
fn header(line: &str) -> Option<(&str, bool)> {
    let line = line.split('#').next()?.trim();
    if let Some(name) = line.strip_prefix("[[").and_then(|l| l.strip_suffix("]]")) {
        return Some((name.trim(), true));
    }
    let name = line.strip_prefix('[')?.strip_suffix(']')?;
    Some((name.trim(), false))
}

/// The key assigned on `line` (`name = …`), if any.
fn assigned_key(line: &str) -> Option<&str> {
    let (key, _) = line.split_once('=')?;
    let key = key.trim().trim_matches('"');
    (!key.is_empty() && !key.starts_with('#') && !key.starts_with('[')).then_some(key)
}

/// The section that `line` (1-based) sits in, with the array index for `[[x]]`.
fn section_at_line(text: &str, line: usize) -> Option<String> {
    let mut current = None;
    let mut counts = std::collections::HashMap::<&str, usize>::new();
    for (n, l) in text.lines().enumerate() {
        if n + 1 > line {
            break;
        }
        if let Some((name, array)) = header(l) {
            current = Some(if array {
                let k = counts.entry(name).or_insert(0);
                *k += 1;
                format!("{name}[{}]", *k - 1)
            } else {
                name.to_owned()
            });
        }
    }
    current
}

fn key_at_line(text: &str, line: usize) -> Option<String> {
    let key = assigned_key(text.lines().nth(line - 1)?)?;
    Some(match section_at_line(text, line) {
        Some(section) => format!("{section}.{key}"),
        None => key.to_owned(),
    })
}

/// The line where `key` (e.g. `contact.tolerance`, `grains[3].radius`) is written:
/// its own line if found, else the line of its section's header.
pub fn locate(text: &str, key: &str) -> Option<usize> {
    let (section, field) = match key.rsplit_once('.') {
        Some((s, f)) => (Some(s), f),
        None => (None, key),
    };
    let mut in_section = section.is_none();
    let mut header_line = None;
    let mut counts = std::collections::HashMap::<&str, usize>::new();
    for (n, l) in text.lines().enumerate() {
        if let Some((name, array)) = header(l) {
            let label = if array {
                let k = counts.entry(name).or_insert(0);
                *k += 1;
                format!("{name}[{}]", *k - 1)
            } else {
                name.to_owned()
            };
            in_section = section == Some(label.as_str());
            if in_section {
                header_line = Some(n + 1);
            }
            continue;
        }
        let field_base = field.split('[').next().unwrap_or(field);
        if in_section && assigned_key(l) == Some(field_base) {
            return Some(n + 1);
        }
    }
    header_line.or_else(|| section.and_then(|s| locate(text, s)))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "[case]\nname = \"x\"\n\n[[grains]]\nradius = 1\n[[grains]]\nradius = -1\n[contact]\ntolerance = 2\n";

    #[test]
    fn locates_keys_in_sections_and_array_entries() {
        assert_eq!(locate(TEXT, "case.name"), Some(2));
        assert_eq!(locate(TEXT, "grains[1].radius"), Some(7));
        assert_eq!(locate(TEXT, "grains[0].density"), Some(4));
        assert_eq!(locate(TEXT, "contact.tolerance"), Some(9));
        assert_eq!(key_at_line(TEXT, 7).as_deref(), Some("grains[1].radius"));
    }

    #[test]
    fn plugin_params_name_the_key() {
        #[derive(serde::Deserialize, Debug)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct P {
            tolerance: f64,
        }
        let t: toml::Table = toml::from_str("tolerence = 1.0").unwrap();
        let e = plugin_params::<P>("contact", &t).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("contact.tolerence"));
        let t: toml::Table = toml::from_str("tolerance = \"a\"").unwrap();
        let e = plugin_params::<P>("contact", &t).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("contact.tolerance"));
    }
}
