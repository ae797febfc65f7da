//! Figure 3 of the paper, drawn from the analytical domains of
//! `contact-domains` (its [`contact_domains::figure`] data):
//!
//! * 3a: the part at a sensed pose (near the corner, for an environment
//!   of two edges), and zooms on its contact vertices with the uncertainty
//!   regions of the vertex and of the obstacle edges;
//! * 3c: sections `phi = phi_o` of the configuration domains `DC` of the
//!   single contacts (bands of the reference point), with the sensed point;
//! * 3d: the dual plane for one single contact: the contact-point condition
//!   (cc), the direction condition (dc) and their intersection `DGr`;
//! * 3e: `DGr` of two single-contact states at one orientation; 3f: the
//!   domain of their two-contact state.
//!
//! The states are the task's own, picked by what the panel needs
//! ([`Figure3States::pick`]), never by the paper's state numbers.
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
use contact_model::{BasicContact, StateIndex, Task};
use nalgebra::Point2;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// Which orientations and states Figure 3 shows. The states are picked
/// from the task's own derived states by what each panel needs (see
/// [`Figure3States::pick`]) unless given here by number.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Figure3Config {
    /// Sensed orientation of 3a, 3c and 3d, degrees.
    pub phi_deg: f64,
    /// Orientation of 3e and 3f, degrees.
    pub phi_pair_deg: f64,
    /// State number of the single contact of 3d (`None`: the task's first
    /// state of one basic contact).
    pub single_state: Option<u32>,
    /// State number of the two-contact state of 3f (`None`: picked, see
    /// [`Figure3States::pick`]); 3e draws the states of its two contacts.
    pub double_state: Option<u32>,
    /// Gap of the sensed part from each edge in 3a and 3c, mm.
    pub gap: f64,
    /// Grid points per side of the dual-plane rasters.
    pub grid: usize,
}

/// The paper's orientations: 3a-3d at 2 degrees, 3e-3f at -2 degrees.
pub const PAPER_PHI_DEG: (f64, f64) = (2.0, -2.0);

impl Default for Figure3Config {
    fn default() -> Self {
        Figure3Config {
            phi_deg: PAPER_PHI_DEG.0,
            phi_pair_deg: PAPER_PHI_DEG.1,
            single_state: None,
            double_state: None,
            gap: 0.3,
            grid: 320,
        }
    }
}

impl Figure3Config {
    /// The orientations a user asked for: `phi_deg` draws every panel at
    /// that orientation, `phi_pair_deg` sets 3e-3f apart; with neither,
    /// the paper's ([`PAPER_PHI_DEG`]).
    pub fn at(phi_deg: Option<f64>, phi_pair_deg: Option<f64>) -> Figure3Config {
        let d = Figure3Config::default();
        Figure3Config {
            phi_deg: phi_deg.unwrap_or(d.phi_deg),
            phi_pair_deg: phi_pair_deg.or(phi_deg).unwrap_or(d.phi_pair_deg),
            ..d
        }
    }
}

/// The states Figure 3d-3f draw, with how each was chosen (for the
/// captions).
#[derive(Clone, Debug, PartialEq)]
pub struct Figure3States {
    /// 3d: a state of one basic contact.
    pub single: Option<StateIndex>,
    /// 3e-3f: a state of two basic contacts, each a state of its own, and
    /// those two states; `(a, b, ab)`.
    pub pair: Option<(StateIndex, StateIndex, StateIndex)>,
    /// How the single state was chosen ("given" or the rule).
    pub single_rule: String,
    /// How the two-contact state was chosen.
    pub pair_rule: String,
}

impl Figure3States {
    /// The states of 3d-3f: those `cfg` names, or else, from the task's
    /// state list in order, for 3d the first state of a single basic
    /// contact (one realization, one contact) whose dual plane has a
    /// panel, and for 3e-3f the first state of two basic contacts that
    /// are each a state of their own, preferring two contacts on
    /// different environment features (an edge or a vertex of an
    /// obstacle) over two on the same one. On the paper's task these are
    /// its choice: state 1 (A-floor), and 4 (B-floor+A-wall) with 3 and 5.
    /// A named state that does not fit is an error; a task with no state
    /// that fits gets `None` (the panel is not drawn).
    pub fn pick(
        task: &Task,
        est: &AnalyticEstimator,
        cfg: &Figure3Config,
    ) -> Result<Figure3States, ReportError> {
        let st = task.states();
        let single_contact = |k: StateIndex| match est.realizations(k).as_slice() {
            [r] if r.len() == 1 => Some(r[0]),
            _ => None,
        };
        let drawable =
            |i: usize| !dual::dual_windows(task, est, &[i], cfg.phi_deg.to_radians()).is_empty();
        let (single, single_rule) = match cfg.single_state {
            Some(n) => {
                let k = state(task, "figure 3d", n)?;
                if single_contact(k).is_none() {
                    return Err(fig_err(
                        "figure 3d",
                        format!("state {n} is not a single basic contact"),
                    ));
                }
                (Some(k), "given".to_string())
            }
            None => {
                let first = st
                    .iter()
                    .map(|(k, _)| k)
                    .find(|&k| single_contact(k).is_some());
                let k = st
                    .iter()
                    .map(|(k, _)| k)
                    .find(|&k| single_contact(k).is_some_and(drawable));
                let rule = match first {
                    Some(f) if Some(f) != k => format!(
                        "the task's first state of one basic contact whose forces have a torque about the \
                         grasp (state {}'s have none)",
                        st.get(f).number
                    ),
                    _ => "the task's first state of one basic contact".to_string(),
                };
                (k, rule)
            }
        };
        // the state of table entry i alone
        let alone = |i: usize| {
            st.iter()
                .map(|(k, _)| k)
                .find(|&k| single_contact(k) == Some(i))
        };
        let contacts = est.basic_contacts();
        let feature = |i: usize| match task.contacts().get(contacts[i]) {
            BasicContact::VertexEdge { edge, .. } => (0, edge),
            BasicContact::EdgeVertex { vertex, .. } => (1, vertex),
            BasicContact::VertexVertex { env_vertex, .. } => (2, env_vertex),
        };
        let pair_of = |ab: StateIndex| match est.realizations(ab).as_slice() {
            [r] if r.len() == 2 => {
                let (a, b) = (alone(r[0])?, alone(r[1])?);
                Some((a.min(b), a.max(b), ab, feature(r[0]) != feature(r[1])))
            }
            _ => None,
        };
        let (pair, pair_rule) = match cfg.double_state {
            Some(n) => {
                let ab = state(task, "figure 3f", n)?;
                let Some((a, b, ab, _)) = pair_of(ab) else {
                    return Err(fig_err(
                        "figure 3f",
                        format!(
                            "state {n} is not two basic contacts that are each a state of their own"
                        ),
                    ));
                };
                (Some((a, b, ab)), "given".to_string())
            }
            None => {
                let pairs: Vec<_> = st.iter().filter_map(|(k, _)| pair_of(k)).collect();
                match pairs.iter().find(|p| p.3).or(pairs.first()) {
                    Some(&(a, b, ab, apart)) => (
                        Some((a, b, ab)),
                        if apart {
                            "the task's first state of two basic contacts on different environment features, \
                             each contact a state of its own"
                        } else {
                            "the task's first state of two basic contacts, each a state of its own (none has \
                             its two on different environment features)"
                        }
                        .to_string(),
                    ),
                    None => (None, String::new()),
                }
            }
        };
        Ok(Figure3States {
            single,
            pair,
            single_rule,
            pair_rule,
        })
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
/// A panel whose states the task lacks (no state of one basic contact for
/// 3d; none of two contacts that are each a state for 3e-3f) is left out.
pub fn figure3(
    task: &Task,
    est: &AnalyticEstimator,
    cfg: &Figure3Config,
) -> Result<Vec<Figure3File>, ReportError> {
    let picked = Figure3States::pick(task, est, cfg)?;
    let mut out = vec![
        physical::fig3a(task, cfg)?,
        physical::fig3c(task, est, cfg)?,
    ];
    if let Some(k) = picked.single {
        out.push(dual::fig3d(task, est, cfg, k, &picked.single_rule)?);
    }
    if let Some(pair) = picked.pair {
        let [e, f] = dual::fig3ef(task, est, cfg, pair, &picked.pair_rule)?;
        out.push(e);
        out.push(f);
    }
    Ok(out)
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
