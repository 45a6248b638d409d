//! `--set key.path=value` overrides, applied to the case text with toml_edit so that the
//! lines of everything not overridden stay where the user wrote them.

use toml_edit::{DocumentMut, Item, Value};

use crate::InputError;

/// One segment of a key path: `walls[2]` is `Key("walls")` then `Index(2)`.
#[derive(Debug, Clone, PartialEq)]
enum Segment {
    Key(String),
    Index(usize),
}

/// An override as given on the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    pub path: String,
    pub value: String,
}

impl Override {
    /// Parses `key.path=value`.
    pub fn parse(text: &str) -> Result<Self, InputError> {
        let (path, value) = text
            .split_once('=')
            .ok_or_else(|| InputError::new(format!("--set {text}: expected key.path=value")))?;
        Ok(Override {
            path: path.trim().to_owned(),
            value: value.trim().to_owned(),
        })
    }
}

fn parse_path(path: &str) -> Result<Vec<Segment>, String> {
    let mut segments = Vec::new();
    let mut chars = path.chars().peekable();
    while chars.peek().is_some() {
        let mut key = String::new();
        if chars.peek() == Some(&'"') {
            chars.next();
            for c in chars.by_ref() {
                if c == '"' {
                    break;
                }
                key.push(c);
            }
        } else {
            while let Some(&c) = chars.peek() {
                if c == '.' || c == '[' {
                    break;
                }
                key.push(c);
                chars.next();
            }
        }
        if key.is_empty() {
            return Err(format!("empty key in path `{path}`"));
        }
        segments.push(Segment::Key(key));
        while chars.peek() == Some(&'[') {
            chars.next();
            let digits: String = chars.by_ref().take_while(|c| *c != ']').collect();
            let index = digits
                .parse()
                .map_err(|_| format!("bad index `[{digits}]` in path `{path}`"))?;
            segments.push(Segment::Index(index));
        }
        match chars.next() {
            None | Some('.') => {}
            Some(c) => return Err(format!("unexpected `{c}` in path `{path}`")),
        }
    }
    Ok(segments)
}

/// A value as TOML if it parses as one (`1e-5`, `true`, `[1, 2]`, `"x"`), else a string.
fn parse_value(text: &str) -> Value {
    text.parse::<Value>()
        .unwrap_or_else(|_| Value::from(text.to_owned()))
}

/// Applies `overrides` in order to the case text and returns the new text.
pub fn apply(text: &str, overrides: &[Override]) -> Result<String, InputError> {
    if overrides.is_empty() {
        return Ok(text.to_owned());
    }
    let mut doc: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| InputError::new(e.to_string()))?;
    for o in overrides {
        let fail = |m: String| InputError::at(o.path.clone(), format!("--set: {m}"));
        let segments = parse_path(&o.path).map_err(fail)?;
        set(doc.as_item_mut(), &segments, parse_value(&o.value)).map_err(fail)?;
    }
    Ok(doc.to_string())
}

fn set(item: &mut Item, path: &[Segment], value: Value) -> Result<(), String> {
    let Some((first, rest)) = path.split_first() else {
        *item = Item::Value(value);
        return Ok(());
    };
    let child = match first {
        Segment::Key(key) => {
            let table = item
                .as_table_like_mut()
                .ok_or_else(|| format!("`{key}` is under a value that is not a table"))?;
            if table.get(key).is_none() {
                if rest.is_empty() {
                    table.insert(key, Item::Value(value));
                    return Ok(());
                }
                table.insert(key, Item::Table(toml_edit::Table::new()));
            }
            table.get_mut(key).expect("just inserted")
        }
        Segment::Index(index) => match item {
            Item::ArrayOfTables(array) => {
                let len = array.len();
                let entry = array
                    .get_mut(*index)
                    .ok_or_else(|| format!("index {index} out of range (length {len})"))?;
                return set_in_table(entry, rest, value);
            }
            Item::Value(Value::Array(array)) => {
                let len = array.len();
                let entry = array
                    .get_mut(*index)
                    .ok_or_else(|| format!("index {index} out of range (length {len})"))?;
                if rest.is_empty() {
                    *entry = value;
                    return Ok(());
                }
                let mut wrapped = Item::Value(entry.clone());
                set(&mut wrapped, rest, value)?;
                *entry = wrapped
                    .into_value()
                    .map_err(|_| "cannot set here".to_owned())?;
                return Ok(());
            }
            _ => {
                return Err(format!(
                    "[{index}] applied to something that is not an array"
                ));
            }
        },
    };
    set(child, rest, value)
}

fn set_in_table(
    table: &mut toml_edit::Table,
    path: &[Segment],
    value: Value,
) -> Result<(), String> {
    let mut item = Item::Table(std::mem::take(table));
    let result = set(&mut item, path, value);
    *table = item
        .into_table()
        .map_err(|_| "cannot set here".to_owned())?;
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply_one(text: &str, o: &str) -> Result<toml::Table, InputError> {
        let text = apply(text, &[Override::parse(o)?])?;
        Ok(toml::from_str(&text).unwrap())
    }

    #[test]
    fn overrides_nested_keys_arrays_and_strings() {
        let text = "[case]\nname = \"a\"\n[contact]\nsolver = \"nscd\"\n[[walls]]\nname = \"w\"\n";
        let t = apply_one(text, "contact.tolerance=1e-5").unwrap();
        assert_eq!(t["contact"]["tolerance"].as_float(), Some(1e-5));
        let t = apply_one(text, "contact.solver=rapier").unwrap();
        assert_eq!(t["contact"]["solver"].as_str(), Some("rapier"));
        let t = apply_one(text, "walls[0].angular_velocity=2").unwrap();
        assert_eq!(t["walls"][0]["angular_velocity"].as_integer(), Some(2));
        let t = apply_one(text, "friction.\"glass/wall\"=0.3").unwrap();
        assert_eq!(t["friction"]["glass/wall"].as_float(), Some(0.3));
        assert!(apply_one(text, "case.name.x=1").is_err());
        assert!(apply_one(text, "walls[3].name=x").is_err());
        assert!(apply_one(text, "nokey").is_err());
    }
}
