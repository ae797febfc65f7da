//! Figure 3 of the paper, drawn from the analytical domains of
//! `contact-domains` (its [`contact_domains::figure`] data):
//!
//! * 3a: the block at a sensed pose near the corner, and zooms on its
//!   contact vertices with the uncertainty regions of the vertex and of
//!   the obstacle edges;
//! * 3c: sections `phi = phi_o` of the configuration domains `DC` of the
//!   single contacts (bands of the reference point), with the sensed point;
//! * 3d: the dual plane for one single contact: the contact-point condition
//!   (cc), the direction condition (dc) and their intersection `DGr`;
//! * 3e: `DGr` of two single-contact states at one orientation; 3f: the
//!   domain of their two-contact state.
//!
//! The dual plane maps a wrench `(fx, fy, tau)` to `q = (fy, -fx) / tau`
//! (1/mm) with the sign of `tau`; each dual figure has one panel per sign.
//! Dual domains are drawn by testing a grid of dual points with the same
//! membership functions the estimator uses (so the picture is the test).

mod dual;
mod physical;

use super::plot_err;
use crate::error::ReportError;
use contact_domains::AnalyticEstimator;
use contact_model::{StateIndex, Task};
use nalgebra::Point2;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// Which orientations and states Figure 3 shows (the paper's choice by
/// default: state 1 for 3d, states 3 and 5 and their union 4 for 3e-3f).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Figure3Config {
    /// Sensed orientation of 3a, 3c and 3d, degrees.
    pub phi_deg: f64,
    /// Orientation of 3e and 3f, degrees.
    pub phi_pair_deg: f64,
    /// State number of the single contact of 3d.
    pub single_state: u32,
    /// State numbers of the two single contacts of 3e.
    pub pair_states: (u32, u32),
    /// State number of the two-contact state of 3f.
    pub double_state: u32,
    /// Gap of the sensed block from each edge in 3a and 3c, mm.
    pub gap: f64,
    /// Grid points per side of the dual-plane rasters.
    pub grid: usize,
}

impl Default for Figure3Config {
    fn default() -> Self {
        Figure3Config {
            phi_deg: 2.0,
            phi_pair_deg: -2.0,
            single_state: 1,
            pair_states: (3, 5),
            double_state: 4,
            gap: 0.3,
            grid: 320,
        }
    }
}

/// One drawn panel of Figure 3: file name, caption, SVG.
pub type Figure3File = (String, String, String);

fn fig_err(figure: &str, message: String) -> ReportError {
    ReportError::Plot {
        figure: figure.to_string(),
        message,
    }
}

/// A rectangle `[x0, x1] x [y0, y1]`.
#[derive(Clone, Copy, Debug)]
struct Window {
    x: (f64, f64),
    y: (f64, f64),
}

impl Window {
    fn around(c: Point2<f64>, half: f64) -> Window {
        Window {
            x: (c.x - half, c.x + half),
            y: (c.y - half, c.y + half),
        }
    }
}

/// Sutherland-Hodgman: `poly` clipped to the window.
fn clip(poly: &[Point2<f64>], w: &Window) -> Vec<(f64, f64)> {
    let mut out: Vec<Point2<f64>> = poly.to_vec();
    // (axis, bound, keep greater)
    for (axis, bound, greater) in [
        (0, w.x.0, true),
        (0, w.x.1, false),
        (1, w.y.0, true),
        (1, w.y.1, false),
    ] {
        let inside = |p: &Point2<f64>| {
            if greater {
                p[axis] >= bound
            } else {
                p[axis] <= bound
            }
        };
        let input = std::mem::take(&mut out);
        for k in 0..input.len() {
            let (a, b) = (input[k], input[(k + 1) % input.len()]);
            let cross = |a: &Point2<f64>, b: &Point2<f64>| {
                let t = (bound - a[axis]) / (b[axis] - a[axis]);
                a + (b - a) * t
            };
            match (inside(&a), inside(&b)) {
                (true, true) => out.push(b),
                (true, false) => out.push(cross(&a, &b)),
                (false, true) => {
                    out.push(cross(&a, &b));
                    out.push(b);
                }
                (false, false) => {}
            }
        }
    }
    out.iter().map(|p| (p.x, p.y)).collect()
}

/// The coordinate system of a square chart.
type Coords = Cartesian2d<RangedCoordf64, RangedCoordf64>;

/// One square chart `win` in `area`, with its mesh drawn.
fn square_chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    figure: &str,
    caption: &str,
    win: Window,
    axes: (&str, &str),
) -> Result<ChartContext<'a, SVGBackend<'b>, Coords>, ReportError> {
    let err = plot_err(figure);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(52)
        .build_cartesian_2d(win.x.0..win.x.1, win.y.0..win.y.1)
        .map_err(&err)?;
    chart
        .configure_mesh()
        .x_desc(axes.0)
        .y_desc(axes.1)
        .x_labels(5)
        .y_labels(5)
        .max_light_lines(0)
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()
        .map_err(&err)?;
    Ok(chart)
}

/// Width of one panel, px.
const PANEL_WIDTH: u32 = 400;

fn svg_panels(
    figure: &str,
    title: &str,
    count: usize,
    draw: impl FnMut(usize, &DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), ReportError>,
) -> Result<String, ReportError> {
    svg_panels_of_width(figure, title, count, PANEL_WIDTH, draw)
}

/// [`svg_panels`] with panels `width` px wide.
fn svg_panels_of_width(
    figure: &str,
    title: &str,
    count: usize,
    width: u32,
    mut draw: impl FnMut(usize, &DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), ReportError>,
) -> Result<String, ReportError> {
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (width * count as u32, 440)).into_drawing_area();
        let err = plot_err(figure);
        root.fill(&WHITE).map_err(&err)?;
        let body = root.titled(title, ("sans-serif", 18)).map_err(&err)?;
        for (k, a) in body.split_evenly((1, count)).iter().enumerate() {
            draw(k, a)?;
        }
        root.present().map_err(&err)?;
    }
    Ok(svg)
}

fn state(task: &Task, figure: &str, number: u32) -> Result<StateIndex, ReportError> {
    task.states()
        .index_of_number(number)
        .ok_or_else(|| fig_err(figure, format!("the task has no state {number}")))
}

/// Every panel of Figure 3 (3a, 3c, 3d, 3e, 3f) as `(file, caption, svg)`.
pub fn figure3(
    task: &Task,
    est: &AnalyticEstimator,
    cfg: &Figure3Config,
) -> Result<Vec<Figure3File>, ReportError> {
    let [e, f] = dual::fig3ef(task, est, cfg)?;
    Ok(vec![
        physical::fig3a(task, cfg)?,
        physical::fig3c(task, est, cfg)?,
        dual::fig3d(task, est, cfg)?,
        e,
        f,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_a_square_by_a_window() {
        let sq = [
            Point2::new(-1.0, -1.0),
            Point2::new(1.0, -1.0),
            Point2::new(1.0, 1.0),
            Point2::new(-1.0, 1.0),
        ];
        let w = Window {
            x: (0.0, 2.0),
            y: (0.0, 2.0),
        };
        let c = clip(&sq, &w);
        let area: f64 = (0..c.len())
            .map(|k| {
                let (a, b) = (c[k], c[(k + 1) % c.len()]);
                a.0 * b.1 - a.1 * b.0
            })
            .sum::<f64>()
            / 2.0;
        assert!((area - 1.0).abs() < 1e-12, "clipped area {area}");
        let far = Window {
            x: (5.0, 6.0),
            y: (5.0, 6.0),
        };
        assert!(clip(&sq, &far).is_empty());
    }
}
