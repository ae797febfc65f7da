//! Estimation along a motion: one held-out motion as the trackers saw it
//! (the filter's posterior as a stacked band, each method's decision and
//! the true state as bands), and the closed loop's outcomes per decider.

use super::{PALETTE, plot_err, state_band, state_color};
use crate::error::ReportError;
use contact_eval::closed_loop::LoopSummary;
use contact_eval::results::TrackTrace;
use plotters::prelude::*;

/// The figure of `trace` as SVG: the filter's posterior stacked over the
/// states (top), then one band per method's decision and the true state.
pub fn tracking_figure(trace: &TrackTrace) -> Result<String, ReportError> {
    let title = format!("One held-out motion, tracked ({})", trace.strategy);
    let err = plot_err(&title);
    let steps = trace.t.len();
    let bad = |message: &str| ReportError::Plot {
        figure: title.clone(),
        message: message.to_string(),
    };
    if steps < 2 {
        return Err(bad("the motion has fewer than two kept steps"));
    }
    if trace.posterior.len() != trace.states.len()
        || trace.posterior.iter().any(|p| p.len() != steps)
        || trace.truth.len() != steps
        || trace.decisions.iter().any(|(_, d)| d.len() != steps)
    {
        return Err(bad("the trace's columns differ in length"));
    }
    let t1 = trace.t[steps - 1];
    let mut rows: Vec<(&str, &[Option<u32>])> = trace
        .decisions
        .iter()
        .map(|(n, d)| (n.as_str(), d.as_slice()))
        .collect();
    rows.push(("true state", &trace.truth));
    let band_h = 34;
    let top_h = 300;
    let height = 40 + top_h + band_h * rows.len() as u32 + 50;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, height)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let root = root.titled(&title, ("sans-serif", 20)).map_err(&err)?;
        let (top, bands) = root.split_vertically(top_h);
        let mut c = ChartBuilder::on(&top)
            .margin_left(10)
            .margin_right(70)
            .margin_top(5)
            .y_label_area_size(110)
            .x_label_area_size(0)
            .build_cartesian_2d(0.0..t1, 0.0..1.0)
            .map_err(&err)?;
        c.configure_mesh()
            .y_desc("filter posterior")
            .disable_x_mesh()
            .max_light_lines(0)
            .draw()
            .map_err(&err)?;
        // the states stacked in their order: state s spans the running sum
        let mut lower = vec![0.0; steps];
        for (row, &number) in trace.posterior.iter().zip(&trace.states) {
            let upper: Vec<f64> = lower.iter().zip(row).map(|(l, p)| l + p).collect();
            if row.iter().any(|p| *p > 1e-3) {
                let mut pts: Vec<(f64, f64)> =
                    trace.t.iter().copied().zip(upper.iter().copied()).collect();
                pts.extend(trace.t.iter().copied().zip(lower.iter().copied()).rev());
                c.draw_series(std::iter::once(Polygon::new(
                    pts,
                    state_color(number).mix(0.7).filled(),
                )))
                .map_err(&err)?
                .label(format!("state {number}"))
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 12, y + 5)], state_color(number).filled())
                });
            }
            lower = upper;
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(&err)?;
        let breaks: Vec<u32> = (1..=rows.len() as u32).map(|k| k * band_h).collect();
        let areas = bands.split_by_breakpoints(&[] as &[u32], &breaks);
        for ((name, states), area) in rows.iter().zip(&areas) {
            let mut b = ChartBuilder::on(area)
                .margin_left(10)
                .margin_right(70)
                .margin_top(3)
                .y_label_area_size(110)
                .x_label_area_size(0)
                .build_cartesian_2d(0.0..t1, 0.0..1.0)
                .map_err(&err)?;
            b.draw_series(std::iter::once(Text::new(
                name.to_string(),
                (-0.0, 0.35),
                TextStyle::from(("sans-serif", 13).into_font()).pos(text_anchor_right()),
            )))
            .map_err(&err)?;
            state_band(&mut b, &trace.t, states, t1).map_err(&err)?;
        }
        let axis = &areas[rows.len()];
        let mut a = ChartBuilder::on(axis)
            .margin_left(10)
            .margin_right(70)
            .y_label_area_size(110)
            .x_label_area_size(30)
            .build_cartesian_2d(0.0..t1, 0.0..1.0)
            .map_err(&err)?;
        a.configure_mesh()
            .x_desc("time (s)")
            .x_label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .disable_y_axis()
            .disable_mesh()
            .draw()
            .map_err(&err)?;
    }
    Ok(svg)
}

fn text_anchor_right() -> plotters::style::text_anchor::Pos {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    Pos::new(HPos::Right, VPos::Center)
}

/// The closed loop's outcomes as SVG: one horizontal bar per decider,
/// split into success, jammed, contact lost and force limit (shares of
/// its insertions).
pub fn closed_loop_chart(loops: &[LoopSummary]) -> Result<String, ReportError> {
    let title = "Closed loop: how each decider's insertions ended";
    let err = plot_err(title);
    if loops.is_empty() {
        return Err(ReportError::Plot {
            figure: title.to_string(),
            message: "no deciders".into(),
        });
    }
    let rows = loops.len();
    let mut svg = String::new();
    {
        let height = 140 + 40 * rows as u32;
        let root = SVGBackend::with_string(&mut svg, (1000, height)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(&err)?;
        let (plot, legend) = root.split_vertically(height - 80);
        let mut c = ChartBuilder::on(&plot)
            .margin(10)
            .margin_right(30)
            .x_label_area_size(36)
            .y_label_area_size(330)
            .build_cartesian_2d(0.0..100.0, 0.0..rows as f64)
            .map_err(&err)?;
        c.configure_mesh()
            .x_desc("share of insertions (%)")
            .disable_y_axis()
            .disable_y_mesh()
            .max_light_lines(0)
            .draw()
            .map_err(&err)?;
        let parts: [(&str, RGBColor); 4] = [
            ("success", PALETTE[2]),
            ("jammed", PALETTE[4]),
            ("contact lost", PALETTE[5]),
            ("force limit", PALETTE[1]),
        ];
        for (k, (name, color)) in parts.iter().enumerate() {
            let bars: Vec<Rectangle<(f64, f64)>> = loops
                .iter()
                .enumerate()
                .filter_map(|(i, l)| {
                    let n = l.insertions.max(1) as f64;
                    let shares = [
                        100.0 * l.success_rate,
                        100.0 * l.jammed as f64 / n,
                        100.0 * l.contact_lost as f64 / n,
                        100.0 * l.force_limit as f64 / n,
                    ];
                    let a: f64 = shares[..k].iter().sum();
                    let w = shares[k];
                    // top row first
                    let y = (rows - 1 - i) as f64;
                    (w > 0.0)
                        .then(|| Rectangle::new([(a, y + 0.15), (a + w, y + 0.85)], color.filled()))
                })
                .collect();
            c.draw_series(bars).map_err(&err)?;
            // the legend, in a strip under the chart
            let x = 340 + 150 * k as i32;
            legend
                .draw(&Rectangle::new([(x, 12), (x + 14, 26)], color.filled()))
                .map_err(&err)?;
            legend
                .draw(&Text::new(*name, (x + 20, 12), ("sans-serif", 14)))
                .map_err(&err)?;
        }
        for (i, l) in loops.iter().enumerate() {
            let y = (rows - 1 - i) as f64 + 0.5;
            c.draw_series(std::iter::once(Text::new(
                format!("{} ({:.1}%)", l.method, 100.0 * l.success_rate),
                (-1.0, y),
                TextStyle::from(("sans-serif", 13).into_font()).pos(text_anchor_right()),
            )))
            .map_err(&err)?;
        }
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::testing::svg_texts;

    fn trace() -> TrackTrace {
        let t: Vec<f64> = (0..50).map(|k| k as f64 * 0.002).collect();
        let truth: Vec<Option<u32>> = (0..50).map(|k| Some(if k < 25 { 1 } else { 2 })).collect();
        TrackTrace {
            strategy: "down".into(),
            t,
            decisions: vec![("filter".into(), truth.clone())],
            truth,
            states: vec![1, 2],
            posterior: vec![
                (0..50).map(|k| if k < 25 { 0.9 } else { 0.1 }).collect(),
                (0..50).map(|k| if k < 25 { 0.1 } else { 0.9 }).collect(),
            ],
        }
    }

    #[test]
    fn the_tracking_figure_names_its_rows_and_states() {
        let svg = tracking_figure(&trace()).unwrap();
        let texts = svg_texts(&svg);
        for want in [
            "One held-out motion, tracked (down)",
            "filter",
            "true state",
            "state 1",
            "state 2",
        ] {
            assert!(texts.iter().any(|t| t == want), "{want} missing: {texts:?}");
        }
    }

    #[test]
    fn a_ragged_trace_is_an_error_not_a_panic() {
        let mut t = trace();
        t.posterior[1].pop();
        assert!(tracking_figure(&t).is_err());
        t = trace();
        t.t.truncate(1);
        assert!(tracking_figure(&t).is_err());
    }

    #[test]
    fn the_closed_loop_chart_names_each_decider_with_its_success() {
        let l = LoopSummary {
            method: "oracle".into(),
            insertions: 10,
            success_rate: 0.9,
            mean_time_to_goal: 1.0,
            mean_peak_force: 5.0,
            force_limit: 1,
            contact_lost: 0,
            jammed: 0,
            jammed_in: vec![],
            recoveries: 0,
        };
        let svg = closed_loop_chart(&[l]).unwrap();
        let texts = svg_texts(&svg);
        assert!(texts.iter().any(|t| t == "oracle (90.0%)"), "{texts:?}");
        assert!(texts.iter().any(|t| t == "force limit"));
        assert!(closed_loop_chart(&[]).is_err());
    }
}
