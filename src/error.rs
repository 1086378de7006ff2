//! The one error of every input file read by the library: where (the case, the scene, the
//! configuration, the place in a state), which field, what is wrong. Case files, scene files and
//! checkpoints, engine states, audit thresholds and oedometer configurations all report an
//! [`InputError`]; its [`Display`](std::fmt::Display) is the one line the command line prints.

/// Where in its input an [`InputError`] is: the prefix of its message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Place {
    /// The file as a whole (a case file's JSON, its format, its list of cases): no prefix.
    File,
    /// A case of a case file, by id (or by position, `#3`, when the id itself is unusable):
    /// `case ID: `.
    Case(String),
    /// A scene file or a checkpoint, by the scene's name (or `(unnamed)`, `(checkpoint)` before
    /// the name is known): `scene NAME: `.
    Scene(String),
    /// An oedometer configuration, by the preset or the user's file: `oedometer config NAME: `.
    Config(String),
    /// A place said as it is: a state's `body 7`, `contact #12 ...` or `header`, a thresholds
    /// file's `thresholds FILE`: `PLACE: `.
    At(String),
}

/// A problem in an input file: where, which field, what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputError {
    /// Where: the case, the scene, the configuration, the place in a state.
    pub place: Place,
    /// The field path, e.g. `points[3][1]`, `fall.unbalanced`, `(file)`, `(top)`.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl InputError {
    /// The error at `place`, field `field`.
    pub fn new(place: Place, field: impl Into<String>, message: impl Into<String>) -> InputError {
        InputError {
            place,
            field: field.into(),
            message: message.into(),
        }
    }
}

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.place {
            Place::File => {}
            Place::Case(c) => write!(f, "case {c}: ")?,
            Place::Scene(s) => write!(f, "scene {s}: ")?,
            Place::Config(c) => write!(f, "oedometer config {c}: ")?,
            Place::At(a) => write!(f, "{a}: ")?,
        }
        write!(f, "field {}: {}", self.field, self.message)
    }
}

impl std::error::Error for InputError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_place_prefixes_its_message() {
        let e = |place| InputError::new(place, "a.b[1]", "bad").to_string();
        assert_eq!(e(Place::File), "field a.b[1]: bad");
        assert_eq!(e(Place::Case("c1".into())), "case c1: field a.b[1]: bad");
        assert_eq!(e(Place::Scene("s".into())), "scene s: field a.b[1]: bad");
        assert_eq!(
            e(Place::Config("smoke".into())),
            "oedometer config smoke: field a.b[1]: bad"
        );
        assert_eq!(e(Place::At("body 7".into())), "body 7: field a.b[1]: bad");
    }
}
