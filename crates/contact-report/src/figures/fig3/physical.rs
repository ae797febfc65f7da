//! Figures 3a and 3c: the physical plane and the configuration domains.

use super::{
    Figure3Config, Figure3File, PANEL_WIDTH, Window, clip, square_chart, svg_panels,
    svg_panels_of_width,
};
use crate::error::ReportError;
use crate::figures::{PALETTE, plot_err};
use contact_domains::AnalyticEstimator;
use contact_domains::figure::{edge_region, vertex_region};
use contact_model::Task;
use contact_model::cspace::Pose;
use nalgebra::{Point2, Vector2};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The sensed pose of 3a/3c: orientation `phi`; for an environment of two
/// real edges (a corner), translated so that the part's lowest vertex is
/// `gap` from the first edge's line and `gap` from the second's; otherwise
/// at the middle of the sampling region.
fn sensed_pose(task: &Task, phi: f64, gap: f64) -> Pose {
    let env = task.environment();
    let real: Vec<usize> = env.real_edges().collect();
    if real.len() != 2 {
        let c = &task.sampling().corners;
        let mid = c.iter().fold(Vector2::zeros(), |a, p| a + p.coords) / c.len().max(1) as f64;
        return Pose::new(mid, phi);
    }
    let rot = nalgebra::Rotation2::new(phi);
    let pts: Vec<Vector2<f64>> = task
        .part()
        .vertices()
        .iter()
        .map(|v| rot * v.coords)
        .collect();
    let origin = |e: usize| env.segment(e).0.coords;
    // distance of each vertex from each edge line, along its normal
    let shift = |e: usize| {
        let n = env.edges()[e].normal.into_inner();
        pts.iter()
            .map(|p| n.dot(&(p - origin(e))))
            .fold(f64::INFINITY, f64::min)
    };
    // solve n0 . t = gap - s0, n1 . t = gap - s1
    let (n0, n1) = (
        env.edges()[real[0]].normal.into_inner(),
        env.edges()[real[1]].normal.into_inner(),
    );
    let shift = |k: usize| shift(real[k]) - n_dot_origin(k, &real, env);
    let (b0, b1) = (gap - shift(0), gap - shift(1));
    let _ = origin;
    let det = n0.x * n1.y - n0.y * n1.x;
    let t = if det.abs() > 1e-12 {
        Vector2::new((b0 * n1.y - b1 * n0.y) / det, (n0.x * b1 - n1.x * b0) / det)
    } else {
        n0 * b0
    };
    Pose::new(t, phi)
}

/// `n_k . o_k` of the `k`-th real edge: its line's offset from the world
/// origin (zero for the corner's edges through the origin).
fn n_dot_origin(k: usize, real: &[usize], env: &contact_model::Environment) -> f64 {
    let e = real[k];
    -env.edges()[e].normal.dot(&env.segment(e).0.coords)
}

/// Where [`sensed_pose`] puts the part, in words from the task.
fn pose_words(task: &Task) -> String {
    let env = task.environment();
    let real: Vec<usize> = env.real_edges().collect();
    match real.as_slice() {
        [a, b] => format!(
            "near the corner of edges {} and {}",
            env.edges()[*a].name,
            env.edges()[*b].name
        ),
        _ => "at the middle of the sampling region".to_string(),
    }
}

/// The task's real obstacle edges by name: `a`, `a and b`, `a, b and c`.
fn edge_list(task: &Task) -> String {
    let env = task.environment();
    let names: Vec<&str> = env
        .real_edges()
        .map(|e| env.edges()[e].name.as_str())
        .collect();
    match names.split_last() {
        None => "(none)".to_string(),
        Some((last, [])) => (*last).to_string(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

/// Figure 3a: the part at the sensed pose, and zooms on the contact
/// vertices with the vertex and edge uncertainty regions.
pub(super) fn fig3a(task: &Task, cfg: &Figure3Config) -> Result<Figure3File, ReportError> {
    let fig = "figure 3a";
    let pose = sensed_pose(task, cfg.phi_deg.to_radians(), cfg.gap);
    let block: Vec<Point2<f64>> = task.part().vertices().iter().map(|v| pose * v).collect();
    // part vertices that touch an edge in some contact, in id order
    let mut verts: Vec<usize> = task
        .states()
        .basic_contacts()
        .iter()
        .filter_map(|c| match task.contacts().get(*c) {
            contact_model::BasicContact::VertexEdge { vertex, .. } => Some(vertex),
            contact_model::BasicContact::EdgeVertex { .. }
            | contact_model::BasicContact::VertexVertex { .. } => None,
        })
        .collect();
    verts.dedup();
    verts.sort_unstable();
    verts.dedup();
    verts.truncate(3);
    let (lo, hi) = block.iter().fold(
        (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(l, h), p| ((l.0.min(p.x), l.1.min(p.y)), (h.0.max(p.x), h.1.max(p.y))),
    );
    let size = (hi.0 - lo.0).max(hi.1 - lo.1) * 1.2;
    let scene = Window {
        x: (lo.0.min(0.0) - 0.1 * size, lo.0.min(0.0) + size),
        y: (lo.1.min(0.0) - 0.1 * size, lo.1.min(0.0) + size),
    };
    let env = task.environment();
    let edges: Vec<Vec<Point2<f64>>> = env.real_edges().map(|e| edge_region(task, e)).collect();
    let edge_lines: Vec<(Point2<f64>, Point2<f64>)> =
        env.real_edges().map(|e| env.segment(e)).collect();
    let count = 1 + verts.len();
    let u = task.uncertainty();
    let zoom = 4.0 * (u.vertex_radius + u.slip.norm() + u.position.norm()).max(0.05);
    let title = format!(
        "Figure 3a: uncertainty regions, sensed phi = {} deg",
        cfg.phi_deg
    );
    let svg = svg_panels(fig, &title, count, |k, area| {
        let err = plot_err(fig);
        let (win, caption) = if k == 0 {
            (scene, "part at the sensed pose".to_string())
        } else {
            let v = verts[k - 1];
            (
                Window::around(block[v], zoom),
                format!("vertex {} (zoom)", task.part().names()[v]),
            )
        };
        let mut chart = square_chart(area, fig, &caption, win, ("x (mm)", "y (mm)"))?;
        let ch = &mut chart;
        {
            for (e, poly) in edges.iter().enumerate() {
                let pts = clip(poly, &win);
                if pts.len() >= 3 {
                    ch.draw_series(std::iter::once(Polygon::new(
                        pts,
                        PALETTE[5 + e % 2].mix(0.45),
                    )))
                    .map_err(&err)?;
                }
            }
            for (a, b) in &edge_lines {
                let seg = clip(&[*a, *b, *b + Vector2::new(1e-9, 1e-9)], &win);
                if seg.len() >= 2 {
                    ch.draw_series(std::iter::once(PathElement::new(
                        seg,
                        BLACK.stroke_width(2),
                    )))
                    .map_err(&err)?;
                }
            }
            let outline = clip(&block, &win);
            if outline.len() >= 3 {
                let mut closed = outline.clone();
                closed.push(outline[0]);
                ch.draw_series(std::iter::once(PathElement::new(
                    closed,
                    PALETTE[0].stroke_width(2),
                )))
                .map_err(&err)?;
            }
            for &v in &verts {
                let region = vertex_region(task, v, &pose, 64);
                let pts = clip(&region, &win);
                if pts.len() >= 3 {
                    ch.draw_series(std::iter::once(Polygon::new(pts, PALETTE[1].mix(0.6))))
                        .map_err(&err)?;
                }
            }
            Ok(())
        }
    })?;
    let caption = format!(
        "Figure 3a: the part at a sensed pose {} (blue), the regions where its contact vertices can be \
         (vermillion) and where the obstacle edges {} can lie (shaded)",
        pose_words(task),
        edge_list(task)
    );
    Ok(("figure3a.svg".into(), caption, svg))
}

/// Figure 3c: sections of the configuration domains at the sensed
/// orientation, with the sensed reference point.
pub(super) fn fig3c(
    task: &Task,
    est: &AnalyticEstimator,
    cfg: &Figure3Config,
) -> Result<Figure3File, ReportError> {
    let fig = "figure 3c";
    let phi = cfg.phi_deg.to_radians();
    let pose = sensed_pose(task, phi, cfg.gap);
    let p = Point2::from(pose.translation.vector);
    let rot = nalgebra::Rotation2::new(phi);
    let u = task.uncertainty();
    let half = 3.0 * (cfg.gap + u.vertex_radius + u.slip.norm()).max(0.2);
    let env = task.environment();
    let win = Window::around(p, half);
    let contacts = est.basic_contacts();
    let mut inside = Vec::new();
    let title = format!("Figure 3c: DC sections at phi = {} deg", cfg.phi_deg);
    // the legend goes beside the plot, where it covers no domain
    let legend_width = 220;
    let svg = svg_panels_of_width(fig, &title, 1, PANEL_WIDTH + legend_width, |_, area| {
        let err = plot_err(fig);
        let (plot, side) = area.split_horizontally(PANEL_WIDTH);
        let mut entries: Vec<(String, RGBColor)> = Vec::new();
        let mut chart = square_chart(
            &plot,
            fig,
            "reference point (x, y)",
            win,
            ("x (mm)", "y (mm)"),
        )?;
        let ch = &mut chart;
        {
            for (i, c) in contacts.iter().enumerate() {
                let d = est.config_domain(i);
                let (Some((lo, hi)), contact_model::BasicContact::VertexEdge { vertex, edge }) =
                    (d.band_at(phi), task.contacts().get(*c))
                else {
                    continue;
                };
                let ed = &env.edges()[edge];
                let (n, dir) = (ed.normal.into_inner(), env.direction(edge));
                let base = ed.pivot.coords - rot * task.part().vertices()[vertex].coords;
                let l = 10.0 * half + 1000.0;
                let strip: Vec<Point2<f64>> = [(lo, -l), (lo, l), (hi, l), (hi, -l)]
                    .iter()
                    .map(|&(s, t)| Point2::from(base + n * s + dir * t))
                    .collect();
                let pts = clip(&strip, &win);
                let name = task.contacts().name(*c).to_string();
                if d.contains_at(p.x, p.y, phi) {
                    inside.push(name.clone());
                }
                if pts.len() >= 3 {
                    let color = PALETTE[i % PALETTE.len()];
                    ch.draw_series(std::iter::once(Polygon::new(pts, color.mix(0.35))))
                        .map_err(&err)?;
                    entries.push((format!("DC of {name}"), color));
                }
            }
            ch.draw_series(std::iter::once(Circle::new(
                (p.x, p.y),
                5,
                BLACK.stroke_width(2),
            )))
            .map_err(&err)?;
            // the legend, in the area beside the plot: one row per domain
            // drawn, then the sensed configuration
            let (x0, y0, step) = (8, 60, 20);
            let font = ("sans-serif", 12)
                .into_font()
                .into_text_style(&side)
                .pos(Pos::new(HPos::Left, VPos::Center));
            for (k, (label, color)) in entries.iter().enumerate() {
                let y = y0 + step * k as i32;
                side.draw(&Rectangle::new(
                    [(x0, y - 5), (x0 + 14, y + 5)],
                    color.mix(0.5).filled(),
                ))
                .map_err(&err)?;
                side.draw(&Text::new(label.clone(), (x0 + 22, y), font.clone()))
                    .map_err(&err)?;
            }
            let y = y0 + step * entries.len() as i32;
            side.draw(&Circle::new((x0 + 7, y), 4, BLACK.stroke_width(2)))
                .map_err(&err)?;
            side.draw(&Text::new(
                "sensed configuration",
                (x0 + 22, y),
                font.clone(),
            ))
            .map_err(&err)?;
            Ok(())
        }
    })?;
    let caption = format!(
        "Figure 3c: sections phi = {} deg of the configuration domains DC of the single contacts (bands at edge \
         turn 0; the on-line test widens them by the turn); the circle is the sensed configuration, which lies in {}",
        cfg.phi_deg,
        if inside.is_empty() {
            "no domain DC".to_string()
        } else {
            format!("DC of {}", inside.join(", "))
        }
    );
    Ok(("figure3c.svg".into(), caption, svg))
}
