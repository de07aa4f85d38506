//! Where every drop is. `initial + emitted = held + falling + spilled` at every step, to
//! rounding: volumes are f64 and the running totals are compensated sums, so an hour of
//! 60 Hz steps adds no drift that a plain sum would.

/// A snapshot of where the world's liquid is, m³.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ledger {
    /// Put into containers when the scene was set up.
    pub initial: f64,
    /// Emitted by taps since the start.
    pub emitted: f64,
    /// Held in containers now.
    pub held: f64,
    /// Falling now (key particles or dense particles, and dense volume still in an outlet
    /// that is less than one particle).
    pub falling: f64,
    /// Reached the ground (or left the scene) since the start.
    pub spilled: f64,
    /// Made (positive) or used up (negative) by reactions since the start: a species' ledger
    /// only (see [`Reaction`](crate::Reaction)); always 0 in the volume ledger, since
    /// reactions do not change volumes.
    pub reacted: f64,
}

impl Ledger {
    /// `(initial + emitted + reacted) - (held + falling + spilled)`: zero to rounding.
    #[must_use]
    pub fn imbalance(&self) -> f64 {
        (self.initial + self.emitted + self.reacted) - (self.held + self.falling + self.spilled)
    }

    /// [`Ledger::imbalance`] over what entered the world (and what reactions made or used
    /// up); the imbalance itself when nothing did.
    #[must_use]
    pub fn relative_imbalance(&self) -> f64 {
        let total = self.initial + self.emitted + self.reacted.abs();
        if total > 0.0 {
            self.imbalance().abs() / total
        } else {
            self.imbalance().abs()
        }
    }
}

/// A running sum with Neumaier's compensation: the error stays at one rounding of the total
/// instead of growing with the number of terms.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct Total {
    sum: f64,
    compensation: f64,
}

impl From<f64> for Total {
    fn from(x: f64) -> Self {
        Self {
            sum: x,
            compensation: 0.0,
        }
    }
}

impl Total {
    /// Refuses a total read from a saved world that is negative (every total the world keeps
    /// counts an amount); `what` names it.
    pub fn check_loaded(&self, what: &'static str) -> Result<(), crate::PourError> {
        crate::error::non_negative(what, self.value()).map(|_| ())
    }

    pub fn add(&mut self, x: f64) {
        let t = self.sum + x;
        self.compensation += if self.sum.abs() >= x.abs() {
            (self.sum - t) + x
        } else {
            (x - t) + self.sum
        };
        self.sum = t;
    }

    /// Takes `x` (at most the value) away, never leaving less than nothing: taking all of it,
    /// or a rounding that would leave a negative value, leaves exactly 0. Returns what was
    /// taken, so a volume moved out of one total into another stays accounted for.
    pub fn take(&mut self, x: f64) -> f64 {
        let before = self.value();
        if x < before {
            self.add(-x);
            if self.value() >= 0.0 {
                return x;
            }
        }
        *self = Self::default();
        before
    }

    pub fn value(&self) -> f64 {
        self.sum + self.compensation
    }
}

/// The compensated sum of `values`.
pub(crate) fn sum(values: impl IntoIterator<Item = f64>) -> f64 {
    let mut t = Total::default();
    values.into_iter().for_each(|v| t.add(v));
    t.value()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn taking_all_leaves_exactly_zero() {
        // Three additions leave a compensation term; taking the value away plainly then ends
        // a rounding below zero.
        let parts = [5.026548185712104e-4, -1.4865674750185558e-5, 1e-17];
        let mut plain = Total::default();
        let mut taken = Total::default();
        for x in parts {
            plain.add(x);
            taken.add(x);
        }
        let all = taken.value();
        plain.add(-all);
        assert_ne!(
            plain.value(),
            0.0,
            "the plain subtraction leaves a rounding"
        );
        assert_eq!(taken.take(all), all);
        assert_eq!(taken.value(), 0.0);
        let mut part = Total::from(1.0);
        assert_eq!(part.take(0.25), 0.25);
        assert_eq!(part.value(), 0.75);
    }

    #[test]
    fn compensated_total_does_not_drift() {
        let mut t = Total::default();
        let mut plain = 0.0_f64;
        for _ in 0..1_000_000 {
            t.add(0.1);
            plain += 0.1;
        }
        assert!((t.value() - 100_000.0).abs() < 1e-9);
        assert!(
            (plain - 100_000.0).abs() > 1e-7,
            "the plain sum drifts: {plain}"
        );
    }
}
