//! The shot sizes framed by the body (issue 14): for each stdlib shot, the
//! landmarks of the subject that must be in the frame, where the frame cuts
//! the body and how much room it leaves above the head.
//!
//! Image heights are in normalised device coordinates: −1 is the frame's
//! lower edge, +1 its upper edge. Headroom is the fraction of the frame's
//! height above the highest framed landmark.

/// A point on a character's body: a joint, or a blend of two joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Landmark {
    pub from: &'static str,
    pub to: &'static str,
    /// 0 is `from`, 1 is `to`.
    pub blend: f64,
}

const fn joint(name: &'static str) -> Landmark {
    Landmark {
        from: name,
        to: name,
        blend: 0.0,
    }
}

/// A shot size framed by its subject's body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyShot {
    pub name: &'static str,
    /// Joints that must be inside the frame.
    pub framed: &'static [&'static str],
    /// Whether the arms (elbows, hands) are framed too where they rise
    /// above the cut, so that raised hands stay in the picture.
    pub arms: bool,
    /// Where the frame's lower edge cuts the body (`None`: below the feet).
    pub cut: Option<Landmark>,
    /// The height of the cut (or, without one, of the lowest framed
    /// landmark), normalised device coordinates.
    pub cut_y: f64,
    /// The headroom aimed at, fraction of the frame's height.
    pub headroom: f64,
    /// The headroom accepted: [min, max].
    pub band: [f64; 2],
}

const HEAD: &[&str] = &["head_end", "head"];
const FACE: &[&str] = &["head_end", "head", "neck"];
const BUST: &[&str] = &["head_end", "head", "neck", "shoulder.l", "shoulder.r"];
const WAIST_UP: &[&str] = &[
    "head_end",
    "head",
    "neck",
    "chest",
    "shoulder.l",
    "shoulder.r",
    "upper_arm.l",
    "upper_arm.r",
];
const THIGHS_UP: &[&str] = &[
    "head_end",
    "head",
    "neck",
    "chest",
    "spine",
    "pelvis",
    "shoulder.l",
    "shoulder.r",
    "upper_arm.l",
    "upper_arm.r",
    "thigh.l",
    "thigh.r",
];
/// Every joint of the humanoid: the whole figure.
pub const WHOLE: &[&str] = &[];

/// The arm joints framed where they rise above the cut.
pub const ARMS: &[&str] = &[
    "forearm.l",
    "forearm.r",
    "hand.l",
    "hand.r",
    "hand_end.l",
    "hand_end.r",
];

/// The stdlib's shot sizes, tightest first.
pub const BODY_SHOTS: [BodyShot; 8] = [
    BodyShot {
        name: "extreme-close-up",
        framed: HEAD,
        arms: false,
        cut: Some(joint("head")),
        cut_y: -0.85,
        headroom: 0.03,
        band: [0.0, 0.1],
    },
    BodyShot {
        name: "close-up",
        framed: FACE,
        arms: false,
        cut: Some(joint("chest")),
        cut_y: -1.0,
        headroom: 0.08,
        band: [0.03, 0.16],
    },
    BodyShot {
        name: "medium-close-up",
        framed: BUST,
        arms: true,
        cut: Some(Landmark {
            from: "chest",
            to: "spine",
            blend: 0.5,
        }),
        cut_y: -1.0,
        headroom: 0.08,
        band: [0.03, 0.16],
    },
    BodyShot {
        name: "medium",
        framed: WAIST_UP,
        arms: true,
        cut: Some(joint("spine")),
        cut_y: -0.97,
        headroom: 0.08,
        band: [0.03, 0.18],
    },
    BodyShot {
        name: "cowboy",
        framed: THIGHS_UP,
        arms: true,
        cut: Some(Landmark {
            from: "thigh.l",
            to: "shin.l",
            blend: 0.5,
        }),
        cut_y: -1.0,
        headroom: 0.08,
        band: [0.03, 0.18],
    },
    BodyShot {
        name: "full",
        framed: WHOLE,
        arms: true,
        cut: None,
        cut_y: -0.88,
        headroom: 0.07,
        band: [0.03, 0.15],
    },
    BodyShot {
        name: "wide",
        framed: WHOLE,
        arms: true,
        cut: None,
        cut_y: -0.5,
        headroom: 0.35,
        band: [0.2, 0.5],
    },
    BodyShot {
        name: "extreme-wide",
        framed: WHOLE,
        arms: true,
        cut: None,
        cut_y: -0.1,
        headroom: 0.42,
        band: [0.3, 0.55],
    },
];

/// The body-framed shot called `name`, if it is one of the stdlib's.
pub fn body_shot(name: &str) -> Option<&'static BodyShot> {
    BODY_SHOTS.iter().find(|s| s.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shot_leaves_room_for_its_headroom_inside_its_band() {
        for s in BODY_SHOTS {
            assert!(
                s.band[0] <= s.headroom && s.headroom <= s.band[1],
                "{}",
                s.name
            );
            // The head's top sits above the cut.
            assert!(1.0 - 2.0 * s.headroom > s.cut_y, "{}", s.name);
        }
    }
}
