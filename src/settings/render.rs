//! The settings tree as text (`ekonte settings`): one line per leaf with its
//! value, unit and provenance, so that a tuning change is a one-line diff.

use super::Settings;
use serde_json::Value;

/// One leaf of the tree.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Leaf {
    /// Dotted path from the root, e.g. `lift.figure.candidates`.
    pub path: String,
    /// Its value as JSON.
    pub value: Value,
    /// Its unit (empty when undocumented).
    pub unit: &'static str,
    /// How it was chosen (empty when undocumented).
    pub provenance: &'static str,
}

/// Every leaf of `settings` in tree order; arrays (such as bounds) are one
/// leaf.
pub fn leaves(settings: &Settings) -> Vec<Leaf> {
    let tree = serde_json::to_value(settings).expect("settings serialise");
    let mut out = Vec::new();
    walk(&tree, String::new(), &mut out);
    out
}

fn walk(value: &Value, path: String, out: &mut Vec<Leaf>) {
    match value {
        Value::Object(map) => {
            for (key, v) in map {
                let sub = if path.is_empty() {
                    key.clone()
                } else {
                    format!("{path}.{key}")
                };
                walk(v, sub, out);
            }
        }
        _ => {
            let (unit, provenance) = Settings::provenance(&path).unwrap_or(("", ""));
            out.push(Leaf {
                path,
                value: value.clone(),
                unit,
                provenance,
            });
        }
    }
}

/// The text of `ekonte settings` for the preset called `name`.
pub fn text(name: &str, settings: &Settings) -> String {
    let mut out = format!("# ekonte settings, {name} preset: path = value  [unit]  provenance\n");
    for leaf in leaves(settings) {
        out.push_str(&format!(
            "{} = {}  [{}]  {}\n",
            leaf.path, leaf.value, leaf.unit, leaf.provenance
        ));
    }
    out
}

/// The JSON of `ekonte settings --json`: the tree and its leaves.
pub fn json(name: &str, settings: &Settings) -> Value {
    serde_json::json!({
        "preset": name,
        "settings": settings,
        "leaves": leaves(settings),
    })
}
