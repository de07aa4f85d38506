//! Outflow over the lip: a sharp-crested weir over the submerged part of the rim.
//!
//! For a sharp-crested (Poleni) weir the discharge per unit crest length under a head `H` is
//! `q = C_d · (2/3) · √(2g) · H^{3/2}`; over a rim whose head varies along it,
//! `Q = C_d · (2/3) · √(2g) · ∫ H(s)^{3/2} ds` over the submerged part. `C_d = 0.62` is the
//! textbook coefficient of a sharp-crested weir (Rehbock's 0.611 + 0.08 H/P for a deep
//! approach, rounded; Henderson, *Open Channel Flow*, 1966, §6.6). The water leaves at about
//! critical depth `2H/3`, so its mean speed is `Q / ∫ (2/3) H ds`.

use glam::Vec3;

/// Discharge coefficient of a sharp-crested weir.
pub const WEIR_COEFFICIENT: f64 = 0.62;

/// The flow over a rim at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Weir {
    /// Discharge, m³/s.
    pub rate: f64,
    /// Mean speed of the sheet leaving the lip, m/s.
    pub speed: f64,
    /// Where it leaves: the rim point under the deepest head, world frame, m.
    pub lip: Vec3,
    /// Length of rim under the surface, m.
    pub crest_length: f64,
}

/// The weir flow over the closed `rim`: each rim point (world position, in order) with the head
/// of the free surface above it, m (negative below it; the head varies linearly along each
/// edge), with gravity `g` (m/s², positive). A level surface at world height `L` has heads
/// `L − y`; a sloshing or swirling one has its own. `None` when no rim point is under the
/// surface. The rim is an iterator (walked twice), so a pouring container need not collect
/// its rim into new buffers every step.
pub(crate) fn weir(rim: impl Iterator<Item = (Vec3, f64)> + Clone, g: f64) -> Option<Weir> {
    let (mut flux, mut depth, mut length) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut lip: Option<(f64, Vec3)> = None;
    let next = rim.clone().cycle().skip(1);
    for ((a, ha), (b, hb)) in rim.zip(next) {
        if ha > lip.map_or(0.0, |(h, _)| h) {
            lip = Some((ha, a));
        }
        let edge = f64::from(a.distance(b));
        let (f, d, l) = edge_integrals(ha, hb, edge);
        flux += f;
        depth += d;
        length += l;
    }
    let (_, lip) = lip?;
    if flux <= 0.0 || depth <= 0.0 {
        return None;
    }
    let rate = WEIR_COEFFICIENT * (2.0 / 3.0) * (2.0 * g).sqrt() * flux;
    Some(Weir {
        rate,
        speed: rate / ((2.0 / 3.0) * depth),
        lip,
        crest_length: length,
    })
}

/// `(∫ H^{3/2} ds, ∫ H ds, submerged length)` along one straight rim edge of length `edge`
/// whose head varies linearly from `ha` to `hb`, over the part where the head is positive.
/// Exact for the linear head (powers by `sqrt` only, so portable bit for bit).
fn edge_integrals(ha: f64, hb: f64, edge: f64) -> (f64, f64, f64) {
    let p32 = |h: f64| h * h.sqrt();
    let p52 = |h: f64| h * h * h.sqrt();
    match (ha > 0.0, hb > 0.0) {
        (false, false) => (0.0, 0.0, 0.0),
        (true, true) => {
            let flux = if (hb - ha).abs() <= 1e-9 * ha.max(hb) {
                edge * p32(0.5 * (ha + hb))
            } else {
                edge * 0.4 * (p52(hb) - p52(ha)) / (hb - ha)
            };
            (flux, edge * 0.5 * (ha + hb), edge)
        }
        (wet_a, _) => {
            let (wet, dry) = if wet_a { (ha, hb) } else { (hb, ha) };
            let part = edge * wet / (wet - dry);
            (part * 0.4 * p32(wet), part * 0.5 * wet, part)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rim under a level surface at world height `level`: each point with its head.
    fn under(rim: &[Vec3], level: f64) -> impl Iterator<Item = (Vec3, f64)> + Clone + '_ {
        rim.iter().map(move |&p| (p, level - f64::from(p.y)))
    }

    #[test]
    fn level_straight_crest_gives_the_textbook_weir() {
        // A 0.1 m crest at height 0 under a 5 mm head, between steep sides 1 m high: the crest
        // gives Q = C (2/3) √(2g) b H^1.5; each side adds a wetted triangle, (2/5) (H/slope) H^1.5.
        let (b, h) = (0.1_f64, 0.005_f64);
        let rim = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.1, 0.0, 0.0),
            Vec3::new(0.1, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let w = weir(under(&rim, h), 9.81).expect("submerged");
        let sides = 2.0 * 0.4 * h;
        let want = 0.62 * (2.0 / 3.0) * (2.0 * 9.81_f64).sqrt() * (b + sides) * h.powf(1.5);
        assert!((w.rate / want - 1.0).abs() < 1e-6, "{} vs {want}", w.rate);
        assert!((w.crest_length - (b + 2.0 * h)).abs() < 1e-6);
        let depth = (2.0 / 3.0) * (b * h + 2.0 * 0.5 * h * h);
        assert!((w.speed / (w.rate / depth) - 1.0).abs() < 1e-6);
        assert!(
            w.speed > 0.6 * (2.0 * 9.81 * h).sqrt() && w.speed < 0.62 * (2.0 * 9.81 * h).sqrt()
        );
    }

    #[test]
    fn a_sloping_edge_integrates_the_varying_head_exactly() {
        // Head from 0 to H over length L: ∫ (H s/L)^1.5 ds = (2/5) L H^1.5.
        let (f, d, l) = edge_integrals(0.0, 0.01, 0.2);
        assert!((f - 0.4 * 0.2 * 0.01_f64.powf(1.5)).abs() < 1e-15);
        assert!((d - 0.5 * 0.2 * 0.01).abs() < 1e-15);
        assert!((l - 0.2).abs() < 1e-15);
        // Half submerged: the dry half adds nothing.
        let (f2, _, l2) = edge_integrals(-0.01, 0.01, 0.4);
        assert!((f2 - f).abs() < 1e-15 && (l2 - 0.2).abs() < 1e-15);
    }

    #[test]
    fn a_rim_above_the_surface_has_no_flow() {
        let rim = [
            Vec3::new(0.0, 0.1, 0.0),
            Vec3::new(0.1, 0.1, 0.0),
            Vec3::new(0.0, 0.1, 0.1),
        ];
        assert!(weir(under(&rim, 0.05), 9.81).is_none());
    }
}
