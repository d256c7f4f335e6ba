//! [`Warnings`]: what checks found wrong with the furnishing (an object standing in a door's
//! clear way, …), for the editor to show and the state document to list (DESIGN §13,
//! `warnings`).
//!
//! Each check (a plug-in's system) owns its warnings under its own name and replaces them
//! whole when it recomputes ([`Warnings::replace`]); the list is kept sorted by object, then
//! message, then check, so it reads the same on every run whatever order the checks ran in.

/// One warning: the object it is about and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Warning {
    /// The object's instance name.
    pub object: String,
    /// What is wrong, in words (`stands in the clear way of door ground.door0`).
    pub message: String,
    /// The name of the check that found it.
    pub check: &'static str,
}

/// Every check's warnings, sorted (resource).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Warnings(Vec<Warning>);

impl Warnings {
    /// Replaces the warnings of `check` with `found` (each `(object, message)`), keeping the
    /// list sorted and without repeats.
    pub fn replace(&mut self, check: &'static str, found: Vec<(String, String)>) {
        self.0.retain(|w| w.check != check);
        self.0
            .extend(found.into_iter().map(|(object, message)| Warning {
                object,
                message,
                check,
            }));
        self.0.sort();
        self.0.dedup();
    }

    /// The warnings, sorted by object, message, check.
    #[must_use]
    pub fn all(&self) -> &[Warning] {
        &self.0
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// How many there are.
    #[must_use]
    pub fn len(&self) -> usize {
        self.0.len()
    }
}

#[cfg(test)]
mod tests {
    use super::Warnings;

    fn found(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
        pairs
            .iter()
            .map(|(o, m)| ((*o).to_owned(), (*m).to_owned()))
            .collect()
    }

    #[test]
    fn each_check_replaces_its_own_and_the_list_stays_sorted() {
        let mut warnings = Warnings::default();
        warnings.replace("b", found(&[("zed", "x"), ("amy", "y"), ("amy", "y")]));
        warnings.replace("a", found(&[("kim", "z")]));
        let objects: Vec<&str> = warnings.all().iter().map(|w| w.object.as_str()).collect();
        assert_eq!(objects, ["amy", "kim", "zed"]);
        warnings.replace("b", Vec::new());
        assert_eq!(warnings.len(), 1);
        assert_eq!(warnings.all()[0].check, "a");
        warnings.replace("a", Vec::new());
        assert!(warnings.is_empty());
    }
}
