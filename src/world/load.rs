//! Reading a world file: TOML syntax, strict serde types and a scan for non-finite numbers. The
//! world keeps its source text and the span of every field, so that [`super::Model::compile`]
//! (the semantic rules) reports file, line, column, field and rule too (miette spans).
//! `--set` overrides are applied to the TOML document before any of this, so they get exactly
//! the same checks as the file.

use std::path::Path;
use std::sync::Arc;

use miette::Diagnostic;
use thiserror::Error;
use toml_edit::DocumentMut;

use super::overrides::{apply_override, reach};
use super::World;
pub use crate::input::strict::Problem;
use crate::input::strict::{read, Located};

/// The text a world was read from and the span of every field in it; shared by the clones of
/// the world. Not part of the world's value: two worlds compare equal whatever their source.
#[derive(Clone, Default)]
pub struct Source(Option<Arc<Located>>);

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
        let unread;
        let at = match &self.0 {
            Some(s) => s.as_ref(),
            None => {
                unread = Located::unread(self.file());
                &unread
            }
        };
        WorldError {
            file: at.file.clone(),
            problems: rules
                .into_iter()
                .map(|(path, rule)| at.problem(&path, path.clone(), rule))
                .collect(),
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
            problems: vec![Problem::unplaced(file, field, rule)],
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
    load_str_with(&text, &file, overrides)
}

/// A world file's `text` (named `file` in messages) after the `--set` `overrides`, as
/// [`load_world`] reads a file (for a world held as text: Python's `World.from_toml`, a
/// pickled `World`).
pub fn load_str_with(text: &str, file: &str, overrides: &[String]) -> Result<World, WorldError> {
    let text = if overrides.is_empty() {
        text.to_string()
    } else {
        let mut doc: DocumentMut = match text.parse() {
            Ok(d) => d,
            Err(_) => return load_str(text, file), // report the syntax error itself
        };
        for o in overrides {
            apply_override(&mut doc, o).map_err(|rule| {
                let key = o.split_once('=').map_or(o.as_str(), |(k, _)| k).trim();
                WorldError::single(&format!("{file} (--set {o})"), key, rule.0)
            })?;
        }
        doc.to_string()
    };
    load_text(&text, file, overrides)
}

/// Parses world text (syntax, types, finite numbers); `file` names it in messages. The world
/// keeps the text for [`super::Model::compile`]'s messages.
pub fn load_str(text: &str, file: &str) -> Result<World, WorldError> {
    load_text(text, file, &[])
}

/// [`load_str`] of a file's text after the `--set` `overrides`.
fn load_text(text: &str, file: &str, overrides: &[String]) -> Result<World, WorldError> {
    let reached: Vec<(String, String)> = overrides.iter().map(|o| (reach(o), o.clone())).collect();
    let mut read = read::<World>(text, file, &reached);
    let only_unknown = read.only_unknown_keys();
    let fail = |problems: Vec<Problem>| WorldError {
        file: file.to_string(),
        problems,
    };
    let Some(mut world) = read.value.take() else {
        return Err(fail(read.problems));
    };
    if !read.problems.is_empty() {
        if only_unknown {
            // the rest of the file, read without the unknown keys, is judged too
            for (path, rule) in super::validate(&world) {
                read.problems
                    .push(read.located.problem(&path, path.clone(), rule));
            }
        }
        return Err(fail(read.problems));
    }
    world.source = Source(Some(Arc::new(read.located)));
    Ok(world)
}
