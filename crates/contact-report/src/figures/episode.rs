//! One engine motion: the part's path, the sensed wrench over time and the
//! true state as a band.

use super::{PALETTE, plot_err};
use crate::error::ReportError;
use contact_eval::results::EpisodeTrace;
use plotters::prelude::*;

/// The figure of `trace` as SVG: path (left), wrench over time (right) and
/// the true state as a band under it.
pub fn episode_figure(trace: &EpisodeTrace) -> Result<String, ReportError> {
    let title = format!("One engine motion ({})", trace.strategy);
    let err = plot_err(&title);
    if trace.t.is_empty() {
        return Err(ReportError::Plot {
            figure: title.clone(),
            message: "the motion has no steps".into(),
        });
    }
    let span = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let pad = 0.05 * (hi - lo).max(1e-6);
        (lo - pad, hi + pad)
    };
    let t1 = trace.t.last().copied().unwrap_or(1.0);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let root = root.titled(&title, ("sans-serif", 20)).map_err(&err)?;
        let (left, right) = root.split_horizontally(400);
        // the path of the reference point
        let (x0, x1) = span(&trace.x);
        let (y0, y1) = span(&trace.y);
        let mut c = ChartBuilder::on(&left)
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(x0.min(-1.0)..x1, y0.min(-1.0)..y1)
            .map_err(&err)?;
        c.configure_mesh()
            .x_desc("x (mm)")
            .y_desc("y (mm)")
            .max_light_lines(0)
            .draw()
            .map_err(&err)?;
        c.draw_series(LineSeries::new(
            trace.x.iter().copied().zip(trace.y.iter().copied()),
            PALETTE[0].stroke_width(2),
        ))
        .map_err(&err)?;
        c.draw_series(std::iter::once(Circle::new(
            (trace.x[0], trace.y[0]),
            4,
            PALETTE[1].filled(),
        )))
        .map_err(&err)?;
        // the wrench over time, and the state band under it
        let (top, band) = right.split_vertically(380);
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for v in trace.fx.iter().chain(&trace.fy) {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
        let tau_scale = 0.05;
        lo = lo.min(trace.tau.iter().map(|t| t * tau_scale).fold(0.0, f64::min));
        hi = hi.max(trace.tau.iter().map(|t| t * tau_scale).fold(0.0, f64::max));
        let mut w = ChartBuilder::on(&top)
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(48)
            .build_cartesian_2d(0.0..t1, lo.min(0.0)..hi.max(1.0))
            .map_err(&err)?;
        w.configure_mesh()
            .y_desc("sensed wrench (N; torque in N x 20 mm)")
            .max_light_lines(0)
            .draw()
            .map_err(&err)?;
        for (k, (name, vals, scale)) in [
            ("fx (N)", &trace.fx, 1.0),
            ("fy (N)", &trace.fy, 1.0),
            ("tau / 20 (N mm)", &trace.tau, tau_scale),
        ]
        .into_iter()
        .enumerate()
        {
            let color = PALETTE[(k + 1) % PALETTE.len()];
            w.draw_series(LineSeries::new(
                trace.t.iter().copied().zip(vals.iter().map(|v| v * scale)),
                color.stroke_width(1),
            ))
            .map_err(&err)?
            .label(name)
            .legend(move |(px, py)| PathElement::new([(px, py), (px + 18, py)], color));
        }
        w.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(&err)?;
        let mut b = ChartBuilder::on(&band)
            .margin_left(58)
            .margin_right(10)
            .x_label_area_size(0)
            .build_cartesian_2d(0.0..t1, 0.0..1.0)
            .map_err(&err)?;
        super::state_band(&mut b, &trace.t, &trace.state, t1).map_err(&err)?;
    }
    Ok(svg)
}
