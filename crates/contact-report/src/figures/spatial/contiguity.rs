//! The contiguity of a spatial task's formations as an adjacency matrix.
//!
//! The planar contiguity graph (nodes in rows by contact count, lines
//! between them) stays legible at a few dozen states; the cube in the
//! corner has 252 formations and 939 contiguous pairs, and drawn as lines
//! those cross so often that no line can be followed from one node to the
//! other. A matrix has no crossings: row `a`, column `b` is filled when
//! formations `a` and `b` are contiguous, every pair has a cell of its own
//! and one row read across lists a formation's neighbours. The formations
//! are numbered by contact count, so the rows and columns fall into bands
//! of equal count (shaded alternately, labelled on both sides): the blocks
//! off the diagonal show which counts lead to which. A cell's colour says
//! how many contacts the pair differs by (one, two, three or more), its
//! hover title names both formations, and the number right of a row is the
//! formation's count of neighbours.

use super::svg::{Paint, Svg, hex};
use crate::error::ReportError;
use crate::figures::PALETTE;
use contact_spatial::{Formations, SpatialTask};
use plotters::style::RGBColor;
use std::fmt::Write;

const FIGURE: &str = "spatial contiguity";

/// The side of the matrix, px, that the cell size aims at.
const TARGET: f64 = 1650.0;

/// A cell's side for `n` formations, px: [`TARGET`] over `n`, between 3
/// and 14.
pub fn cell_size(n: usize) -> f64 {
    (TARGET / n.max(1) as f64).clamp(3.0, 14.0)
}

/// The colour of a contiguous pair whose contact counts differ by `d`.
fn step_color(d: usize) -> RGBColor {
    match d {
        0 | 1 => PALETTE[0],
        2 => PALETTE[1],
        _ => PALETTE[2],
    }
}

/// The contiguity matrix of `formations` (of `task`) as SVG.
pub fn formation_contiguity(
    task: &SpatialTask,
    formations: &Formations,
) -> Result<String, ReportError> {
    let n = formations.list.len();
    if n == 0 {
        return Err(ReportError::Plot {
            figure: FIGURE.to_string(),
            message: format!("{} has no formations to draw", task.name()),
        });
    }
    if let Some(&(a, b)) = formations
        .contiguous
        .iter()
        .find(|(a, b)| *a >= n || *b >= n)
    {
        return Err(ReportError::Plot {
            figure: FIGURE.to_string(),
            message: format!("contiguous pair ({a}, {b}) names a formation beyond the {n}"),
        });
    }
    let count: Vec<usize> = formations.list.iter().map(|f| f.contacts.len()).collect();
    // bands of equal contact count: (count, first, end)
    let mut bands: Vec<(usize, usize, usize)> = Vec::new();
    for (k, &c) in count.iter().enumerate() {
        match bands.last_mut() {
            Some(b) if b.0 == c => b.2 = k + 1,
            _ => bands.push((c, k, k + 1)),
        }
    }
    let cell = cell_size(n);
    let every = if cell >= 7.0 { 1 } else { 10 };
    let font = (cell * 0.9).clamp(6.0, 11.0);
    let label = 8.0 + font * 0.62 * (n.to_string().len() as f64);
    let band_label = 70.0;
    let (left, top) = (12.0 + band_label + label, 100.0 + label);
    let side = cell * n as f64;
    let width = left + side + 16.0 + font * 2.5 + 12.0;
    let height = top + side + 24.0;
    let mut s = Svg::new(width.max(720.0), height);
    s.text(
        12.0,
        24.0,
        18.0,
        &format!(
            "Contiguity of {}: {} formation{}, {} contiguous pair{}",
            task.name(),
            n,
            if n == 1 { "" } else { "s" },
            formations.contiguous.len(),
            if formations.contiguous.len() == 1 {
                ""
            } else {
                "s"
            }
        ),
        &Paint::default(),
    );
    s.text(
        12.0,
        44.0,
        11.0,
        "A cell per pair: row and column are formation numbers, banded by contact count; \
         filled where the two are contiguous (one reached from the other by adding contacts). \
         Right of each row: its number of neighbours.",
        &Paint::default(),
    );
    let mut x = 12.0;
    for (d, what) in [
        (1, "one contact more"),
        (2, "two more"),
        (3, "three or more"),
    ] {
        s.rect(x, 58.0, 10.0, 10.0, &Paint::fill(step_color(d)));
        s.text(x + 14.0, 67.0, 11.0, what, &Paint::default());
        x += 30.0 + 6.5 * what.len() as f64;
    }
    // the bands, shaded alternately, with their counts on both sides
    for (i, &(c, a, b)) in bands.iter().enumerate() {
        let (p, w) = (a as f64 * cell, (b - a) as f64 * cell);
        for (j, &(_, a2, b2)) in bands.iter().enumerate() {
            if (i + j) % 2 == 0 {
                let q = a2 as f64 * cell;
                s.rect(
                    left + q,
                    top + p,
                    (b2 - a2) as f64 * cell,
                    w,
                    &Paint::fill(RGBColor(238, 238, 238)),
                );
            }
        }
        let text = if w >= 60.0 {
            format!("{c} contact{}", if c == 1 { "" } else { "s" })
        } else {
            c.to_string()
        };
        let mid = p + w / 2.0;
        s.text(
            left - label - 6.0,
            top + mid + 4.0,
            11.0,
            &text,
            &Paint::default().with("text-anchor", "end"),
        );
        s.text(
            left + mid,
            top - label - 8.0,
            11.0,
            &text,
            &Paint::default().with("text-anchor", "middle"),
        );
        let rule = Paint::stroke(RGBColor(120, 120, 120), 0.6);
        if a > 0 {
            s.line((left, top + p), (left + side, top + p), &rule);
            s.line((left + p, top), (left + p, top + side), &rule);
        }
    }
    s.rect(
        left,
        top,
        side,
        side,
        &Paint::stroke(RGBColor(90, 90, 90), 0.8),
    );
    // the formation numbers
    for k in (0..n).filter(|k| (k + 1) % every == 0 || *k == 0) {
        let c = (k as f64 + 0.5) * cell;
        let t = (k + 1).to_string();
        s.text(
            left - 4.0,
            top + c + font * 0.35,
            font,
            &t,
            &Paint::default().with("text-anchor", "end"),
        );
        let (x, y) = (left + c + font * 0.35, top - 4.0);
        s.text(
            x,
            y,
            font,
            &t,
            &Paint::default().with("transform", &format!("rotate(-90 {x:.1} {y:.1})")),
        );
    }
    // the cells, both halves, each with its pair as hover title
    let mut degree = vec![0_usize; n];
    let mut cells = String::new();
    for &(a, b) in &formations.contiguous {
        degree[a] += 1;
        degree[b] += 1;
        let fill = hex(step_color(count[a].abs_diff(count[b])));
        let title = super::super::xml_escape(&format!(
            "{} ({}) and {} ({})",
            a + 1,
            formations.name(task, a),
            b + 1,
            formations.name(task, b)
        ));
        for (r, c) in [(a, b), (b, a)] {
            let _ = writeln!(
                cells,
                "<rect class=\"pair\" data-row=\"{}\" data-col=\"{}\" x=\"{:.2}\" y=\"{:.2}\" \
                 width=\"{cell:.2}\" height=\"{cell:.2}\" fill=\"{fill}\"><title>{title}</title></rect>",
                r + 1,
                c + 1,
                left + c as f64 * cell,
                top + r as f64 * cell,
            );
        }
    }
    s.raw(&cells);
    if every == 1 {
        for (k, d) in degree.iter().enumerate() {
            s.text(
                left + side + 4.0,
                top + (k as f64 + 0.5) * cell + font * 0.35,
                font,
                &d.to_string(),
                &Paint::default().with("fill", "#555555"),
            );
        }
    }
    Ok(s.finish())
}
