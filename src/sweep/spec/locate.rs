//! Reading a spec or suite file through the one strict loader ([`crate::input::strict`]:
//! syntax, non-finite numbers, unknown keys, serde's types) and locating the plan's own rules
//! at their `file:line:col` in the same text, so that every problem is reported at once.

use std::path::Path;

use serde::de::DeserializeOwned;

use super::SpecError;
use crate::input::strict::{read as read_strict, Located, Problem};

/// A broken rule: the TOML path it is located at, the field as named in the message, the rule.
pub(super) struct Rule {
    path: String,
    field: String,
    rule: String,
}

pub(super) fn rule(path: &str, field: &str, rule: String) -> Rule {
    Rule {
        path: path.into(),
        field: field.into(),
        rule,
    }
}

/// The rules broken in one file, located in its text.
pub(super) fn locate(at: &Located, rules: Vec<Rule>) -> Vec<Problem> {
    rules
        .into_iter()
        .map(|r| at.problem_or_start(&r.path, r.field, r.rule))
        .collect()
}

pub(super) fn read(path: &Path, what: &'static str) -> Result<String, SpecError> {
    crate::input::read_text(path, what).map_err(|e| {
        let file = path.display().to_string();
        SpecError::new(
            &file,
            vec![Problem::unplaced(
                &file,
                "-",
                format!("cannot read the {what}: {}", e.reason()),
            )],
        )
    })
}

/// A spec text read strictly: the value when it could be read (perhaps without its unknown
/// keys, which are then among the problems), the problems, and the located text.
pub(super) fn parse_toml<T: DeserializeOwned>(
    text: &str,
    path: &Path,
) -> (Option<T>, Vec<Problem>, Located) {
    let file = path.display().to_string();
    let r = read_strict::<T>(text, &file, &[]);
    // a value read despite a non-finite number or a type error is not judged further
    let judged = r.only_unknown_keys();
    (r.value.filter(|_| judged), r.problems, r.located)
}
