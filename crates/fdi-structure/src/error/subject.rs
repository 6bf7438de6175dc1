//! [`Subject`]: what a model error is about.

use std::fmt;

/// What a model error is about: a numbered part (`mass 2`, `sensor 1`), a numbered part the
/// file named (`element 3 ('brace')`), a named one (`section 'tube'`), or a quantity or part of
/// the whole model (`the damping ratio`, `mass` as in "the mass matrix").
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Subject {
    /// Kind of part, or the quantity itself when there is no number or name.
    pub kind: &'static str,
    /// The 1-based number, as the user counts.
    pub number: Option<usize>,
    /// The name the model file gave it.
    pub name: Option<String>,
}

impl Subject {
    /// A subject without number or name.
    pub fn new(kind: &'static str) -> Self {
        Self {
            kind,
            number: None,
            name: None,
        }
    }

    /// Part `number` (1-based) of kind `kind`.
    pub fn numbered(kind: &'static str, number: usize) -> Self {
        Self {
            number: Some(number),
            ..Self::new(kind)
        }
    }

    /// The same subject with the name the file gave it, if any.
    pub fn named(self, name: Option<String>) -> Self {
        Self { name, ..self }
    }
}

impl fmt::Display for Subject {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.kind)?;
        if let Some(number) = self.number {
            write!(f, " {number}")?;
        }
        match (&self.name, self.number) {
            (Some(name), Some(_)) => write!(f, " ('{name}')"),
            (Some(name), None) => write!(f, " '{name}'"),
            (None, _) => Ok(()),
        }
    }
}

/// `mass 2 is -1` or `element 1 has stiffness 0`.
pub(super) fn valued(what: &Subject, quantity: &Option<&'static str>, value: &f64) -> String {
    match quantity {
        Some(q) => format!("{what} has {q} {value}"),
        None => format!("{what} is {value}"),
    }
}
