//! Mixing liquids: volumes add; colours mix in linear RGBA and species concentrations mix,
//! both weighted by volume, in [`mix`], the one place where liquids meet.

use glam::Vec4;

/// Most species a world can register ([`World::add_species`](crate::World::add_species)): a
/// fixed size, so every particle carries its concentrations without an allocation.
pub const MAX_SPECIES: usize = 8;

/// Concentrations of a world's species by index, amount per m³ (the amount's unit is the
/// user's: mol, g, ...). Unregistered indices stay 0.
pub type Concentrations = [f64; MAX_SPECIES];

/// What a piece of liquid is: its colour and the concentrations of its species. Carried by
/// taps, falling particles, containers and what they pour.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Composition {
    /// Linear RGBA in `[0, 1]`.
    pub color: Vec4,
    /// Amount of each species per m³ of liquid.
    pub species: Concentrations,
}

impl Composition {
    /// Liquid of `color` carrying no species.
    #[must_use]
    pub const fn of_color(color: Vec4) -> Self {
        Self {
            color,
            species: [0.0; MAX_SPECIES],
        }
    }

    /// Amount of each species in `volume` m³ of this liquid.
    #[must_use]
    pub fn amounts(&self, volume: f64) -> Concentrations {
        self.species.map(|c| c * volume)
    }
}

/// `volume` of `liquid` with `added` of `added_liquid` poured in: the total volume and its
/// composition. The species' amounts add exactly (to one rounding each):
/// `(v + a) c' = v c + a c_a`.
pub(crate) fn mix(
    volume: f64,
    liquid: &Composition,
    added: f64,
    added_liquid: &Composition,
) -> (f64, Composition) {
    let total = volume + added;
    if total <= 0.0 {
        return (total, *liquid);
    }
    let share = added / total;
    let mut species = liquid.species;
    for (c, a) in species.iter_mut().zip(added_liquid.species) {
        if *c != a {
            *c = (volume * *c + added * a) / total;
        }
    }
    let color = liquid.color.lerp(added_liquid.color, share as f32);
    (total, Composition { color, species })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_volumes_mix_halfway_and_nothing_keeps_the_colour() {
        let (x, y) = (
            Composition::of_color(Vec4::X),
            Composition::of_color(Vec4::Y),
        );
        let (v, c) = mix(1.0, &x, 1.0, &y);
        assert_eq!(v, 2.0);
        assert!((c.color - Vec4::new(0.5, 0.5, 0.0, 0.0)).length() < 1e-7);
        assert_eq!(mix(0.0, &x, 0.0, &y), (0.0, x));
    }

    #[test]
    fn species_amounts_add() {
        let mut acid = Composition::of_color(Vec4::ONE);
        acid.species[0] = 3.0;
        let mut base = Composition::of_color(Vec4::ONE);
        base.species[1] = 5.0;
        let (v, c) = mix(0.2, &acid, 0.6, &base);
        assert!((c.amounts(v)[0] - 0.6).abs() < 1e-15);
        assert!((c.amounts(v)[1] - 3.0).abs() < 1e-15);
        assert_eq!(c.species[2..], [0.0; 6]);
    }
}
