//! [`Settings`]: the typed values of the options that `option.<name>=<value>` sets (the names,
//! presets and ranges of [`OPTIONS`]).
//!
//! # Design
//! Each option is one field of its own type: a switch is a `bool`, a choice an enum, a number
//! an `f32` (or a count) that any value within the option's documented range sets — not only
//! the presets the UI offers. Text becomes a value once, in [`Settings::set`], which refuses a
//! name that is not an option, a word that is not one of a choice's, and a number that is not
//! finite or lies outside the range, with a message saying what the option takes; nothing
//! changes then. Systems read the fields, so a misspelt option is a compile error, not a
//! silent default. [`Settings::text`] gives a value back in the session syntax (what the state
//! hash and the UI show).

use walkedit_ecs::{StateHash, StateHasher};

use super::commands::{OptionInfo, OptionValue, OPTIONS};

/// How the pointer picks objects (thesis §2.3.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SelectBy {
    /// The first face the ray meets (the default).
    #[default]
    Faces,
    /// The nearest object whose world box the ray enters (faster, and catches thin objects).
    Boxes,
}

/// What a new edit does to the redo list (thesis §3.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RedoMode {
    /// A new edit drops what could be redone (the default).
    #[default]
    Drop,
    /// A new edit is inserted before what could be redone, which stays redoable.
    Insert,
}

/// Why an option setting was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SettingError {
    /// The text is not `<name>=<value>`.
    #[error("{0:?} is not option.<name>=<value>")]
    Form(String),
    /// No option has that name.
    #[error("unknown option {name:?} (options: {known})")]
    Unknown {
        /// The name given.
        name: String,
        /// The options there are, comma separated.
        known: String,
    },
    /// The value is not one the option takes.
    #[error("option {name:?} takes {takes}, not {value:?}")]
    Value {
        /// The option.
        name: &'static str,
        /// What it takes, in words.
        takes: String,
        /// The value given.
        value: String,
    },
}

/// The value of every option (resource); each starts at its default, the first preset of
/// [`OPTIONS`].
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Implicit grouping on (`grouping`).
    pub grouping: bool,
    /// Picking by faces or boxes (`select_by`).
    pub select_by: SelectBy,
    /// Collision checking of drags (`collision`).
    pub collision: bool,
    /// Scaling relocations allowed (`scaling`).
    pub scaling: bool,
    /// What a new edit does to the redo list (`redo`).
    pub redo: RedoMode,
    /// An object keeps one reference (`one_reference`).
    pub one_reference: bool,
    /// Gathering steps per frame (`grouping_steps`).
    pub grouping_steps: usize,
    /// The walking eye height in metres; `None` keeps the initial one (`eye_height`).
    pub eye_height: Option<f32>,
    /// How much of a step up the eye rises per frame, percent (`rise`).
    pub rise: f32,
    /// The fall acceleration, m/s² (`fall_acceleration`).
    pub fall_acceleration: f32,
    /// The landing damping, per second (`landing_damping`).
    pub landing_damping: f32,
    /// A step small enough to climb at once, percent of the eye height (`small_step`).
    pub small_step: f32,
    /// The toe-hold, percent of the walk radius (`toe_hold`).
    pub toe_hold: f32,
    /// The walking avatar collides with walls and objects (`walk_collision`).
    pub walk_collision: bool,
    /// The walking capsule's radius, metres (`capsule_radius`).
    pub capsule_radius: f32,
    /// How high above the feet the capsule begins, metres (`step_over`).
    pub step_over: f32,
    /// The elevator cars' speed, m/s (`elevator_speed`).
    pub elevator_speed: f32,
    /// Pseudo-static simulation of drags (`simulation`).
    pub simulation: bool,
    /// The settling repulsion constant, m³/s² (`repulsion`).
    pub repulsion: f32,
    /// A drawn wall's thickness, metres (`wall_thickness`).
    pub wall_thickness: f32,
    /// A door cut with the door tool: its width, metres (`door_width`).
    pub door_width: f32,
    /// A door cut with the door tool or `structure.door`: its head, metres above the floor
    /// (`door_head`).
    pub door_head: f32,
    /// A window cut with the window tool: its width, metres (`window_width`).
    pub window_width: f32,
    /// A window cut with the window tool or `structure.window`: its sill, metres above the
    /// floor (`window_sill`).
    pub window_sill: f32,
    /// And its head (`window_head`).
    pub window_head: f32,
}

impl Default for Settings {
    fn default() -> Self {
        let mut settings = Self {
            grouping: true,
            select_by: SelectBy::Faces,
            collision: false,
            scaling: false,
            redo: RedoMode::Drop,
            one_reference: true,
            grouping_steps: 16,
            eye_height: None,
            rise: 75.0,
            fall_acceleration: 9.8,
            landing_damping: 4.5,
            small_step: 50.0,
            toe_hold: 20.0,
            walk_collision: true,
            capsule_radius: 0.25,
            step_over: 0.35,
            elevator_speed: 1.5,
            simulation: false,
            repulsion: 1e-7,
            wall_thickness: 0.2,
            door_width: 0.9,
            door_head: 2.1,
            window_width: 1.2,
            window_sill: 0.9,
            window_head: 2.1,
        };
        // The table's first presets are the defaults; setting them keeps the two in step.
        for option in OPTIONS {
            settings
                .set(option.name, option.values[0])
                .expect("every option's first preset is a value it takes");
        }
        settings
    }
}

/// `on` or `off` as a switch.
fn switch(on: bool) -> &'static str {
    if on {
        "on"
    } else {
        "off"
    }
}

/// A number in the session syntax: the shortest text that reads back as the same value.
fn number_text(value: f32) -> String {
    let plain = format!("{value}");
    let exp = format!("{value:e}");
    if exp.len() < plain.len() {
        exp
    } else {
        plain
    }
}

impl Settings {
    /// Sets option `name` to `value` (the text after `=`); refused with a message, changing
    /// nothing, when the option is unknown or does not take the value.
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), SettingError> {
        let info = find_option(name)?;
        let number = match info.accepts(value) {
            Some(OptionValue::Number(n)) => Some(n),
            Some(OptionValue::Word) => None,
            None => {
                return Err(SettingError::Value {
                    name: info.name,
                    takes: info.takes(),
                    value: value.to_owned(),
                })
            }
        };
        let on = value == "on";
        let n = number.unwrap_or(0.0) as f32;
        match info.name {
            "grouping" => self.grouping = on,
            "select_by" => {
                self.select_by = if value == "boxes" {
                    SelectBy::Boxes
                } else {
                    SelectBy::Faces
                }
            }
            "collision" => self.collision = on,
            "scaling" => self.scaling = on,
            "redo" => {
                self.redo = if value == "insert" {
                    RedoMode::Insert
                } else {
                    RedoMode::Drop
                }
            }
            "one_reference" => self.one_reference = on,
            "grouping_steps" => self.grouping_steps = n as usize,
            "eye_height" => self.eye_height = number.map(|h| h as f32),
            "rise" => self.rise = n,
            "fall_acceleration" => self.fall_acceleration = n,
            "landing_damping" => self.landing_damping = n,
            "small_step" => self.small_step = n,
            "toe_hold" => self.toe_hold = n,
            "walk_collision" => self.walk_collision = on,
            "capsule_radius" => self.capsule_radius = n,
            "step_over" => self.step_over = n,
            "elevator_speed" => self.elevator_speed = n,
            "simulation" => self.simulation = on,
            "repulsion" => self.repulsion = n,
            "wall_thickness" => self.wall_thickness = n,
            "door_width" => self.door_width = n,
            "door_head" => self.door_head = n,
            "window_width" => self.window_width = n,
            "window_sill" => self.window_sill = n,
            "window_head" => self.window_head = n,
            other => unreachable!("option {other} is in OPTIONS but has no field"),
        }
        Ok(())
    }

    /// Sets `option.<name>=<value>` from its setting text `name=value`.
    pub fn apply(&mut self, setting: &str) -> Result<(), SettingError> {
        let (name, value) = setting
            .split_once('=')
            .ok_or_else(|| SettingError::Form(format!("option.{setting}")))?;
        self.set(name, value)
    }

    /// The value of option `name` in the session syntax, if it is one.
    #[must_use]
    pub fn text(&self, name: &str) -> Option<String> {
        let text = match name {
            "grouping" => switch(self.grouping).to_owned(),
            "select_by" => match self.select_by {
                SelectBy::Faces => "faces".to_owned(),
                SelectBy::Boxes => "boxes".to_owned(),
            },
            "collision" => switch(self.collision).to_owned(),
            "scaling" => switch(self.scaling).to_owned(),
            "redo" => match self.redo {
                RedoMode::Drop => "drop".to_owned(),
                RedoMode::Insert => "insert".to_owned(),
            },
            "one_reference" => switch(self.one_reference).to_owned(),
            "grouping_steps" => self.grouping_steps.to_string(),
            "eye_height" => self
                .eye_height
                .map_or_else(|| "initial".to_owned(), number_text),
            "rise" => number_text(self.rise),
            "fall_acceleration" => number_text(self.fall_acceleration),
            "landing_damping" => number_text(self.landing_damping),
            "small_step" => number_text(self.small_step),
            "toe_hold" => number_text(self.toe_hold),
            "walk_collision" => switch(self.walk_collision).to_owned(),
            "capsule_radius" => number_text(self.capsule_radius),
            "step_over" => number_text(self.step_over),
            "elevator_speed" => number_text(self.elevator_speed),
            "simulation" => switch(self.simulation).to_owned(),
            "repulsion" => number_text(self.repulsion),
            "wall_thickness" => number_text(self.wall_thickness),
            "door_width" => number_text(self.door_width),
            "door_head" => number_text(self.door_head),
            "window_width" => number_text(self.window_width),
            "window_sill" => number_text(self.window_sill),
            "window_head" => number_text(self.window_head),
            _ => return None,
        };
        Some(text)
    }

    /// Whether option `name` holds `value` (a preset the UI shows): the same word, or the
    /// same number.
    #[must_use]
    pub fn holds(&self, name: &str, value: &str) -> bool {
        let mut other = self.clone();
        other.set(name, value).is_ok() && other.text(name) == self.text(name)
    }
}

/// The option called `name`.
fn find_option(name: &str) -> Result<&'static OptionInfo, SettingError> {
    OPTIONS
        .iter()
        .find(|o| o.name == name)
        .ok_or_else(|| SettingError::Unknown {
            name: name.to_owned(),
            known: OPTIONS
                .iter()
                .map(|o| o.name)
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Checks `option.<name>=<value>` from its setting text `name=value`.
pub fn check_setting(setting: &str) -> Result<(), SettingError> {
    Settings::default().apply(setting)
}

impl StateHash for Settings {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&OPTIONS.len());
        for option in OPTIONS {
            hasher.add(self.text(option.name).unwrap_or_default().as_str());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_first_presets() {
        let settings = Settings::default();
        for option in OPTIONS {
            assert!(
                settings.holds(option.name, option.values[0]),
                "{}: {:?}",
                option.name,
                settings.text(option.name)
            );
        }
        assert!(settings.grouping && !settings.collision);
        assert_eq!(
            settings.grouping_steps,
            crate::grouping::DEFAULT_STEPS_PER_FRAME
        );
        assert_eq!(settings.repulsion, 1e-7);
        assert_eq!(settings.text("repulsion").as_deref(), Some("1e-7"));
        assert_eq!(settings.text("eye_height").as_deref(), Some("initial"));
    }

    #[test]
    fn numbers_take_any_value_in_range_and_refuse_the_rest() {
        let mut settings = Settings::default();
        settings.set("eye_height", "1.63").unwrap();
        assert_eq!(settings.eye_height, Some(1.63));
        assert_eq!(settings.text("eye_height").as_deref(), Some("1.63"));
        settings.set("eye_height", "initial").unwrap();
        assert_eq!(settings.eye_height, None);
        settings.set("grouping_steps", "100").unwrap();
        assert_eq!(settings.grouping_steps, 100);
        settings.apply("repulsion=2.5e-6").unwrap();
        assert_eq!(settings.repulsion, 2.5e-6);
        assert!(settings.holds("repulsion", "0.0000025"));

        let before = settings.clone();
        for (name, value, says) in [
            ("eye_height", "12", "0.3 to 3"),
            ("eye_height", "tall", "initial or a number"),
            ("grouping_steps", "2.5", "a whole number"),
            ("grouping_steps", "0", "1 to 4096"),
            ("rise", "NaN", "0 to 100"),
            ("capsule_radius", "-1", "0.05 to 1"),
            ("grouping", "maybe", "on or off"),
        ] {
            let e = settings.set(name, value).unwrap_err().to_string();
            assert!(e.contains(says), "{name}={value}: {e}");
            assert!(e.contains(name), "{e}");
        }
        assert_eq!(settings, before, "a refused value changes nothing");
        assert!(matches!(
            settings.apply("colour=red"),
            Err(SettingError::Unknown { .. })
        ));
        assert!(matches!(
            settings.apply("grouping"),
            Err(SettingError::Form(_))
        ));
    }
}
