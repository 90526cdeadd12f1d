//! Joint-name maps from a mocap skeleton to the stdlib humanoid.
//!
//! One mapping per line, `SourceJoint = humanoid_joint`; `#` starts a
//! comment; blank lines are ignored. The stdlib's maps live in
//! `stdlib/retarget/` and are built into the binary.

use crate::diag::{did_you_mean, Diagnostic, Diagnostics};
use crate::skeleton::Skeleton;
use crate::source::{FileId, Span};

/// One line `source = target` of a map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapEntry {
    /// Joint name in the mocap file.
    pub source: String,
    /// Joint name in the humanoid.
    pub target: String,
    /// Where the target name is written, for diagnostics.
    pub span: Span,
}

/// A parsed joint-name map.
#[derive(Debug, Clone, PartialEq)]
pub struct RetargetMap {
    /// The map's name (the stdlib file stem or the user's file name).
    pub name: String,
    /// The mappings in file order.
    pub entries: Vec<MapEntry>,
}

/// The maps shipped with ekonte, as `(name, text)`.
pub const STDLIB_MAPS: &[(&str, &str)] = &[
    ("bandai", include_str!("../../stdlib/retarget/bandai.map")),
    ("cc", include_str!("../../stdlib/retarget/cc.map")),
    ("cmu", include_str!("../../stdlib/retarget/cmu.map")),
    ("mixamo", include_str!("../../stdlib/retarget/mixamo.map")),
    ("ekonte", include_str!("../../stdlib/retarget/ekonte.map")),
];

/// Most lines a map may have.
const MAX_ENTRIES: usize = 4096;

/// A joint name without a namespace prefix (`mixamorig:Hips` → `Hips`).
pub fn bare_name(name: &str) -> &str {
    name.rsplit(':').next().unwrap_or(name)
}

impl RetargetMap {
    /// The humanoid joint that source joint `name` maps to, ignoring
    /// namespace prefixes on both sides.
    pub fn target_of(&self, name: &str) -> Option<&str> {
        let bare = bare_name(name);
        self.entries
            .iter()
            .find(|e| e.source == name || bare_name(&e.source) == bare)
            .map(|e| e.target.as_str())
    }

    /// Diagnostics for targets that are not joints of `humanoid`.
    pub fn check(&self, humanoid: &Skeleton) -> Diagnostics {
        let names = || humanoid.joints.iter().map(|j| j.name.as_str());
        self.entries
            .iter()
            .filter(|e| humanoid.joint(&e.target).is_none())
            .map(|e| {
                let d = Diagnostic::error(
                    "E0523",
                    format!("`{}` is not a joint of the humanoid", e.target),
                )
                .at(e.span, "unknown joint");
                match did_you_mean(&e.target, names()) {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
                    None => d,
                }
            })
            .collect()
    }
}

/// Parses the map text of `file`, named `name`.
pub fn parse_map(name: &str, text: &str, file: FileId) -> Result<RetargetMap, Diagnostics> {
    let mut entries: Vec<MapEntry> = Vec::new();
    let mut errors = Vec::new();
    let mut line_start = 0;
    for raw in text.split_inclusive('\n') {
        let start = line_start;
        line_start += raw.len();
        let line = raw.split('#').next().unwrap_or("");
        if line.trim().is_empty() {
            continue;
        }
        let span_of = |s: &str| {
            // `s` is a sub-slice of `raw`; its offset locates it in the file.
            let off = s.as_ptr() as usize - raw.as_ptr() as usize;
            Span::new(file, start + off, start + off + s.len())
        };
        let Some((lhs, rhs)) = line.split_once('=') else {
            errors.push(
                Diagnostic::error("E0520", "expected `SourceJoint = humanoid_joint`")
                    .at(span_of(line.trim()), "no `=` on this line"),
            );
            continue;
        };
        let (source, target) = (lhs.trim(), rhs.trim());
        if source.is_empty() || target.is_empty() || target.contains(char::is_whitespace) {
            errors.push(
                Diagnostic::error("E0520", "expected one joint name on each side of `=`")
                    .at(span_of(line.trim()), "here"),
            );
            continue;
        }
        if entries.len() >= MAX_ENTRIES {
            errors.push(
                Diagnostic::error("E0520", format!("more than {MAX_ENTRIES} mappings"))
                    .at(span_of(line.trim()), "here"),
            );
            break;
        }
        if let Some(prev) = entries.iter().find(|e| e.source == source) {
            errors.push(
                Diagnostic::error("E0521", format!("`{source}` is mapped twice"))
                    .at(span_of(source), "second mapping")
                    .at(prev.span, "first mapping"),
            );
            continue;
        }
        if let Some(prev) = entries.iter().find(|e| e.target == target) {
            errors.push(
                Diagnostic::error("E0522", format!("two joints map to `{target}`"))
                    .at(span_of(target), "second mapping")
                    .at(prev.span, "first mapping"),
            );
            continue;
        }
        entries.push(MapEntry {
            source: source.into(),
            target: target.into(),
            span: span_of(target),
        });
    }
    if errors.is_empty() {
        Ok(RetargetMap {
            name: name.into(),
            entries,
        })
    } else {
        Err(errors)
    }
}

/// The stdlib map called `name` (`bandai`, `cc`, `cmu`, `mixamo`, `ekonte`).
pub fn stdlib_map(name: &str) -> Option<RetargetMap> {
    let (_, text) = STDLIB_MAPS.iter().find(|(n, _)| *n == name)?;
    // The stdlib maps are tested to parse; a failure here is a build defect.
    parse_map(name, text, FileId(u32::MAX)).ok()
}

/// The stdlib map that names the most joints of a skeleton with `joint_names`,
/// if any maps the pelvis and at least half of its own entries.
pub fn choose_stdlib_map<'a>(
    joint_names: impl IntoIterator<Item = &'a str> + Clone,
) -> Option<RetargetMap> {
    let maps = STDLIB_MAPS.iter().filter_map(|(n, _)| stdlib_map(n));
    let score = |m: &RetargetMap| {
        m.entries
            .iter()
            .filter(|e| {
                joint_names
                    .clone()
                    .into_iter()
                    .any(|n| bare_name(n) == bare_name(&e.source))
            })
            .count()
    };
    maps.filter(|m| {
        let s = score(m);
        let pelvis = m.entries.iter().any(|e| {
            e.target == "pelvis"
                && joint_names
                    .clone()
                    .into_iter()
                    .any(|n| bare_name(n) == bare_name(&e.source))
        });
        pelvis && 2 * s >= m.entries.len()
    })
    .max_by_key(|m| score(m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stdlib_maps_parse() {
        for (name, text) in STDLIB_MAPS {
            let map = parse_map(name, text, FileId(0)).unwrap_or_else(|d| panic!("{name}: {d:?}"));
            assert!(map.entries.len() >= 20, "{name}");
            // ekonte's own map names the pelvis `pelvis`, Character
            // Creator's `CC_Base_Hip`; the others `Hips`.
            let pelvis = match *name {
                "ekonte" => "pelvis",
                "cc" => "CC_Base_Hip",
                _ => "Hips",
            };
            assert_eq!(map.target_of(pelvis), Some("pelvis"), "{name}");
        }
        assert_eq!(
            stdlib_map("mixamo")
                .unwrap()
                .target_of("mixamorig:LeftUpLeg"),
            Some("thigh.l")
        );
    }

    #[test]
    fn errors_point_at_the_line() {
        let text = "# c\nHips = pelvis\nbroken line\nSpine = pelvis\n";
        let errs = parse_map("x", text, FileId(0)).unwrap_err();
        assert_eq!(errs.len(), 2);
        assert_eq!(errs[0].code, "E0520");
        assert_eq!(&text[errs[0].span().unwrap().range()], "broken line");
        assert_eq!(errs[1].code, "E0522");
        assert_eq!(&text[errs[1].span().unwrap().range()], "pelvis");
        assert_eq!(errs[1].span().unwrap().start, 38);
    }

    #[test]
    fn the_map_is_chosen_by_joint_names() {
        let bandai = [
            "joint_Root",
            "Hips",
            "Spine",
            "Chest",
            "UpperLeg_L",
            "LowerLeg_L",
            "Foot_L",
        ];
        assert!(choose_stdlib_map(bandai).is_none());
        let map = stdlib_map("bandai").unwrap();
        let names: Vec<&str> = map.entries.iter().map(|e| e.source.as_str()).collect();
        let chosen = choose_stdlib_map(names.iter().copied()).unwrap();
        assert_eq!(chosen.name, "bandai");
    }

    proptest::proptest! {
        #[test]
        fn any_text_parses_or_is_refused_without_panic(text in "([A-Za-z_.:]{0,8}|=|#|\\s|\n){0,40}") {
            let _ = parse_map("fuzz", &text, FileId(0));
            let _ = crate::mocap::labels::parse_labels(&text, FileId(0));
        }
    }
}
