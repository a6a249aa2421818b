//! Dotted scene keys as a campaign names them (`particles.packing.seed`,
//! `capillary.law`, `phase[4].velocity`, `phase[tensile].velocity`): parsed once, then set
//! or removed in a scene held as a TOML value.

use toml::Value;

/// One step of a key: a table entry, or an entry of an array of tables (`phase[4]`,
/// 1-based as the scene's errors count them, or `phase[tensile]`: the first entry whose
/// `kind` is `tensile`).
#[derive(Debug, Clone, PartialEq)]
enum Step {
    /// `name`.
    Field(String),
    /// `name[n]`, `n` 1-based.
    Nth(String, usize),
    /// `name[kind]`.
    Kind(String, String),
}

/// A parsed key.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyPath {
    /// The key as the user typed it.
    pub text: String,
    steps: Vec<Step>,
}

fn is_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

impl KeyPath {
    /// Parses `text`; the error says what is wrong with it.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut steps = Vec::new();
        for part in text.split('.') {
            let step = match part.split_once('[') {
                None if is_name(part) => Step::Field(part.to_string()),
                Some((name, rest)) if is_name(name) && rest.ends_with(']') => {
                    let inner = &rest[..rest.len() - 1];
                    match inner.parse::<usize>() {
                        Ok(0) => return Err(format!("`{part}`: entries count from 1")),
                        Ok(n) => Step::Nth(name.to_string(), n),
                        Err(_) if is_name(inner) => Step::Kind(name.to_string(), inner.to_string()),
                        Err(_) => {
                            return Err(format!("`{part}`: give `{name}[n]` (from 1) or `{name}[kind]`"))
                        }
                    }
                }
                _ => {
                    return Err(format!(
                    "`{part}` is not a key: keys are names of letters, digits, `_` and `-`, joined by `.`, \
                         with `[n]` or `[kind]` after an array of tables (`phase[4].velocity`)"
                ))
                }
            };
            steps.push(step);
        }
        Ok(KeyPath {
            text: text.to_string(),
            steps,
        })
    }

    /// Sets the key in `scene` to `value`, creating missing tables on the way; the error
    /// says where the key does not lead.
    pub fn set(&self, scene: &mut Value, value: Value) -> Result<(), String> {
        let (last, parent) = self.walk(scene, true)?;
        parent.insert(last.to_string(), value);
        Ok(())
    }

    /// Removes the key from `scene` (nothing happens where it is absent).
    pub fn unset(&self, scene: &mut Value) -> Result<(), String> {
        let (last, parent) = self.walk(scene, false)?;
        parent.remove(last);
        Ok(())
    }

    /// The table holding the last step, and the last step's name.
    fn walk<'a>(
        &'a self,
        scene: &'a mut Value,
        create: bool,
    ) -> Result<(&'a str, &'a mut toml::Table), String> {
        let (last, inner) = self.steps.split_last().expect("a parsed key has a step");
        let Step::Field(last) = last else {
            return Err(format!(
                "`{}` names a whole array entry: name a key inside it",
                self.text
            ));
        };
        let mut at = scene
            .as_table_mut()
            .ok_or_else(|| "the scene is not a table".to_string())?;
        for step in inner {
            at = match step {
                Step::Field(name) => {
                    if create && !at.contains_key(name) {
                        at.insert(name.clone(), Value::Table(toml::Table::new()));
                    }
                    match at.get_mut(name) {
                        Some(Value::Table(t)) => t,
                        Some(_) => return Err(format!("`{}`: `{name}` is not a table", self.text)),
                        None => return Err(format!("`{}`: the scene has no `{name}`", self.text)),
                    }
                }
                Step::Nth(name, n) => {
                    let entries = array_of_tables(at, name, &self.text)?;
                    let count = entries.len();
                    entries
                        .get_mut(n - 1)
                        .and_then(Value::as_table_mut)
                        .ok_or_else(|| {
                            format!("`{}`: the scene has {count} `{name}` entries, not {n}", self.text)
                        })?
                }
                Step::Kind(name, kind) => array_of_tables(at, name, &self.text)?
                    .iter_mut()
                    .filter_map(Value::as_table_mut)
                    .find(|t| t.get("kind").and_then(Value::as_str) == Some(kind.as_str()))
                    .ok_or_else(|| format!("`{}`: the scene has no `{name}` of kind `{kind}`", self.text))?,
            };
        }
        Ok((last.as_str(), at))
    }
}

fn array_of_tables<'a>(at: &'a mut toml::Table, name: &str, key: &str) -> Result<&'a mut Vec<Value>, String> {
    match at.get_mut(name) {
        Some(Value::Array(a)) => Ok(a),
        Some(_) => Err(format!("`{key}`: `{name}` is not an array of tables")),
        None => Err(format!("`{key}`: the scene has no `{name}` entries")),
    }
}

/// A value as a table cell and a message show it: strings bare, floats in Rust's shortest
/// form that reads back to the same bits, anything else as TOML writes it.
pub fn display(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        Value::Float(x) => format!("{x}"),
        Value::Integer(n) => n.to_string(),
        Value::Boolean(b) => b.to_string(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Value {
        toml::from_str(
            "[capillary]\nlaw = \"toroidal\"\n[[phase]]\nkind = \"distribute_liquid\"\nsaturation = 0.1\n\
             [[phase]]\nkind = \"tensile\"\nvelocity = 0.1\n",
        )
        .unwrap()
    }

    #[test]
    fn keys_reach_tables_entries_by_number_and_by_kind() {
        let mut s = scene();
        KeyPath::parse("capillary.law")
            .unwrap()
            .set(&mut s, "washino".into())
            .unwrap();
        KeyPath::parse("phase[2].velocity")
            .unwrap()
            .set(&mut s, Value::Float(0.3))
            .unwrap();
        KeyPath::parse("phase[distribute_liquid].humidity")
            .unwrap()
            .set(&mut s, Value::Float(0.99))
            .unwrap();
        KeyPath::parse("phase[distribute_liquid].saturation")
            .unwrap()
            .unset(&mut s)
            .unwrap();
        KeyPath::parse("gravity.acceleration")
            .unwrap()
            .set(&mut s, Value::Float(1.0))
            .unwrap();
        assert_eq!(s["capillary"]["law"].as_str(), Some("washino"));
        assert_eq!(s["phase"][1]["velocity"].as_float(), Some(0.3));
        assert_eq!(s["phase"][0]["humidity"].as_float(), Some(0.99));
        assert!(s["phase"][0].get("saturation").is_none());
        assert_eq!(s["gravity"]["acceleration"].as_float(), Some(1.0));
    }

    #[test]
    fn bad_keys_are_refused_with_the_key_as_typed() {
        for (key, says) in [
            ("phase[0].velocity", "count from 1"),
            ("phase[x y].velocity", "phase[n]"),
            ("a..b", "is not a key"),
        ] {
            let e = KeyPath::parse(key).unwrap_err();
            assert!(e.contains(says), "{key}: {e}");
        }
        let mut s = scene();
        for (key, says) in [
            ("phase[3].velocity", "has 2 `phase` entries, not 3"),
            ("phase[run].steps", "no `phase` of kind `run`"),
            ("capillary.law.name", "`law` is not a table"),
            ("phase[2]", "names a whole array entry"),
        ] {
            let e = KeyPath::parse(key)
                .unwrap()
                .set(&mut s, Value::Integer(1))
                .unwrap_err();
            assert!(e.contains(says) && e.contains(key), "{key}: {e}");
        }
    }
}
