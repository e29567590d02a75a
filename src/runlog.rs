//! The one `log.csv` reader: a run's whole log as typed series (the reference, the load, every
//! vehicle with its commands, every cable, and the controller's diagnostics), parsed with the
//! `csv` crate and looked up through [`LogSchema`], the writer's own column list. Fig. 2, the
//! replay and the MCAP export read runs through it.
//!
//! The schema is taken from the header (vehicles from the `v<i>_x` columns, cables from the
//! `c<i>_length` columns, chain cables from `c<i>_bow` and their nodes from `c<i>_p<k>_x`,
//! diagnostics from the `d_` ones); every column it implies must be there,
//! others are ignored. Fields are trimmed; blank lines are skipped; a last line without its
//! newline is refused (a torn write). Errors name the file and the line or column.

use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

use crate::plant::CableCondition;
use crate::record::{
    BodyField, CableField, ChainField, ColumnKind, LogSchema, RefField, VehicleField, TIME,
};

/// Why a log could not be read.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// Opening or reading the file failed; the message names the file.
    #[error("i/o error: {0}")]
    Io(#[from] std::io::Error),
    /// The log is malformed (missing column, wrong field count, non-numeric value, …): the
    /// message names the file and the line or column.
    #[error("malformed log: {0}")]
    Format(String),
}

/// An i/o error that names what failed on which file.
fn io_error(e: std::io::Error, what: &str, path: &Path) -> LogError {
    LogError::Io(std::io::Error::new(
        e.kind(),
        format!("{what} {}: {e}", path.display()),
    ))
}

/// The bytes of the log file `path` (a regular file within the table size limit).
fn read_log_bytes(path: &Path) -> Result<Vec<u8>, LogError> {
    crate::input::read_bytes(path, "run log", crate::input::TABLE_MAX_BYTES).map_err(|e| match e {
        crate::input::InputError::Io { source, .. } => io_error(source, "cannot open", path),
        e => LogError::Format(e.to_string()),
    })
}

/// One body's pose and velocity over the log.
#[derive(Debug, Clone, Default)]
pub struct BodySeries {
    /// `x`: the centre's x per row (m, east).
    pub x: Vec<f64>,
    /// `y`: the centre's y per row (m, north).
    pub y: Vec<f64>,
    /// `heading` per row (rad, counter-clockwise from east).
    pub heading: Vec<f64>,
    /// `vx`: the velocity's x component per row (m/s, world frame).
    pub vx: Vec<f64>,
    /// `vy`: the velocity's y component per row (m/s, world frame).
    pub vy: Vec<f64>,
    /// `r`: the yaw rate per row (rad/s, counter-clockwise positive).
    pub r: Vec<f64>,
}

/// One vehicle: its body and its requested and applied (surge force, yaw torque).
#[derive(Debug, Clone, Default)]
pub struct VehicleSeries {
    /// The vehicle's pose and velocity.
    pub body: BodySeries,
    /// `f_req`: the requested surge force per row (N).
    pub f_req: Vec<f64>,
    /// `tau_req`: the requested yaw torque per row (N m).
    pub tau_req: Vec<f64>,
    /// `f_app`: the applied surge force per row, after saturation and lag (N).
    pub f_app: Vec<f64>,
    /// `tau_app`: the applied yaw torque per row, after saturation and lag (N m).
    pub tau_app: Vec<f64>,
    /// 1 when the command was saturated, else 0.
    pub saturated: Vec<f64>,
}

/// One cable: attach-point distance, tension and condition, and a chain cable's further
/// readings.
#[derive(Debug, Clone, Default)]
pub struct CableSeries {
    /// `length`: the distance between the attach points per row (m; a chain: its chord).
    pub length: Vec<f64>,
    /// `tension`: the mean tension over the step per row (N; a chain: at the vehicle's end).
    pub tension: Vec<f64>,
    /// `state`: taut, slack or broken per row.
    pub state: Vec<CableCondition>,
    /// A chain cable's further columns; `None` for a rope or an elastic cable.
    pub chain: Option<ChainSeries>,
}

/// A chain cable's load-end tension, largest tension, bow and free nodes over the log.
#[derive(Debug, Clone, Default)]
pub struct ChainSeries {
    /// `load_tension`: the mean tension at the load's end per row (N).
    pub load_tension: Vec<f64>,
    /// `max_tension`: the largest segment tension per row (N).
    pub max_tension: Vec<f64>,
    /// `bow`: the largest distance of the cable from its chord per row (m).
    pub bow: Vec<f64>,
    /// Per free node (from the vehicle's end), its x and y over the log (`NaN` once broken).
    pub nodes: Vec<(Vec<f64>, Vec<f64>)>,
}

/// Every column of a `log.csv`, one vector per column, all of the log's length.
#[derive(Debug, Clone, Default)]
pub struct RunLog {
    /// `t`: the simulation time of each row (s).
    pub t: Vec<f64>,
    /// `ref_x`: the reference position's x per row (m, east).
    pub ref_x: Vec<f64>,
    /// `ref_y`: the reference position's y per row (m, north).
    pub ref_y: Vec<f64>,
    /// `ref_heading`: the reference heading per row (rad, counter-clockwise from east).
    pub ref_heading: Vec<f64>,
    /// The load's pose and velocity (`load_*` columns).
    pub load: BodySeries,
    /// Each vehicle's columns (`v<i>_*`), in vehicle order.
    pub vehicles: Vec<VehicleSeries>,
    /// Each cable's columns (`c<i>_*`), in vehicle order.
    pub cables: Vec<CableSeries>,
    /// The sea at the load (`load_water_u`, `load_water_v`, `load_eta`, `wind_u`, `wind_v`:
    /// those the log has) as (column, values), in log order.
    pub sea: Vec<(String, Vec<f64>)>,
    /// The controller's diagnostics (`d_<name>` columns) as (name without `d_`, values).
    pub diagnostics: Vec<(String, Vec<f64>)>,
}

/// Shortens a field for an error message.
fn excerpt(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if out.len() < s.len() {
        out.push('…');
    }
    out
}

fn condition(field: &str) -> Option<CableCondition> {
    [
        CableCondition::Taut,
        CableCondition::Slack,
        CableCondition::Broken,
    ]
    .into_iter()
    .find(|c| c.as_str() == field)
}

/// The parsed columns by name.
#[derive(Default)]
struct Parsed {
    num: HashMap<String, Vec<f64>>,
    states: HashMap<String, Vec<CableCondition>>,
}

impl Parsed {
    fn num(&mut self, name: &str) -> Vec<f64> {
        self.num.remove(name).unwrap_or_default()
    }

    fn body(&mut self, column: impl Fn(BodyField) -> String) -> BodySeries {
        let mut get = |f| self.num(&column(f));
        BodySeries {
            x: get(BodyField::X),
            y: get(BodyField::Y),
            heading: get(BodyField::Heading),
            vx: get(BodyField::Vx),
            vy: get(BodyField::Vy),
            r: get(BodyField::R),
        }
    }
}

/// A run's log written to memory and read back:
///
/// ```
/// use flotilla::control::registry::Registry;
/// use flotilla::runner::Episode;
/// use flotilla::runlog::{LogError, RunLog};
/// use flotilla::world::Model;
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
/// let short = ["simulation.duration=1.0".into(), "simulation.settle_time=0.5".into()];
/// let registry = Registry::builtin();
/// let model = Model::load(path.as_ref(), &short, &registry)?;
/// let mut csv = Vec::new();
/// Episode::of(&model).runner(&model, &registry)?.run(Some(&mut csv))?;
/// let log = RunLog::from_reader(&csv[..], "log.csv".as_ref())?;
/// assert_eq!(log.t.len(), 21); // 1 s at the paper tank's 20 Hz log rate, both ends
/// assert_eq!(log.vehicles.len(), 2);
/// // a cut row is refused with its line
/// let cut = &csv[..csv.len() - 20];
/// let e = RunLog::from_reader(cut, "log.csv".as_ref()).unwrap_err();
/// assert!(matches!(e, LogError::Format(ref m) if m.contains("line 22")), "{e}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
impl RunLog {
    /// Reads the `log.csv` at `path`; errors name the file and the line or column.
    pub fn read(path: &Path) -> Result<RunLog, LogError> {
        RunLog::from_reader(&read_log_bytes(path)?[..], path)
    }

    /// Reads a `log.csv` from `input`; `path` names it in errors. The writer ends every row
    /// with a newline, so a last row without one is a torn write (a killed run): refused, since
    /// its last number may be cut short and still parse.
    pub fn from_reader(mut input: impl Read, path: &Path) -> Result<RunLog, LogError> {
        let mut bytes = Vec::new();
        input
            .read_to_end(&mut bytes)
            .map_err(|e| io_error(e, "cannot read", path))?;
        let (schema, table) = LogTable::parse(&bytes, path)?;
        Ok(RunLog::from_table(&schema, table))
    }

    /// The typed series of a parsed table.
    fn from_table(schema: &LogSchema, table: LogTable) -> RunLog {
        let mut p = Parsed::default();
        for (name, column) in table.names.into_iter().zip(table.columns) {
            match column {
                LogColumn::Numbers(n) => p.num.insert(name, n).map(drop),
                LogColumn::States(s) => p.states.insert(name, s).map(drop),
            };
        }
        RunLog::assemble(schema, p)
    }
}

/// One column of a log: numbers, or a cable's states.
#[derive(Debug, Clone, PartialEq)]
pub enum LogColumn {
    /// A numeric column's values, one per row.
    Numbers(Vec<f64>),
    /// A cable's `state` column, one condition per row.
    States(Vec<CableCondition>),
}

/// A log's columns by name, in the order of [`LogSchema::columns`] (what the Python package's
/// `read_log` gives as arrays), read with the same checks as [`RunLog`].
#[derive(Debug, Clone, PartialEq)]
pub struct LogTable {
    /// The column names, in log order.
    pub names: Vec<String>,
    /// The columns' values, in the order of `names`.
    pub columns: Vec<LogColumn>,
}

impl LogTable {
    /// Reads the `log.csv` at `path` (see [`RunLog::read`]).
    pub fn read(path: &Path) -> Result<LogTable, LogError> {
        LogTable::from_reader(&read_log_bytes(path)?[..], path)
    }

    /// Reads a `log.csv` from `input`; `path` names it in errors.
    pub fn from_reader(mut input: impl Read, path: &Path) -> Result<LogTable, LogError> {
        let mut bytes = Vec::new();
        input
            .read_to_end(&mut bytes)
            .map_err(|e| io_error(e, "cannot read", path))?;
        Ok(LogTable::parse(&bytes, path)?.1)
    }

    /// The schema of the header and the columns it implies; an earlier malformed line is
    /// reported first, then a torn last one.
    fn parse(bytes: &[u8], path: &Path) -> Result<(LogSchema, LogTable), LogError> {
        let parsed = LogTable::parse_rows(bytes, path)?;
        if !bytes.is_empty() && !bytes.ends_with(b"\n") {
            let line = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
            return Err(LogError::Format(format!(
                "{}: line {line} is cut short (no newline at its end: a torn write)",
                path.display()
            )));
        }
        Ok(parsed)
    }

    fn parse_rows(input: &[u8], path: &Path) -> Result<(LogSchema, LogTable), LogError> {
        let format = |msg: String| LogError::Format(format!("{}: {msg}", path.display()));
        let csv_error = |e: csv::Error| -> LogError {
            let line = e.position().map(|p| p.line()).unwrap_or(0);
            match e.into_kind() {
                csv::ErrorKind::Io(e) => io_error(e, "cannot read", path),
                csv::ErrorKind::Utf8 { .. } => format(format!("line {line} is not valid UTF-8")),
                other => format(format!("line {line}: {other:?}")),
            }
        };
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(input);
        let names: Vec<String> = reader
            .headers()
            .map_err(csv_error)?
            .iter()
            .map(str::to_owned)
            .collect();
        if names.is_empty() {
            return Err(format("empty file, expected a header line".into()));
        }
        let mut index = HashMap::with_capacity(names.len());
        for (i, n) in names.iter().enumerate() {
            if index.insert(n.as_str(), i).is_some() {
                return Err(format(format!("column `{n}` appears twice in the header")));
            }
        }
        let schema = LogSchema::from_header(names.iter().map(String::as_str));
        let columns = schema
            .columns()
            .into_iter()
            .map(|(name, kind)| match index.get(name.as_str()) {
                Some(&at) => Ok((at, name, kind)),
                None => Err(format(format!("missing column `{name}` in the header"))),
            })
            .collect::<Result<Vec<_>, _>>()?;

        let mut num: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
        let mut states: Vec<Vec<CableCondition>> = vec![Vec::new(); columns.len()];
        // the time column: rows go forward in time (a log whose time runs backwards was
        // replayed without a word)
        let time = columns.iter().position(|(_, name, _)| name == TIME);
        let mut last_t = f64::NEG_INFINITY;
        let mut record = csv::StringRecord::new();
        while reader.read_record(&mut record).map_err(csv_error)? {
            let line = record.position().map(|p| p.line()).unwrap_or(0);
            if record.len() == 1 && record[0].is_empty() {
                continue;
            }
            if record.len() != names.len() {
                return Err(format(format!(
                    "line {line} has {} fields but the header has {}",
                    record.len(),
                    names.len()
                )));
            }
            for (k, (at, name, kind)) in columns.iter().enumerate() {
                let field = &record[*at];
                match kind {
                    ColumnKind::Number => num[k].push(field.parse::<f64>().map_err(|_| {
                        format(format!(
                            "line {line}, column `{name}`: `{}` is not a number",
                            excerpt(field)
                        ))
                    })?),
                    ColumnKind::CableState => {
                        states[k].push(condition(field).ok_or_else(|| {
                            format(format!(
                                "line {line}, column `{name}`: `{}` is not taut, slack or broken",
                                excerpt(field)
                            ))
                        })?)
                    }
                }
            }
            if let Some(t) = time.and_then(|k| num[k].last().copied()) {
                if t.partial_cmp(&last_t) != Some(std::cmp::Ordering::Greater) {
                    return Err(format(format!(
                        "line {line}: time {t} s does not come after the previous row's {last_t} s \
                         (rows must go forward in time)"
                    )));
                }
                last_t = t;
            }
        }
        let mut table = LogTable {
            names: Vec::with_capacity(columns.len()),
            columns: Vec::with_capacity(columns.len()),
        };
        for ((_, name, kind), (n, s)) in columns.into_iter().zip(num.into_iter().zip(states)) {
            table.names.push(name);
            table.columns.push(match kind {
                ColumnKind::Number => LogColumn::Numbers(n),
                ColumnKind::CableState => LogColumn::States(s),
            });
        }
        Ok((schema, table))
    }
}

impl RunLog {
    fn assemble(schema: &LogSchema, mut p: Parsed) -> RunLog {
        let load = p.body(LogSchema::load);
        let vehicles = (0..schema.vehicles())
            .map(|i| {
                let column = |f| LogSchema::vehicle(i, f);
                VehicleSeries {
                    body: p.body(|b| column(VehicleField::Body(b))),
                    f_req: p.num(&column(VehicleField::FReq)),
                    tau_req: p.num(&column(VehicleField::TauReq)),
                    f_app: p.num(&column(VehicleField::FApp)),
                    tau_app: p.num(&column(VehicleField::TauApp)),
                    saturated: p.num(&column(VehicleField::Saturated)),
                }
            })
            .collect();
        let cables = (0..schema.cables())
            .map(|i| CableSeries {
                length: p.num(&LogSchema::cable(i, CableField::Length)),
                tension: p.num(&LogSchema::cable(i, CableField::Tension)),
                state: p
                    .states
                    .remove(&LogSchema::cable(i, CableField::State))
                    .unwrap_or_default(),
                chain: schema.chain_nodes(i).map(|nodes| ChainSeries {
                    load_tension: p.num(&LogSchema::chain(i, ChainField::LoadTension)),
                    max_tension: p.num(&LogSchema::chain(i, ChainField::MaxTension)),
                    bow: p.num(&LogSchema::chain(i, ChainField::Bow)),
                    nodes: (1..=nodes)
                        .map(|k| {
                            (
                                p.num(&LogSchema::chain_node(i, k, 'x')),
                                p.num(&LogSchema::chain_node(i, k, 'y')),
                            )
                        })
                        .collect(),
                }),
            })
            .collect();
        RunLog {
            t: p.num(TIME),
            ref_x: p.num(RefField::X.column()),
            ref_y: p.num(RefField::Y.column()),
            ref_heading: p.num(RefField::Heading.column()),
            load,
            vehicles,
            cables,
            sea: schema
                .sea()
                .into_iter()
                .map(|c| (c.to_owned(), p.num(c)))
                .collect(),
            diagnostics: schema
                .diagnostics()
                .iter()
                .map(|d| (d.clone(), p.num(&LogSchema::diagnostic(d))))
                .collect(),
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the log has no rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}
