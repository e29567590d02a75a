//! log.csv keeps its header's width when diagnostics appear late: with sensor latency the first
//! control tick has no measurement, and every bundled controller still names all its
//! diagnostics there (they are the log's columns); a controller that sets a new name later
//! gets rows of the header's width and the name reported in `Metrics::late_diagnostics`.

use crate::support;

use flotilla::control::registry::Registry;
use flotilla::control::{Command, ControlError, Controller, Diagnostics, Observation, PlantInfo};

fn latency_world() -> flotilla::world::World {
    let mut w = support::paper();
    w.simulation.duration = 3.0;
    w.simulation.settle_time = 1.0;
    w.sensors.latency = 0.05;
    w
}

/// Runs `ctrl` on `w` with a log; returns the header, the rows and the metrics.
fn logged(
    w: &flotilla::world::World,
    ctrl: Box<dyn Controller>,
) -> (
    Vec<String>,
    Vec<csv::StringRecord>,
    flotilla::metrics::Metrics,
) {
    let mut out = Vec::new();
    let m = support::runner(w, ctrl).run(Some(&mut out)).expect("run");
    // strict: a row of another width is an error
    let mut r = csv::Reader::from_reader(out.as_slice());
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.expect("row of the header's width"))
        .collect();
    (header, rows, m)
}

#[test]
fn bundled_controllers_log_all_their_diagnostics_under_sensor_latency() {
    let w = latency_world();
    let reg = Registry::builtin();
    for e in flotilla::control::registry::entries() {
        let ctrl = reg.build(&w.controller, Some(e.name)).expect("controller");
        let (header, rows, m) = logged(&w, ctrl);
        assert!(rows.len() > 50, "{}", e.name);
        assert_eq!(m.late_diagnostics, "", "{}", e.name);
        let expect = match e.name {
            "geometric" | "geometric_recovery" => Some("d_lyapunov"),
            "kinematic" => Some("d_v_c"),
            "tension_allocation" => Some("d_flag_infeasible"),
            _ => None,
        };
        if let Some(col) = expect {
            assert!(header.iter().any(|h| h == col), "{}: {header:?}", e.name);
        }
    }
}

/// Idles, and from t = 1 s also reports `late`.
struct LateReporter;
impl Controller for LateReporter {
    fn reset(&mut self, _: &PlantInfo, _: u64) -> Result<(), ControlError> {
        Ok(())
    }
    fn update(
        &mut self,
        o: &Observation,
        cmd: &mut Command,
        d: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        cmd.idle();
        d.set("early", o.t);
        if o.t >= 1.0 {
            d.set("late", 1.0);
        }
        Ok(())
    }
}

#[test]
fn a_diagnostic_first_set_after_the_first_tick_is_reported_not_torn_into_the_log() {
    let (header, rows, m) = logged(&latency_world(), Box::new(LateReporter));
    assert!(header.iter().any(|h| h == "d_early"));
    assert!(!header.iter().any(|h| h == "d_late"));
    assert!(rows.iter().all(|r| r.len() == header.len()));
    assert_eq!(m.late_diagnostics, "late");
}
