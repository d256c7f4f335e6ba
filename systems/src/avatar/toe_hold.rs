//! The eye-height ray's error and the toe-hold rule (thesis §4.1): a second ray one fifth of
//! the eye height ahead of the eye keeps a crack in the floor or a balcony's edge from
//! dropping the eye.

/// The eye-height error: the distance found straight down less the set height (negative:
/// the eye is too low; positive: it should fall). `None` when nothing is below.
#[must_use]
pub fn height_error(distance: Option<f32>, eye_height: f32) -> Option<f32> {
    distance.filter(|d| d.is_finite()).map(|d| d - eye_height)
}

/// The error the step uses: the eye's, unless it says fall and the toe-hold ray's says a
/// lesser fall or a rise, then the toe-hold ray's. With nothing under the eye the toe-hold
/// ray's is used if it found a floor.
#[must_use]
pub fn toe_hold_error(eye: Option<f32>, toe: Option<f32>) -> Option<f32> {
    match (eye, toe) {
        (Some(e), Some(t)) if e > 0.0 && t < e => Some(t),
        (None, Some(t)) => Some(t),
        (e, _) => e,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_toe_hold_is_used_only_against_a_fall() {
        // Stable or rising under the eye: the eye's error.
        assert_eq!(toe_hold_error(Some(0.0), Some(2.0)), Some(0.0));
        assert_eq!(toe_hold_error(Some(-0.2), Some(-0.5)), Some(-0.2));
        // A fall under the eye (a crack) and floor ahead: the toe's.
        assert_eq!(toe_hold_error(Some(3.0), Some(0.0)), Some(0.0));
        assert_eq!(toe_hold_error(Some(3.0), Some(-0.1)), Some(-0.1));
        // A fall under the eye and a greater one ahead: the eye's.
        assert_eq!(toe_hold_error(Some(0.2), Some(3.0)), Some(0.2));
        // Nothing under the eye.
        assert_eq!(toe_hold_error(None, Some(0.1)), Some(0.1));
        assert_eq!(toe_hold_error(None, None), None);
        assert_eq!(toe_hold_error(Some(1.0), None), Some(1.0));
    }

    #[test]
    fn the_error_is_the_distance_less_the_height() {
        assert_eq!(height_error(Some(1.6), 1.6), Some(0.0));
        assert!((height_error(Some(1.4), 1.6).unwrap() + 0.2).abs() < 1e-6);
        assert_eq!(height_error(None, 1.6), None);
        assert_eq!(height_error(Some(f32::NAN), 1.6), None);
    }
}
