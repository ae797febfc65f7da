//! The state atlas: the part drawn in every derived state of a task,
//! labelled, and the contiguity graph. A user checks a task file by looking
//! at it: every state should be a contact formation they recognize.
//!
//! Each panel shows the environment's real edges (black) over the obstacle
//! (shaded), the sampling region of the reference point (dotted), and the
//! part at a configuration of the state ([`contact_model::derive::representative_pose`]),
//! with its contact points marked. The window is the same in every panel.

use super::{PALETTE, plot_err};
use crate::error::ReportError;
use contact_model::cspace::Geometry;
use contact_model::derive::representative_pose;
use contact_model::{Occurrence, StateIndex, Task};
use nalgebra::Point2;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Panels per row of the atlas.
const COLUMNS: usize = 4;
/// Side of one panel, px.
const PANEL: u32 = 300;

fn bounds(pts: impl Iterator<Item = Point2<f64>>) -> ((f64, f64), (f64, f64)) {
    pts.fold(
        (
            (f64::INFINITY, f64::NEG_INFINITY),
            (f64::INFINITY, f64::NEG_INFINITY),
        ),
        |((x0, x1), (y0, y1)), p| ((x0.min(p.x), x1.max(p.x)), (y0.min(p.y), y1.max(p.y))),
    )
}

/// The state atlas of `task` as an SVG: one panel per state.
pub fn state_atlas(task: &Task) -> Result<String, ReportError> {
    let fig = "state atlas";
    let err = plot_err(fig);
    let scene = task.scene();
    let states = task.states();
    let poses: Vec<_> = states
        .iter()
        .map(|(_, s)| representative_pose(&scene, task.uncertainty(), s))
        .collect();
    // one window for all panels: the region plus the part around it
    let reach = task
        .part()
        .vertices()
        .iter()
        .map(|v| v.coords.norm())
        .fold(0.0, f64::max);
    let ((x0, x1), (y0, y1)) = bounds(task.sampling().corners.iter().copied());
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let half = ((x1 - x0).max(y1 - y0) / 2.0 + reach) * 1.05;
    let win = ((cx - half, cx + half), (cy - half, cy + half));
    let env = task.environment();
    let nominal = Geometry::nominal(task.part(), env);
    let n = states.len();
    let rows = n.div_ceil(COLUMNS).max(1);
    let mut svg = String::new();
    {
        let size = (PANEL * COLUMNS as u32, PANEL * rows as u32 + 40);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let body = root
            .titled(
                &format!("State atlas of {}: {} states", task.name(), n),
                ("sans-serif", 20),
            )
            .map_err(&err)?;
        let panels = body.split_evenly((rows, COLUMNS));
        for ((i, s), area) in states.iter().zip(&panels) {
            let note = match s.occurrence {
                Occurrence::Nominal => "",
                Occurrence::UnderDeviations => " (under deviations)",
                Occurrence::AtExtremes => " (at the extremes)",
            };
            let caption = format!("{}: {}{}", s.number, s.name, note);
            let mut chart = ChartBuilder::on(area)
                .caption(&caption, ("sans-serif", 11))
                .margin(6)
                .build_cartesian_2d(win.0.0..win.0.1, win.1.0..win.1.1)
                .map_err(&err)?;
            // the obstacles, shaded
            for o in env.obstacles() {
                let pts: Vec<(f64, f64)> = env.vertices()[o.vertices.clone()]
                    .iter()
                    .map(|v| (v.point.x, v.point.y))
                    .collect();
                chart
                    .draw_series(std::iter::once(Polygon::new(pts, RGBColor(220, 220, 220))))
                    .map_err(&err)?;
            }
            for e in env.real_edges() {
                let (a, b) = env.segment(e);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(a.x, a.y), (b.x, b.y)],
                        BLACK.stroke_width(2),
                    )))
                    .map_err(&err)?;
            }
            let mut region: Vec<(f64, f64)> =
                task.sampling().corners.iter().map(|p| (p.x, p.y)).collect();
            if let Some(first) = region.first().copied() {
                region.push(first);
            }
            chart
                .draw_series(std::iter::once(PathElement::new(
                    region,
                    RGBColor(150, 150, 150).stroke_width(1),
                )))
                .map_err(&err)?;
            let Some(pose) = poses[i.0] else {
                continue;
            };
            let mut outline: Vec<(f64, f64)> = task
                .part()
                .vertices()
                .iter()
                .map(|v| {
                    let w = pose * v;
                    (w.x, w.y)
                })
                .collect();
            let color = PALETTE[(s.contacts.len() - 1).min(PALETTE.len() - 1)];
            chart
                .draw_series(std::iter::once(Polygon::new(
                    outline.clone(),
                    color.mix(0.35),
                )))
                .map_err(&err)?;
            outline.push(outline[0]);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    outline,
                    color.stroke_width(2),
                )))
                .map_err(&err)?;
            let points: Vec<(f64, f64)> = s
                .contacts
                .iter()
                .map(|c| {
                    let (p, _) = nominal.contact_frame(&pose, task.contacts().get(c));
                    (p.x, p.y)
                })
                .collect();
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|p| Circle::new(*p, 3, PALETTE[1].filled())),
                )
                .map_err(&err)?;
        }
        root.present().map_err(&err)?;
    }
    Ok(svg)
}

/// Font size of a contiguity node's label, px.
const NODE_FONT: u32 = 13;

/// Radius of a contiguity node, px: 12 for labels of up to two digits
/// (a digit of the 13 px sans-serif font is about 7.5 px wide), and wider
/// for longer ones so that the label stays inside with a margin.
fn node_radius(label: &str) -> u32 {
    let half_width = (label.len() as f64 * 0.58 * NODE_FONT as f64 / 2.0).ceil() as u32;
    12.max(half_width + 4)
}

/// The contiguity graph as an SVG: states in rows by their number of
/// contacts, joined where one's contacts are a proper subset of the
/// other's and no state lies between them (the cover relation; the full
/// relation is its transitive closure).
pub fn contiguity_graph(task: &Task) -> Result<String, ReportError> {
    let fig = "contiguity graph";
    let err = plot_err(fig);
    let states = task.states();
    let n = states.len();
    let mut layers: Vec<Vec<StateIndex>> = Vec::new();
    for (i, s) in states.iter() {
        let k = s.contacts.len();
        if layers.len() < k {
            layers.resize(k, Vec::new());
        }
        layers[k - 1].push(i);
    }
    let width = layers.iter().map(Vec::len).max().unwrap_or(1).max(1);
    let (w, h) = (
        (90 * width as u32).max(400),
        110 * layers.len().max(1) as u32 + 40,
    );
    let mut pos = vec![(0.0, 0.0); n];
    for (row, layer) in layers.iter().enumerate() {
        for (col, s) in layer.iter().enumerate() {
            let x = (col as f64 + 0.5) / layer.len() as f64;
            let y = 1.0 - (row as f64 + 0.5) / layers.len() as f64;
            pos[s.0] = (x, y);
        }
    }
    let covers = |a: StateIndex, b: StateIndex| {
        let (ca, cb) = (&states.get(a).contacts, &states.get(b).contacts);
        ca.is_proper_subset_of(cb)
            && !states.iter().any(|(_, m)| {
                ca.is_proper_subset_of(&m.contacts) && m.contacts.is_proper_subset_of(cb)
            })
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let body = root
            .titled(
                &format!("Contiguity of {}: rows by number of contacts", task.name()),
                ("sans-serif", 18),
            )
            .map_err(&err)?;
        let mut chart = ChartBuilder::on(&body)
            .margin(20)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(&err)?;
        for (a, _) in states.iter() {
            for (b, _) in states.iter() {
                if covers(a, b) {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![pos[a.0], pos[b.0]],
                            RGBColor(120, 120, 120).stroke_width(1),
                        )))
                        .map_err(&err)?;
                }
            }
        }
        for (i, s) in states.iter() {
            let color = PALETTE[(s.contacts.len() - 1).min(PALETTE.len() - 1)];
            let label = s.number.to_string();
            chart
                .draw_series(std::iter::once(Circle::new(
                    pos[i.0],
                    node_radius(&label),
                    color.filled(),
                )))
                .map_err(&err)?;
            // centred on the node (plotters anchors text at its top left)
            chart
                .draw_series(std::iter::once(Text::new(
                    label,
                    pos[i.0],
                    ("sans-serif", NODE_FONT)
                        .into_font()
                        .color(&WHITE)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                )))
                .map_err(&err)?;
        }
        root.present().map_err(&err)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::testing::svg_texts;

    fn task(name: &str) -> Task {
        let path = format!("{}/../../data/tasks/{name}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).expect("task file");
        Task::from_toml_str(&text, &path).expect("valid task")
    }

    #[test]
    fn the_atlas_labels_every_state_of_every_shipped_task() {
        for name in ["block-corner.toml", "peg-in-hole.toml", "block-step.toml"] {
            let t = task(name);
            let svg = state_atlas(&t).expect("atlas");
            let texts = svg_texts(&svg);
            for (_, s) in t.states().iter() {
                assert!(
                    texts
                        .iter()
                        .any(|x| x.starts_with(&format!("{}: {}", s.number, s.name))),
                    "{name}: no panel for state {}",
                    s.name
                );
            }
            // every nominal state is drawn at a configuration of it
            let scene = t.scene();
            for (_, s) in t
                .states()
                .iter()
                .filter(|(_, s)| s.occurrence == Occurrence::Nominal)
            {
                assert!(
                    representative_pose(&scene, t.uncertainty(), s).is_some(),
                    "{name}: no configuration of {}",
                    s.name
                );
            }
        }
    }

    #[test]
    fn the_contiguity_graph_names_every_state() {
        let t = task("block-corner.toml");
        let svg = contiguity_graph(&t).expect("graph");
        let texts = svg_texts(&svg);
        for n in 1..=9 {
            assert!(texts.contains(&n.to_string()), "state {n}");
        }
    }

    /// Every node label of the contiguity graph is centred on its circle
    /// and narrower than it (two-digit labels used to start at the centre
    /// and spill out to the right).
    #[test]
    fn contiguity_labels_fit_inside_their_circles() {
        let t = task("peg-in-hole.toml");
        let svg = contiguity_graph(&t).expect("graph");
        let doc = roxmltree::Document::parse(&svg).expect("valid SVG");
        let num = |n: roxmltree::Node, a: &str| -> f64 {
            n.attribute(a)
                .and_then(|v| v.parse().ok())
                .unwrap_or(f64::NAN)
        };
        let circles: Vec<(f64, f64, f64)> = doc
            .descendants()
            .filter(|n| n.has_tag_name("circle"))
            .map(|n| (num(n, "cx"), num(n, "cy"), num(n, "r")))
            .collect();
        let mut seen = 0;
        for n in doc.descendants().filter(|n| n.has_tag_name("text")) {
            let label = n.text().unwrap_or("").trim();
            if label.parse::<u32>().is_err() {
                continue;
            }
            let (x, y) = (num(n, "x"), num(n, "y"));
            let &(_, _, r) = circles
                .iter()
                .find(|c| c.0 == x && c.1 == y)
                .unwrap_or_else(|| panic!("label {label} at ({x}, {y}) is not at a node's centre"));
            assert_eq!(n.attribute("text-anchor"), Some("middle"), "label {label}");
            // a digit of a sans-serif font is at most 0.6 of its size wide
            let width = 0.6 * num(n, "font-size") * label.len() as f64;
            assert!(
                width / 2.0 < r,
                "label {label}: {width} px wide, radius {r} px"
            );
            seen += 1;
        }
        assert_eq!(seen, t.states().len());
        assert!(node_radius("100") > node_radius("99"));
    }
}
