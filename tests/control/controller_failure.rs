//! A controller that returns an error, writes a non-finite command or panics ends its own run
//! with termination `controller_failed` and the message; in `compare` the other runs go on and
//! complete.

use flotilla::compare::run_all;
use flotilla::control::registry::{Entry, Registry};
use flotilla::control::{Command, ControlError, Controller, Diagnostics, Observation, PlantInfo};
use flotilla::metrics::Termination;
use flotilla::world::load_world;

#[derive(Clone, Copy)]
enum Fault {
    Error,
    NonFinite,
    Panic,
}

struct Faulty(Fault, usize);

impl Controller for Faulty {
    fn reset(&mut self, _: &PlantInfo, _: u64) -> Result<(), ControlError> {
        self.1 = 0;
        Ok(())
    }
    fn update(
        &mut self,
        o: &Observation,
        c: &mut Command,
        _: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        self.1 += 1;
        if self.1 < 30 {
            return Ok(()); // fail a little into the run
        }
        match self.0 {
            Fault::Error => Err(ControlError(format!("gave up at t = {}", o.t))),
            Fault::NonFinite => {
                c.vehicles[0].force = f64::NAN;
                Ok(())
            }
            Fault::Panic => panic!("deliberate panic in a test controller"),
        }
    }
}

fn registry() -> Registry {
    let mut r = Registry::builtin();
    r.register(Entry {
        name: "errs",
        summary: "",
        build: |_| Ok(Box::new(Faulty(Fault::Error, 0))),
    })
    .unwrap();
    r.register(Entry {
        name: "nans",
        summary: "",
        build: |_| Ok(Box::new(Faulty(Fault::NonFinite, 0))),
    })
    .unwrap();
    r.register(Entry {
        name: "panics",
        summary: "",
        build: |_| Ok(Box::new(Faulty(Fault::Panic, 0))),
    })
    .unwrap();
    r
}

#[test]
fn failing_controllers_end_their_own_runs_and_the_rest_complete() {
    let mut w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[],
    )
    .unwrap();
    w.simulation.duration = 4.0;
    w.simulation.settle_time = 2.0;
    let names: Vec<String> = ["errs", "geometric", "nans", "panics", "formation_pd"]
        .map(String::from)
        .to_vec();
    let reg = registry();
    let model = flotilla::world::Model::compile(&w, &reg).expect("valid world");
    let runs = run_all(&model, &reg, &names, &[1, 2]);
    assert_eq!(runs.len(), 10);
    for r in &runs {
        let m = &r.metrics;
        match r.controller.as_str() {
            "errs" => {
                assert_eq!(m.termination, Termination::ControllerFailed);
                assert!(
                    m.termination_detail.contains("gave up"),
                    "{}",
                    m.termination_detail
                );
            }
            "nans" => {
                assert_eq!(m.termination, Termination::ControllerFailed);
                assert!(
                    m.termination_detail
                        .contains("non-finite command for vehicle 0"),
                    "{}",
                    m.termination_detail
                );
            }
            "panics" => {
                assert_eq!(m.termination, Termination::ControllerFailed);
                assert!(
                    m.termination_detail.contains("deliberate panic"),
                    "{}",
                    m.termination_detail
                );
            }
            _ => assert_eq!(
                m.termination,
                Termination::Completed,
                "{}: {}",
                r.controller,
                m.termination_detail
            ),
        }
        if m.termination == Termination::ControllerFailed {
            assert!(
                m.sim_time_s < 1.0,
                "the failing run stopped at its failure ({} s)",
                m.sim_time_s
            );
        }
    }
}
