//! The one strict reader of the TOML files a user writes — world files, sweep specs and suite
//! files: TOML syntax, non-finite numbers, unknown keys and serde's types, with every problem
//! reported at once, each located at its `file:line:col` (or in the `--set` override that made
//! it) and carrying its source for miette's rendering. A file's own rules (the world's
//! [`crate::world::validate`], a spec's plan rules) are located through the same `Located`
//! text, so that every file flotilla reads reports its problems the same way.

use std::ops::Range;

use miette::{Diagnostic, NamedSource, SourceSpan};
use serde::de::DeserializeOwned;
use thiserror::Error;
use toml_edit::{Document, DocumentMut, Item, Value};

/// One broken rule, located in the file (`file:line:col: field: rule`), or in the `--set`
/// override that made it (`file (--set key=value): field: rule`).
#[derive(Debug, Clone, Error, Diagnostic)]
#[error("{}: {field}: {rule}", self.location())]
pub struct Problem {
    /// The file's path, or `file (--set key=value)` for a problem an override made.
    pub file: String,
    /// 1-based line of the offending value; 0 when the problem has no place in the file.
    pub line: usize,
    /// 1-based column of the offending value; 0 when the problem has no place in the file.
    pub col: usize,
    /// Dotted path of the offending field (`vehicles[0].cable.length`), or `-` for syntax.
    pub field: String,
    /// The rule the value breaks, in words.
    pub rule: String,
    #[source_code]
    src: NamedSource<String>,
    #[label("{rule}")]
    span: Option<SourceSpan>,
}

impl Problem {
    /// A problem with no place in a text (the file cannot be read, an override cannot be
    /// applied).
    pub fn unplaced(file: &str, field: &str, rule: String) -> Problem {
        Problem {
            file: file.to_string(),
            line: 0,
            col: 0,
            field: field.to_string(),
            rule,
            src: NamedSource::new(file, String::new()),
            span: None,
        }
    }

    /// `file:line:col`, or the file alone when the problem has no place in it.
    pub fn location(&self) -> String {
        if self.line == 0 {
            self.file.clone()
        } else {
            format!("{}:{}:{}", self.file, self.line, self.col)
        }
    }
}

/// A text as read: its file name, the span of every item (by dotted path) and the `--set`
/// overrides applied to it; locates a rule broken at a path.
pub(crate) struct Located {
    pub(crate) file: String,
    pub(crate) text: String,
    spans: Vec<(String, Range<usize>)>,
    /// The `--set` overrides applied to the file's text: the key each reaches (a `*` segment
    /// reaches any one) and the override as written, for messages.
    overrides: Vec<(String, String)>,
    src: NamedSource<String>,
}

impl Located {
    fn new(
        file: &str,
        text: &str,
        spans: Vec<(String, Range<usize>)>,
        overrides: &[(String, String)],
    ) -> Self {
        Located {
            file: file.to_string(),
            text: text.to_string(),
            spans,
            overrides: overrides.to_vec(),
            src: NamedSource::new(file, text.to_string()),
        }
    }

    /// A file with no text to point into (a world built in code, a spec kept in a manifest).
    pub(crate) fn unread(file: &str) -> Self {
        Located::new(file, "", Vec::new(), &[])
    }

    /// The rule broken at the dotted `path`, named `field` in the message: located at the
    /// path's value (or its nearest ancestor in the file), or in the override that set it.
    pub(crate) fn problem(&self, path: &str, field: String, rule: String) -> Problem {
        if let Some(o) = override_of(&self.overrides, path) {
            return Problem::unplaced(&format!("{} (--set {o})", self.file), &field, rule);
        }
        self.problem_spanned(field, rule, span_of(&self.spans, path))
    }

    /// [`Located::problem`], but anchored at the file's start (`file:1:1`) when the path is
    /// not in a text there is (a table a spec lacks), like [`Located::at`].
    #[cfg_attr(not(feature = "harness"), allow(dead_code))]
    pub(crate) fn problem_or_start(&self, path: &str, field: String, rule: String) -> Problem {
        let p = self.problem(path, field, rule);
        if p.line == 0 && !self.text.is_empty() && override_of(&self.overrides, path).is_none() {
            let (field, rule) = (p.field, p.rule);
            return self.problem_spanned(field, rule, Some(0..0));
        }
        p
    }

    /// A problem at the key of `path` (its first span: a key's comes before its value's), or
    /// in the override that set it.
    fn problem_at_key(&self, path: &str, rule: String) -> Problem {
        match self.spans.iter().find(|(q, _)| q == path) {
            Some((_, s)) if override_of(&self.overrides, path).is_none() => {
                self.problem_spanned(path.to_string(), rule, Some(s.clone()))
            }
            _ => self.problem(path, path.to_string(), rule),
        }
    }

    /// A problem at a value's own span, or in the override that set it.
    fn problem_spanned_or_set(&self, path: &str, rule: String, span: Range<usize>) -> Problem {
        match override_of(&self.overrides, path) {
            Some(_) => self.problem(path, path.to_string(), rule),
            None => self.problem_spanned(path.to_string(), rule, Some(span)),
        }
    }

    fn problem_spanned(&self, field: String, rule: String, span: Option<Range<usize>>) -> Problem {
        let text = self.text.as_str();
        let (line, col) = span
            .as_ref()
            .map(|s| line_col(text, s.start))
            .unwrap_or((0, 0));
        Problem {
            file: self.file.clone(),
            line,
            col,
            field,
            rule,
            src: self.src.clone(),
            span: span
                .map(|s| SourceSpan::from(s.start..s.end.max(s.start + 1).min(text.len().max(1)))),
        }
    }

    /// `file:line:col` of a dotted path (of its nearest ancestor present), `file:1:1` when
    /// the text has neither, the file alone when there is no text.
    #[cfg_attr(not(feature = "harness"), allow(dead_code))]
    pub(crate) fn at(&self, path: &str) -> String {
        match span_of(&self.spans, path) {
            Some(s) => {
                let (l, c) = line_col(&self.text, s.start);
                format!("{}:{l}:{c}", self.file)
            }
            None if !self.text.is_empty() => format!("{}:1:1", self.file),
            None => self.file.clone(),
        }
    }
}

/// A text read strictly into a `T`: the value when serde could read it (perhaps after
/// dropping unknown keys), every problem found, and the located text for the file's own rules.
pub(crate) struct Strict<T> {
    pub(crate) value: Option<T>,
    pub(crate) problems: Vec<Problem>,
    pub(crate) located: Located,
}

impl<T> Strict<T> {
    /// Whether every problem is an unknown key, so that the value (read without them) can
    /// still be judged by the file's own rules.
    pub(crate) fn only_unknown_keys(&self) -> bool {
        self.problems
            .iter()
            .all(|p| p.rule.starts_with("unknown field"))
    }
}

/// Most unknown keys reported (and dropped, to read on) from one file.
const UNKNOWN_KEYS_MAX: usize = 64;

/// Reads `text` (the file `file` after the `--set` `overrides`: each the key it reaches and the
/// override as written) into a `T`: syntax, every non-finite number, every unknown key, then
/// serde's first type error.
pub(crate) fn read<T: DeserializeOwned>(
    text: &str,
    file: &str,
    overrides: &[(String, String)],
) -> Strict<T> {
    let doc = match Document::parse(text.to_string()) {
        Ok(d) => d,
        Err(e) => {
            let located = Located::new(file, text, Vec::new(), overrides);
            let rule = format!("TOML syntax error: {}", e.message().trim());
            return Strict {
                value: None,
                problems: vec![located.problem_spanned("-".into(), rule, e.span())],
                located,
            };
        }
    };
    let located = Located::new(file, text, walk(doc.as_item()), overrides);

    let mut problems = Vec::new();
    for (path, span, v) in non_finite(doc.as_item()) {
        let rule = format!("must be a finite number (got {v})");
        problems.push(located.problem_spanned_or_set(&path, rule, span));
    }

    // serde stops at the first error: an unknown key is reported, dropped, and the text read
    // again, so every typo is reported at once and the rules still judge the rest
    let mut work: DocumentMut = text.parse().expect("parsed above");
    let mut value = None;
    for _ in 0..=UNKNOWN_KEYS_MAX {
        let current = work.to_string();
        let e = match toml::from_str::<T>(&current) {
            Ok(v) => {
                value = Some(v);
                break;
            }
            Err(e) => e,
        };
        let rule = e.message().trim().replace('\n', " ");
        let here = Document::parse(current.clone()).map(|d| walk(d.as_item()));
        let field = e
            .span()
            .zip(here.as_ref().ok())
            .and_then(|(s, sp)| path_at(sp, s.start))
            .or_else(|| {
                // an unknown key at the top level: name the key itself
                let k = rule.strip_prefix("unknown field `")?.split('`').next()?;
                Some(k.to_string())
            })
            .unwrap_or_else(|| "(top level)".into());
        // a non-finite number the type rejected is already reported above
        if !problems.iter().any(|p| p.field == field) {
            problems.push(if rule.starts_with("unknown field") {
                // the key itself is what is wrong, not its value
                located.problem_at_key(&field, rule.clone())
            } else {
                located.problem(&field, field.clone(), rule.clone())
            });
        }
        if !(rule.starts_with("unknown field") && remove(&mut work, &field)) {
            break;
        }
    }
    Strict {
        value,
        problems,
        located,
    }
}

/// The last `--set` override whose key reaches the field, a table holding it, or a key inside
/// it (`vehicles.0.mass` or `vehicles.*.mass` for `vehicles[0].mass`); the override as written.
fn override_of<'a>(overrides: &'a [(String, String)], field: &str) -> Option<&'a str> {
    overrides
        .iter()
        .rev()
        .find_map(|(reach, shown)| reaches(field, reach).then_some(shown.as_str()))
}

/// Whether a field (`vehicles[3].cable`) and a dotted key (`vehicles.*.cable.length`) lie one
/// within the other, segment by segment, a `*` in the key matching any one segment.
pub(crate) fn reaches(field: &str, key: &str) -> bool {
    let f = field.replace('[', ".").replace(']', "");
    f.split('.')
        .zip(key.split('.'))
        .all(|(a, k)| k == "*" || a == k)
}

/// Removes the item at a dotted path (`vehicles[0].cable.lenght`) from the document; false
/// when there is none.
fn remove(doc: &mut DocumentMut, path: &str) -> bool {
    let segs: Vec<String> = path
        .replace('[', ".")
        .replace(']', "")
        .split('.')
        .map(str::to_string)
        .collect();
    let Some((last, parents)) = segs.split_last() else {
        return false;
    };
    let mut item: &mut Item = doc.as_item_mut();
    for seg in parents {
        let next = match seg.parse::<usize>() {
            Ok(i) => item.get_mut(i),
            Err(_) => item.get_mut(seg.as_str()),
        };
        match next {
            Some(n) => item = n,
            None => return false,
        }
    }
    item.as_table_like_mut()
        .and_then(|t| t.remove(last))
        .is_some()
}

/// 1-based (line, column) of a byte offset.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = offset - before.rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
    (line, col)
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// One node of a TOML document met by [`visit`].
enum Node<'a> {
    /// A table (its header or inline span).
    Table(Option<Range<usize>>),
    /// A key of a table.
    Key(Option<Range<usize>>),
    /// A value (arrays and inline tables are entered too).
    Value(&'a Value),
}

/// Visits every table, key and value of `item` with its dotted path (`vehicles[0].cable`),
/// a key before its value.
fn visit<'a>(item: &'a Item, path: &str, f: &mut dyn FnMut(&str, Node<'a>)) {
    match item {
        Item::None => {}
        Item::Value(v) => visit_value(v, path, f),
        Item::Table(t) => visit_table(t, path, f),
        Item::ArrayOfTables(a) => {
            for (i, t) in a.iter().enumerate() {
                visit_table(t, &format!("{path}[{i}]"), f);
            }
        }
    }
}

fn visit_table<'a>(t: &'a toml_edit::Table, path: &str, f: &mut dyn FnMut(&str, Node<'a>)) {
    f(path, Node::Table(t.span()));
    for (k, it) in t.iter() {
        let p = join(path, k);
        f(
            &p,
            Node::Key(t.get_key_value(k).and_then(|(key, _)| key.span())),
        );
        visit(it, &p, f);
    }
}

fn visit_value<'a>(v: &'a Value, path: &str, f: &mut dyn FnMut(&str, Node<'a>)) {
    f(path, Node::Value(v));
    match v {
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                visit_value(x, &format!("{path}[{i}]"), f);
            }
        }
        Value::InlineTable(t) => {
            for (k, x) in t.iter() {
                visit_value(x, &join(path, k), f);
            }
        }
        _ => {}
    }
}

/// Every item's dotted path and span.
fn walk(item: &Item) -> Vec<(String, Range<usize>)> {
    let mut out = Vec::new();
    visit(item, "", &mut |p, node| {
        let span = match node {
            Node::Table(s) | Node::Key(s) => s,
            Node::Value(v) => v.span(),
        };
        if let Some(s) = span {
            out.push((p.to_string(), s));
        }
    });
    out
}

/// Every `nan`/`inf` float in the document, with its path and span.
fn non_finite(item: &Item) -> Vec<(String, Range<usize>, f64)> {
    let mut out = Vec::new();
    visit(item, "", &mut |p, node| {
        if let Node::Value(Value::Float(f)) = node {
            if !f.value().is_finite() {
                out.push((p.to_string(), f.span().unwrap_or(0..0), *f.value()));
            }
        }
    });
    out
}

/// The innermost item whose span contains `pos`.
fn path_at(spans: &[(String, Range<usize>)], pos: usize) -> Option<String> {
    spans
        .iter()
        .filter(|(p, s)| !p.is_empty() && s.start <= pos && pos < s.end.max(s.start + 1))
        .min_by_key(|(p, s)| (s.end - s.start, std::cmp::Reverse(p.len())))
        .map(|(p, _)| p.clone())
}

/// The span of a path, or of its nearest ancestor present in the file.
fn span_of(spans: &[(String, Range<usize>)], path: &str) -> Option<Range<usize>> {
    let mut p = path.to_string();
    loop {
        // prefer the value span (pushed last for a key) over the key span
        if let Some((_, s)) = spans.iter().rev().find(|(q, _)| *q == p) {
            return Some(s.clone());
        }
        let cut = p.rfind(['.', '['])?;
        p.truncate(cut);
        if p.is_empty() {
            return None;
        }
    }
}
