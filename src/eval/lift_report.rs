//! The results of `ekonte eval lift`: per condition and method the scores,
//! as a table and as the brief's JSON.

use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// The scores of one method in one condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MethodScore {
    /// MPJPE after moving the predicted pelvis onto the true one, mm.
    pub mpjpe_mm: f64,
    /// MPJPE after a similarity Procrustes fit, mm.
    pub pa_mpjpe_mm: f64,
    /// Fraction of clearly ordered bones whose depth order is right.
    pub depth_order: f64,
    /// Mean lifting time per figure, ms.
    pub ms_per_figure: f64,
    /// Median lifting time per figure, ms (table only).
    #[serde(skip)]
    pub median_ms: f64,
}

/// One camera × noise × proportions combination.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Condition {
    /// `ortho` or `pinhole`.
    pub camera: &'static str,
    /// Noise σ as a fraction of the figure's image height.
    pub noise: f64,
    /// `exact` (the clip's own bone lengths) or `stdlib` (the humanoid's,
    /// scaled to the subject).
    pub proportions: &'static str,
    /// Scores by method (`ekonte`, `flat`, `greedy`, `oracle`, `gt_depth`).
    pub methods: BTreeMap<String, MethodScore>,
}

/// A whole run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LiftReport {
    /// Test clips.
    #[serde(skip)]
    pub clips: usize,
    /// Test poses.
    #[serde(skip)]
    pub poses: usize,
    /// Figures per condition and method.
    #[serde(skip)]
    pub figures: usize,
    /// Every combination.
    pub conditions: Vec<Condition>,
}

impl LiftReport {
    /// The scores of `method` under the given condition.
    pub fn score(
        &self,
        camera: &str,
        noise: f64,
        proportions: &str,
        method: &str,
    ) -> Option<&MethodScore> {
        self.conditions
            .iter()
            .find(|c| c.camera == camera && c.noise == noise && c.proportions == proportions)?
            .methods
            .get(method)
    }

    /// A Markdown table: one row per proportions × method × camera, one
    /// column per noise level with MPJPE / PA-MPJPE / depth order.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{} clips, {} poses, {} figures per row (MPJPE mm / PA-MPJPE mm / depth order; ms per figure mean, median)\n",
            self.clips, self.poses, self.figures
        );
        let noises: Vec<f64> = {
            let mut v: Vec<f64> = self.conditions.iter().map(|c| c.noise).collect();
            v.dedup();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        };
        let _ = write!(out, "| proportions | method | camera |");
        for n in &noises {
            let _ = write!(out, " noise {:.0} % |", n * 100.0);
        }
        let _ = writeln!(out, " ms |");
        let _ = writeln!(out, "|---|---|---|{}---|", "---|".repeat(noises.len()));
        for proportions in ["exact", "stdlib"] {
            for method in ["ekonte", "flat", "greedy", "oracle", "gt_depth"] {
                for camera in ["ortho", "pinhole"] {
                    let scores: Vec<Option<&MethodScore>> = noises
                        .iter()
                        .map(|&n| self.score(camera, n, proportions, method))
                        .collect();
                    if scores.iter().all(Option::is_none) {
                        continue;
                    }
                    let _ = write!(out, "| {proportions} | {method} | {camera} |");
                    let mut ms = (0.0f64, 0.0f64);
                    for s in &scores {
                        match s {
                            Some(s) => {
                                let _ = write!(
                                    out,
                                    " {:.1} / {:.1} / {:.3} |",
                                    s.mpjpe_mm, s.pa_mpjpe_mm, s.depth_order
                                );
                                ms = (ms.0.max(s.ms_per_figure), ms.1.max(s.median_ms));
                            }
                            None => out.push_str(" – |"),
                        }
                    }
                    let _ = writeln!(out, " {:.3}, {:.3} |", ms.0, ms.1);
                }
            }
        }
        out
    }
}
