//! The world's species and the reactions among them.

use super::World;
use crate::Container;
use crate::error::PourError;
use crate::ledger::{self, Ledger};
use crate::mix::Composition;
use crate::react::Reaction;

impl World {
    /// Registers a species that liquids can carry (e.g. "acid"); returns its index into every
    /// [`Concentrations`] array (taps', containers', particles'). Indices run 0, 1, ... in the
    /// order of registration.
    ///
    /// ```
    /// use pourkit::{TapParams, World, WorldParams};
    /// let mut world = World::new(WorldParams::default())?;
    /// let acid = world.add_species("acid")?;
    /// let mut tap = TapParams::default();
    /// tap.species[acid] = 100.0;                       // mol/m³, i.e. 0.1 mol/L
    /// world.add_tap(tap)?;
    /// world.step(1.0)?;
    /// let acid = world.species_ledger(acid)?;
    /// assert!((acid.emitted - 100.0 * 30e-6).abs() < 1e-15 && acid.relative_imbalance() < 1e-12);
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    ///
    /// # Errors
    /// `BadSpecies`: an empty or taken name, or [`MAX_SPECIES`](crate::MAX_SPECIES) already.
    pub fn add_species(&mut self, name: &str) -> Result<usize, PourError> {
        self.species.add(name)
    }

    /// Adds a reaction among registered species, run from the next step on in every
    /// container's held liquid (see [`Reaction`]); returns its index (0, 1, ... in the order
    /// added). The species' ledgers count what it makes and uses up as `reacted`.
    ///
    /// # Errors
    /// `UnknownSpecies`, `OutOfRange` (a coefficient, order or rate constant), `BadReaction`
    /// (see [`PourError::BadReaction`]).
    pub fn add_reaction(&mut self, reaction: Reaction) -> Result<usize, PourError> {
        self.species.add_reaction(&reaction)
    }

    /// The registered species' names, by index.
    #[must_use]
    pub fn species_names(&self) -> &[String] {
        self.species.names()
    }

    /// The index of species `name`.
    ///
    /// # Errors
    /// `UnknownSpecies`.
    pub fn species_index(&self, name: &str) -> Result<usize, PourError> {
        self.species.index(name)
    }

    /// Where the world's amount of species `index` is, in the species' amount unit: the
    /// [`Ledger`] of `concentration × volume` (initial: put in containers at set-up or by
    /// [`add_liquid`](Self::add_liquid)). It balances to rounding at every step.
    ///
    /// # Errors
    /// `UnknownSpecies` for an index not registered.
    pub fn species_ledger(&self, index: usize) -> Result<Ledger, PourError> {
        if index >= self.species.names().len() {
            return Err(PourError::UnknownSpecies(format!("#{index}")));
        }
        let amount = |volume: f64, liquid: &Composition| liquid.species[index] * volume;
        let outlets = self.taps.values().map(|t| &t.outlet);
        let lips = self.containers.values().flat_map(Container::outlets);
        let pending = outlets
            .chain(lips)
            .map(|o| amount(o.pending, &o.pending_composition));
        let keys = self
            .streams
            .particles()
            .map(|p| amount(p.volume(), p.composition()));
        let dense = self
            .dense
            .particles
            .iter()
            .map(|p| amount(p.volume, &p.composition));
        let held = self.containers.values().map(|c| c.species_amounts()[index]);
        Ok(Ledger {
            initial: self.species.initial[index].value(),
            emitted: self.species.emitted[index].value(),
            held: ledger::sum(held),
            falling: ledger::sum(keys.chain(dense).chain(pending)),
            spilled: self.species.spilled[index].value(),
            reacted: self.species.reacted[index].value(),
        })
    }
}
