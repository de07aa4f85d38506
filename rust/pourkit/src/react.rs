//! Reactions between species in held liquid, by mass-action kinetics.
//!
//! A [`Reaction`] uses up reactants and makes products in fixed proportions (its
//! stoichiometric coefficients) at the rate `r = k · Π cᵢ^oᵢ` (amount per m³ per s), the
//! product over its reactants' concentrations, each to its order (by default its coefficient:
//! an elementary reaction). Several reactions run together; a reversible one is two.
//!
//! What is integrated is each reaction's *extent* ξ (amount per m³ it has run), and the
//! concentrations are `c = c₀ + Σ ν ξ` with ν the net coefficients: whatever the coefficients
//! conserve (atoms, charge, acid + salt in acid + base → salt + water) is conserved by
//! construction, to one rounding per species. The extents follow `dξ/dt = r(c(ξ))`,
//! integrated over each step by RODAS3, a stiffly accurate, L-stable Rosenbrock method of order
//! 3 with an embedded one of order 2 (Sandu et al., *Benchmarking stiff ODE solvers for
//! atmospheric chemistry problems II: Rosenbrock solvers*, Atmos. Environ. 31, 1997; the method
//! the Kinetic PreProcessor uses for atmospheric chemistry) with error control, so
//! fast reactions stay stable at any step and the result does not depend on the frame size:
//! each step is cut into sub-steps whose estimated error is under [`TOLERANCE`] of the largest
//! concentration.
//!
//! Liquid reacts where it is held (in containers); in flight it keeps its composition (a
//! stream falls for well under a second). Reactions do not change volumes (a dilute
//! solution), and liquid that arrives during a step reacts from the step's end on.

use crate::error::PourError;
use crate::limits;
use crate::mix::{Concentrations, MAX_SPECIES};

/// Most reactions a world can hold.
pub const MAX_REACTIONS: usize = 8;
/// Highest total order of a reaction (the sum of its reactants' orders): real elementary
/// reactions have at most 3.
pub const MAX_TOTAL_ORDER: f64 = 4.0;
/// The error each sub-step may make in a concentration, relative to the largest concentration
/// in the liquid at the step's start.
pub const TOLERANCE: f64 = 1e-8;
/// Sub-steps a container's reactions may take in one step; past it the rest of the step is
/// taken in one stable (L-stable) sub-step without error control.
const MAX_SUBSTEPS: usize = 10_000;

/// A reaction between registered species (indices from
/// [`World::add_species`](crate::World::add_species)).
///
/// ```
/// use std::sync::Arc;
/// use pourkit::{Cavity, ContainerParams, Reaction, World, WorldParams};
/// let mut world = World::new(WorldParams::default())?;
/// let (acid, base, salt) = (world.add_species("acid")?, world.add_species("base")?, world.add_species("salt")?);
/// // acid + base -> salt at k = 1e-3 m³/(mol·s), i.e. 1 L/(mol·s).
/// world.add_reaction(Reaction {
///     reactants: vec![(acid, 1.0), (base, 1.0)],
///     products: vec![(salt, 1.0)],
///     rate_constant: 1e-3,
///     orders: None,
/// })?;
/// let mut beaker = ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 32)?));
/// beaker.volume = 100e-6;
/// beaker.species[acid] = 100.0; // mol/m³
/// beaker.species[base] = 100.0;
/// let beaker = world.add_container(beaker)?;
/// for _ in 0..60 {
///     world.step(1.0 / 60.0)?;
/// }
/// // Second order, equal amounts: c(t) = c₀ / (1 + k c₀ t).
/// let c = world.container(beaker).unwrap().composition().species[acid];
/// assert!((c - 100.0 / (1.0 + 1e-3 * 100.0 * 1.0)).abs() < 1e-6 * 100.0);
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Reaction {
    /// The species used up, each with its stoichiometric coefficient (amount used per unit of
    /// the reaction's extent).
    pub reactants: Vec<(usize, f64)>,
    /// The species made, each with its coefficient.
    pub products: Vec<(usize, f64)>,
    /// `k` in `r = k · Π cᵢ^oᵢ`, in (m³/amount)^(order − 1)/s.
    pub rate_constant: f64,
    /// The order in each reactant; `None`: its coefficient (an elementary reaction).
    pub orders: Option<Vec<(usize, f64)>>,
}

/// A reaction as the integrator uses it: net coefficients and orders by species index.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct Rule {
    /// Net coefficient of each species: products minus reactants.
    net: Concentrations,
    /// Order of each species in the rate (0 for species that are not reactants).
    orders: Concentrations,
    rate_constant: f64,
}

impl Rule {
    /// Checks `reaction` against the `species` registered and makes its rule.
    ///
    /// # Errors
    /// `UnknownSpecies`; `OutOfRange` for a coefficient, order or rate constant outside its
    /// range in [`limits`]; `BadReaction` for a reaction with no reactant, a species listed twice
    /// on one side, an order for a species that is not a reactant, or a total order past
    /// [`MAX_TOTAL_ORDER`].
    pub fn new(reaction: &Reaction, species: usize) -> Result<Self, PourError> {
        let bad = |reason| Err(PourError::BadReaction(reason));
        let known = |i: usize| {
            if i < species {
                Ok(i)
            } else {
                Err(PourError::UnknownSpecies(format!("#{i}")))
            }
        };
        limits::RATE_CONSTANT.check(reaction.rate_constant)?;
        if reaction.reactants.is_empty() {
            return bad("a reaction needs at least one reactant");
        }
        let mut net = [0.0; MAX_SPECIES];
        let mut orders = [0.0; MAX_SPECIES];
        let sides = [
            (&reaction.reactants, -1.0, "reactants"),
            (&reaction.products, 1.0, "products"),
        ];
        for (side, sign, argument) in sides {
            let mut seen = [false; MAX_SPECIES];
            for &(i, coefficient) in side {
                let i = known(i)?;
                limits::STOICHIOMETRY.check_as(argument, coefficient)?;
                if std::mem::replace(&mut seen[i], true) {
                    return bad("a species is listed twice on one side");
                }
                net[i] += sign * coefficient;
                if sign < 0.0 {
                    orders[i] = coefficient;
                }
            }
        }
        if let Some(given) = &reaction.orders {
            let reactant = |i: usize| reaction.reactants.iter().any(|&(j, _)| j == i);
            let mut set = [false; MAX_SPECIES];
            for &(i, order) in given {
                let i = known(i)?;
                limits::ORDER.check(order)?;
                if !reactant(i) {
                    return bad("an order is given for a species that is not a reactant");
                }
                if std::mem::replace(&mut set[i], true) {
                    return bad("an order is given twice for one species");
                }
                orders[i] = order;
            }
        }
        if orders.iter().sum::<f64>() > MAX_TOTAL_ORDER {
            return bad("the reactants' orders add up to more than 4");
        }
        Ok(Self {
            net,
            orders,
            rate_constant: reaction.rate_constant,
        })
    }

    /// Refuses a rule read from a saved world that [`new`](Self::new) would not have made from
    /// `species` registered species.
    pub fn check_loaded(&self, species: usize) -> Result<(), PourError> {
        let bad = |reason| Err(PourError::BadReaction(reason));
        limits::RATE_CONSTANT.check(self.rate_constant)?;
        for (i, (&n, &o)) in self.net.iter().zip(&self.orders).enumerate() {
            limits::ORDER.check(o)?;
            if i >= species && (n != 0.0 || o != 0.0) {
                return bad("a saved reaction names a species not registered");
            }
            if n.is_nan() || n.abs() > 2.0 * limits::STOICHIOMETRY.max {
                return bad("a saved reaction's coefficient is out of range");
            }
        }
        if self.orders.iter().sum::<f64>() > MAX_TOTAL_ORDER
            || self.orders.iter().all(|&o| o == 0.0) && self.net.iter().all(|&n| n == 0.0)
        {
            return bad("a saved reaction has no reactant or orders past 4");
        }
        Ok(())
    }

    /// The rate at concentrations `c` (negative ones, a rounding past zero, count as zero).
    #[inline]
    fn rate(&self, c: &Concentrations) -> f64 {
        let mut r = self.rate_constant;
        for (&ci, &o) in c.iter().zip(&self.orders) {
            if o != 0.0 {
                r *= power(ci, o);
            }
        }
        r
    }

    /// `∂r/∂cⱼ` for every species at `c`.
    fn gradient(&self, c: &Concentrations) -> Concentrations {
        let mut g = [0.0; MAX_SPECIES];
        for (j, gj) in g.iter_mut().enumerate() {
            let o = self.orders[j];
            if o == 0.0 {
                continue;
            }
            let mut d = self.rate_constant * o * power(c[j], o - 1.0);
            for (i, (&ci, &oi)) in c.iter().zip(&self.orders).enumerate() {
                if i != j && oi != 0.0 {
                    d *= power(ci, oi);
                }
            }
            // An order under 1 has an unbounded slope at 0: the Jacobian is only a guide.
            *gj = if d.is_finite() { d } else { 0.0 };
        }
        g
    }
}

/// `c^o` for a concentration (a negative one, a rounding past zero, counts as zero); whole
/// orders, the usual ones, by multiplication.
#[inline]
fn power(c: f64, o: f64) -> f64 {
    let c = c.max(0.0);
    match o {
        0.0 => 1.0,
        1.0 => c,
        2.0 => c * c,
        3.0 => c * c * c,
        _ => c.powf(o),
    }
}

/// Extents of up to [`MAX_REACTIONS`] reactions, amount per m³.
type Extents = [f64; MAX_REACTIONS];

/// The change in each concentration that `rules` make in `dt` seconds, starting from `c0`:
/// `Σ ν ξ` with the extents ξ integrated with error control.
pub(crate) fn change(rules: &[Rule], c0: &Concentrations, dt: f64) -> Concentrations {
    let system = System { rules, c0 };
    let scale = c0.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    let mut xi = [0.0; MAX_REACTIONS];
    let (mut t, mut h) = (0.0, dt);
    let mut substeps = 0;
    if scale == 0.0 {
        return [0.0; MAX_SPECIES];
    }
    while t < dt {
        let forced = substeps >= MAX_SUBSTEPS;
        h = if forced { dt - t } else { h.min(dt - t) };
        let (next, error) = system.rodas3(&xi, h);
        let c = system.concentrations(&next);
        let norm = system.error_norm(&error, &c, scale);
        substeps += 1;
        if norm <= 1.0 || forced || h <= dt * f64::EPSILON {
            xi = next;
            t = if h >= dt - t { dt } else { t + h };
        }
        // The usual step-size rule for an error estimate of local order 3.
        let factor = if norm > 0.0 {
            0.9 * norm.powf(-1.0 / 3.0)
        } else {
            5.0
        };
        h *= factor.clamp(0.2, 5.0);
    }
    #[cfg(test)]
    SUBSTEPS.with(|n| n.set(n.get() + substeps));
    let dc = along(rules, &xi);
    // Within its tolerance the integrator may use up a little more of a species than there
    // was (a sub-step may end at -TOLERANCE of the scale): the extents shrink together, so
    // the proportions hold, until none is used past what it had.
    let within = dc
        .iter()
        .zip(c0)
        .filter(|(d, _)| **d < 0.0)
        .map(|(d, c)| c.max(0.0) / -d)
        .fold(1.0_f64, f64::min);
    if within < 1.0 {
        dc.map(|d| d * within)
    } else {
        dc
    }
}

/// `Σ ν ξ`: the change in each concentration that `rules` make over the extents `xi` (or the
/// error in it, for the extents' error).
fn along(rules: &[Rule], xi: &Extents) -> Concentrations {
    let mut dc = [0.0; MAX_SPECIES];
    for (rule, x) in rules.iter().zip(xi) {
        for (d, n) in dc.iter_mut().zip(rule.net) {
            *d += n * x;
        }
    }
    dc
}

/// `dξ/dt = r(c₀ + Σ ν ξ)` for a set of rules.
struct System<'a> {
    rules: &'a [Rule],
    c0: &'a Concentrations,
}

impl System<'_> {
    fn concentrations(&self, xi: &Extents) -> Concentrations {
        let mut c = *self.c0;
        for (rule, x) in self.rules.iter().zip(xi) {
            for (cj, n) in c.iter_mut().zip(rule.net) {
                *cj += n * x;
            }
        }
        c
    }

    fn rates(&self, xi: &Extents) -> Extents {
        let c = self.concentrations(xi);
        let mut r = [0.0; MAX_REACTIONS];
        for (ri, rule) in r.iter_mut().zip(self.rules) {
            *ri = rule.rate(&c);
        }
        r
    }

    /// `∂rᵣ/∂ξₛ = Σⱼ ∂rᵣ/∂cⱼ νₛⱼ`.
    fn jacobian(&self, xi: &Extents) -> [Extents; MAX_REACTIONS] {
        let c = self.concentrations(xi);
        let mut jac = [[0.0; MAX_REACTIONS]; MAX_REACTIONS];
        for (row, rule) in jac.iter_mut().zip(self.rules) {
            let g = rule.gradient(&c);
            for (entry, other) in row.iter_mut().zip(self.rules) {
                *entry = g.iter().zip(other.net).map(|(a, b)| a * b).sum();
            }
        }
        jac
    }

    /// One step of RODAS3 from `xi` over `h`: the new extents (third order) and the error
    /// estimate (against the embedded second-order solution).
    ///
    /// With `G = I/(γh) − J` (γ = 1/2) and stages `G Kᵢ = f(Yᵢ) + Σⱼ Cᵢⱼ Kⱼ / h`:
    /// `Y₂ = Y₁ = ξ`, `Y₃ = ξ + 2K₁`, `Y₄ = ξ + 2K₁ + K₃`, `C₂₁ = 4`, `C₃₁ = 1`, `C₃₂ = −1`,
    /// `C₄₁ = 1`, `C₄₂ = −1`, `C₄₃ = −8/3`; the step is `ξ + 2K₁ + K₃ + K₄` and its error `K₄`.
    fn rodas3(&self, xi: &Extents, h: f64) -> (Extents, Extents) {
        let m = self.rules.len();
        let jac = self.jacobian(xi);
        let mut g = [[0.0; MAX_REACTIONS]; MAX_REACTIONS];
        for (i, row) in g.iter_mut().enumerate().take(m) {
            for (j, entry) in row.iter_mut().enumerate().take(m) {
                *entry = -jac[i][j];
            }
            row[i] += 2.0 / h;
        }
        let lu = Lu::new(g, m);
        let sum = |terms: &[(f64, &Extents)]| -> Extents {
            std::array::from_fn(|i| terms.iter().map(|(c, v)| c * v[i]).sum())
        };
        let f1 = self.rates(xi);
        let k1 = lu.solve(f1);
        let k2 = lu.solve(sum(&[(1.0, &f1), (4.0 / h, &k1)]));
        let y3 = sum(&[(1.0, xi), (2.0, &k1)]);
        let f3 = self.rates(&y3);
        let k3 = lu.solve(sum(&[(1.0, &f3), (1.0 / h, &k1), (-1.0 / h, &k2)]));
        let y4 = sum(&[(1.0, &y3), (1.0, &k3)]);
        let f4 = self.rates(&y4);
        let k4 = lu.solve(sum(&[
            (1.0, &f4),
            (1.0 / h, &k1),
            (-1.0 / h, &k2),
            (-8.0 / (3.0 * h), &k3),
        ]));
        (sum(&[(1.0, &y4), (1.0, &k4)]), k4)
    }

    /// The largest error in a concentration over what it may be: [`TOLERANCE`] of `scale`.
    fn error_norm(&self, error: &Extents, c: &Concentrations, scale: f64) -> f64 {
        let dc = along(self.rules, error);
        let allowed = TOLERANCE * scale;
        let norm = dc.iter().fold(0.0, |m: f64, d| m.max(d.abs())) / allowed;
        // A sub-step that drives a concentration below zero is too long.
        if c.iter().any(|&cj| cj < -allowed) || norm.is_nan() {
            f64::INFINITY
        } else {
            norm
        }
    }
}

/// An LU factorisation with partial pivoting of the leading `m × m` block.
struct Lu {
    a: [Extents; MAX_REACTIONS],
    pivots: [usize; MAX_REACTIONS],
    m: usize,
}

impl Lu {
    fn new(mut a: [Extents; MAX_REACTIONS], m: usize) -> Self {
        let mut pivots = [0; MAX_REACTIONS];
        for k in 0..m {
            let p = (k..m)
                .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
                .unwrap_or(k);
            pivots[k] = p;
            a.swap(k, p);
            let pivot = a[k][k];
            if pivot == 0.0 {
                continue;
            }
            let (top, bottom) = a.split_at_mut(k + 1);
            let pivot_row = &top[k];
            for row in &mut bottom[..m - k - 1] {
                let f = row[k] / pivot;
                row[k] = f;
                for (x, p) in row[k + 1..m].iter_mut().zip(&pivot_row[k + 1..m]) {
                    *x -= f * p;
                }
            }
        }
        Self { a, pivots, m }
    }

    fn solve(&self, mut b: Extents) -> Extents {
        let (a, m) = (&self.a, self.m);
        for k in 0..m {
            b.swap(k, self.pivots[k]);
            for i in k + 1..m {
                b[i] -= a[i][k] * b[k];
            }
        }
        for k in (0..m).rev() {
            let s: f64 = (k + 1..m).map(|j| a[k][j] * b[j]).sum();
            b[k] = if a[k][k] == 0.0 {
                0.0
            } else {
                (b[k] - s) / a[k][k]
            };
        }
        b
    }
}

#[cfg(test)]
thread_local! {
    /// Sub-steps taken (accepted or not) by [`change`] on this thread.
    static SUBSTEPS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rule(reactants: &[(usize, f64)], products: &[(usize, f64)], k: f64) -> Rule {
        let reaction = Reaction {
            reactants: reactants.to_vec(),
            products: products.to_vec(),
            rate_constant: k,
            orders: None,
        };
        Rule::new(&reaction, MAX_SPECIES).expect("valid")
    }

    fn concentrations(values: &[f64]) -> Concentrations {
        std::array::from_fn(|i| values.get(i).copied().unwrap_or(0.0))
    }

    #[test]
    fn a_fast_neutralisation_takes_few_substeps_and_lands_on_its_rate_law() {
        // acid + base -> salt, k = 1e5 m³/(mol·s), 100 mol/m³ each: k c = 1e7 /s against a
        // 1/60 s step. Equal amounts: c(t) = c₀ / (1 + k c₀ t).
        let rules = [rule(&[(0, 1.0), (1, 1.0)], &[(2, 1.0)], 1e5)];
        for (c0, b0) in [(100.0, 100.0), (100.0, 50.0), (1.0, 100.0)] {
            SUBSTEPS.with(|n| n.set(0));
            let dt = 1.0 / 60.0;
            let dc = change(&rules, &concentrations(&[c0, b0]), dt);
            let taken = SUBSTEPS.with(std::cell::Cell::get);
            assert!(taken < 1000, "{taken}");
            if c0 == b0 {
                let want = c0 / (1.0 + 1e5 * c0 * dt);
                assert!((c0 + dc[0] - want).abs() < 1e-6 * c0, "{dc:?}");
            } else {
                // The scarcer one is used up, to the tolerance.
                let used = c0.min(b0);
                assert!((dc[0] + used).abs() < 1e-6 * c0.max(b0), "{dc:?}");
            }
        }
    }

    #[test]
    fn first_order_decay_follows_its_exponential_at_any_step() {
        let rules = [rule(&[(0, 1.0)], &[(1, 1.0)], 2.0)];
        for steps in [1, 30, 144] {
            let mut c = concentrations(&[5.0]);
            for _ in 0..steps {
                let dc = change(&rules, &c, 1.0 / f64::from(steps));
                c = std::array::from_fn(|i| c[i] + dc[i]);
            }
            let want = 5.0 * (-2.0_f64).exp();
            assert!(
                (c[0] - want).abs() < 1e-6 * want,
                "{steps}: {} {want}",
                c[0]
            );
            assert!((c[0] + c[1] - 5.0).abs() < 1e-14, "conserved");
        }
    }

    #[test]
    fn a_stiff_reaction_is_stable_in_one_long_step() {
        // k c₀ = 1e9 /s against a 1 s step: an explicit method would need 1e9 sub-steps.
        let rules = [rule(&[(0, 1.0), (1, 1.0)], &[(2, 1.0)], 1e9)];
        let dc = change(&rules, &concentrations(&[1.0, 2.0]), 1.0);
        assert!(
            (dc[0] + 1.0).abs() < 1e-6 && (dc[1] + 1.0).abs() < 1e-6,
            "{dc:?}"
        );
        assert!((dc[2] - 1.0).abs() < 1e-6);
    }

    #[test]
    fn lu_solves_a_pivoting_system() {
        let mut a = [[0.0; MAX_REACTIONS]; MAX_REACTIONS];
        a[0] = [0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        a[1] = [3.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let x = Lu::new(a, 2).solve([4.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!((x[1] - 2.0).abs() < 1e-15 && (x[0] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn bad_reactions_are_refused() {
        let r = |reactants: Vec<(usize, f64)>, orders| Reaction {
            reactants,
            products: vec![],
            rate_constant: 1.0,
            orders,
        };
        assert!(matches!(
            Rule::new(&r(vec![], None), 2),
            Err(PourError::BadReaction(_))
        ));
        assert!(matches!(
            Rule::new(&r(vec![(2, 1.0)], None), 2),
            Err(PourError::UnknownSpecies(_))
        ));
        assert!(matches!(
            Rule::new(&r(vec![(0, 1.0), (0, 1.0)], None), 2),
            Err(PourError::BadReaction(_))
        ));
        assert!(matches!(
            Rule::new(&r(vec![(0, 1.0)], Some(vec![(1, 1.0)])), 2),
            Err(PourError::BadReaction(_))
        ));
        assert!(matches!(
            Rule::new(&r(vec![(0, 3.0), (1, 2.0)], None), 2),
            Err(PourError::BadReaction(_))
        ));
        assert!(matches!(
            Rule::new(&r(vec![(0, -1.0)], None), 2),
            Err(PourError::OutOfRange { .. })
        ));
    }
}
