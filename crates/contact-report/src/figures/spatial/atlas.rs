//! The formation atlas of a spatial task: small multiples, one panel per
//! formation, [`PER_PAGE`] to a page.
//!
//! Each panel draws the environment's faces near the part (clipped to one
//! window, the same in every panel; faces that look away from the eye
//! culled) and, over them, the part at the formation's witness pose in the
//! fixed axonometric view of [`super::view`]: its seen faces painted
//! opaque, its hidden edges dashed. The touching features are marked in
//! the colour of the environment feature they touch (the page's key): an
//! environment face touched is tinted (outlined, dashed, when it looks
//! away), a convex edge drawn thick, a convex vertex dotted (both drawn
//! again over the part, dashed, so that they show through it); a part vertex
//! touching gets a dot cut in one slice per face it is on (clockwise from
//! the top, in the key's order), a part edge is drawn thick, a part face
//! tinted (outlined, dashed, when hidden). Features behind
//! the part are drawn faded with a dashed outline. The caption gives the
//! formation's number and its contacts grouped by environment feature
//! (`floor: A B C D`); the panel's hover title its full name.

use super::features::{EnvFeature, Key, PartFeature, Touch, part_name, touches};
use super::svg::{Paint, Svg, hex, lighten, scale};
use super::view::{Axonometric, Window};
use crate::error::ReportError;
use contact_spatial::{Formations, SpatialTask};
use nalgebra::{Isometry3, Point3};
use plotters::style::RGBColor;
use std::collections::BTreeMap;

/// Panels per page.
pub const PER_PAGE: usize = 48;
/// Panels per row.
const COLUMNS: usize = 6;
/// A panel's width, px, with the gap to the next.
const PANEL_W: f64 = 230.0;
/// The width of a panel's drawing, px.
const DRAW_W: f64 = PANEL_W - 8.0;
/// The height of a panel's drawing, px (the caption is below it).
const DRAW_H: f64 = 180.0;
/// Space between the drawing's edge and the scene, px.
const PAD: f64 = 8.0;
/// A caption line's height, px.
const LINE: f64 = 13.0;
/// The page's header height, px, with a key of one line.
const HEADER: f64 = 92.0;
/// The colour of the part's faces (a warm light grey), before shading.
const PART: RGBColor = RGBColor(236, 228, 212);
/// The colour of the environment's faces, before shading.
const ENV: RGBColor = RGBColor(214, 214, 214);
/// The radius of a touching vertex's dot, px.
const DOT: f64 = 6.5;
/// Outlines.
const INK: RGBColor = RGBColor(40, 40, 40);

const FIGURE: &str = "spatial formation atlas";

fn fail(message: String) -> ReportError {
    ReportError::Plot {
        figure: FIGURE.to_string(),
        message,
    }
}

/// The environment's faces clipped to the window, as drawn.
struct EnvPolygon {
    face: EnvFeature,
    pts: Vec<Point3<f64>>,
    shade: f64,
    seen: bool,
}

/// What every panel shares: the view, the window, the page transform.
struct Stage<'a> {
    task: &'a SpatialTask,
    view: Axonometric,
    window: Window,
    env: Vec<EnvPolygon>,
    key: Key,
    /// Page position (px, y down) of projected (0, 0), and px per mm.
    origin: (f64, f64),
    px: f64,
}

impl<'a> Stage<'a> {
    fn new(task: &'a SpatialTask, poses: &[Isometry3<f64>]) -> Result<Stage<'a>, ReportError> {
        let view = Axonometric::default();
        let part = task.part();
        let posed = || {
            poses
                .iter()
                .flat_map(|p| part.vertices().iter().map(move |v| p * v))
        };
        let size = contact_spatial::plane::diameter(part.vertices());
        let window = Window::around(posed(), 0.12 * size)
            .ok_or_else(|| fail("no finite witness pose to draw".to_string()))?;
        let envr = task.environment();
        let mut env = Vec::new();
        for id in envr.face_ids() {
            let face = envr.face(id);
            let surface = &envr.surfaces()[id.obstacle];
            let n = face.plane.normal.into_inner();
            for &p in &face.polygons {
                let pts = window.clip(&surface.polygon_points(p));
                if pts.len() >= 3 {
                    env.push(EnvPolygon {
                        face: EnvFeature::Face(id),
                        pts,
                        shade: view.shade(&n),
                        seen: view.faces_eye(&n),
                    });
                }
            }
        }
        // back to front, so that nearer faces of the environment cover farther ones
        let depth =
            |e: &EnvPolygon| e.pts.iter().map(|p| view.depth(p)).sum::<f64>() / e.pts.len() as f64;
        env.sort_by(|a, b| depth(a).total_cmp(&depth(b)));
        let projected: Vec<(f64, f64)> = env
            .iter()
            .filter(|e| e.seen)
            .flat_map(|e| e.pts.iter().map(|p| view.project(p)))
            .chain(posed().map(|p| view.project(&p)))
            .collect();
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (x, y) in &projected {
            (x0, x1, y0, y1) = (x0.min(*x), x1.max(*x), y0.min(*y), y1.max(*y));
        }
        let px = ((DRAW_W - 2.0 * PAD) / (x1 - x0)).min((DRAW_H - 2.0 * PAD) / (y1 - y0));
        if !px.is_finite() || px <= 0.0 {
            return Err(fail("the scene has no extent to draw".to_string()));
        }
        let origin = (
            DRAW_W / 2.0 - px * (x0 + x1) / 2.0,
            DRAW_H / 2.0 + px * (y0 + y1) / 2.0,
        );
        Ok(Stage {
            task,
            view,
            window,
            env,
            key: Key::new(task),
            origin,
            px,
        })
    }

    /// Page position (px, panel-local) of world point `p`.
    fn at(&self, p: &Point3<f64>) -> (f64, f64) {
        let (x, y) = self.view.project(p);
        (self.origin.0 + self.px * x, self.origin.1 - self.px * y)
    }

    /// Draw formation `k` (touching `touch`, at `pose`) into the panel
    /// whose top left is `at`, its caption below it.
    fn panel(&self, s: &mut Svg, k: usize, touch: &[Touch], pose: &Isometry3<f64>, at: (f64, f64)) {
        let task = self.task;
        let name: Vec<&str> = touch.iter().map(|t| t.name.as_str()).collect();
        let clip = format!("panel-{}", k + 1);
        s.clip_rect(&clip, 0.0, 0.0, DRAW_W, DRAW_H);
        s.open(
            &Paint::default()
                .with("id", &format!("formation-{}", k + 1))
                .with("class", "formation")
                .with("data-contacts", &name.join("+")),
        );
        s.title(&format!("{}: {}", k + 1, name.join("+")));
        s.open(
            &Paint::default()
                .with("transform", &format!("translate({:.1} {:.1})", at.0, at.1))
                .with("clip-path", &format!("url(#{clip})")),
        );
        s.rect(
            0.0,
            0.0,
            DRAW_W,
            DRAW_H,
            &Paint::fill(RGBColor(250, 250, 250)),
        );
        let touched_env: Vec<EnvFeature> = touch.iter().map(|t| t.env).collect();
        self.environment(s, &touched_env);
        self.part(s, touch, pose);
        self.env_marks_over(s, &touched_env);
        s.close();
        // the caption: number, then the contacts grouped by environment feature
        let mut groups: BTreeMap<usize, (EnvFeature, Vec<String>)> = BTreeMap::new();
        for t in touch {
            groups
                .entry(self.key.index(&t.env))
                .or_insert((t.env, Vec::new()))
                .1
                .push(part_name(task, &t.part));
        }
        let n = touch.len();
        let (cx, mut cy) = (at.0 + 4.0, at.1 + DRAW_H + LINE);
        s.text(
            cx,
            cy,
            12.0,
            &format!("{}  ({n} contact{})", k + 1, if n == 1 { "" } else { "s" }),
            &Paint::default().with("font-weight", "bold"),
        );
        let room = ((DRAW_W - 17.0) / 5.9) as usize;
        for (e, parts) in groups.values() {
            cy += LINE;
            s.rect(cx, cy - 8.5, 9.0, 9.0, &Paint::fill(self.key.color(e)));
            let mut line = format!("{}: {}", self.key.name(e), parts.join(" "));
            if line.chars().count() > room {
                line = line
                    .chars()
                    .take(room.saturating_sub(1))
                    .collect::<String>()
                    + "…";
            }
            s.text(cx + 13.0, cy, 10.5, &line, &Paint::default());
        }
        s.close();
    }

    /// The environment under the part; `touched` tinted or marked.
    fn environment(&self, s: &mut Svg, touched: &[EnvFeature]) {
        let envr = self.task.environment();
        for e in self.env.iter().filter(|e| e.seen) {
            let base = scale(ENV, e.shade);
            let hit = touched.contains(&e.face);
            let fill = if hit {
                mix(base, self.key.color(&e.face), 0.45)
            } else {
                base
            };
            let pts: Vec<(f64, f64)> = e.pts.iter().map(|p| self.at(p)).collect();
            let mut paint = Paint::fill(fill)
                .with("class", "env-face")
                .with("stroke", &hex(RGBColor(150, 150, 150)))
                .with("stroke-width", "0.6");
            if hit {
                paint = paint.with("data-feature", self.key.name(&e.face));
            }
            s.polygon(&pts, &paint);
        }
        // a touched face that looks away: its outline, dashed
        for e in self
            .env
            .iter()
            .filter(|e| !e.seen && touched.contains(&e.face))
        {
            let pts: Vec<(f64, f64)> = e.pts.iter().map(|p| self.at(p)).collect();
            let paint = Paint::stroke(self.key.color(&e.face), 1.5)
                .with("stroke-dasharray", "4 2")
                .with("data-feature", self.key.name(&e.face));
            s.polygon(&pts, &paint);
        }
        for f in touched {
            let color = self.key.color(f);
            let tag = |p: Paint| p.with("data-feature", self.key.name(f));
            match *f {
                EnvFeature::Face(_) => {}
                EnvFeature::Edge(id) => {
                    let edge = envr.edge(id);
                    let v = envr.surfaces()[id.obstacle].vertices();
                    let seg = [v[edge.vertices[0]].position, v[edge.vertices[1]].position];
                    if let Some((a, b)) = self.window.clip_segment(&seg) {
                        s.line(self.at(&a), self.at(&b), &tag(Paint::stroke(color, 4.0)));
                    }
                }
                EnvFeature::Vertex(id) => {
                    let p = envr.vertex(id).position;
                    s.circle(self.at(&p), 4.5, &tag(Paint::fill(color)));
                }
            }
        }
    }

    /// The environment's touched edges and vertices once more, over the
    /// part, faded and dashed: seen through it where it hides them.
    fn env_marks_over(&self, s: &mut Svg, touched: &[EnvFeature]) {
        let envr = self.task.environment();
        for f in touched {
            let paint = Paint::stroke(self.key.color(f), 1.5)
                .with("stroke-dasharray", "3 2")
                .with("stroke-opacity", "0.8");
            match *f {
                EnvFeature::Face(_) => {}
                EnvFeature::Edge(id) => {
                    let edge = envr.edge(id);
                    let v = envr.surfaces()[id.obstacle].vertices();
                    let seg = [v[edge.vertices[0]].position, v[edge.vertices[1]].position];
                    if let Some((a, b)) = self.window.clip_segment(&seg) {
                        s.line(self.at(&a), self.at(&b), &paint);
                    }
                }
                EnvFeature::Vertex(id) => {
                    let p = envr.vertex(id).position;
                    s.circle(self.at(&p), 4.5, &paint);
                }
            }
        }
    }

    /// The part at `pose`, its touching features marked.
    fn part(&self, s: &mut Svg, touch: &[Touch], pose: &Isometry3<f64>) {
        let part = self.task.part();
        let world: Vec<Point3<f64>> = part.vertices().iter().map(|v| pose * v).collect();
        let seen: Vec<bool> = part
            .faces()
            .iter()
            .map(|f| {
                self.view
                    .faces_eye(&(pose.rotation * f.plane.normal.into_inner()))
            })
            .collect();
        let face_pts = |f: usize| -> Vec<(f64, f64)> {
            part.faces()[f]
                .vertices
                .iter()
                .map(|v| self.at(&world[v.0]))
                .collect()
        };
        let touched_faces: BTreeMap<usize, &Touch> = touch
            .iter()
            .filter_map(|t| match t.part {
                PartFeature::Face(f) => Some((f.0, t)),
                _ => None,
            })
            .collect();
        // the seen faces, opaque (the part is convex: they do not overlap)
        for (f, face) in part.faces().iter().enumerate().filter(|(f, _)| seen[*f]) {
            let n = pose.rotation * face.plane.normal.into_inner();
            let mut fill = scale(PART, self.view.shade(&n));
            let mut paint = Paint::default().with("class", "part-face");
            if let Some(t) = touched_faces.get(&f) {
                fill = mix(fill, self.key.color(&t.env), 0.5);
                paint = paint.with("data-contact", &t.name);
            }
            s.polygon(&face_pts(f), &paint.with("fill", &hex(fill)));
        }
        // edges: hidden ones dashed, then the seen ones
        let edge_seen = |e: &contact_spatial::PartEdge| seen[e.faces[0].0] || seen[e.faces[1].0];
        for e in part.edges().iter().filter(|e| !edge_seen(e)) {
            let (a, b) = (world[e.vertices[0].0], world[e.vertices[1].0]);
            let dash = Paint::stroke(RGBColor(130, 130, 130), 0.8).with("stroke-dasharray", "3 2");
            s.line(self.at(&a), self.at(&b), &dash);
        }
        for e in part.edges().iter().filter(|e| edge_seen(e)) {
            let (a, b) = (world[e.vertices[0].0], world[e.vertices[1].0]);
            s.line(self.at(&a), self.at(&b), &Paint::stroke(INK, 1.2));
        }
        // the markers: hidden ones first, faded and dashed
        let vertex_seen = |v: usize| {
            part.faces()
                .iter()
                .enumerate()
                .any(|(f, face)| seen[f] && face.vertices.iter().any(|x| x.0 == v))
        };
        for hidden in [true, false] {
            for (f, t) in &touched_faces {
                if seen[*f] == hidden {
                    continue;
                }
                if hidden {
                    let paint = Paint::stroke(self.key.color(&t.env), 2.0)
                        .with("stroke-dasharray", "4 2")
                        .with("data-contact", &t.name);
                    s.polygon(&face_pts(*f), &paint);
                }
            }
            for t in touch {
                let PartFeature::Edge(id) = t.part else {
                    continue;
                };
                let e = &part.edges()[id.0];
                if edge_seen(e) == hidden {
                    continue;
                }
                let (a, b) = (world[e.vertices[0].0], world[e.vertices[1].0]);
                let mut paint =
                    Paint::stroke(self.key.color(&t.env), 3.5).with("data-contact", &t.name);
                if hidden {
                    paint = paint
                        .with("stroke-dasharray", "4 2")
                        .with("stroke-opacity", "0.6");
                }
                s.line(self.at(&a), self.at(&b), &paint);
            }
            // vertices: a dot cut in one slice per environment feature
            let mut dots: BTreeMap<usize, Vec<&Touch>> = BTreeMap::new();
            for t in touch {
                if let PartFeature::Vertex(v) = t.part {
                    dots.entry(v.0).or_default().push(t);
                }
            }
            for (v, mut ts) in dots {
                if vertex_seen(v) == hidden {
                    continue;
                }
                ts.sort_by_key(|t| self.key.index(&t.env));
                let c = self.at(&world[v]);
                let slice = std::f64::consts::TAU / ts.len() as f64;
                for (i, t) in ts.iter().enumerate() {
                    let color = self.key.color(&t.env);
                    let fill = if hidden { lighten(color, 0.55) } else { color };
                    let paint = Paint::fill(fill).with("data-contact", &t.name);
                    let paint = if hidden {
                        paint.with("stroke-dasharray", "2 1.5")
                    } else {
                        paint
                    };
                    s.slice(c, DOT, i as f64 * slice, (i + 1) as f64 * slice, &paint);
                }
                let rim = if hidden {
                    Paint::stroke(RGBColor(90, 90, 90), 1.0).with("stroke-dasharray", "2 1.5")
                } else {
                    Paint::stroke(RGBColor(255, 255, 255), 1.0)
                };
                s.circle(c, DOT, &rim);
            }
        }
    }

    /// The page's title and key.
    fn header(&self, s: &mut Svg, title: &str, width: f64) {
        s.text(12.0, 24.0, 18.0, title, &Paint::default());
        let lines = [
            format!(
                "Each panel: the part at a pose of the formation over the environment near it, seen from \
                 azimuth {:.0}° and elevation {:.0}° (world z up); faces that look away are not drawn.",
                super::view::AZIMUTH_DEG,
                super::view::ELEVATION_DEG
            ),
            "Touching features in the colour of the environment feature they touch: part vertices \
             dotted (a slice per face, clockwise from the top in the key's order), edges thick, faces tinted; \
             dashed and faded: behind the part."
                .to_string(),
        ];
        for (i, l) in lines.iter().enumerate() {
            s.text(12.0, 42.0 + 14.0 * i as f64, 11.0, l, &Paint::default());
        }
        for (e, x, y) in self.key_places(width) {
            let name = self.key.name(&e).to_string();
            s.rect(x, y - 9.0, 10.0, 10.0, &Paint::fill(self.key.color(&e)));
            s.text(x + 14.0, y, 11.0, &name, &Paint::default());
        }
    }

    /// Where each entry of the key goes on a page `width` wide (its
    /// baseline), wrapping onto more lines as needed.
    fn key_places(&self, width: f64) -> Vec<(EnvFeature, f64, f64)> {
        let (mut x, mut y) = (12.0, 78.0);
        let mut out = Vec::new();
        for e in self.key.features() {
            let w = 20.0 + 6.5 * self.key.name(&e).chars().count() as f64;
            if x + w > width - 12.0 && x > 12.0 {
                (x, y) = (12.0, y + 16.0);
            }
            out.push((e, x, y));
            x += w + 10.0;
        }
        out
    }

    /// The height of the page's header, px: the title, the note and the key.
    fn header_height(&self, width: f64) -> f64 {
        let last = self.key_places(width).last().map_or(78.0, |p| p.2);
        HEADER + (last - 78.0)
    }
}

/// `a` mixed with `b` by `t` (0: `a`, 1: `b`).
fn mix(a: RGBColor, b: RGBColor, t: f64) -> RGBColor {
    let m = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * t).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

/// The formation atlas of `task` as SVG pages, [`PER_PAGE`] panels each:
/// formation `k` in the panel of page `k / PER_PAGE`, numbered `k + 1`, at
/// its first witness pose.
pub fn formation_atlas(
    task: &SpatialTask,
    formations: &Formations,
) -> Result<Vec<String>, ReportError> {
    let poses: Vec<Isometry3<f64>> = formations
        .list
        .iter()
        .enumerate()
        .map(|(k, f)| {
            f.witnesses
                .first()
                .copied()
                .ok_or_else(|| fail(format!("formation {} has no witness pose", k + 1)))
        })
        .collect::<Result<_, _>>()?;
    if poses.is_empty() {
        return Err(fail(format!("{} has no formations to draw", task.name())));
    }
    let stage = Stage::new(task, &poses)?;
    let touch: Vec<Vec<Touch>> = formations
        .list
        .iter()
        .map(|f| touches(task, &f.contacts, FIGURE))
        .collect::<Result<_, _>>()?;
    let n = poses.len();
    let pages = n.div_ceil(PER_PAGE);
    let mut out = Vec::with_capacity(pages);
    for page in 0..pages {
        let range = page * PER_PAGE..((page + 1) * PER_PAGE).min(n);
        let lines = range
            .clone()
            .map(|k| {
                let mut envs: Vec<usize> =
                    touch[k].iter().map(|t| stage.key.index(&t.env)).collect();
                envs.sort_unstable();
                envs.dedup();
                envs.len()
            })
            .max()
            .unwrap_or(0);
        let panel_h = DRAW_H + LINE * (lines as f64 + 1.0) + 10.0;
        let rows = range.len().div_ceil(COLUMNS);
        let width = COLUMNS as f64 * PANEL_W + 24.0;
        let header = stage.header_height(width);
        let height = header + rows as f64 * panel_h + 10.0;
        let mut s = Svg::new(width, height);
        let title = format!(
            "Contact formations of {}: {} to {} of {} (page {} of {})",
            task.name(),
            range.start + 1,
            range.end,
            n,
            page + 1,
            pages
        );
        stage.header(&mut s, &title, width);
        for (i, k) in range.enumerate() {
            let at = (
                12.0 + (i % COLUMNS) as f64 * PANEL_W,
                header + (i / COLUMNS) as f64 * panel_h,
            );
            stage.panel(&mut s, k, &touch[k], &poses[k], at);
        }
        out.push(s.finish());
    }
    Ok(out)
}
