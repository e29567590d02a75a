//! Reading a spec or suite file, its strict parsing (syntax, non-finite numbers, serde's
//! types), and the location of a broken rule at its `file:line:col`.

use std::path::Path;

use super::SpecError;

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

/// `file:line:col` of each TOML path of a parsed text (the file alone when not found).
pub(super) struct Locate<'a> {
    pub(super) file: String,
    pub(super) text: &'a str,
    pub(super) doc: Option<toml_edit::Document<String>>,
}

impl Locate<'_> {
    pub(super) fn at(&self, path: &str) -> String {
        let span = self
            .doc
            .as_ref()
            .and_then(|d| crate::world::span_in(d.as_item(), path));
        match span {
            Some(s) => {
                let (l, c) = crate::world::line_col(self.text, s.start);
                format!("{}:{l}:{c}", self.file)
            }
            None if self.doc.is_some() => format!("{}:1:1", self.file),
            None => self.file.clone(),
        }
    }

    pub(super) fn error(&self, r: Rule) -> SpecError {
        SpecError(format!("{}: {}: {}", self.at(&r.path), r.field, r.rule))
    }
}

pub(super) fn read(path: &Path, what: &'static str) -> Result<String, SpecError> {
    crate::input::read_text(path, what).map_err(|e| {
        SpecError(format!(
            "{}: cannot read the {what}: {}",
            path.display(),
            e.reason()
        ))
    })
}

/// Syntax, non-finite numbers and strict types of a spec text, and the locator of its paths.
pub(super) fn parse_toml<'a, T: serde::de::DeserializeOwned>(
    text: &'a str,
    path: &Path,
) -> Result<(T, Locate<'a>), SpecError> {
    let file = path.display().to_string();
    let at = |off: usize| {
        let (l, c) = crate::world::line_col(text, off);
        format!("{file}:{l}:{c}")
    };
    let doc = toml_edit::Document::parse(text.to_string()).map_err(|e| {
        let off = e.span().map(|s| s.start).unwrap_or(0);
        SpecError(format!(
            "{}: TOML syntax error: {}",
            at(off),
            e.message().trim()
        ))
    })?;
    if let Some((field, span, v)) = crate::world::non_finite(doc.as_item()).first() {
        return Err(SpecError(format!(
            "{}: {field}: must be a finite number (got {v})",
            at(span.start)
        )));
    }
    let spec: T = toml::from_str(text).map_err(|e| {
        let loc = e
            .span()
            .map(|s| at(s.start))
            .unwrap_or_else(|| file.clone());
        SpecError(format!("{loc}: {}", e.message().trim().replace('\n', " ")))
    })?;
    Ok((
        spec,
        Locate {
            file,
            text,
            doc: Some(doc),
        },
    ))
}
