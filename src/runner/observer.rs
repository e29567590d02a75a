//! The outputs attached to a run: the [`Frame`] the runner shows at each log row, the
//! [`Observer`] that sees it, and the `log.csv` writer as one ([`LogObserver`]).

use std::io::Write;

use crate::control::Wrench;
use crate::plant::{Environment, PlantState};
use crate::record::{LogSchema, LogWriter};
use crate::trajectory::ReferenceSample;

/// What the runner shows its observers at each log row: the state at t, the reference, the
/// command requested at the last tick and applied over [t, t + dt), and the diagnostics.
pub struct Frame<'a> {
    /// The true plant state at t.
    pub state: &'a PlantState,
    /// The load's reference at t.
    pub reference: &'a ReferenceSample,
    /// Each vehicle's wrench requested at the last control tick.
    pub requested: &'a [Wrench],
    /// Each vehicle's wrench applied over [t, t + dt), after saturation and lag.
    pub applied: &'a [Wrench],
    /// Whether each vehicle's request was saturated over [t, t + dt).
    pub saturated: &'a [bool],
    /// Values in the order of the names given to [`Observer::start`].
    pub diagnostics: &'a [f64],
    /// The water, waves and wind at the load at t.
    pub environment: Environment,
    /// Each hull's clearance to the nearest obstacle at t (m; load first); empty without
    /// obstacles.
    pub clearance: &'a [f64],
}

/// An output attached to a run: it sees every log-rate [`Frame`] (log writer, replay frames,
/// a Python callback, ...). The runner itself writes nothing.
pub trait Observer {
    /// Before the first frame, once the controller's diagnostics are named (after its first
    /// tick), with the columns of the log (vehicles, cables, diagnostics).
    fn start(&mut self, schema: &LogSchema) -> std::io::Result<()>;
    /// One log row's frame.
    fn frame(&mut self, frame: &Frame<'_>) -> std::io::Result<()>;
    /// After the last frame.
    fn finish(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The `log.csv` writer as an observer.
pub struct LogObserver<W: Write> {
    out: Option<W>,
    writer: Option<LogWriter<W>>,
}

impl<W: Write> LogObserver<W> {
    /// An observer writing the log to `out` (the header at [`Observer::start`]).
    pub fn new(out: W) -> Self {
        LogObserver {
            out: Some(out),
            writer: None,
        }
    }
}

impl<W: Write> Observer for LogObserver<W> {
    fn start(&mut self, schema: &LogSchema) -> std::io::Result<()> {
        if let Some(out) = self.out.take() {
            self.writer = Some(LogWriter::with_schema(out, schema)?);
        }
        Ok(())
    }

    fn frame(&mut self, f: &Frame<'_>) -> std::io::Result<()> {
        match self.writer.as_mut() {
            Some(w) => w.row(
                f.state,
                f.reference,
                f.requested,
                f.applied,
                f.saturated,
                f.diagnostics,
                &f.environment,
                f.clearance,
            ),
            None => Ok(()),
        }
    }

    fn finish(&mut self) -> std::io::Result<()> {
        match self.writer.take() {
            Some(w) => w.finish().map(|_| ()),
            None => Ok(()),
        }
    }
}
