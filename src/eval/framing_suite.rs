//! The generated storyboards `ekonte eval framing --suite` builds (issue
//! 14): a walking and a running subject under every shot size, one panel
//! per angle, the camera `on` the subject; two characters in dialogue under
//! every shot size (both framed, then each alone), and staged on one side
//! of their line of action (two-shot, over the shoulder, reverse); and each
//! follow mode.

use crate::framing::shots::BODY_SHOTS;

/// One generated storyboard.
#[derive(Debug, Clone, PartialEq)]
pub struct FramingCase {
    /// A name saying what it tests, e.g. `walks-medium`.
    pub name: String,
    /// The storyboard text.
    pub text: String,
}

/// The angles of the stdlib, each a panel of the moving cases.
pub const ANGLES: [&str; 9] = [
    "front",
    "three-quarter",
    "three-quarter.r",
    "side",
    "side.r",
    "back",
    "high",
    "low",
    "birds-eye",
];

/// A subject who `verb`s across the stage under `shot`, a panel per angle,
/// turning round at each end (speed in m/s).
fn moving(verb: &str, speed: f64, shot: &str, follow: &str) -> String {
    let mut text = String::from("fps 30\ncast {\n  mika: humanoid(height: 1.70m)\n}\n\n");
    text +=
        "panel \"Start\" 1s {\n  camera full front on mika\n  mika at (-3m, 0m) facing right\n}\n";
    let seconds = 2.0;
    let mut x = -3.0;
    let mut dir = 1.0;
    for angle in ANGLES {
        let to = x + dir * speed * seconds;
        let (to, turn) = if to.abs() > 4.0 {
            dir = -dir;
            (x + dir * speed * seconds, true)
        } else {
            (to, false)
        };
        text += &format!(
            "\npanel \"{angle}\" {seconds}s {{\n  camera {shot} {angle} on mika{follow}\n"
        );
        if turn {
            text += &format!(
                "  mika facing {}\n",
                if dir > 0.0 { "right" } else { "left" }
            );
        }
        text += &format!("  mika {verb} to ({to:.2}m, 0m)\n}}\n");
        x = to;
    }
    text
}

/// Two characters in dialogue under `shot`: both framed, then each alone
/// from the three-quarter angles.
fn dialogue(shot: &str) -> String {
    format!(
        "fps 30\ncast {{\n  aki: humanoid(height: 1.62m)\n  ren: humanoid(height: 1.80m)\n}}\n\n\
         panel \"Both\" 2s {{\n  camera {shot} front on aki, ren\n  aki at (-0.8m, 0m) facing right\n  ren at (0.8m, 0m) facing left\n  say aki \"Hello.\"\n}}\n\n\
         panel \"Aki\" 2s {{\n  camera {shot} three-quarter on aki\n  say aki \"You came.\"\n  aki waves\n}}\n\n\
         panel \"Ren\" 2s {{\n  camera {shot} three-quarter on ren\n  say ren \"I did.\"\n  ren bows\n}}\n\n\
         panel \"Walk off\" 2s {{\n  camera {shot} side on aki, ren\n  aki walks to (-3m, 0m)\n  ren walks to (-1.5m, 0m)\n}}\n"
    )
}

/// Two characters staged on one side of the line of action under `shot`:
/// a two-shot, over each one's shoulder, a reverse, and a two-shot as one
/// walks away.
fn staged(shot: &str) -> String {
    format!(
        "fps 30\ncast {{\n  aki: humanoid(height: 1.62m)\n  ren: humanoid(height: 1.80m)\n}}\n\n\
         panel \"Both\" 2s {{\n  camera {shot} two-shot on aki, ren\n  aki at (-1m, 0.5m) facing right\n  ren at (1m, -0.5m) facing left\n  say aki \"Hello.\"\n}}\n\n\
         panel \"Aki\" 2s {{\n  camera {shot} over-the-shoulder ren on aki\n  say aki \"You came.\"\n  aki waves\n}}\n\n\
         panel \"Ren\" 2s {{\n  camera {shot} over-the-shoulder aki on ren\n  say ren \"I did.\"\n  ren bows\n}}\n\n\
         panel \"Aki again\" 2s {{\n  camera {shot} reverse on aki\n  say aki \"Good.\"\n}}\n\n\
         panel \"Walk off\" 2s {{\n  camera {shot} two-shot on aki, ren\n  ren walks to (2.5m, -1m)\n}}\n"
    )
}

/// Every case of the suite.
pub fn suite() -> Vec<FramingCase> {
    let mut out = Vec::new();
    for shot in BODY_SHOTS {
        for (verb, speed) in [("walks", 1.2), ("runs", 3.0)] {
            out.push(FramingCase {
                name: format!("{verb}-{}", shot.name),
                text: moving(verb, speed, shot.name, ""),
            });
        }
        out.push(FramingCase {
            name: format!("dialogue-{}", shot.name),
            text: dialogue(shot.name),
        });
        out.push(FramingCase {
            name: format!("staged-{}", shot.name),
            text: staged(shot.name),
        });
    }
    for follow in ["locked", "panning"] {
        out.push(FramingCase {
            name: format!("walks-full-{follow}"),
            text: moving("walks", 1.2, "full", &format!(" {follow}")),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_checks_cleanly() {
        for case in suite() {
            let checked =
                crate::check::check_text(std::path::Path::new("suite.ekonte"), &case.text);
            assert!(
                checked.result.is_ok(),
                "{}: {:?}\n{}",
                case.name,
                checked.diagnostics(),
                case.text
            );
            if case.name.starts_with("staged") {
                // Staged on one side: no cut crosses the line.
                let codes: Vec<&str> = checked.diagnostics().iter().map(|d| d.code).collect();
                assert!(!codes.contains(&"W0431"), "{}: {codes:?}", case.name);
            }
        }
    }
}
