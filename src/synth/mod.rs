//! Synthesis (paper section 3.3–3.4): the motion between key poses from the
//! sample clips, joined smoothly, and component edits that change its style.

pub mod baseline;
pub mod clip_adapter;
pub mod contact;
pub mod displacement;
pub mod hermite;
pub mod inbetween;
pub mod matching;
pub mod root;
pub mod style;
pub mod timewarp;
