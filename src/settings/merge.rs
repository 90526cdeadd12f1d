//! A partial settings tree (JSON) merged over a preset: every key must be
//! one of the preset's, at its place in the tree (E0871 names the first that
//! is not); values are checked by deserialising the merged tree (E0872).

use super::Settings;
use crate::diag::Diagnostic;
use serde_json::{Map, Value};
use std::path::Path;

/// `overrides` (a JSON object, possibly partial) merged over `preset`.
pub fn merged(preset: &Settings, overrides: &Value) -> Result<Settings, Diagnostic> {
    let mut tree = serde_json::to_value(preset).expect("settings serialise");
    let Value::Object(over) = overrides else {
        return Err(Diagnostic::error(
            "E0872",
            "the settings must be a JSON object (a partial tree such as {\"lift\": {\"prior_stride\": 2}})",
        ));
    };
    let Value::Object(base) = &mut tree else {
        unreachable!("settings serialise to an object")
    };
    merge_into(base, over, "")?;
    serde_json::from_value(tree).map_err(|e| {
        Diagnostic::error("E0872", format!("invalid settings: {e}"))
            .with_help("`ekonte settings --json` shows every knob with its type of value")
    })
}

/// Replaces the leaves of `base` named in `over`, recursing into objects.
fn merge_into(
    base: &mut Map<String, Value>,
    over: &Map<String, Value>,
    at: &str,
) -> Result<(), Diagnostic> {
    for (key, value) in over {
        let path = if at.is_empty() {
            key.clone()
        } else {
            format!("{at}.{key}")
        };
        let Some(slot) = base.get_mut(key) else {
            let known: Vec<String> = base.keys().map(|k| format!("`{k}`")).collect();
            return Err(
                Diagnostic::error("E0871", format!("unknown setting `{path}`"))
                    .with_help(format!("known here: {}", known.join(", "))),
            );
        };
        match (slot, value) {
            (Value::Object(inner), Value::Object(sub)) => merge_into(inner, sub, &path)?,
            (slot, value) => *slot = value.clone(),
        }
    }
    Ok(())
}

/// `preset` with the settings file at `path` (if any) merged over it.
pub fn over_preset(preset: Settings, path: Option<&Path>) -> Result<Settings, Diagnostic> {
    match path {
        Some(path) => merged(&preset, &read_overrides(path)?).map_err(|d| {
            let message = format!("{}: {}", path.display(), d.message);
            Diagnostic { message, ..d }
        }),
        None => Ok(preset),
    }
}

/// The settings file at `path` read as JSON (E0873 when it cannot be).
pub fn read_overrides(path: &Path) -> Result<Value, Diagnostic> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        Diagnostic::error("E0873", format!("cannot read `{}`: {e}", path.display()))
    })?;
    serde_json::from_str(&text)
        .map_err(|e| Diagnostic::error("E0873", format!("`{}` is not JSON: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_partial_tree_changes_only_its_leaves() {
        let preset = Settings::storyboard();
        let s = merged(
            &preset,
            &json!({"synth": {"inbetween": {"matching": {"k": 7}}}}),
        )
        .unwrap();
        assert_eq!(s.synth.inbetween.matching.k, 7);
        let mut want = preset;
        want.synth.inbetween.matching.k = 7;
        assert_eq!(s, want);
        assert_eq!(merged(&preset, &json!({})).unwrap(), preset);
    }

    #[test]
    fn an_unknown_key_is_refused_by_its_path() {
        let e = merged(
            &Settings::benchmark(),
            &json!({"lift": {"figure": {"candidatez": 3}}}),
        )
        .unwrap_err();
        assert_eq!(e.code, "E0871");
        assert!(
            e.message.contains("`lift.figure.candidatez`"),
            "{}",
            e.message
        );
    }

    #[test]
    fn a_value_of_the_wrong_kind_is_refused() {
        let e = merged(
            &Settings::benchmark(),
            &json!({"lift": {"prior_stride": "three"}}),
        )
        .unwrap_err();
        assert_eq!(e.code, "E0872");
        let e = merged(&Settings::benchmark(), &json!([1])).unwrap_err();
        assert_eq!(e.code, "E0872");
    }
}
