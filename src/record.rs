//! The run log (`log.csv`) and its schema: one row per logged step with the reference, the load,
//! every vehicle (pose, velocity, requested and applied wrench, saturation) and every cable
//! (length, tension, condition; a chain cable also its load-end tension, largest tension, bow
//! and free nodes' positions), the sea at the load where the world has one (the water's
//! velocity with a current or waves, the elevation with waves, the wind with wind), in a world
//! with obstacles each hull's clearance to the nearest (`load_clearance`, `v<i>_clearance`),
//! then the controller's diagnostics (`d_<name>`). A row holds the
//! state at t and the command requested at the last tick and applied over [t, t + dt). Numbers
//! are written in Rust's shortest round-trip form, so equal runs give byte-identical files.
//!
//! [`LogSchema`] is the one definition of the columns: the writer ([`LogWriter`]) writes its
//! header and rows in its order, and readers (`runlog`) and tests look columns up
//! through it.

use std::fmt::Write as _;
use std::io::Write;

use crate::control::Wrench;
use crate::plant::{BodyState, CableState, Environment, PlantState};
use crate::trajectory::ReferenceSample;

/// The time column.
pub const TIME: &str = "t";

/// The load's clearance column (a world with obstacles).
const CLEARANCE_LOAD: &str = "load_clearance";

/// The water's velocity at the load (m/s, world frame: current plus the waves' orbital
/// velocity; a world with a current or waves).
pub const WATER: [&str; 2] = ["load_water_u", "load_water_v"];
/// The waves' elevation at the load (m; a world with waves).
pub const ELEVATION: &str = "load_eta";
/// The wind's velocity (m/s, world frame; a world with wind).
pub const WIND: [&str; 2] = ["wind_u", "wind_v"];

/// Which of the sea's columns a log has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct SeaColumns {
    water: bool,
    elevation: bool,
    wind: bool,
}

impl SeaColumns {
    /// The values of these columns at `e`, in log order (the one mapping of the sea to its
    /// columns: the log writer and the replay's track both read it).
    fn values(self, e: &Environment) -> impl Iterator<Item = f64> {
        let (w, h, a) = (self.water, self.elevation, self.wind);
        [
            (w, e.water.x),
            (w, e.water.y),
            (h, e.elevation),
            (a, e.wind.x),
            (a, e.wind.y),
        ]
        .into_iter()
        .filter(|(on, _)| *on)
        .map(|(_, v)| v)
    }
}

/// The reference's columns, in log order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RefField {
    /// `ref_x`: the reference position's x (m, east).
    X,
    /// `ref_y`: the reference position's y (m, north).
    Y,
    /// `ref_heading`: the reference heading (rad, counter-clockwise from east).
    Heading,
}

impl RefField {
    /// Every reference column, in log order.
    pub const ALL: [RefField; 3] = [RefField::X, RefField::Y, RefField::Heading];

    /// The column's name (`ref_x`, …).
    pub fn column(self) -> &'static str {
        match self {
            RefField::X => "ref_x",
            RefField::Y => "ref_y",
            RefField::Heading => "ref_heading",
        }
    }
}

/// A body's pose and velocity, `<prefix>_<field>`: the load (`load_x`) and each vehicle (`v0_x`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyField {
    /// `x`: the centre's x (m, east).
    X,
    /// `y`: the centre's y (m, north).
    Y,
    /// `heading`: the heading (rad, counter-clockwise from east).
    Heading,
    /// `vx`: the velocity's x component (m/s, world frame).
    Vx,
    /// `vy`: the velocity's y component (m/s, world frame).
    Vy,
    /// `r`: the yaw rate (rad/s, counter-clockwise positive).
    R,
}

impl BodyField {
    /// Every body column, in log order.
    pub const ALL: [BodyField; 6] = [
        BodyField::X,
        BodyField::Y,
        BodyField::Heading,
        BodyField::Vx,
        BodyField::Vy,
        BodyField::R,
    ];

    /// The column's name after the body's prefix and `_` (`x`, `vx`, …).
    pub fn suffix(self) -> &'static str {
        match self {
            BodyField::X => "x",
            BodyField::Y => "y",
            BodyField::Heading => "heading",
            BodyField::Vx => "vx",
            BodyField::Vy => "vy",
            BodyField::R => "r",
        }
    }

    fn value(self, b: &BodyState) -> f64 {
        match self {
            BodyField::X => b.position.x,
            BodyField::Y => b.position.y,
            BodyField::Heading => b.heading,
            BodyField::Vx => b.velocity.x,
            BodyField::Vy => b.velocity.y,
            BodyField::R => b.yaw_rate,
        }
    }
}

/// A vehicle's columns, `v<i>_<field>`, in log order: its body, then its requested and applied
/// (surge force, yaw torque) and whether the command was saturated (0 or 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleField {
    /// One of the vehicle's [`BodyField`] columns.
    Body(BodyField),
    /// `f_req`: the surge force the controller requested (N).
    FReq,
    /// `tau_req`: the yaw torque the controller requested (N m).
    TauReq,
    /// `f_app`: the surge force applied over the step, after saturation and lag (N).
    FApp,
    /// `tau_app`: the yaw torque applied over the step, after saturation and lag (N m).
    TauApp,
    /// `saturated`: 1 when a thruster's set point was clipped to its limits (or a dead thruster was
    /// asked for force), else 0.
    Saturated,
}

impl VehicleField {
    /// Every vehicle column, in log order.
    pub const ALL: [VehicleField; 11] = [
        VehicleField::Body(BodyField::X),
        VehicleField::Body(BodyField::Y),
        VehicleField::Body(BodyField::Heading),
        VehicleField::Body(BodyField::Vx),
        VehicleField::Body(BodyField::Vy),
        VehicleField::Body(BodyField::R),
        VehicleField::FReq,
        VehicleField::TauReq,
        VehicleField::FApp,
        VehicleField::TauApp,
        VehicleField::Saturated,
    ];

    /// The column's name after the vehicle's prefix `v<i>_` (`x`, `f_req`, …).
    pub fn suffix(self) -> &'static str {
        match self {
            VehicleField::Body(b) => b.suffix(),
            VehicleField::FReq => "f_req",
            VehicleField::TauReq => "tau_req",
            VehicleField::FApp => "f_app",
            VehicleField::TauApp => "tau_app",
            VehicleField::Saturated => "saturated",
        }
    }
}

/// A cable's columns, `c<i>_<field>`, in log order. `State` is `taut`, `slack` or `broken`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CableField {
    /// `length`: the distance between the attach points (m; a chain: its chord).
    Length,
    /// `tension`: the mean tension over the last step (N; a chain: at the vehicle's end).
    Tension,
    /// `state`: `taut`, `slack` or `broken`.
    State,
}

impl CableField {
    /// Every cable column, in log order.
    pub const ALL: [CableField; 3] = [CableField::Length, CableField::Tension, CableField::State];

    /// The column's name after the cable's prefix `c<i>_` (`length`, …).
    pub fn suffix(self) -> &'static str {
        match self {
            CableField::Length => "length",
            CableField::Tension => "tension",
            CableField::State => "state",
        }
    }
}

/// A chain cable's further columns, `c<i>_<field>`, after its [`CableField`]s: the mean tension
/// at the load's end, the largest segment tension, the bow (all of the last step), then each
/// free node's position `c<i>_p<k>_x`, `c<i>_p<k>_y` (k = 1..K − 1 from the vehicle's end).
/// A broken chain logs zero tensions and `NaN` for the bow and the nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChainField {
    /// `load_tension`: the mean tension at the load's end over the last step (N).
    LoadTension,
    /// `max_tension`: the largest segment tension during the last step (N).
    MaxTension,
    /// `bow`: the largest distance of the cable from its chord (m).
    Bow,
}

impl ChainField {
    /// Every chain column, in log order (the node positions follow them).
    pub const ALL: [ChainField; 3] = [
        ChainField::LoadTension,
        ChainField::MaxTension,
        ChainField::Bow,
    ];

    /// The column's name after the cable's prefix `c<i>_` (`load_tension`, …).
    pub fn suffix(self) -> &'static str {
        match self {
            ChainField::LoadTension => "load_tension",
            ChainField::MaxTension => "max_tension",
            ChainField::Bow => "bow",
        }
    }
}

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnKind {
    /// A number (booleans as 0 or 1).
    Number,
    /// A cable condition: `taut`, `slack` or `broken`.
    CableState,
}

/// The columns of a `log.csv`: `t`, the reference, the load, every vehicle, every cable, then
/// the diagnostics.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogSchema {
    vehicles: usize,
    cables: usize,
    /// Per cable, the free nodes of a chain cable (K − 1), `None` for any other cable.
    chains: Vec<Option<usize>>,
    /// Whether each hull's clearance to the obstacles is logged (a world with obstacles).
    clearance: bool,
    sea: SeaColumns,
    diagnostics: Vec<String>,
}

impl LogSchema {
    /// The schema of `n` vehicles, one rope or elastic cable each, and the controller's
    /// diagnostics (names without `d_`).
    pub fn new(n: usize, diagnostics: &[String]) -> Self {
        LogSchema {
            vehicles: n,
            cables: n,
            chains: vec![None; n],
            clearance: false,
            sea: SeaColumns::default(),
            diagnostics: diagnostics.to_vec(),
        }
    }

    /// The schema the runner writes for `world`: its vehicles, their cables (chain cables with
    /// their further columns) and the controller's diagnostics.
    pub fn for_world(world: &crate::world::World, diagnostics: &[String]) -> Self {
        let chains = world
            .vehicles
            .iter()
            .map(|v| match v.cable.model {
                crate::world::CableModel::Chain { segments, .. } => Some(segments - 1),
                _ => None,
            })
            .collect();
        let waves = world.water.waves.is_some();
        LogSchema {
            chains,
            clearance: !world.obstacles.is_empty(),
            sea: SeaColumns {
                water: waves || !matches!(world.water.current, crate::world::Current::None),
                elevation: waves,
                wind: world.wind.is_some(),
            },
            ..Self::new(world.vehicles.len(), diagnostics)
        }
    }

    /// The schema of a header: as many vehicles as `v<i>_x` columns, as many cables as
    /// `c<i>_length` columns, the `d_<name>` columns as diagnostics (in header order).
    pub fn from_header<'a>(names: impl IntoIterator<Item = &'a str> + Clone) -> Self {
        let count = |prefix: &str, field: &str| {
            names
                .clone()
                .into_iter()
                .filter(|n| {
                    n.strip_prefix(prefix)
                        .and_then(|rest| rest.strip_suffix(field))
                        .and_then(|rest| rest.strip_suffix('_'))
                        .and_then(|i| i.parse::<usize>().ok().filter(|v| v.to_string() == i))
                        .is_some()
                })
                .count()
        };
        let cables = count("c", CableField::Length.suffix());
        let has = |name: &str| names.clone().into_iter().any(|n| n == name);
        let chains = (0..cables)
            .map(|i| {
                has(&Self::chain(i, ChainField::Bow)).then(|| {
                    (1..)
                        .take_while(|&k| has(&Self::chain_node(i, k, 'x')))
                        .count()
                })
            })
            .collect();
        LogSchema {
            vehicles: count("v", VehicleField::Body(BodyField::X).suffix()),
            cables,
            chains,
            clearance: has(CLEARANCE_LOAD),
            sea: SeaColumns {
                water: has(WATER[0]),
                elevation: has(ELEVATION),
                wind: has(WIND[0]),
            },
            diagnostics: names
                .into_iter()
                .filter_map(|n| n.strip_prefix("d_"))
                .map(str::to_owned)
                .collect(),
        }
    }

    /// The number of vehicles the log has columns for.
    pub fn vehicles(&self) -> usize {
        self.vehicles
    }

    /// The number of cables the log has columns for.
    pub fn cables(&self) -> usize {
        self.cables
    }

    /// Cable `i`'s free chain nodes, `None` when it is not a chain cable.
    pub fn chain_nodes(&self, i: usize) -> Option<usize> {
        self.chains.get(i).copied().flatten()
    }

    /// The diagnostics' names (without `d_`).
    pub fn diagnostics(&self) -> &[String] {
        &self.diagnostics
    }

    /// The load's column for `f` (`load_x`, …).
    pub fn load(f: BodyField) -> String {
        format!("load_{}", f.suffix())
    }

    /// Vehicle `i`'s column for `f` (`v0_f_app`, …).
    pub fn vehicle(i: usize, f: VehicleField) -> String {
        format!("v{i}_{}", f.suffix())
    }

    /// Cable `i`'s column for `f` (`c0_length`, …).
    pub fn cable(i: usize, f: CableField) -> String {
        format!("c{i}_{}", f.suffix())
    }

    /// Chain cable `i`'s column for `f` (`c0_bow`, …).
    pub fn chain(i: usize, f: ChainField) -> String {
        format!("c{i}_{}", f.suffix())
    }

    /// Chain cable `i`'s free node `k` (1-based from the vehicle's end), coordinate `axis`
    /// (`'x'` or `'y'`): `c0_p3_x`.
    pub fn chain_node(i: usize, k: usize, axis: char) -> String {
        format!("c{i}_p{k}_{axis}")
    }

    /// Hull `i`'s clearance column (0 the load, i ≥ 1 vehicle i − 1): `load_clearance`,
    /// `v0_clearance`, …
    pub fn clearance(i: usize) -> String {
        match i {
            0 => CLEARANCE_LOAD.to_owned(),
            i => format!("v{}_clearance", i - 1),
        }
    }

    /// The values of [`LogSchema::sea`]'s columns at `e`, in the same order.
    pub fn sea_values(&self, e: &Environment) -> impl Iterator<Item = f64> {
        self.sea.values(e)
    }

    /// The sea's columns this log has (`load_water_u`, `load_water_v`, `load_eta`, `wind_u`,
    /// `wind_v`, those of them the world calls for), in log order.
    pub fn sea(&self) -> Vec<&'static str> {
        let mut out = Vec::new();
        if self.sea.water {
            out.extend(WATER);
        }
        if self.sea.elevation {
            out.push(ELEVATION);
        }
        if self.sea.wind {
            out.extend(WIND);
        }
        out
    }

    /// The column of diagnostic `name` (`d_<name>`).
    pub fn diagnostic(name: &str) -> String {
        format!("d_{name}")
    }

    /// Every column with its kind, in log order.
    pub fn columns(&self) -> Vec<(String, ColumnKind)> {
        let num = |s: String| (s, ColumnKind::Number);
        let mut out = vec![num(TIME.to_owned())];
        out.extend(RefField::ALL.map(|f| num(f.column().to_owned())));
        out.extend(BodyField::ALL.map(|f| num(Self::load(f))));
        for i in 0..self.vehicles {
            out.extend(VehicleField::ALL.map(|f| num(Self::vehicle(i, f))));
        }
        for i in 0..self.cables {
            out.extend(CableField::ALL.map(|f| {
                let kind = match f {
                    CableField::State => ColumnKind::CableState,
                    _ => ColumnKind::Number,
                };
                (Self::cable(i, f), kind)
            }));
            if let Some(nodes) = self.chain_nodes(i) {
                out.extend(ChainField::ALL.map(|f| num(Self::chain(i, f))));
                for k in 1..=nodes {
                    out.push(num(Self::chain_node(i, k, 'x')));
                    out.push(num(Self::chain_node(i, k, 'y')));
                }
            }
        }
        out.extend(self.sea().into_iter().map(|c| num(c.to_owned())));
        if self.clearance {
            out.extend((0..=self.vehicles).map(|i| num(Self::clearance(i))));
        }
        out.extend(self.diagnostics.iter().map(|d| num(Self::diagnostic(d))));
        out
    }

    /// The header: every column's name, in log order.
    pub fn header(&self) -> Vec<String> {
        self.columns().into_iter().map(|(n, _)| n).collect()
    }
}

/// Writes `log.csv` rows into any writer through the `csv` crate, formatting each number into
/// one reused buffer (no allocation per row).
pub struct LogWriter<W: Write> {
    out: csv::Writer<W>,
    field: String,
    chains: Vec<Option<usize>>,
    clearance: bool,
    sea: SeaColumns,
}

impl<W: Write> LogWriter<W> {
    /// Writes the header for `n` vehicles and the controller's diagnostics.
    pub fn new(out: W, n: usize, diagnostics: &[String]) -> std::io::Result<Self> {
        Self::with_schema(out, &LogSchema::new(n, diagnostics))
    }

    /// Writes the header of `schema`.
    pub fn with_schema(out: W, schema: &LogSchema) -> std::io::Result<Self> {
        let mut out = csv::Writer::from_writer(out);
        out.write_record(schema.header())?;
        Ok(LogWriter {
            out,
            field: String::with_capacity(32),
            chains: schema.chains.clone(),
            clearance: schema.clearance,
            sea: schema.sea,
        })
    }

    fn num(&mut self, v: impl std::fmt::Display) -> std::io::Result<()> {
        self.field.clear();
        let _ = write!(self.field, "{v}");
        Ok(self.out.write_field(self.field.as_bytes())?)
    }

    /// Appends one row; `sea` is the plant's [`Environment`] and `clearance` each hull's
    /// (load first), each written where the schema logs it.
    #[allow(clippy::too_many_arguments)]
    pub fn row(
        &mut self,
        s: &PlantState,
        r: &ReferenceSample,
        requested: &[Wrench],
        applied: &[Wrench],
        saturated: &[bool],
        diagnostics: &[f64],
        sea: &Environment,
        clearance: &[f64],
    ) -> std::io::Result<()> {
        self.num(s.t)?;
        for f in RefField::ALL {
            self.num(match f {
                RefField::X => r.position.x,
                RefField::Y => r.position.y,
                RefField::Heading => r.heading,
            })?;
        }
        for f in BodyField::ALL {
            self.num(f.value(&s.load))?;
        }
        for (i, v) in s.vehicles.iter().enumerate() {
            for f in VehicleField::ALL {
                match f {
                    VehicleField::Body(b) => self.num(b.value(v))?,
                    VehicleField::FReq => self.num(requested[i].force)?,
                    VehicleField::TauReq => self.num(requested[i].torque)?,
                    VehicleField::FApp => self.num(applied[i].force)?,
                    VehicleField::TauApp => self.num(applied[i].torque)?,
                    VehicleField::Saturated => self.num(saturated[i] as u8)?,
                }
            }
        }
        for (i, c) in s.cables.iter().enumerate() {
            self.cable(c)?;
            if let Some(nodes) = self.chains.get(i).copied().flatten() {
                let r = c.chain.unwrap_or_default();
                self.num(r.load_tension)?;
                self.num(r.max_tension)?;
                let live = c.chain.is_some();
                self.num(if live { r.bow } else { f64::NAN })?;
                let shape = s.cable_nodes.get(i).map_or(&[][..], |v| &v[..]);
                for k in 0..nodes {
                    match shape.get(k) {
                        Some(p) if live => {
                            self.num(p.x)?;
                            self.num(p.y)?;
                        }
                        _ => {
                            self.num(f64::NAN)?;
                            self.num(f64::NAN)?;
                        }
                    }
                }
            }
        }
        for v in self.sea.values(sea) {
            self.num(v)?;
        }
        if self.clearance {
            for i in 0..=s.vehicles.len() {
                self.num(clearance.get(i).copied().unwrap_or(f64::NAN))?;
            }
        }
        for d in diagnostics {
            self.num(d)?;
        }
        Ok(self.out.write_record(None::<&[u8]>)?)
    }

    fn cable(&mut self, c: &CableState) -> std::io::Result<()> {
        for f in CableField::ALL {
            match f {
                CableField::Length => self.num(c.length)?,
                CableField::Tension => self.num(c.tension)?,
                CableField::State => self.out.write_field(c.condition.as_str())?,
            }
        }
        Ok(())
    }

    /// Flushes the log and hands back the underlying writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        self.out.into_inner().map_err(|e| e.into_error())
    }
}
