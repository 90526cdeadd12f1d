//! The knobs of a feature-space fit, with their defaults and validation.

use crate::diag::Diagnostic;
use serde::{Deserialize, Serialize};

/// How many principal components to keep before ICA (paper section 3.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ComponentRule {
    /// The fewest leading components whose cumulative contribution to the
    /// total variance reaches this fraction (0 < f ≤ 1); the paper uses about 0.9.
    Variance(f64),
    /// Exactly this many components (clamped to the rank of the data, with a warning).
    Fixed(usize),
}

/// Settings of [`FeatureSpace::fit`](super::FeatureSpace::fit).
///
/// Every field takes part in the cache key, so a changed setting refits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IcaSettings {
    /// How many components to keep.
    pub components: ComponentRule,
    /// The constant a₁ of the contrast derivative g(y) = tanh(a₁·y) (paper eq. 12), in [1, 2].
    pub a1: f64,
    /// Convergence tolerance on max |1 − |⟨wᵢ⁺, wᵢ⟩|| between two iterations.
    pub tol: f64,
    /// Most fixed-point iterations before giving up (with a warning).
    pub max_iter: usize,
    /// Seed of the random initial unmixing matrix.
    pub seed: u64,
}

impl Default for IcaSettings {
    fn default() -> IcaSettings {
        IcaSettings {
            components: ComponentRule::Variance(0.9),
            a1: 1.0,
            tol: 1e-4,
            max_iter: 400,
            seed: 0,
        }
    }
}

impl IcaSettings {
    /// Checks that every setting is in range; the errors use code E0610.
    pub fn validate(&self) -> Result<(), Diagnostic> {
        let bad = |what: String| Err(Diagnostic::error("E0610", what));
        match self.components {
            ComponentRule::Variance(f) if !(f > 0.0 && f <= 1.0) => {
                return bad(format!("the variance fraction must be in (0, 1], not {f}"));
            }
            ComponentRule::Fixed(0) => return bad("at least one component is needed".into()),
            _ => {}
        }
        if !(self.a1.is_finite() && self.a1 > 0.0) {
            return bad(format!("a1 must be a positive number, not {}", self.a1));
        }
        if !(self.tol.is_finite() && self.tol > 0.0) {
            return bad(format!(
                "the tolerance must be a positive number, not {}",
                self.tol
            ));
        }
        if self.max_iter == 0 {
            return bad("max_iter must be at least 1".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_refused() {
        assert!(IcaSettings::default().validate().is_ok());
        for components in [
            ComponentRule::Variance(0.0),
            ComponentRule::Variance(1.5),
            ComponentRule::Variance(f64::NAN),
            ComponentRule::Fixed(0),
        ] {
            let s = IcaSettings {
                components,
                ..IcaSettings::default()
            };
            assert_eq!(s.validate().unwrap_err().code, "E0610");
        }
        let s = IcaSettings {
            tol: -1.0,
            ..IcaSettings::default()
        };
        assert!(s.validate().is_err());
    }
}
