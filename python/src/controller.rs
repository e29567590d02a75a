//! Python controllers inside the Rust runner. A Python object with `reset(plant_info, seed)`
//! and `update(obs) -> array (N, 2)` (surge force N, yaw torque N m per vehicle) is wrapped as a
//! [`flotilla::control::Controller`]: it sees the same observation as the bundled controllers
//! (noisy, delayed, `None` on dropout) through one reused [`Observation`] object, and is held
//! to the same failure rules (an exception, a wrong shape, a non-finite command end its run as
//! `controller_failed`, the traceback in `termination_detail`). The GIL is taken once per
//! control tick, never per physics step.

use std::sync::Arc;

use flotilla::control::{
    BodyMeasurement, Command, ControlError, Controller, Diagnostics, PlantInfo,
};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The text of a Python exception with its traceback (for `termination_detail`).
pub(crate) fn describe(py: Python<'_>, e: &PyErr) -> String {
    let formatted = py.import("traceback").and_then(|tb| {
        let lines = tb.call_method1(
            "format_exception",
            (e.get_type(py), e.value(py), e.traceback(py)),
        )?;
        let s: Vec<String> = lines.extract()?;
        Ok(s.concat())
    });
    match formatted {
        Ok(s) => s.trim_end().to_string(),
        Err(_) => e.to_string(),
    }
}

/// A Python exception raised by a controller's `what` (`reset`, `update`), as the run's
/// error; a `KeyboardInterrupt` or `SystemExit` is also kept, to be raised once the run has
/// stopped (see `interrupt`), so that it is not mistaken for a failed controller.
fn raised(py: Python<'_>, name: &str, what: &str, e: PyErr) -> ControlError {
    let text = describe(py, &e);
    if crate::interrupt::is_fatal(py, &e) {
        crate::interrupt::keep(e);
    }
    ControlError(format!("{name}.{what} raised: {text}"))
}

/// Refuses, with a `TypeError`, an object that is not a controller.
pub(crate) fn check_controller_object(c: &Bound<'_, PyAny>) -> PyResult<()> {
    for m in ["reset", "update"] {
        if !c.hasattr(m)? || !c.getattr(m)?.is_callable() {
            return Err(PyTypeError::new_err(format!(
                "a controller is a registered name or an object with reset(plant_info, seed) \
                 and update(obs); {} has no `{m}` method",
                c.get_type().name()?
            )));
        }
    }
    Ok(())
}

/// A controller from a registered factory: `factory(**params)`.
pub(crate) fn build_from_factory(
    factory: &Arc<Py<PyAny>>,
    name: &str,
    params: &toml::Table,
) -> Result<Box<dyn Controller>, String> {
    Python::attach(|py| {
        let kwargs = PyDict::new(py);
        for (k, v) in params {
            let value = toml_to_py(py, v).map_err(|e| describe(py, &e))?;
            kwargs.set_item(k, value).map_err(|e| describe(py, &e))?;
        }
        let obj = factory
            .bind(py)
            .call((), Some(&kwargs))
            .map_err(|e| raised(py, name, "__init__", e).0)?;
        check_controller_object(&obj).map_err(|e| describe(py, &e))?;
        Ok(
            Box::new(PyController::new(Arc::new(obj.unbind()), name.to_string()))
                as Box<dyn Controller>,
        )
    })
}

fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    let json = serde_json::to_string(v).map_err(|e| PyTypeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (json,))
}

/// What a controller is told about the plant, as nested `types.SimpleNamespace`s
/// (`plant.vehicles[0].body.mass`, `plant.load.drag.xu`, `plant.control_period`, …).
pub(crate) fn plant_info<'py>(py: Python<'py>, p: &PlantInfo) -> PyResult<Bound<'py, PyAny>> {
    let ns = py.import("types")?.getattr("SimpleNamespace")?;
    let make = |pairs: &[(&str, Bound<'py, PyAny>)]| -> PyResult<Bound<'py, PyAny>> {
        let d = PyDict::new(py);
        for (k, v) in pairs {
            d.set_item(k, v)?;
        }
        ns.call((), Some(&d))
    };
    let f = |x: f64| x.into_pyobject(py).map(|b| b.into_any());
    let body = |b: &flotilla::control::BodyInfo| -> PyResult<Bound<'py, PyAny>> {
        let d = &b.drag;
        let drag = make(&[
            ("xu", f(d.xu)?),
            ("xuu", f(d.xuu)?),
            ("yv", f(d.yv)?),
            ("yvv", f(d.yvv)?),
            ("nr", f(d.nr)?),
            ("nrr", f(d.nrr)?),
        ])?;
        make(&[
            ("mass", f(b.mass)?),
            ("inertia", f(b.inertia)?),
            ("drag", drag),
        ])
    };
    let vehicles = PyList::empty(py);
    for v in &p.vehicles {
        let t = &v.thrusters;
        let thrusters = make(&[
            ("separation", f(t.separation)?),
            ("min", f(t.min)?),
            ("max", f(t.max)?),
            ("lag", f(t.lag)?),
            ("deadband", f(t.deadband)?),
            ("reverse_efficiency", f(t.reverse_efficiency)?),
        ])?;
        vehicles.append(make(&[
            ("body", body(&v.body)?),
            ("thrusters", thrusters),
            ("cable_length", f(v.cable_length)?),
            (
                "vehicle_attach",
                PyArray1::from_slice(py, v.vehicle_attach.as_slice()).into_any(),
            ),
            (
                "load_attach",
                PyArray1::from_slice(py, v.load_attach.as_slice()).into_any(),
            ),
            (
                "hull",
                make(&[
                    ("half_length", f(v.hull.half_length)?),
                    ("radius", f(v.hull.radius)?),
                ])?,
            ),
        ])?)?;
    }
    let obstacles = PyList::empty(py);
    for o in &p.obstacles {
        let corners: Vec<Vec<f64>> = o.outline().iter().map(|c| c.to_vec()).collect();
        obstacles.append(make(&[
            ("shape", o.kind().into_pyobject(py)?.into_any()),
            (
                "outline",
                PyArray2::from_vec2(py, &corners)
                    .map_err(|e| PyValueError::new_err(e.to_string()))?
                    .into_any(),
            ),
        ])?)?;
    }
    make(&[
        ("load", body(&p.load)?),
        ("vehicles", vehicles.into_any()),
        ("control_period", f(p.control_period)?),
        (
            "tank_size",
            PyArray1::from_slice(py, &p.tank_size).into_any(),
        ),
        ("obstacles", obstacles.into_any()),
    ])
}

/// The observation a Python controller gets at a tick (world frame, SI, radians). One object
/// is reused for a whole run; its attributes are built when read, so a controller pays only
/// for what it reads.
#[pyclass(module = "flotilla")]
pub struct Observation {
    pub(crate) inner: flotilla::control::Observation,
}

/// [x, y, heading, vx, vy, yaw_rate, stamp] of a measurement.
fn measurement<'py>(
    py: Python<'py>,
    m: &Option<BodyMeasurement>,
) -> Option<Bound<'py, PyArray1<f64>>> {
    m.map(|m| {
        PyArray1::from_slice(
            py,
            &[
                m.position.x,
                m.position.y,
                m.heading,
                m.velocity.x,
                m.velocity.y,
                m.yaw_rate,
                m.stamp,
            ],
        )
    })
}

#[pymethods]
impl Observation {
    /// Simulation time of the tick (s).
    #[getter]
    fn t(&self) -> f64 {
        self.inner.t
    }
    /// The latest delivered load measurement, `[x, y, heading, vx, vy, yaw_rate, stamp]`, or
    /// `None` when none was delivered at this tick (dropout, or latency at the start).
    #[getter]
    fn load<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        measurement(py, &self.inner.load)
    }
    /// Per vehicle, as `load` (a list; `None` where nothing was delivered).
    #[getter]
    fn vehicles<'py>(&self, py: Python<'py>) -> Vec<Option<Bound<'py, PyArray1<f64>>>> {
        self.inner
            .vehicles
            .iter()
            .map(|m| measurement(py, m))
            .collect()
    }
    /// Cable readings, shape (N, 4): length (m), tension (N), taut (0/1), broken (0/1).
    #[getter]
    fn cables<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = self
            .inner
            .cables
            .iter()
            .map(|c| {
                vec![
                    c.length,
                    c.tension,
                    f64::from(u8::from(c.taut)),
                    f64::from(u8::from(c.broken)),
                ]
            })
            .collect();
        Ok(PyArray2::from_vec2(py, &rows)?)
    }
    /// The command applied during the previous period (after saturation and lag), shape (N, 2).
    #[getter]
    fn last_applied<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = self
            .inner
            .last_applied
            .iter()
            .map(|w| vec![w.force, w.torque])
            .collect();
        Ok(PyArray2::from_vec2(py, &rows)?)
    }
    /// The load's reference at `t`: a namespace with t, position, velocity, acceleration,
    /// jerk (arrays of 2), heading, speed, turn_rate, speed_rate, turn_accel.
    #[getter]
    fn reference<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let r = &self.inner.reference;
        let d = PyDict::new(py);
        d.set_item("t", r.t)?;
        d.set_item("position", PyArray1::from_slice(py, r.position.as_slice()))?;
        d.set_item("velocity", PyArray1::from_slice(py, r.velocity.as_slice()))?;
        d.set_item(
            "acceleration",
            PyArray1::from_slice(py, r.acceleration.as_slice()),
        )?;
        d.set_item("jerk", PyArray1::from_slice(py, r.jerk.as_slice()))?;
        d.set_item("heading", r.heading)?;
        d.set_item("speed", r.speed)?;
        d.set_item("turn_rate", r.turn_rate)?;
        d.set_item("speed_rate", r.speed_rate)?;
        d.set_item("turn_accel", r.turn_accel)?;
        py.import("types")?
            .getattr("SimpleNamespace")?
            .call((), Some(&d))
    }
    fn __repr__(&self) -> String {
        format!(
            "Observation(t={}, vehicles={}, load={})",
            self.inner.t,
            self.inner.vehicles.len(),
            if self.inner.load.is_some() {
                "measured"
            } else {
                "None"
            }
        )
    }
}

/// A Python object as a [`Controller`].
pub(crate) struct PyController {
    obj: Arc<Py<PyAny>>,
    name: String,
    /// The observation object handed to `update`, reused every tick.
    obs: Option<Py<Observation>>,
    /// The object has a `diagnostics` attribute (read after every `update`).
    has_diagnostics: bool,
}

impl PyController {
    pub(crate) fn new(obj: Arc<Py<PyAny>>, name: String) -> Self {
        PyController {
            obj,
            name,
            obs: None,
            has_diagnostics: false,
        }
    }
}

impl PyController {
    /// Copies the object's `diagnostics` dict (name → number) into the tick's diagnostics:
    /// `d_<name>` log columns, `flag_*` names counted in the metrics, as for a Rust controller.
    fn diagnostics(&self, py: Python<'_>, diag: &mut Diagnostics) -> Result<(), ControlError> {
        let fail = |what: String| ControlError(format!("{}.diagnostics: {what}", self.name));
        let d = self
            .obj
            .bind(py)
            .getattr(intern!(py, "diagnostics"))
            .map_err(|e| fail(describe(py, &e)))?;
        let d = d
            .cast::<PyDict>()
            .map_err(|_| fail("must be a dict of name -> number".into()))?;
        for (k, v) in d.iter() {
            let k = k
                .extract::<pyo3::pybacked::PyBackedStr>()
                .map_err(|_| fail("names must be strings".into()))?;
            let v: f64 = v
                .extract()
                .map_err(|_| fail(format!("`{}` is not a number", &*k)))?;
            diag.set(&k, v);
        }
        Ok(())
    }
}

impl Controller for PyController {
    fn reset(&mut self, plant: &PlantInfo, seed: u64) -> Result<(), ControlError> {
        Python::attach(|py| {
            self.obs = None;
            let info = plant_info(py, plant).map_err(|e| ControlError(describe(py, &e)))?;
            self.obj
                .bind(py)
                .call_method1(intern!(py, "reset"), (info, seed))
                .map_err(|e| raised(py, &self.name, "reset", e))?;
            // set by the controller's own reset (or earlier) if it reports diagnostics at all
            self.has_diagnostics = self
                .obj
                .bind(py)
                .hasattr(intern!(py, "diagnostics"))
                .unwrap_or(false);
            Ok(())
        })
    }

    fn update(
        &mut self,
        obs: &flotilla::control::Observation,
        cmd: &mut Command,
        diag: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        Python::attach(|py| {
            let o = match &self.obs {
                Some(o) => {
                    o.bind(py).borrow_mut().inner.clone_from(obs);
                    o.clone_ref(py)
                }
                None => {
                    let o = Py::new(py, Observation { inner: obs.clone() })
                        .map_err(|e| ControlError(describe(py, &e)))?;
                    self.obs = Some(o.clone_ref(py));
                    o
                }
            };
            let out = self
                .obj
                .bind(py)
                .call_method1(intern!(py, "update"), (o,))
                .map_err(|e| raised(py, &self.name, "update", e))?;
            let n = cmd.vehicles.len();
            let arr: PyArrayLike2<f64, AllowTypeChange> = out.extract().map_err(|_| {
                ControlError(format!(
                    "{}.update returned {}, not an array of shape ({n}, 2)",
                    self.name,
                    out.get_type()
                        .name()
                        .map(|s| s.to_string())
                        .unwrap_or_default()
                ))
            })?;
            let a = arr.as_array();
            if a.shape() != [n, 2] {
                return Err(ControlError(format!(
                    "{}.update returned shape {:?}; expected ({n}, 2): surge force and yaw \
                     torque per vehicle",
                    self.name,
                    a.shape()
                )));
            }
            for (w, row) in cmd.vehicles.iter_mut().zip(a.rows()) {
                w.force = row[0];
                w.torque = row[1];
            }
            if self.has_diagnostics {
                self.diagnostics(py, diag)?;
            }
            Ok(())
        })
    }
}
