//! The `compare` overlays: every controller's load path over the reference
//! (`trajectories.svg`) and its tracking error over time (`errors.svg`), drawn by
//! [`super::plot`].

use std::path::{Path, PathBuf};

use super::error::ReportError;
use super::plot::{
    finite_range, path_series, time_series, vehicle_color, write_panels, Dash, Panel, DOTTED,
    REFERENCE,
};

/// One controller's curves for the `compare` overlays.
pub struct Overlay {
    pub label: String,
    /// Load path (x, y) in metres.
    pub path: Vec<(f64, f64)>,
    /// Tracking error (t, ‖p − p_ref‖) in seconds and metres.
    pub error: Vec<(f64, f64)>,
}

/// Writes `trajectories.svg` (the reference dotted and every overlay's load path, equal axes)
/// and `errors.svg` (each overlay's tracking error over time) into `out_dir`.
pub fn write_overlays(
    reference: &[(f64, f64)],
    overlays: &[Overlay],
    out_dir: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    let split = |pts: &[(f64, f64)]| -> (Vec<f64>, Vec<f64>) { pts.iter().copied().unzip() };
    let mut paths = Panel::new(
        "trajectories.svg",
        "Load paths",
        "x, east (m)",
        "y, north (m)",
    );
    paths.equal_axes = true;
    let (rx, ry) = split(reference);
    paths.line(
        Some("reference".into()),
        REFERENCE,
        2,
        DOTTED,
        path_series(&rx, &ry),
    );
    let mut errors = Panel::new("errors.svg", "Tracking error", "t (s)", "error (m)");
    errors.x_span = finite_range(overlays.iter().flat_map(|o| o.error.iter().map(|p| p.0)));
    for (i, o) in overlays.iter().enumerate() {
        let (x, y) = split(&o.path);
        paths.line(
            Some(o.label.clone()),
            vehicle_color(i),
            1,
            Dash::Solid,
            path_series(&x, &y),
        );
        errors.line(
            Some(o.label.clone()),
            vehicle_color(i),
            1,
            Dash::Solid,
            time_series(o.error.iter().copied()),
        );
    }
    write_panels(&[paths, errors], out_dir)
}
