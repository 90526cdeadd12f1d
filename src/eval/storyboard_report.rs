//! The storyboard benchmark's report: per group (camera × drawing × N) and
//! method, the plain means over cases of every metric, the README's table,
//! and the check of the SLERP reference against `reference.json`.

use super::storyboard::{CaseResult, MethodResult};
use serde::Serialize;
use serde_json::{Map, Value};
use std::fmt::Write;

/// The methods, in table order.
pub const METHODS: [&str; 2] = ["ekonte", "slerp"];

/// A method's numbers over one group.
#[derive(Debug, Clone, Serialize)]
pub struct GroupMethod {
    /// Cases run.
    pub runs: usize,
    /// Cases that did not compile or score.
    pub failures: usize,
    /// Median compile time, ms (ekonte only).
    pub median_compile_ms: Option<f64>,
    /// Means over the scored cases: `translation`, `rigid`, `skate`
    /// (numbers only; a metric a case lacks, like a missing tail, is left
    /// out of its mean).
    pub means: Value,
}

/// One group of cases.
#[derive(Debug, Clone, Serialize)]
pub struct Group {
    /// `fixed` or `track`.
    pub camera: String,
    /// `exact` or `sketch`.
    pub variant: String,
    /// Frames between panel starts.
    #[serde(rename = "N")]
    pub n: usize,
    /// Cases in the group.
    pub cases: usize,
    /// Per method (`ekonte`, `slerp`).
    pub methods: std::collections::BTreeMap<String, GroupMethod>,
}

fn method<'a>(c: &'a CaseResult, name: &str) -> Option<&'a MethodResult> {
    match name {
        "ekonte" => c.ekonte.as_ref(),
        _ => c.slerp.as_ref(),
    }
}

/// The mean of the numbers at each key of `values` (objects nested),
/// ignoring arrays and missing or null entries.
pub fn mean_values(values: &[&Value]) -> Value {
    let mut keys: Vec<String> = Vec::new();
    for v in values {
        if let Value::Object(m) = v {
            for k in m.keys() {
                if !keys.contains(k) {
                    keys.push(k.clone());
                }
            }
        }
    }
    let mut out = Map::new();
    for k in keys {
        let items: Vec<&Value> = values.iter().filter_map(|v| v.get(&k)).collect();
        if items.iter().any(|v| v.is_object()) {
            out.insert(k, mean_values(&items));
            continue;
        }
        let nums: Vec<f64> = items.iter().filter_map(|v| v.as_f64()).collect();
        if !nums.is_empty() && !items.iter().any(|v| v.is_array()) {
            out.insert(k, Value::from(nums.iter().sum::<f64>() / nums.len() as f64));
        }
    }
    Value::Object(out)
}

/// The groups of `results`, ordered camera (fixed, track), drawing (exact,
/// sketch), N.
pub fn groups(results: &[CaseResult]) -> Vec<Group> {
    let mut keys: Vec<(String, String, usize)> = results
        .iter()
        .map(|c| (c.camera.clone(), c.variant.clone(), c.n))
        .collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .map(|(camera, variant, n)| {
            let members: Vec<&CaseResult> = results
                .iter()
                .filter(|c| c.camera == camera && c.variant == variant && c.n == n)
                .collect();
            let mut methods = std::collections::BTreeMap::new();
            for name in METHODS {
                let ran: Vec<&MethodResult> =
                    members.iter().filter_map(|c| method(c, name)).collect();
                if ran.is_empty() {
                    continue;
                }
                let scores: Vec<Value> = ran
                    .iter()
                    .filter_map(|m| m.score.as_ref())
                    .filter_map(|s| serde_json::to_value(s).ok())
                    .collect();
                let refs: Vec<&Value> = scores.iter().collect();
                let mut times: Vec<f64> = ran.iter().filter_map(|m| m.compile_ms).collect();
                times.sort_by(f64::total_cmp);
                let median = (!times.is_empty()).then(|| {
                    let k = times.len();
                    if k % 2 == 1 {
                        times[k / 2]
                    } else {
                        (times[k / 2 - 1] + times[k / 2]) / 2.0
                    }
                });
                methods.insert(
                    name.to_string(),
                    GroupMethod {
                        runs: ran.len(),
                        failures: ran.iter().filter(|m| m.failed.is_some()).count(),
                        median_compile_ms: median,
                        means: mean_values(&refs),
                    },
                );
            }
            Group {
                cases: members.len(),
                camera,
                variant,
                n,
                methods,
            }
        })
        .collect()
}

fn get(v: &Value, path: &[&str]) -> Option<f64> {
    path.iter().try_fold(v, |v, k| v.get(*k))?.as_f64()
}

fn cell(v: Option<f64>, decimals: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.decimals$}"))
}

/// The README's table: one row per group and method.
pub fn table(groups: &[Group]) -> String {
    let mut out = String::new();
    let head = [
        "camera",
        "drawing",
        "N",
        "method",
        "panel",
        "in-between",
        "tail",
        "all",
        "inb rigid",
        "pelvis xz",
        "facing°",
        "NPSS",
        "skate out/truth",
        "failed",
        "median ms",
    ];
    let _ = writeln!(out, "| {} |", head.join(" | "));
    let _ = writeln!(
        out,
        "|{}",
        head.iter()
            .enumerate()
            .map(|(i, _)| if i < 4 { "---|" } else { "---:|" })
            .collect::<String>()
    );
    for g in groups {
        for name in METHODS {
            let Some(m) = g.methods.get(name) else {
                continue;
            };
            let v = &m.means;
            let t = |k: &str| get(v, &["translation", k]);
            let row = [
                g.camera.clone(),
                g.variant.clone(),
                g.n.to_string(),
                name.to_string(),
                cell(t("mpjpe_panel_mm"), 1),
                cell(t("mpjpe_inbetween_mm"), 1),
                cell(t("mpjpe_tail_mm"), 1),
                cell(t("mpjpe_all_mm"), 1),
                cell(get(v, &["rigid", "mpjpe_inbetween_mm"]), 1),
                cell(t("root_xz_mm"), 1),
                cell(t("facing_deg"), 1),
                cell(t("npss"), 2),
                format!(
                    "{} / {}",
                    cell(get(v, &["skate", "pred_cm_s"]), 1),
                    cell(get(v, &["skate", "truth_cm_s"]), 1)
                ),
                format!("{}/{}", m.failures, m.runs),
                cell(m.median_compile_ms, 0),
            ];
            let _ = writeln!(out, "| {} |", row.join(" | "));
        }
    }
    out
}

/// The SLERP reference against `reference.json`: per case and per-N means.
#[derive(Debug, Clone, Serialize, Default)]
pub struct SlerpCheck {
    /// Numbers compared.
    pub compared: usize,
    /// Of them, within the tolerance.
    pub within: usize,
    /// The relative tolerance.
    pub tolerance: f64,
    /// The largest relative difference among those above the 0.001 floor,
    /// where, and the two numbers (ours, the reference).
    pub worst: Option<(f64, String, f64, f64)>,
}

/// The per-case metrics compared (under both alignments).
const CHECKED: [&str; 9] = [
    "mpjpe_inbetween_mm",
    "mpjpe_tail_mm",
    "mpjpe_all_mm",
    "root_mm",
    "root_xz_mm",
    "facing_deg",
    "npss",
    "npss_pooled",
    "mpjpe_panel_mm",
];

/// Whether `ours` is within `tol` (relative) of `reference`; numbers below
/// `floor` in absolute difference always pass (the panel MPJPE is 6e-6 mm,
/// BVH rounding).
pub fn close(ours: f64, reference: f64, tol: f64, floor: f64) -> bool {
    (ours - reference).abs() <= tol * reference.abs() || (ours - reference).abs() <= floor
}

/// Compares the SLERP results with `reference` (the parsed
/// `reference.json`), per case (`{clip}_N{N}`) and, for every N whose 24
/// clips were all run, the means.
pub fn check_slerp(results: &[CaseResult], reference: &Value, tol: f64) -> SlerpCheck {
    let mut check = SlerpCheck {
        tolerance: tol,
        ..Default::default()
    };
    let mut compare = |what: String, ours: Option<f64>, theirs: Option<f64>| {
        let (Some(a), Some(b)) = (ours, theirs) else {
            return;
        };
        check.compared += 1;
        if close(a, b, tol, 1e-3) {
            check.within += 1;
        }
        // Differences under the floor (the panel MPJPE's BVH rounding) are
        // not "worst" candidates: their relative size means nothing.
        let rel = (a - b).abs() / b.abs().max(1e-3);
        if (a - b).abs() > 1e-3 && check.worst.as_ref().is_none_or(|w| rel > w.0) {
            check.worst = Some((rel, what, a, b));
        }
    };
    let per_case = reference
        .pointer("/slerp_on_true_keys/per_case")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    for c in results {
        let Some(score) = c.slerp.as_ref().and_then(|m| m.score.as_ref()) else {
            continue;
        };
        let key = format!("{}_N{}", c.clip, c.n);
        let Some(r) = per_case.iter().find(|r| r["case"] == key.as_str()) else {
            continue;
        };
        let ours = serde_json::to_value(score).unwrap_or_default();
        for align in ["translation", "rigid"] {
            for m in CHECKED {
                compare(
                    format!("{} {align} {m}", c.case),
                    get(&ours, &[align, m]),
                    get(r, &[align, m]),
                );
            }
        }
        compare(
            format!("{} rotation_deg", c.case),
            get(&ours, &["rigid", "rotation_deg"]),
            get(r, &["rigid", "rotation_deg"]),
        );
        for k in ["pred_cm_s", "truth_cm_s"] {
            compare(
                format!("{} skate {k}", c.case),
                get(&ours, &["skate", k]),
                get(r, &["skate", k]),
            );
        }
    }
    check
}

/// The SLERP means per N against the reference's, for the groups that hold
/// every clip of their N (24 cases): `(group, metric, ours, reference)`.
pub fn slerp_mean_rows(groups: &[Group], reference: &Value) -> Vec<(String, String, f64, f64)> {
    let mut rows = Vec::new();
    for g in groups.iter().filter(|g| g.cases == 24) {
        let Some(m) = g.methods.get("slerp") else {
            continue;
        };
        let r = reference.pointer(&format!("/slerp_on_true_keys/means/{}", g.n));
        let Some(r) = r else { continue };
        for align in ["translation", "rigid"] {
            for k in CHECKED {
                if let (Some(a), Some(b)) = (get(&m.means, &[align, k]), get(r, &[align, k])) {
                    let name = format!("{}|{}|{}", g.camera, g.variant, g.n);
                    rows.push((name, format!("{align} {k}"), a, b));
                }
            }
        }
        if let (Some(a), Some(b)) = (
            get(&m.means, &["skate", "pred_cm_s"]),
            get(r, &["skate_pred_cm_s"]),
        ) {
            let name = format!("{}|{}|{}", g.camera, g.variant, g.n);
            rows.push((name, "skate pred_cm_s".into(), a, b));
        }
    }
    rows
}
