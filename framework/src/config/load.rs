//! Reading a case file: text, overrides, parse, and the location of errors.

use std::ops::Range;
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
        // An override that cannot be applied points at the line of the value it meets.
        let text = overrides::apply(text, overrides).map_err(|e| {
            let line = e.key.as_deref().and_then(|k| locate(text, k));
            e.in_file(path).on_line(line)
        })?;
        Ok(CaseSource {
            path: path.to_owned(),
            text,
            overrides: overrides.to_vec(),
        })
    }

    /// Parses the framework's sections; unknown keys and wrong types are errors.
    pub fn parse(&self) -> Result<CaseFile, InputError> {
        toml::from_str(&self.text).map_err(|e| {
            let message = e.message().trim().to_owned();
            let field = field_in_message(&message);
            let Some(span) = e.span() else {
                return self.error(field, message);
            };
            let line = line_of_offset(&self.text, span.start);
            let key = match key_path_at(&self.text, &span) {
                // The span is the key itself (unknown, duplicate) or the table that lacks
                // a field (missing): the field ends the path either way.
                Some(mut path) => {
                    if let Some(field) = field
                        && path.last() != Some(&Part::Key(field.clone()))
                    {
                        path.push(Part::Key(field));
                    }
                    (!path.is_empty()).then(|| render(&path))
                }
                // Not even TOML: the key written on that line.
                None => key_at_line(&self.text, line),
            };
            // An empty span is the whole document (a missing top-level table).
            let line = (!span.is_empty()).then_some(line);
            let mut error = self.error(key, message);
            error.line = line.or(error.line);
            error
        })
    }

    /// An error at `key`, with the line found in the text when it can be.
    pub fn error(&self, key: Option<String>, message: impl Into<String>) -> InputError {
        let line = key.as_deref().and_then(|k| locate(&self.text, k));
        let from_override = key
            .as_deref()
            .is_some_and(|k| self.overrides.iter().any(|o| overrides_key(&o.path, k)));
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

/// Whether the override of `path` set `key`: the same key or one inside its value.
fn overrides_key(path: &str, key: &str) -> bool {
    key.strip_prefix(path)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with('.') || rest.starts_with('['))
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

/// One step of a key path: `grains[1].radius` is `grains`, `[1]`, `radius`.
#[derive(Debug, Clone, PartialEq)]
enum Part {
    Key(String),
    Index(usize),
}

/// A key path as the user writes it: `grains[1].radius`, `friction."glass/wall"`.
fn render(path: &[Part]) -> String {
    let mut out = String::new();
    for part in path {
        match part {
            Part::Key(key) => {
                if !out.is_empty() {
                    out.push('.');
                }
                let bare = !key.is_empty()
                    && key
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
                if bare {
                    out.push_str(key);
                } else {
                    out.push_str(&format!("{key:?}"));
                }
            }
            Part::Index(index) => out.push_str(&format!("[{index}]")),
        }
    }
    out
}

/// The key path of the tightest key or value of `text` that holds `span`: the key
/// itself for an unknown key, the value for a wrong type, the table for a missing key
/// (an empty path for the whole document). `None` when `text` is not TOML.
fn key_path_at(text: &str, span: &Range<usize>) -> Option<Vec<Part>> {
    let document = toml_edit::Document::parse(text).ok()?;
    if span.is_empty() {
        return Some(Vec::new());
    }
    let mut best: Option<(usize, Vec<Part>)> = None;
    let mut path = Vec::new();
    visit_item(document.as_item(), span, &mut path, &mut best);
    Some(best.map(|(_, path)| path).unwrap_or_default())
}

type Best = Option<(usize, Vec<Part>)>;

/// Keeps `path` if `candidate` holds `span` more tightly (or as tightly, deeper).
fn consider(candidate: Option<Range<usize>>, span: &Range<usize>, path: &[Part], best: &mut Best) {
    let Some(c) = candidate else { return };
    if c.start <= span.start && span.end <= c.end {
        let len = c.end - c.start;
        let better = match best {
            None => true,
            Some((best_len, best_path)) => {
                len < *best_len || (len == *best_len && path.len() > best_path.len())
            }
        };
        if better {
            *best = Some((len, path.to_vec()));
        }
    }
}

fn visit_item(item: &toml_edit::Item, span: &Range<usize>, path: &mut Vec<Part>, best: &mut Best) {
    use toml_edit::Item;
    match item {
        Item::None => {}
        Item::Value(value) => visit_value(value, span, path, best),
        Item::Table(table) => visit_table(table, span, path, best),
        Item::ArrayOfTables(array) => {
            for (k, table) in array.iter().enumerate() {
                path.push(Part::Index(k));
                consider(table.span(), span, path, best);
                visit_table(table, span, path, best);
                path.pop();
            }
        }
    }
}

fn visit_value(
    value: &toml_edit::Value,
    span: &Range<usize>,
    path: &mut Vec<Part>,
    best: &mut Best,
) {
    use toml_edit::Value;
    match value {
        Value::Array(array) => {
            for (k, v) in array.iter().enumerate() {
                path.push(Part::Index(k));
                consider(v.span(), span, path, best);
                visit_value(v, span, path, best);
                path.pop();
            }
        }
        Value::InlineTable(table) => visit_table(table, span, path, best),
        _ => {}
    }
}

fn visit_table(
    table: &dyn toml_edit::TableLike,
    span: &Range<usize>,
    path: &mut Vec<Part>,
    best: &mut Best,
) {
    for (name, item) in table.iter() {
        path.push(Part::Key(name.to_owned()));
        consider(table.key(name).and_then(|k| k.span()), span, path, best);
        consider(item.span(), span, path, best);
        visit_item(item, span, path, best);
        path.pop();
    }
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

/// Names the table headers of a text read top to bottom: `[a]` is `a`, the k-th
/// `[[x]]` is `x[k]`.
#[derive(Default)]
struct SectionLabels<'t> {
    entries: std::collections::HashMap<&'t str, usize>,
}

impl<'t> SectionLabels<'t> {
    /// The section `line` opens, if it is a header.
    fn label(&mut self, line: &'t str) -> Option<String> {
        let (name, array) = header(line)?;
        Some(if array {
            let k = self.entries.entry(name).or_insert(0);
            *k += 1;
            format!("{name}[{}]", *k - 1)
        } else {
            name.to_owned()
        })
    }
}

/// The section that `line` (1-based) sits in, with the array index for `[[x]]`.
fn section_at_line(text: &str, line: usize) -> Option<String> {
    let mut labels = SectionLabels::default();
    text.lines()
        .take(line)
        .filter_map(|l| labels.label(l))
        .last()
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
    let mut labels = SectionLabels::default();
    let field_base = field.split('[').next().unwrap_or(field).trim_matches('"');
    for (n, l) in text.lines().enumerate() {
        if let Some(label) = labels.label(l) {
            in_section = section == Some(label.as_str());
            if in_section {
                header_line = Some(n + 1);
            }
            continue;
        }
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
    fn parse_errors_name_the_key_written_in_the_file() {
        let case = "[case]\nname = \"x\"\nend_time = 1.0\ndt_max = 1.0\noutput_every = 1.0\n";
        let error = |extra: &str| {
            let text = format!("{case}{extra}");
            let source = CaseSource::from_text(Path::new("c.toml"), &text, &[]).unwrap();
            let e = source.parse().unwrap_err();
            (e.key.unwrap_or_default(), e.line)
        };
        let domain = "domain = { min = [0.0, 0.0], mx = [1.0, 1.0] }\n";
        assert_eq!(error(domain), ("case.domain.mx".into(), Some(6)));
        let domain = "domain = { min = [0.0, 0.0], max = [1.0, \"a\"] }\n";
        assert_eq!(error(domain), ("case.domain.max[1]".into(), Some(6)));
        assert_eq!(error("[frictions]\n"), ("frictions".into(), Some(6)));
        assert_eq!(error("[[foo]]\nx = 1\n"), ("foo".into(), Some(6)));
        assert_eq!(error("[case.foo]\nx = 1\n"), ("case.foo".into(), Some(6)));
        let friction = "[friction]\n\"a/b\" = \"x\"\n";
        assert_eq!(error(friction), ("friction.\"a/b\"".into(), Some(7)));
        let grains = "[[grains]]\nposition = [0.0, 0.0]\nradius = 1.0\ndensity = 1.0\nmaterial = \"a\"\n[[grains]]\nradus = 1.0\n";
        assert_eq!(error(grains), ("grains[1].radus".into(), Some(12)));
        let source = CaseSource::from_text(Path::new("c.toml"), "[contact]\n", &[]).unwrap();
        let e = source.parse().unwrap_err();
        assert_eq!((e.key.as_deref(), e.line), (Some("case"), None));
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
