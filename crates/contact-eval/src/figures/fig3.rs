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

use super::{PALETTE, plot_err};
use crate::error::EvalError;
use contact_domains::AnalyticEstimator;
use contact_domains::figure::{
    dual_to_wrench, edge_region, in_state_domain, single_contact_conditions, vertex_region,
};
use contact_model::cspace::Pose;
use contact_model::{StateIndex, Task};
use nalgebra::{Point2, Vector2};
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

fn fig_err(figure: &str, message: String) -> EvalError {
    EvalError::Plot {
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

/// The sensed pose of 3a/3c: orientation `phi`, translated so that the
/// block's lowest vertex is `gap` above the floor line and its leftmost
/// `gap` right of the wall line (for the default corner).
fn sensed_pose(task: &Task, phi: f64, gap: f64) -> Pose {
    let rot = nalgebra::Rotation2::new(phi);
    let pts: Vec<Vector2<f64>> = task.block.vertices.iter().map(|v| rot * v.coords).collect();
    // distance of each vertex from each edge line, along its normal
    let shift = |e: usize| {
        let edge = &task.edges[e];
        let n = edge.normal.into_inner();
        pts.iter()
            .map(|p| n.dot(&(p - edge.origin.coords)))
            .fold(f64::INFINITY, f64::min)
    };
    // solve n0 . t = gap - s0, n1 . t = gap - s1
    let (n0, n1) = (
        task.edges[0].normal.into_inner(),
        task.edges[1].normal.into_inner(),
    );
    let (b0, b1) = (gap - shift(0), gap - shift(1));
    let det = n0.x * n1.y - n0.y * n1.x;
    let t = if det.abs() > 1e-12 {
        Vector2::new((b0 * n1.y - b1 * n0.y) / det, (n0.x * b1 - n1.x * b0) / det)
    } else {
        n0 * b0
    };
    Pose::new(t, phi)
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
) -> Result<ChartContext<'a, SVGBackend<'b>, Coords>, EvalError> {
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

fn svg_panels(
    figure: &str,
    title: &str,
    count: usize,
    mut draw: impl FnMut(usize, &DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), EvalError>,
) -> Result<String, EvalError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (400 * count as u32, 440)).into_drawing_area();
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

fn state(task: &Task, figure: &str, number: u32) -> Result<StateIndex, EvalError> {
    task.states()
        .index_of_number(number)
        .ok_or_else(|| fig_err(figure, format!("the task has no state {number}")))
}

/// Figure 3a: the block at the sensed pose, and zooms on the contact
/// vertices with the vertex and edge uncertainty regions.
fn fig3a(task: &Task, cfg: &Figure3Config) -> Result<Figure3File, EvalError> {
    let fig = "figure 3a";
    let pose = sensed_pose(task, cfg.phi_deg.to_radians(), cfg.gap);
    let block: Vec<Point2<f64>> = task.block.vertices.iter().map(|v| pose * v).collect();
    // vertices that take part in some contact, in id order
    let mut verts: Vec<usize> = task
        .states()
        .basic_contacts()
        .iter()
        .map(|c| c.vertex)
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
    let edges: Vec<Vec<Point2<f64>>> = (0..2).map(|e| edge_region(task, e)).collect();
    let edge_lines: Vec<(Point2<f64>, Point2<f64>)> = task
        .edges
        .iter()
        .map(|e| (e.origin, e.origin + e.direction.into_inner() * e.length))
        .collect();
    let count = 1 + verts.len();
    let zoom = 4.0
        * (task.uncertainty.vertex_radius
            + task.uncertainty.slip.norm()
            + task.uncertainty.position.norm())
        .max(0.05);
    let title = format!(
        "Figure 3a: uncertainty regions, sensed phi = {} deg",
        cfg.phi_deg
    );
    let svg = svg_panels(fig, &title, count, |k, area| {
        let err = plot_err(fig);
        let (win, caption) = if k == 0 {
            (scene, "block at the sensed pose".to_string())
        } else {
            let v = verts[k - 1];
            (
                Window::around(block[v], zoom),
                format!("vertex {} (zoom)", task.block.names[v]),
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
    let caption = "Figure 3a: the block at a sensed pose near the corner (blue), the regions where its contact \
                   vertices can be (vermillion) and where the floor and wall edges can lie (shaded)";
    Ok(("figure3a.svg".into(), caption.into(), svg))
}

/// Figure 3c: sections of the configuration domains at the sensed
/// orientation, with the sensed reference point.
fn fig3c(
    task: &Task,
    est: &AnalyticEstimator,
    cfg: &Figure3Config,
) -> Result<Figure3File, EvalError> {
    let fig = "figure 3c";
    let phi = cfg.phi_deg.to_radians();
    let pose = sensed_pose(task, phi, cfg.gap);
    let p = Point2::from(pose.translation.vector);
    let rot = nalgebra::Rotation2::new(phi);
    let half =
        3.0 * (cfg.gap + task.uncertainty.vertex_radius + task.uncertainty.slip.norm()).max(0.2);
    let win = Window::around(p, half);
    let contacts = est.basic_contacts();
    let mut inside = Vec::new();
    let title = format!("Figure 3c: DC sections at phi = {} deg", cfg.phi_deg);
    let svg = svg_panels(fig, &title, 1, |_, area| {
        let err = plot_err(fig);
        let mut chart = square_chart(
            area,
            fig,
            "reference point (x, y)",
            win,
            ("x (mm)", "y (mm)"),
        )?;
        let ch = &mut chart;
        {
            for (i, c) in contacts.iter().enumerate() {
                let d = est.config_domain(i);
                let (lo, hi) = d.band_at(phi);
                let edge = &task.edges[c.edge];
                let (n, dir) = (edge.normal.into_inner(), edge.direction.into_inner());
                let base = edge.origin.coords - rot * task.block.vertices[c.vertex].coords;
                let l = 10.0 * half + 1000.0;
                let strip: Vec<Point2<f64>> = [(lo, -l), (lo, l), (hi, l), (hi, -l)]
                    .iter()
                    .map(|&(s, t)| Point2::from(base + n * s + dir * t))
                    .collect();
                let pts = clip(&strip, &win);
                let name = format!("{}-{}", task.block.names[c.vertex], edge.name);
                if d.contains_at(p.x, p.y, phi) {
                    inside.push(name.clone());
                }
                if pts.len() >= 3 {
                    let color = PALETTE[i % PALETTE.len()];
                    ch.draw_series(std::iter::once(Polygon::new(pts, color.mix(0.35))))
                        .map_err(&err)?
                        .label(format!("DC of {name}"))
                        .legend(move |(x, y)| {
                            Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.mix(0.5).filled())
                        });
                }
            }
            ch.draw_series(std::iter::once(Circle::new(
                (p.x, p.y),
                5,
                BLACK.stroke_width(2),
            )))
            .map_err(&err)?
            .label("sensed configuration")
            .legend(|(x, y)| Circle::new((x + 7, y), 4, BLACK.stroke_width(2)));
            ch.configure_series_labels()
                .position(SeriesLabelPosition::LowerRight)
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .draw()
                .map_err(&err)?;
            Ok(())
        }
    })?;
    let caption = format!(
        "Figure 3c: sections phi = {} deg of the configuration domains DC of the single contacts (bands at edge \
         turn 0; the on-line test widens them by the turn); the circle is the sensed configuration, which lies in {}",
        cfg.phi_deg,
        if inside.is_empty() {
            "no domain DC, as in the paper's figure".to_string()
        } else {
            format!("DC of {}", inside.join(", "))
        }
    );
    Ok(("figure3c.svg".into(), caption, svg))
}

/// Dual-plane windows, one per torque sign present: fitted around the dual
/// points of forces along each contact's (enlarged) friction cone through
/// its nominal contact point, at sensed orientation `phi`. Those points
/// span the force domains of the contacts and of their combinations.
fn dual_windows(
    task: &Task,
    est: &AnalyticEstimator,
    contacts: &[usize],
    phi: f64,
) -> Vec<(f64, Window)> {
    let g = task.block.grasp.coords;
    let table = est.basic_contacts();
    let (s, c) = phi.sin_cos();
    // points per sign
    let mut pts: [Vec<Vector2<f64>>; 2] = [Vec::new(), Vec::new()];
    let mut band: f64 = 0.0;
    for &i in contacts {
        let Some(bc) = table.get(i) else { continue };
        let p0 = task.block.vertices[bc.vertex].coords - g;
        let [g0, g1] = est.contact_force(i).generators_at(s, c);
        for t in 0..=16 {
            let w = t as f64 / 16.0;
            let f = g0 * (1.0 - w) + g1 * w;
            let tau = p0.x * f.y - p0.y * f.x;
            if tau.abs() > 1e-9 * f.norm() * p0.norm() {
                let q = Vector2::new(f.y, -f.x) / tau;
                pts[usize::from(tau < 0.0)].push(q);
                // the width of the contact-point band is about
                // (region size) |q|^2
                band = band.max(q.norm_squared());
            }
        }
    }
    let u = &task.uncertainty;
    let region = u.vertex_radius + u.slip.norm() + u.position.norm();
    let min_half = 20.0 * region * band.max(1e-12);
    let cap = 4.0 * band.sqrt().max(1e-9);
    [1.0, -1.0]
        .iter()
        .zip(&pts)
        .filter(|(_, p)| !p.is_empty())
        .map(|(&sign, p)| {
            let (lo, hi) = p.iter().fold(
                (
                    Vector2::repeat(f64::INFINITY),
                    Vector2::repeat(f64::NEG_INFINITY),
                ),
                |(lo, hi), q| (lo.inf(q), hi.sup(q)),
            );
            let mid = (lo + hi) / 2.0;
            let half = (0.6 * (hi - lo).max()).max(min_half).min(cap);
            (sign, Window::around(Point2::from(mid), half))
        })
        .collect()
}

/// The involved contacts of some states (table entries of all their
/// realizations).
fn contacts_of(est: &AnalyticEstimator, states: &[StateIndex]) -> Vec<usize> {
    let mut v: Vec<usize> = states
        .iter()
        .flat_map(|&k| est.realizations(k).concat())
        .collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// A raster of classes over dual-plane windows (one panel each), drawn as
/// run-length rectangles; `classify(q, sign)` gives a class (0 = nothing).
fn dual_panels<F>(
    figure: &str,
    title: &str,
    windows: &[(f64, Window)],
    grid: usize,
    classes: &[(&str, RGBAColor)],
    legend: SeriesLabelPosition,
    classify: F,
) -> Result<String, EvalError>
where
    F: Fn(&Vector2<f64>, f64) -> usize,
{
    if windows.is_empty() {
        return Err(fig_err(
            figure,
            "no force direction of these contacts has a non-zero torque".into(),
        ));
    }
    let n = grid.max(10);
    svg_panels(figure, title, windows.len(), |k, area| {
        let err = plot_err(figure);
        let (sign, win) = windows[k];
        let step = (win.x.1 - win.x.0) / n as f64;
        let caption = if sign > 0.0 { "tau > 0" } else { "tau < 0" };
        let mut chart = square_chart(
            area,
            figure,
            caption,
            win,
            ("q1 = fy / tau (1/mm)", "q2 = -fx / tau (1/mm)"),
        )?;
        let ch = &mut chart;
        {
            for j in 0..n {
                let y = win.y.0 + (j as f64 + 0.5) * step;
                let mut run_start = 0;
                let mut run_class = 0;
                for i in 0..=n {
                    let c = if i < n {
                        classify(&Vector2::new(win.x.0 + (i as f64 + 0.5) * step, y), sign)
                    } else {
                        usize::MAX
                    };
                    if c != run_class {
                        if run_class != 0 && run_class <= classes.len() {
                            let x0 = win.x.0 + run_start as f64 * step;
                            let x1 = win.x.0 + i as f64 * step;
                            let color = classes[run_class - 1].1;
                            ch.draw_series(std::iter::once(Rectangle::new(
                                [(x0, y - step / 2.0), (x1, y + step / 2.0)],
                                color.filled(),
                            )))
                            .map_err(&err)?;
                        }
                        run_start = i;
                        run_class = c;
                    }
                }
            }
            for (name, color) in classes {
                let color = *color;
                ch.draw_series(std::iter::once(Rectangle::new(
                    [(0.0, 0.0), (0.0, 0.0)],
                    color.filled(),
                )))
                .map_err(&err)?
                .label(*name)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled())
                });
            }
            ch.configure_series_labels()
                .position(legend.clone())
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .draw()
                .map_err(&err)?;
            Ok(())
        }
    })
}

/// Figure 3d: the contact-point and direction conditions of one single
/// contact and their intersection `DGr`.
fn fig3d(
    task: &Task,
    est: &AnalyticEstimator,
    cfg: &Figure3Config,
) -> Result<Figure3File, EvalError> {
    let fig = "figure 3d";
    let k = state(task, fig, cfg.single_state)?;
    let reals = est.realizations(k);
    let i = match reals.as_slice() {
        [r] if r.len() == 1 => r[0],
        _ => {
            return Err(fig_err(
                fig,
                format!("state {} is not a single basic contact", cfg.single_state),
            ));
        }
    };
    let phi = cfg.phi_deg.to_radians();
    let classes = [
        ("contact-point condition (cc)", PALETTE[5].mix(0.45)),
        ("direction condition (dc)", PALETTE[4].mix(0.45)),
        ("DGr = cc and dc", PALETTE[0].mix(0.95)),
    ];
    let name = &task.states().get(k).name;
    let title = format!(
        "Figure 3d: DGr of state {} ({name}) at phi = {} deg",
        cfg.single_state, cfg.phi_deg
    );
    let windows = dual_windows(task, est, &[i], phi);
    let svg = dual_panels(
        fig,
        &title,
        &windows,
        cfg.grid,
        &classes,
        SeriesLabelPosition::UpperRight,
        |q, sign| {
            let (f, tau) = dual_to_wrench(q, sign);
            match single_contact_conditions(est, i, phi, &f, tau) {
                (true, true) => 3,
                (true, false) => 1,
                (false, true) => 2,
                (false, false) => 0,
            }
        },
    )?;
    let caption = format!(
        "Figure 3d: dual plane of forces for state {} ({name}) at phi = {} deg: the contact-point condition, the \
         direction condition and their intersection, the force realization domain DGr",
        cfg.single_state, cfg.phi_deg
    );
    Ok(("figure3d.svg".into(), caption, svg))
}

/// Figures 3e and 3f: two single-contact states, then their two-contact
/// state, at one orientation.
fn fig3ef(
    task: &Task,
    est: &AnalyticEstimator,
    cfg: &Figure3Config,
) -> Result<[Figure3File; 2], EvalError> {
    let phi = cfg.phi_pair_deg.to_radians();
    let a = state(task, "figure 3e", cfg.pair_states.0)?;
    let b = state(task, "figure 3e", cfg.pair_states.1)?;
    let ab = state(task, "figure 3f", cfg.double_state)?;
    let st = task.states();
    let (na, nb, nab) = (&st.get(a).name, &st.get(b).name, &st.get(ab).name);
    let windows = dual_windows(task, est, &contacts_of(est, &[a, b, ab]), phi);
    let la = format!("DGr of state {} ({na})", cfg.pair_states.0);
    let lb = format!("DGr of state {} ({nb})", cfg.pair_states.1);
    let e_classes = [
        (la.as_str(), PALETTE[0].mix(0.6)),
        (lb.as_str(), PALETTE[1].mix(0.6)),
        ("both", PALETTE[3].mix(0.8)),
    ];
    let member = |k: StateIndex, q: &Vector2<f64>, sign: f64| {
        let (f, tau) = dual_to_wrench(q, sign);
        in_state_domain(est, k, phi, &f, tau)
    };
    let title_e = format!(
        "Figure 3e: states {} and {} at phi = {} deg",
        cfg.pair_states.0, cfg.pair_states.1, cfg.phi_pair_deg
    );
    let e = dual_panels(
        "figure 3e",
        &title_e,
        &windows,
        cfg.grid,
        &e_classes,
        SeriesLabelPosition::UpperLeft,
        |q, s| match (member(a, q, s), member(b, q, s)) {
            (true, true) => 3,
            (true, false) => 1,
            (false, true) => 2,
            _ => 0,
        },
    )?;
    let lab = format!("DGr of state {} ({nab})", cfg.double_state);
    let f_classes = [
        (
            "single-contact domains (3e)",
            RGBColor(190, 190, 190).mix(0.6),
        ),
        (lab.as_str(), PALETTE[2].mix(0.85)),
    ];
    let title_f = format!(
        "Figure 3f: state {} at phi = {} deg",
        cfg.double_state, cfg.phi_pair_deg
    );
    let f = dual_panels(
        "figure 3f",
        &title_f,
        &windows,
        cfg.grid,
        &f_classes,
        SeriesLabelPosition::UpperLeft,
        |q, s| {
            if member(a, q, s) || member(b, q, s) {
                1
            } else if member(ab, q, s) {
                2
            } else {
                0
            }
        },
    )?;
    Ok([
        (
            "figure3e.svg".into(),
            format!(
                "Figure 3e: force domains DGr of states {} ({na}) and {} ({nb}) at phi = {} deg",
                cfg.pair_states.0, cfg.pair_states.1, cfg.phi_pair_deg
            ),
            e,
        ),
        (
            "figure3f.svg".into(),
            format!(
                "Figure 3f: force domain DGr of state {} ({nab}), the non-negative combinations of its contacts' forces, \
                 at phi = {} deg",
                cfg.double_state, cfg.phi_pair_deg
            ),
            f,
        ),
    ])
}

/// Every panel of Figure 3 (3a, 3c, 3d, 3e, 3f) as `(file, caption, svg)`.
pub fn figure3(
    task: &Task,
    est: &AnalyticEstimator,
    cfg: &Figure3Config,
) -> Result<Vec<Figure3File>, EvalError> {
    let [e, f] = fig3ef(task, est, cfg)?;
    Ok(vec![
        fig3a(task, cfg)?,
        fig3c(task, est, cfg)?,
        fig3d(task, est, cfg)?,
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
