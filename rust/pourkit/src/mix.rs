//! Mixing liquids: volumes add, colours mix in linear RGBA weighted by volume.

use glam::Vec4;

/// `volume` of `color` with `added` of `added_color` poured in: the total volume and its colour.
pub(crate) fn mix(volume: f64, color: Vec4, added: f64, added_color: Vec4) -> (f64, Vec4) {
    let total = volume + added;
    if total > 0.0 {
        (total, color.lerp(added_color, (added / total) as f32))
    } else {
        (total, color)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_volumes_mix_halfway_and_nothing_keeps_the_colour() {
        let (v, c) = mix(1.0, Vec4::X, 1.0, Vec4::Y);
        assert_eq!(v, 2.0);
        assert!((c - Vec4::new(0.5, 0.5, 0.0, 0.0)).length() < 1e-7);
        assert_eq!(mix(0.0, Vec4::X, 0.0, Vec4::Y), (0.0, Vec4::X));
    }
}
