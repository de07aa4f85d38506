//! Named species (e.g. "acid", "indicator") that liquids carry as concentrations, and the
//! running totals of their amounts that make a ledger per species.
//!
//! A world registers up to [`MAX_SPECIES`] names; each gets the next index into every
//! [`Concentrations`] array. The amount of a species in the world, `Σ concentration × volume`
//! over held, falling and spilled liquid, equals what was put in at set-up plus what taps
//! emitted, to rounding: [`mix`](crate::mix) conserves it at every join.

use crate::error::PourError;
use crate::ledger::Total;
use crate::mix::{Composition, Concentrations, MAX_SPECIES};
use crate::react::{MAX_REACTIONS, Reaction, Rule};

/// The species of a world and where their amounts came from or went.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct Registry {
    names: Vec<String>,
    /// Put in containers at set-up or by `World::add_liquid`, per species.
    pub initial: [Total; MAX_SPECIES],
    /// Emitted by taps, per species.
    pub emitted: [Total; MAX_SPECIES],
    /// Reached the ground or left the scene, per species.
    pub spilled: [Total; MAX_SPECIES],
    /// Made (positive) or used up (negative) by reactions, per species.
    pub reacted: [Total; MAX_SPECIES],
    /// The reactions among them, in the order they were added.
    rules: Vec<Rule>,
}

/// Which running total an amount goes to.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Account {
    Initial,
    Emitted,
    Spilled,
}

impl Registry {
    /// Registers `name`; returns its index.
    pub fn add(&mut self, name: &str) -> Result<usize, PourError> {
        let refuse = |reason| PourError::BadSpecies {
            name: name.to_owned(),
            reason,
        };
        if name.is_empty() {
            return Err(refuse("a species needs a name"));
        }
        if self.names.iter().any(|n| n == name) {
            return Err(refuse("already registered"));
        }
        if self.names.len() >= MAX_SPECIES {
            return Err(refuse("a world holds at most 8 species"));
        }
        self.names.push(name.to_owned());
        Ok(self.names.len() - 1)
    }

    /// Adds `reaction` among the registered species; returns its index.
    pub fn add_reaction(&mut self, reaction: &Reaction) -> Result<usize, PourError> {
        let rule = Rule::new(reaction, self.names.len())?;
        if self.rules.len() >= MAX_REACTIONS {
            return Err(PourError::BadReaction("a world holds at most 8 reactions"));
        }
        self.rules.push(rule);
        Ok(self.rules.len() - 1)
    }

    /// The reactions, as the integrator takes them.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }

    /// Books amounts made (or used up, negative) by reactions.
    pub fn book_reacted(&mut self, amounts: &Concentrations) {
        let n = self.names.len();
        for (total, &a) in self.reacted[..n].iter_mut().zip(amounts) {
            if a != 0.0 {
                total.add(a);
            }
        }
    }

    pub fn names(&self) -> &[String] {
        &self.names
    }

    pub fn index(&self, name: &str) -> Result<usize, PourError> {
        self.names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| PourError::UnknownSpecies(name.to_owned()))
    }

    /// Refuses a registry read from a saved world that [`add`](Self::add) would not have made
    /// (an empty, repeated or surplus name) or whose totals are negative.
    pub fn check_loaded(&self) -> Result<(), PourError> {
        let mut made = Self::default();
        for name in &self.names {
            made.add(name)?;
        }
        for total in self
            .initial
            .iter()
            .chain(&self.emitted)
            .chain(&self.spilled)
        {
            total.check_loaded("a species total")?;
        }
        if self.rules.len() > MAX_REACTIONS {
            return Err(PourError::BadReaction("a world holds at most 8 reactions"));
        }
        for rule in &self.rules {
            rule.check_loaded(self.names.len())?;
        }
        Ok(())
    }

    /// Refuses liquid read from a saved world that no mix of valid liquids makes: a colour
    /// outside `[0, 1]`, a bad concentration, one of a species not registered.
    pub fn check_liquid(&self, liquid: &Composition) -> Result<(), PourError> {
        crate::error::unit_interval("color", &liquid.color.to_array())?;
        crate::params::concentrations(&liquid.species)?;
        self.check(&liquid.species)
    }

    /// Refuses a non-zero concentration of a species that is not registered.
    pub fn check(&self, species: &Concentrations) -> Result<(), PourError> {
        match species[self.names.len()..].iter().position(|&c| c != 0.0) {
            Some(i) => Err(PourError::UnknownSpecies(format!(
                "#{}",
                i + self.names.len()
            ))),
            None => Ok(()),
        }
    }

    /// Books the species in `volume` of `liquid` to `account`.
    pub fn book(&mut self, account: Account, volume: f64, liquid: &Composition) {
        let totals = match account {
            Account::Initial => &mut self.initial,
            Account::Emitted => &mut self.emitted,
            Account::Spilled => &mut self.spilled,
        };
        let n = self.names.len();
        for (total, c) in totals[..n].iter_mut().zip(liquid.species) {
            total.add(c * volume);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_non_empty_and_few() {
        let mut r = Registry::default();
        assert_eq!(r.add("acid"), Ok(0));
        assert!(r.add("acid").is_err() && r.add("").is_err());
        for i in 1..MAX_SPECIES {
            assert_eq!(r.add(&format!("s{i}")), Ok(i));
        }
        assert!(r.add("one too many").is_err());
        assert_eq!(r.index("s3"), Ok(3));
        assert!(matches!(r.index("base"), Err(PourError::UnknownSpecies(_))));
    }

    #[test]
    fn unregistered_concentrations_are_refused() {
        let mut r = Registry::default();
        r.add("acid").expect("name");
        let mut c = [0.0; MAX_SPECIES];
        c[0] = 1.0;
        assert!(r.check(&c).is_ok());
        c[1] = 1.0;
        assert_eq!(r.check(&c), Err(PourError::UnknownSpecies("#1".into())));
    }
}
