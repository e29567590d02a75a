//! Reading a world file: TOML syntax, strict serde types and a scan for non-finite numbers. The
//! world keeps its source text and the span of every field, so that [`super::Model::compile`]
//! (the semantic rules) reports file, line, column, field and rule too (miette spans).
//! `--set` overrides are applied to the TOML document before any of this, so they get exactly
//! the same checks as the file.

use std::ops::Range;
use std::path::Path;
use std::sync::Arc;

use miette::{Diagnostic, NamedSource, SourceSpan};
use thiserror::Error;
use toml_edit::{Document, DocumentMut, Item, Value};

use super::World;

/// The text a world was read from and the span of every field in it; shared by the clones of
/// the world. Not part of the world's value: two worlds compare equal whatever their source.
#[derive(Clone, Default)]
pub struct Source(Option<Arc<SourceText>>);

struct SourceText {
    file: String,
    text: String,
    spans: Vec<(String, Range<usize>)>,
    /// The `--set` overrides applied to the file's text.
    overrides: Vec<String>,
}

impl PartialEq for Source {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            Some(s) => write!(f, "Source({})", s.file),
            None => f.write_str("Source(none)"),
        }
    }
}

impl Source {
    /// The file name the world was read from (`<world>` for one built in code).
    pub fn file(&self) -> &str {
        self.0.as_ref().map_or("<world>", |s| s.file.as_str())
    }

    /// The broken rules as an error located in the source (no position for a world built in
    /// code, or for a field the file does not contain).
    pub fn error(&self, rules: Vec<(String, String)>) -> WorldError {
        let file = self.file();
        let (text, spans, overrides) = match &self.0 {
            Some(s) => (s.text.as_str(), s.spans.as_slice(), s.overrides.as_slice()),
            None => ("", &[][..], &[][..]),
        };
        let at = Locator {
            text,
            file,
            src: NamedSource::new(file, text.to_string()),
            overrides,
        };
        WorldError {
            file: file.to_string(),
            problems: rules
                .into_iter()
                .map(|(path, rule)| {
                    let span = span_of(spans, &path);
                    at.problem(path, rule, span)
                })
                .collect(),
        }
    }
}

/// Turns a rule broken at a field into a [`Problem`] located in the text, or in the override
/// that set the field (the overridden text's lines need not be the file's).
struct Locator<'a> {
    text: &'a str,
    file: &'a str,
    src: NamedSource<String>,
    overrides: &'a [String],
}

impl Locator<'_> {
    fn problem(&self, field: String, rule: String, span: Option<Range<usize>>) -> Problem {
        if let Some(o) = override_of(self.overrides, &field) {
            return Problem {
                file: format!("{} (--set {o})", self.file),
                line: 0,
                col: 0,
                field,
                rule,
                src: NamedSource::new(self.file, String::new()),
                span: None,
            };
        }
        let text = self.text;
        let (line, col) = span
            .as_ref()
            .map(|s| line_col(text, s.start))
            .unwrap_or((0, 0));
        Problem {
            file: self.file.to_string(),
            line,
            col,
            field,
            rule,
            src: self.src.clone(),
            span: span
                .map(|s| SourceSpan::from(s.start..s.end.max(s.start + 1).min(text.len().max(1)))),
        }
    }
}

/// The last `--set` override whose key is the field, a table holding it, or a key inside it
/// (`vehicles.0.mass` for `vehicles[0].mass`).
fn override_of<'a>(overrides: &'a [String], field: &str) -> Option<&'a str> {
    let f = field.replace('[', ".").replace(']', "");
    let within = |a: &str, b: &str| a == b || a.starts_with(&format!("{b}."));
    overrides.iter().rev().map(String::as_str).find(|o| {
        let key = o.split_once('=').map_or(*o, |(k, _)| k).trim();
        within(&f, key) || within(key, &f)
    })
}

/// One broken rule, located in the file (`file:line:col: field: rule`), or in the `--set`
/// override that made it (`file (--set key=value): field: rule`).
#[derive(Debug, Error, Diagnostic)]
#[error("{}: {field}: {rule}", self.location())]
pub struct Problem {
    /// The world file's path, or `file (--set key=value)` for a problem an override made.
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
    fn location(&self) -> String {
        if self.line == 0 {
            self.file.clone()
        } else {
            format!("{}:{}:{}", self.file, self.line, self.col)
        }
    }
}

/// All the problems of one world file.
#[derive(Debug, Error, Diagnostic)]
#[error("{file}: {} problem(s) in the world file", problems.len())]
#[diagnostic(code(flotilla::bad_world))]
pub struct WorldError {
    /// The world file's path.
    pub file: String,
    /// Every broken rule, in file order.
    #[related]
    pub problems: Vec<Problem>,
}

impl WorldError {
    fn single(file: &str, field: &str, rule: String) -> Self {
        WorldError {
            file: file.to_string(),
            problems: vec![Problem {
                file: file.to_string(),
                line: 0,
                col: 0,
                field: field.to_string(),
                rule,
                src: NamedSource::new(file, String::new()),
                span: None,
            }],
        }
    }
}

/// Reads, overrides (`key.path=value`) and parses a world file: syntax, types and finite
/// numbers. The semantic rules are [`super::Model::compile`]'s.
///
/// ```
/// use flotilla::control::registry::Registry;
/// use flotilla::world::{load_world, Model};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
/// let w = load_world(path.as_ref(), &["load.mass=0.3".into()])?;
/// assert_eq!(w.load.mass, 0.3);
/// // a broken rule names the file (or the override), the field and the rule
/// let w = load_world(path.as_ref(), &["simulation.dt=-1.0".into()])?;
/// let e = Model::compile(&w, &Registry::builtin()).unwrap_err();
/// assert_eq!(e.problems[0].field, "simulation.dt");
/// assert!(e.problems[0].to_string().contains("(--set simulation.dt=-1.0)"));
/// // so does a file that is not a world file at all, before it is read
/// let e = load_world("/dev/zero".as_ref(), &[]).unwrap_err();
/// assert!(e.problems[0].rule.contains("not a regular file"));
/// # Ok::<(), flotilla::world::WorldError>(())
/// ```
pub fn load_world(path: &Path, overrides: &[String]) -> Result<World, WorldError> {
    let file = path.display().to_string();
    let text = crate::input::read_text(path, "world file").map_err(|e| {
        WorldError::single(&file, "-", format!("cannot read the file: {}", e.reason()))
    })?;
    let text = if overrides.is_empty() {
        text
    } else {
        let mut doc: DocumentMut = match text.parse() {
            Ok(d) => d,
            Err(_) => return load_str(&text, &file), // report the syntax error itself
        };
        for o in overrides {
            apply_override(&mut doc, o).map_err(|rule| {
                let key = o.split_once('=').map_or(o.as_str(), |(k, _)| k).trim();
                WorldError::single(&format!("{file} (--set {o})"), key, rule.0)
            })?;
        }
        doc.to_string()
    };
    load_text(&text, &file, overrides)
}

/// A `--set` override that cannot be applied (not `key=value`, a key that does not reach
/// into the document, a value that starts like a number but is not one).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{0}")]
pub struct OverrideError(pub String);

impl From<String> for OverrideError {
    fn from(m: String) -> Self {
        OverrideError(m)
    }
}

/// Applies one `dotted.path=value` override (array indices as numbers: `vehicles.0.mass`).
/// The value is read as a TOML value, or as a string when it is not one.
pub fn apply_override(doc: &mut DocumentMut, spec: &str) -> Result<(), OverrideError> {
    let (key, raw) = spec
        .split_once('=')
        .ok_or_else(|| format!("--set expects key=value, got `{spec}`"))?;
    let key = key.trim();
    if key.chars().chain(raw.chars()).any(char::is_control) {
        // a newline would let `a=1\nb=2` set `a` and silently drop the rest
        return Err(format!(
            "--set `{}`: keys and values must be one line without control characters",
            spec.escape_debug()
        )
        .into());
    }
    let raw = raw.trim();
    let value: Value = match format!("v = {raw}").parse::<DocumentMut>() {
        Ok(d) => match d.get("v").and_then(|i| i.as_value()) {
            Some(v) => v.clone(),
            None => Value::from(raw),
        },
        // a bare word is a string (`--set controller.kind=geometric`), but what starts like a
        // number is one: `1e400` is an overflow, not the string "1e400"
        Err(e) if raw.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c)) => {
            return Err(format!("`{raw}` is not a TOML number: {}", e.message().trim()).into());
        }
        Err(_) => Value::from(raw),
    };
    let segs: Vec<&str> = key.split('.').collect();
    if segs.iter().any(|s| s.is_empty()) {
        return Err(format!("--set key `{key}` has an empty segment").into());
    }
    let mut item: &mut Item = doc.as_item_mut();
    for (n, seg) in segs.iter().enumerate() {
        let last = n + 1 == segs.len();
        let exists = match seg.parse::<usize>() {
            Ok(i) => item.get(i).is_some(),
            Err(_) => item.get(*seg).is_some(),
        };
        if !exists {
            let walked = segs[..n].join(".");
            let Some(t) = item.as_table_like_mut() else {
                return Err(format!("--set key `{key}`: `{walked}` has no element `{seg}`").into());
            };
            if seg.parse::<usize>().is_ok() {
                return Err(format!("--set key `{key}`: `{walked}` is not an array").into());
            }
            // new keys are allowed (optional fields); the world's own rules judge them
            t.insert(
                seg,
                if last {
                    Item::Value(value.clone())
                } else {
                    Item::Table(toml_edit::Table::new())
                },
            );
        }
        item = match seg.parse::<usize>() {
            Ok(i) => item.get_mut(i),
            Err(_) => item.get_mut(*seg),
        }
        .ok_or_else(|| format!("--set key `{key}`: cannot reach `{seg}`"))?;
        if last {
            let decor = item.as_value().map(|v| v.decor().clone());
            let mut v = value.clone();
            if let Some(d) = decor {
                *v.decor_mut() = d;
            }
            *item = Item::Value(v);
        }
    }
    Ok(())
}

/// Parses world text (syntax, types, finite numbers); `file` names it in messages. The world
/// keeps the text for [`super::Model::compile`]'s messages.
pub fn load_str(text: &str, file: &str) -> Result<World, WorldError> {
    load_text(text, file, &[])
}

/// Most unknown keys reported (and dropped, to read on) from one file.
const UNKNOWN_KEYS_MAX: usize = 64;

/// [`load_str`] of a file's text after the `--set` `overrides`.
fn load_text(text: &str, file: &str, overrides: &[String]) -> Result<World, WorldError> {
    let at = Locator {
        text,
        file,
        src: NamedSource::new(file, text.to_string()),
        overrides,
    };
    let fail = |problems: Vec<Problem>| WorldError {
        file: file.to_string(),
        problems,
    };

    let doc = match Document::parse(text.to_string()) {
        Ok(d) => d,
        Err(e) => {
            let rule = format!("TOML syntax error: {}", e.message().trim());
            return Err(fail(vec![at.problem("-".into(), rule, e.span())]));
        }
    };
    let spans = walk(doc.as_item());

    let mut problems = Vec::new();
    for (path, span, v) in non_finite(doc.as_item()) {
        problems.push(at.problem(
            path,
            format!("must be a finite number (got {v})"),
            Some(span),
        ));
    }

    // serde stops at the first error: an unknown key is reported, dropped, and the text read
    // again, so every typo is reported at once and the rules still judge the rest
    let mut work: DocumentMut = text.parse().expect("parsed above");
    let mut parsed = None;
    for _ in 0..=UNKNOWN_KEYS_MAX {
        let current = work.to_string();
        let e = match toml::from_str::<World>(&current) {
            Ok(w) => {
                parsed = Some(w);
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
            let span = span_of(&spans, &field);
            problems.push(at.problem(field.clone(), rule.clone(), span));
        }
        if !(rule.starts_with("unknown field") && remove(&mut work, &field)) {
            break;
        }
    }
    let Some(mut world) = parsed else {
        return Err(fail(problems));
    };
    if !problems.is_empty() {
        if problems.iter().all(|p| p.rule.starts_with("unknown field")) {
            // the rest of the file, read without the unknown keys, is judged too
            for (path, rule) in super::validate(&world) {
                let span = span_of(&spans, &path);
                problems.push(at.problem(path, rule, span));
            }
        }
        return Err(fail(problems));
    }
    world.source = Source(Some(Arc::new(SourceText {
        file: file.to_string(),
        text: text.to_string(),
        spans,
        overrides: overrides.to_vec(),
    })));
    Ok(world)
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
pub(crate) fn non_finite(item: &Item) -> Vec<(String, Range<usize>, f64)> {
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

/// The span in `item` (a parsed document) of a dotted path (`family[1].param[0]`), or of its
/// nearest ancestor present (the sweep and suite files locate their rules with it).
#[cfg_attr(not(feature = "harness"), allow(dead_code))]
pub(crate) fn span_in(item: &Item, path: &str) -> Option<Range<usize>> {
    span_of(&walk(item), path)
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
