//! [`ElevatorCar`]: an elevator car's state (thesis §4.1: "taking an elevator or moving lift
//! is also handled by this process; the observer rises or falls with the floor").
//!
//! A car stands at one of its stops or moves towards its target stop at a constant speed; it
//! arrives exactly (no overshoot) and stays there until given another target.

/// One elevator car: where its floor is, where it is going and how fast.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElevatorCar {
    /// The height of the car's floor, metres.
    pub height: f32,
    /// The index of the stop it is going to (or standing at).
    pub target: usize,
    /// Its speed, metres per second.
    pub speed: f32,
}

impl ElevatorCar {
    /// A car standing at stop `stop` of `stops` (the lowest when there is no such stop).
    #[must_use]
    pub fn at_stop(stops: &[f32], stop: usize, speed: f32) -> Self {
        let target = if stop < stops.len() { stop } else { 0 };
        Self {
            height: stops.get(target).copied().unwrap_or(0.0),
            target,
            speed,
        }
    }

    /// Whether the car stands at its target stop.
    #[must_use]
    pub fn arrived(&self, stops: &[f32]) -> bool {
        stops.get(self.target).is_none_or(|&z| z == self.height)
    }

    /// The stop nearest the car's floor (0 without stops).
    #[must_use]
    pub fn nearest_stop(&self, stops: &[f32]) -> usize {
        let mut best = 0;
        for (i, z) in stops.iter().enumerate() {
            if (z - self.height).abs() < (stops[best] - self.height).abs() {
                best = i;
            }
        }
        best
    }

    /// The stop after the nearest one, going round to the lowest after the highest.
    #[must_use]
    pub fn next_stop(&self, stops: &[f32]) -> usize {
        if stops.is_empty() {
            return 0;
        }
        (self.nearest_stop(stops) + 1) % stops.len()
    }

    /// Sends the car to stop `stop`; false (nothing changes) when there is no such stop.
    pub fn call(&mut self, stops: &[f32], stop: usize) -> bool {
        if stop >= stops.len() {
            return false;
        }
        self.target = stop;
        true
    }

    /// Moves the car for `dt` seconds towards its target; returns how far its floor moved
    /// (positive up).
    pub fn step(&mut self, stops: &[f32], dt: f32) -> f32 {
        let Some(&goal) = stops.get(self.target) else {
            return 0.0;
        };
        let reach = (self.speed * dt).max(0.0);
        if !reach.is_finite() || !goal.is_finite() {
            return 0.0;
        }
        let before = self.height;
        let gap = goal - self.height;
        self.height = if gap.abs() <= reach {
            goal
        } else {
            self.height + reach.copysign(gap)
        };
        self.height - before
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_car_moves_at_its_speed_and_stops_at_the_stop() {
        let stops = [0.0, 3.0];
        let mut car = ElevatorCar::at_stop(&stops, 0, 2.0);
        assert!(car.arrived(&stops));
        assert_eq!(car.next_stop(&stops), 1);
        assert!(car.call(&stops, 1));
        assert!(!car.call(&stops, 2), "no third stop");
        let mut heights = Vec::new();
        for _ in 0..200 {
            car.step(&stops, 1.0 / 64.0);
            heights.push(car.height);
        }
        assert!(heights.windows(2).all(|w| w[1] >= w[0]), "never goes back");
        assert!((heights[31] - 1.0).abs() < 1e-4, "2 m/s: {}", heights[31]);
        assert_eq!(car.height, 3.0, "arrives exactly");
        assert!(car.arrived(&stops));
        assert_eq!(car.next_stop(&stops), 0, "round to the lowest");
        assert_eq!(car.step(&stops, 1.0), 0.0, "stays");
    }

    #[test]
    fn a_car_without_stops_stays() {
        let mut car = ElevatorCar::at_stop(&[], 3, 1.0);
        assert_eq!(car.height, 0.0);
        assert_eq!(car.step(&[], 1.0), 0.0);
        assert_eq!(car.next_stop(&[]), 0);
        assert!(car.arrived(&[]));
    }
}
