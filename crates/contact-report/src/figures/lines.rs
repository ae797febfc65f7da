//! Line charts: several series of (x, y) points, optionally with a
//! vertical spread bar (e.g. min..max over seeds) at each point, on a
//! linear or logarithmic x axis.

use super::{PALETTE, plot_err};
use crate::error::ReportError;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// How a series' line is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LineStyle {
    /// Full line.
    #[default]
    Solid,
    /// Dashed line.
    Dashed,
    /// Dotted line (the paper's test-set curve in Figure 4).
    Dotted,
}

/// One series.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points `(x, y)`, drawn in the given order.
    pub points: Vec<(f64, f64)>,
    /// Optional spread `(low, high)` per point, drawn as a vertical bar.
    pub spread: Option<Vec<(f64, f64)>>,
    /// Line style.
    pub style: LineStyle,
    /// Mark each point with a dot.
    pub markers: bool,
    /// Palette index of the colour (see [`super::PALETTE`]).
    pub color: usize,
}

/// A whole chart.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LineChart {
    /// Title (the SVG's caption).
    pub title: String,
    /// X axis description, with its unit.
    pub x_label: String,
    /// Y axis description, with its unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Logarithmic x axis (every x must be positive).
    pub log_x: bool,
    /// Y axis range; `None` fits the data (from 0 when all are positive).
    pub y_range: Option<(f64, f64)>,
    /// Horizontal reference lines `(y, label)`, e.g. the paper's 8%.
    pub hlines: Vec<(f64, String)>,
    /// Where the legend goes.
    pub legend: Legend,
    /// Explicit x tick positions on a logarithmic axis (e.g. the data's
    /// x); `None`, or a linear axis, lets plotters choose.
    pub x_ticks: Option<Vec<f64>>,
    /// Size in px.
    pub size: (u32, u32),
}

/// Corner of the legend box.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Legend {
    /// Upper right.
    #[default]
    UpperRight,
    /// Upper left.
    UpperLeft,
    /// Lower right.
    LowerRight,
    /// Lower left.
    LowerLeft,
}

impl LineChart {
    /// An empty chart of the usual size.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        LineChart {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            size: (760, 480),
            ..Default::default()
        }
    }
}

/// Colours of the reference lines, in order.
const HLINE_COLORS: [RGBColor; 3] = [
    RGBColor(110, 110, 110),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
];

/// A tick label with no needless decimals: `1000`, `2.5`, `0.25`.
fn tick(v: f64) -> String {
    let s = if v.abs() >= 100.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    };
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// An axis range `(low, high)`.
type Span = (f64, f64);

fn bounds(chart: &LineChart) -> Result<(Span, Span), ReportError> {
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for s in &chart.series {
        if let Some(sp) = &s.spread
            && sp.len() != s.points.len()
        {
            return Err(ReportError::Plot {
                figure: chart.title.clone(),
                message: format!(
                    "series `{}` has {} points and {} spreads",
                    s.label,
                    s.points.len(),
                    sp.len()
                ),
            });
        }
        for &(x, y) in &s.points {
            xs.push(x);
            ys.push(y);
        }
        for &(lo, hi) in s.spread.iter().flatten() {
            ys.push(lo);
            ys.push(hi);
        }
    }
    ys.extend(chart.hlines.iter().map(|h| h.0));
    if xs.is_empty() || xs.iter().chain(&ys).any(|v| !v.is_finite()) {
        return Err(ReportError::Plot {
            figure: chart.title.clone(),
            message: "needs at least one point, all finite".into(),
        });
    }
    if chart.log_x && xs.iter().any(|&x| x <= 0.0) {
        return Err(ReportError::Plot {
            figure: chart.title.clone(),
            message: "a logarithmic x axis needs positive x".into(),
        });
    }
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (mut x0, mut x1) = (min(&xs), max(&xs));
    if x0 == x1 {
        (x0, x1) = if chart.log_x {
            (x0 / 2.0, x1 * 2.0)
        } else {
            (x0 - 1.0, x1 + 1.0)
        };
    } else if chart.log_x {
        (x0, x1) = (x0 / 1.1, x1 * 1.1);
    } else {
        let pad = 0.03 * (x1 - x0);
        (x0, x1) = (x0 - pad, x1 + pad);
    }
    let y = chart.y_range.unwrap_or_else(|| {
        let (lo, hi) = (min(&ys), max(&ys));
        let lo = if lo >= 0.0 {
            0.0
        } else {
            lo - 0.05 * (hi - lo).max(1e-9)
        };
        let hi = if hi > lo {
            hi + 0.08 * (hi - lo)
        } else {
            lo + 1.0
        };
        (lo, hi)
    });
    Ok(((x0, x1), y))
}

/// Draw a line chart as SVG.
pub fn line_chart(chart: &LineChart) -> Result<String, ReportError> {
    let ((x0, x1), (y0, y1)) = bounds(chart)?;
    let ticks: Option<Vec<f64>> = chart.x_ticks.as_ref().map(|t| {
        t.iter()
            .copied()
            .filter(|v| (x0..=x1).contains(v))
            .collect()
    });
    match (chart.log_x, ticks) {
        (true, Some(t)) => draw(chart, (x0..x1).log_scale().with_key_points(t), y0..y1),
        (true, None) => draw(chart, (x0..x1).log_scale(), y0..y1),
        (false, _) => draw(chart, x0..x1, y0..y1),
    }
}

fn draw<X>(chart: &LineChart, x: X, y: std::ops::Range<f64>) -> Result<String, ReportError>
where
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
{
    let err = plot_err(&chart.title);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, chart.size).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let mut ctx = ChartBuilder::on(&root)
            .caption(&chart.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(62)
            .build_cartesian_2d(x, y)
            .map_err(&err)?;
        ctx.configure_mesh()
            .x_desc(&chart.x_label)
            .y_desc(&chart.y_label)
            .x_labels(
                chart
                    .x_ticks
                    .as_ref()
                    .map_or(if chart.log_x { 12 } else { 10 }, |t| t.len().max(2)),
            )
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .max_light_lines(if chart.log_x { 0 } else { 4 })
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(&err)?;
        let (xa, xb) = {
            let xs: Vec<f64> = chart
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0))
                .collect();
            (
                xs.iter().copied().fold(f64::INFINITY, f64::min),
                xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            )
        };
        for (k, (y, label)) in chart.hlines.iter().enumerate() {
            let style = HLINE_COLORS[k % HLINE_COLORS.len()].stroke_width(2);
            ctx.draw_series(DashedLineSeries::new([(xa, *y), (xb, *y)], 6, 4, style))
                .map_err(&err)?
                .label(label.clone())
                .legend(move |(px, py)| {
                    DashedPathElement::new([(px, py), (px + 20, py)], 6, 3, style)
                });
        }
        for s in &chart.series {
            let color = PALETTE[s.color % PALETTE.len()];
            let style = color.stroke_width(2);
            let pts = s.points.clone();
            let anno = match s.style {
                LineStyle::Solid => ctx.draw_series(LineSeries::new(pts, style)).map_err(&err)?,
                LineStyle::Dashed => ctx
                    .draw_series(DashedLineSeries::new(pts, 8, 5, style))
                    .map_err(&err)?,
                LineStyle::Dotted => ctx
                    .draw_series(DashedLineSeries::new(pts, 2, 4, style))
                    .map_err(&err)?,
            };
            let anno = anno.label(s.label.clone());
            match s.style {
                LineStyle::Solid => {
                    anno.legend(move |(px, py)| PathElement::new([(px, py), (px + 18, py)], style))
                }
                LineStyle::Dashed => anno.legend(move |(px, py)| {
                    DashedPathElement::new([(px, py), (px + 20, py)], 6, 3, style)
                }),
                LineStyle::Dotted => anno.legend(move |(px, py)| {
                    DashedPathElement::new([(px, py), (px + 20, py)], 2, 3, style)
                }),
            };
            if s.markers {
                ctx.draw_series(s.points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                    .map_err(&err)?;
            }
            if let Some(sp) = &s.spread {
                ctx.draw_series(s.points.iter().zip(sp).map(|(&(px, py), &(lo, hi))| {
                    ErrorBar::new_vertical(px, lo, py, hi, color.stroke_width(1), 8)
                }))
                .map_err(&err)?;
            }
        }
        ctx.configure_series_labels()
            .position(match chart.legend {
                Legend::UpperRight => SeriesLabelPosition::UpperRight,
                Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
                Legend::LowerRight => SeriesLabelPosition::LowerRight,
                Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            })
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .draw()
            .map_err(&err)?;
        root.present().map_err(&err)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::testing::svg_texts;

    fn chart(log_x: bool) -> LineChart {
        let mut c = LineChart::new(
            "Figure 4: misclassification per epoch",
            "epoch",
            "misclassification (%)",
        );
        c.log_x = log_x;
        c.series.push(Series {
            label: "training".into(),
            points: vec![(1.0, 50.0), (10.0, 20.0), (100.0, 8.0)],
            ..Default::default()
        });
        c.series.push(Series {
            label: "test".into(),
            points: vec![(1.0, 55.0), (10.0, 25.0), (100.0, 10.0)],
            spread: Some(vec![(50.0, 60.0), (20.0, 30.0), (9.0, 11.0)]),
            style: LineStyle::Dotted,
            markers: true,
            color: 1,
        });
        c.hlines.push((8.0, "paper: 8%".into()));
        c
    }

    #[test]
    fn linear_and_log_charts_are_valid_svg_with_title_and_legend() {
        for log in [false, true] {
            let svg = line_chart(&chart(log)).unwrap();
            let t = svg_texts(&svg);
            for want in [
                "Figure 4: misclassification per epoch",
                "epoch",
                "training",
                "test",
                "paper: 8%",
            ] {
                assert!(
                    t.iter().any(|x| x == want),
                    "log {log}: missing {want:?} in {t:?}"
                );
            }
        }
    }

    #[test]
    fn ticks_drop_needless_decimals() {
        assert_eq!(tick(1000.0), "1000");
        assert_eq!(tick(2.5), "2.5");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(10.0), "10");
    }

    #[test]
    fn bad_data_is_an_error() {
        let mut c = chart(true);
        c.series[0].points[0].0 = 0.0;
        assert!(line_chart(&c).is_err());
        let mut c = chart(false);
        c.series[1].spread = Some(vec![(0.0, 1.0)]);
        assert!(line_chart(&c).is_err());
        let mut c = chart(false);
        c.series[0].points[1].1 = f64::NAN;
        assert!(line_chart(&c).is_err());
        assert!(line_chart(&LineChart::new("empty", "x", "y")).is_err());
    }
}
