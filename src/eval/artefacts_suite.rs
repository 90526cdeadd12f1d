//! The generated storyboards `ekonte eval artefacts --suite` builds (issue
//! 13): every verb in a short, a normal and a long panel; a walk that stops
//! (held, and into `pose stand`); a stand that starts walking; turns; two
//! characters in dialogue. Written as storyboard text, so that each case
//! compiles exactly as a user's file does.

use crate::board::Verb;

/// One generated storyboard.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteCase {
    /// A name saying what it tests, e.g. `bows-short`.
    pub name: String,
    /// The storyboard text.
    pub text: String,
}

/// The panel lengths each verb is played in: short, normal, long.
pub const LENGTHS: [(&str, f64); 3] = [("short", 1.0), ("normal", 2.5), ("long", 5.0)];

/// The cast and first panel every single-character case starts with: Mika
/// standing at the origin facing stage right.
fn opening(panel_seconds: f64) -> String {
    format!(
        "fps 30\ncast {{\n  mika: humanoid(height: 1.70m)\n}}\n\n\
         panel \"Before\" {panel_seconds}s {{\n  camera full three-quarter\n  mika at (0m, 0m) facing right\n}}\n"
    )
}

/// How a verb is written in a case: with the argument it needs or reads by.
fn verb_statement(verb: Verb, seconds: f64) -> String {
    let (name, _) = Verb::ALL
        .iter()
        .find(|(_, v)| *v == verb)
        .copied()
        .unwrap_or(("idles", Verb::Idles));
    match verb {
        // A walk of 1.2 m/s and a run of 3 m/s, far enough for the panel.
        Verb::Walks => format!("mika walks to ({:.2}m, 0m)", 1.2 * seconds),
        Verb::Runs => format!("mika runs to ({:.2}m, 0m)", 3.0 * seconds),
        Verb::Turns => "mika turns left".to_string(),
        _ => format!("mika {name}"),
    }
}

/// Every case of the suite.
pub fn suite() -> Vec<SuiteCase> {
    let mut out = Vec::new();
    for (_, verb) in Verb::ALL {
        for (length, seconds) in LENGTHS {
            let name = Verb::ALL
                .iter()
                .find(|(_, v)| *v == verb)
                .map_or("verb", |(n, _)| n);
            out.push(SuiteCase {
                name: format!("{name}-{length}"),
                text: format!(
                    "{}\npanel \"{name}\" {seconds}s {{\n  {}\n}}\n\npanel \"After\" 1s {{\n}}\n",
                    opening(1.0),
                    verb_statement(verb, seconds)
                ),
            });
        }
    }
    out.push(SuiteCase {
        name: "walk-then-stop".to_string(),
        text: format!(
            "{}\npanel \"Walk\" 3s {{\n  mika walks to (3m, 0m)\n}}\n\npanel \"Stop\" 2s {{\n}}\n",
            opening(1.0)
        ),
    });
    out.push(SuiteCase {
        name: "walk-into-pose-stand".to_string(),
        text: format!(
            "{}\npanel \"Walk\" 3s {{\n  mika walks to (3m, 0m)\n}}\n\npanel \"Stand\" 1.5s {{\n  mika pose stand\n}}\n",
            opening(1.0)
        ),
    });
    out.push(SuiteCase {
        name: "stand-then-walk".to_string(),
        text: format!(
            "{}\npanel \"Walk\" 3s {{\n  mika walks to (3m, 0m)\n}}\n",
            opening(2.0)
        ),
    });
    for (turn, what) in [
        ("left", "left"),
        ("right", "right"),
        ("around", "around"),
        ("45deg", "45deg"),
    ] {
        out.push(SuiteCase {
            name: format!("turn-{turn}"),
            text: format!(
                "{}\npanel \"Turn\" 1.5s {{\n  mika turns {what}\n}}\n\npanel \"After\" 1s {{\n}}\n",
                opening(1.0)
            ),
        });
    }
    out.push(SuiteCase {
        name: "dialogue".to_string(),
        text: "fps 30\ncast {\n  aki: humanoid(height: 1.62m)\n  ren: humanoid(height: 1.80m)\n}\n\n\
               panel \"Two shot\" 2s {\n  camera wide front\n  aki at (-0.8m, 0m) facing right\n  ren at (0.8m, 0m) facing left\n}\n\n\
               panel \"Aki speaks\" 2.5s {\n  camera medium three-quarter on aki\n  say aki \"You came after all.\"\n}\n\n\
               panel \"Ren speaks\" 2.5s {\n  camera medium three-quarter.r on ren\n  say ren \"I said I would.\"\n  ren waves\n}\n\n\
               panel \"Bow\" 2s {\n  camera full side\n  aki bows\n  ren bows\n}\n\n\
               panel \"After\" 1.5s {\n}\n"
            .to_string(),
    });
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
        }
    }
}
