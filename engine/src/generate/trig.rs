//! Sine and cosine from plain arithmetic, so class meshes — and the scene files placed from
//! their bounds — come out bit for bit the same on every platform (the platform's `sinf` may
//! differ in the last bit between C libraries).

use std::f64::consts::FRAC_PI_2;

/// `(sin x, cos x)`: reduced to `[−π/4, π/4]` by quarter turns, then Taylor series in `f64`
/// (error below 1e-16 there), rounded to `f32`.
#[must_use]
pub fn sin_cos(x: f32) -> (f32, f32) {
    let x = f64::from(x);
    let q = (x / FRAC_PI_2).round();
    let r = x - q * FRAC_PI_2;
    let r2 = r * r;
    let mut s = 1.0;
    let mut c = 1.0;
    // Horner form of r − r³/3! + … and 1 − r²/2! + …, to r¹⁹ and r¹⁸.
    for k in (1..=9).rev() {
        let k = f64::from(k);
        s = 1.0 - r2 / ((2.0 * k) * (2.0 * k + 1.0)) * s;
        c = 1.0 - r2 / ((2.0 * k - 1.0) * (2.0 * k)) * c;
    }
    s *= r;
    let (sin, cos) = match (q as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    };
    (sin as f32, cos as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_the_library_to_an_ulp() {
        for i in -2000..=2000 {
            let x = i as f32 * 0.0123;
            let (s, c) = sin_cos(x);
            assert!((s - x.sin()).abs() <= 1.2e-7, "sin {x}: {s} vs {}", x.sin());
            assert!((c - x.cos()).abs() <= 1.2e-7, "cos {x}: {c} vs {}", x.cos());
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(std::f32::consts::FRAC_PI_2).0, 1.0);
    }
}
