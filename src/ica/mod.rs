//! The ICA feature space of a motion library (paper section 3.1–3.2).
