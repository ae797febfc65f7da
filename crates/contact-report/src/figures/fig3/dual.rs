//! Figures 3d, 3e and 3f: force domains in the dual plane.

use super::{Figure3Config, Figure3File, Window, fig_err, square_chart, svg_panels};
use crate::error::ReportError;
use crate::figures::{PALETTE, plot_err};
use contact_domains::AnalyticEstimator;
use contact_domains::figure::{dual_to_wrench, in_state_domain, single_contact_conditions};
use contact_model::{StateIndex, Task};
use nalgebra::{Point2, Vector2};
use plotters::prelude::*;

/// Dual-plane windows, one per torque sign present: fitted around the dual
/// points of forces along each contact's (enlarged) friction cone through
/// its nominal contact point, at sensed orientation `phi`. Those points
/// span the force domains of the contacts and of their combinations.
pub(super) fn dual_windows(
    task: &Task,
    est: &AnalyticEstimator,
    contacts: &[usize],
    phi: f64,
) -> Vec<(f64, Window)> {
    let g = task.part().grasp().coords;
    let table = est.basic_contacts();
    let (s, c) = phi.sin_cos();
    // points per sign
    let mut pts: [Vec<Vector2<f64>>; 2] = [Vec::new(), Vec::new()];
    let mut band: f64 = 0.0;
    for &i in contacts {
        let Some(bc) = table.get(i) else { continue };
        // the contact point: the part vertex, or the middle of the part edge
        let p0 = match task.contacts().get(*bc) {
            contact_model::BasicContact::VertexEdge { vertex, .. }
            | contact_model::BasicContact::VertexVertex { vertex, .. } => {
                task.part().vertices()[vertex].coords - g
            }
            contact_model::BasicContact::EdgeVertex { edge, .. } => {
                let (a, b) = task.part().edge_ends(edge);
                (task.part().vertices()[a].coords + task.part().vertices()[b].coords) / 2.0 - g
            }
        };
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
    let u = task.uncertainty();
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
) -> Result<String, ReportError>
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
pub(super) fn fig3d(
    task: &Task,
    est: &AnalyticEstimator,
    cfg: &Figure3Config,
    k: StateIndex,
    rule: &str,
) -> Result<Figure3File, ReportError> {
    let fig = "figure 3d";
    let number = task.states().get(k).number;
    let i = match est.realizations(k).as_slice() {
        [r] if r.len() == 1 => r[0],
        _ => {
            return Err(fig_err(
                fig,
                format!("state {number} is not a single basic contact"),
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
        "Figure 3d: DGr of state {number} ({name}) at phi = {} deg",
        cfg.phi_deg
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
        "Figure 3d: dual plane of forces for state {number} ({name}; {rule}) at phi = {} deg: the contact-point \
         condition, the direction condition and their intersection, the force realization domain DGr",
        cfg.phi_deg
    );
    Ok(("figure3d.svg".into(), caption, svg))
}

/// Figures 3e and 3f: two single-contact states, then their two-contact
/// state, at one orientation.
pub(super) fn fig3ef(
    task: &Task,
    est: &AnalyticEstimator,
    cfg: &Figure3Config,
    (a, b, ab): (StateIndex, StateIndex, StateIndex),
    rule: &str,
) -> Result<[Figure3File; 2], ReportError> {
    let phi = cfg.phi_pair_deg.to_radians();
    let st = task.states();
    let (na, nb, nab) = (&st.get(a).name, &st.get(b).name, &st.get(ab).name);
    let (ka, kb, kab) = (st.get(a).number, st.get(b).number, st.get(ab).number);
    let windows = dual_windows(task, est, &contacts_of(est, &[a, b, ab]), phi);
    let la = format!("DGr of state {ka} ({na})");
    let lb = format!("DGr of state {kb} ({nb})");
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
        "Figure 3e: states {ka} and {kb} at phi = {} deg",
        cfg.phi_pair_deg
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
    let lab = format!("DGr of state {kab} ({nab})");
    let f_classes = [
        (
            "single-contact domains (3e)",
            RGBColor(190, 190, 190).mix(0.6),
        ),
        (lab.as_str(), PALETTE[2].mix(0.85)),
    ];
    let title_f = format!("Figure 3f: state {kab} at phi = {} deg", cfg.phi_pair_deg);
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
                "Figure 3e: force domains DGr of states {ka} ({na}) and {kb} ({nb}), the single contacts of \
                 state {kab} ({nab}; {rule}), at phi = {} deg",
                cfg.phi_pair_deg
            ),
            e,
        ),
        (
            "figure3f.svg".into(),
            format!(
                "Figure 3f: force domain DGr of state {kab} ({nab}), the two-contact state of 3e's states {ka} and \
                 {kb}: the non-negative combinations of its contacts' forces, at phi = {} deg",
                cfg.phi_pair_deg
            ),
            f,
        ),
    ])
}
