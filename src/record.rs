//! The run log (`log.csv`): one row per logged step with the reference, the load, every vehicle
//! (pose, velocity, requested and applied wrench, saturation) and every cable (length, tension,
//! condition), then the controller's diagnostics (`d_<name>`). A row holds the state at t and
//! the command requested at the last tick and applied over [t, t + dt). Numbers are written in Rust's shortest round-trip form, so equal runs give
//! byte-identical files.

use std::fmt::Write as _;
use std::io::Write;

use crate::control::Wrench;
use crate::plant::PlantState;
use crate::trajectory::ReferenceSample;

/// Writes `log.csv` rows into any writer, reusing one line buffer.
pub struct LogWriter<W: Write> {
    out: W,
    line: String,
}

impl<W: Write> LogWriter<W> {
    /// Writes the header for `n` vehicles and the controller's diagnostics.
    pub fn new(mut out: W, n: usize, diagnostics: &[String]) -> std::io::Result<Self> {
        let mut h = String::from(
            "t,ref_x,ref_y,ref_heading,load_x,load_y,load_heading,load_vx,load_vy,load_r",
        );
        for i in 0..n {
            for k in [
                "x",
                "y",
                "heading",
                "vx",
                "vy",
                "r",
                "f_req",
                "tau_req",
                "f_app",
                "tau_app",
                "saturated",
            ] {
                let _ = write!(h, ",v{i}_{k}");
            }
        }
        for i in 0..n {
            for k in ["length", "tension", "state"] {
                let _ = write!(h, ",c{i}_{k}");
            }
        }
        for d in diagnostics {
            let _ = write!(h, ",d_{d}");
        }
        h.push('\n');
        out.write_all(h.as_bytes())?;
        Ok(LogWriter {
            out,
            line: String::with_capacity(h.len() * 2),
        })
    }

    /// Appends one row.
    pub fn row(
        &mut self,
        s: &PlantState,
        r: &ReferenceSample,
        requested: &[Wrench],
        applied: &[Wrench],
        saturated: &[bool],
        diagnostics: &[f64],
    ) -> std::io::Result<()> {
        let l = &mut self.line;
        l.clear();
        let b = &s.load;
        let _ = write!(
            l,
            "{},{},{},{},{},{},{},{},{},{}",
            s.t,
            r.position.x,
            r.position.y,
            r.heading,
            b.position.x,
            b.position.y,
            b.heading,
            b.velocity.x,
            b.velocity.y,
            b.yaw_rate
        );
        for (i, v) in s.vehicles.iter().enumerate() {
            let _ = write!(
                l,
                ",{},{},{},{},{},{},{},{},{},{},{}",
                v.position.x,
                v.position.y,
                v.heading,
                v.velocity.x,
                v.velocity.y,
                v.yaw_rate,
                requested[i].force,
                requested[i].torque,
                applied[i].force,
                applied[i].torque,
                saturated[i] as u8
            );
        }
        for c in &s.cables {
            let _ = write!(l, ",{},{},{}", c.length, c.tension, c.condition.as_str());
        }
        for d in diagnostics {
            let _ = write!(l, ",{d}");
        }
        l.push('\n');
        self.out.write_all(l.as_bytes())
    }

    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}
