//! Matrices as heat maps, in the paper's layout: one cell per (row,
//! column), state numbers along both sides, the value written in the cell.

use super::plot_err;
use crate::error::ReportError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Width and height of one panel, px, up to [`SMALL`] states.
const PANEL: (u32, u32) = (430, 470);

/// Up to this many states a panel has the fixed [`PANEL`] size; beyond,
/// each cell gets [`CELL`] px and the values whole percents from 10 on,
/// so a 30-state matrix stays legible.
const SMALL: usize = 12;

/// A cell's side beyond [`SMALL`] states, px.
const CELL: f64 = 30.0;

/// The size of one panel for `n` states, px.
fn panel_size(n: usize) -> (u32, u32) {
    if n <= SMALL {
        PANEL
    } else {
        let side = |extra: f64| (CELL * (n as f64 + extra) + 40.0).round() as u32;
        (side(1.2), side(1.7) + 40)
    }
}

/// What a cell shows.
enum Cell {
    /// A percentage: shade by value, print with one decimal (blank at 0);
    /// `true` marks a confusion between non-contiguous states (red frame).
    Percent(f64, bool),
    /// Contiguity: `Some(true)` contiguous, `Some(false)` not, `None` the
    /// diagonal.
    Contiguity(Option<bool>),
}

fn shade(p: f64) -> RGBColor {
    // white to a dark blue, by value in [0, 100]
    let t = (p / 100.0).clamp(0.0, 1.0).sqrt();
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(lerp(255.0, 8.0), lerp(255.0, 48.0), lerp(255.0, 107.0))
}

/// Draw one matrix panel into `area`. `cells[r][c]`: row `r`, column `c`;
/// row labels along the left (rows from the top), column labels below.
fn panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    figure: &str,
    title: &str,
    labels: &[String],
    cells: &[Vec<Cell>],
    axis_note: &str,
) -> Result<(), ReportError> {
    let n = labels.len() as f64;
    let small = labels.len() <= SMALL;
    let (value_font, label_font) = if small { (13, 14) } else { (11, 12) };
    let err = plot_err(figure);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 17))
        .margin(8)
        .build_cartesian_2d(-1.1f64..n + 0.1, -1.6f64..n + 0.1)
        .map_err(&err)?;
    let nrows = cells.len();
    for (r, row) in cells.iter().enumerate() {
        let y0 = (nrows - r - 1) as f64;
        for (c, cell) in row.iter().enumerate() {
            let x0 = c as f64;
            let flagged = matches!(cell, Cell::Percent(p, true) if *p >= 0.05);
            let (fill, text, dark) = match cell {
                Cell::Percent(p, _) => {
                    let t = if *p >= 0.05 {
                        if small || *p < 9.95 {
                            format!("{p:.1}")
                        } else {
                            format!("{p:.0}")
                        }
                    } else {
                        String::new()
                    };
                    (shade(*p), t, *p > 45.0)
                }
                Cell::Contiguity(Some(true)) => (RGBColor(0, 158, 115), "c".to_string(), true),
                Cell::Contiguity(Some(false)) => (RGBColor(245, 245, 245), "n".to_string(), false),
                Cell::Contiguity(None) => (RGBColor(190, 190, 190), ".".to_string(), false),
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), (x0 + 1.0, y0 + 1.0)],
                    fill.filled(),
                )))
                .map_err(&err)?;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), (x0 + 1.0, y0 + 1.0)],
                    RGBColor(160, 160, 160).stroke_width(1),
                )))
                .map_err(&err)?;
            if flagged {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0 + 0.04, y0 + 0.04), (x0 + 0.96, y0 + 0.96)],
                        RGBColor(213, 94, 0).stroke_width(3),
                    )))
                    .map_err(&err)?;
            }
            if !text.is_empty() {
                let color = if dark { WHITE } else { BLACK };
                let style = ("sans-serif", value_font)
                    .into_font()
                    .color(&color)
                    .pos(Pos::new(HPos::Center, VPos::Center));
                chart
                    .draw_series(std::iter::once(Text::new(
                        text,
                        (x0 + 0.5, y0 + 0.5),
                        style,
                    )))
                    .map_err(&err)?;
            }
        }
    }
    let label_style = TextStyle::from(("sans-serif", label_font).into_font())
        .pos(Pos::new(HPos::Center, VPos::Center));
    for (i, l) in labels.iter().enumerate() {
        let i = i as f64;
        chart
            .draw_series([
                Text::new(l.clone(), (i + 0.5, -0.45), label_style.clone()),
                Text::new(l.clone(), (-0.5, n - i - 0.5), label_style.clone()),
            ])
            .map_err(&err)?;
    }
    let note =
        TextStyle::from(("sans-serif", 12).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
    chart
        .draw_series(std::iter::once(Text::new(
            axis_note.to_string(),
            (n / 2.0, -1.15),
            note,
        )))
        .map_err(&err)?;
    Ok(())
}

/// Cells of a `[decision][truth]` matrix; with a contiguity matrix, the
/// confusions between non-contiguous states are flagged.
fn percent_cells(m: &[Vec<f64>], contiguity: Option<&[Vec<bool>]>) -> Vec<Vec<Cell>> {
    m.iter()
        .enumerate()
        .map(|(d, row)| {
            row.iter()
                .enumerate()
                .map(|(t, &p)| {
                    let flag = contiguity.is_some_and(|c| d != t && !c[d][t]);
                    Cell::Percent(p, flag)
                })
                .collect()
        })
        .collect()
}

fn contiguity_cells(m: &[Vec<bool>]) -> Vec<Vec<Cell>> {
    m.iter()
        .enumerate()
        .map(|(r, row)| {
            row.iter()
                .enumerate()
                .map(|(c, &b)| Cell::Contiguity((r != c).then_some(b)))
                .collect()
        })
        .collect()
}

fn check_square<T>(figure: &str, labels: &[String], m: &[Vec<T>]) -> Result<(), ReportError> {
    if labels.is_empty() || m.len() != labels.len() || m.iter().any(|r| r.len() != labels.len()) {
        return Err(ReportError::Plot {
            figure: figure.to_string(),
            message: format!("a {0} x {0} matrix is needed for {0} labels", labels.len()),
        });
    }
    Ok(())
}

const CONFUSION_NOTE: &str = "columns: true state, rows: decision (% of column)";
const FLAGGED_NOTE: &str = "columns: true state, rows: decision (% of column); red: non-contiguous";

/// Panels side by side in one SVG.
fn panels(
    figure: &str,
    title: &str,
    count: usize,
    states: usize,
    draw: impl Fn(usize, &DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), ReportError>,
) -> Result<String, ReportError> {
    let mut svg = String::new();
    {
        let one = panel_size(states);
        let size = (one.0 * count as u32, one.1 + 40);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let err = plot_err(figure);
        root.fill(&WHITE).map_err(&err)?;
        let body = root.titled(title, ("sans-serif", 20)).map_err(&err)?;
        for (k, a) in body.split_evenly((1, count)).iter().enumerate() {
            draw(k, a)?;
        }
        root.present().map_err(&err)?;
    }
    Ok(svg)
}

/// The state contiguity matrix (Figure 6, left): `c` contiguous, `n` not.
pub fn contiguity_heatmap(
    title: &str,
    labels: &[String],
    contiguity: &[Vec<bool>],
) -> Result<String, ReportError> {
    let fig = "contiguity";
    check_square(fig, labels, contiguity)?;
    let cells = contiguity_cells(contiguity);
    panels(fig, title, 1, labels.len(), |_, a| {
        panel(
            a,
            fig,
            "State contiguity",
            labels,
            &cells,
            "c: contiguous, n: not",
        )
    })
}

/// Two confusion matrices side by side (`percent[decision][truth]`), e.g.
/// the paper's and ours: the README's headline figure. With `contiguity`,
/// confusions between non-contiguous states get a red frame.
pub fn confusion_pair(
    title: &str,
    labels: &[String],
    left: (&str, &[Vec<f64>]),
    right: (&str, &[Vec<f64>]),
    contiguity: Option<&[Vec<bool>]>,
) -> Result<String, ReportError> {
    let fig = "confusion pair";
    check_square(fig, labels, left.1)?;
    check_square(fig, labels, right.1)?;
    if let Some(c) = contiguity {
        check_square(fig, labels, c)?;
    }
    let cells = [
        percent_cells(left.1, contiguity),
        percent_cells(right.1, contiguity),
    ];
    let titles = [left.0, right.0];
    let note = if contiguity.is_some() {
        FLAGGED_NOTE
    } else {
        CONFUSION_NOTE
    };
    panels(fig, title, 2, labels.len(), |k, a| {
        panel(a, fig, titles[k], labels, &cells[k], note)
    })
}

/// One confusion matrix (`percent[decision][truth]`); with `contiguity`,
/// confusions between non-contiguous states get a red frame.
pub fn confusion_one(
    title: &str,
    labels: &[String],
    matrix: (&str, &[Vec<f64>]),
    contiguity: Option<&[Vec<bool>]>,
) -> Result<String, ReportError> {
    let fig = "confusion";
    check_square(fig, labels, matrix.1)?;
    if let Some(c) = contiguity {
        check_square(fig, labels, c)?;
    }
    let cells = percent_cells(matrix.1, contiguity);
    let note = if contiguity.is_some() {
        FLAGGED_NOTE
    } else {
        CONFUSION_NOTE
    };
    panels(fig, title, 1, labels.len(), |_, a| {
        panel(a, fig, matrix.0, labels, &cells, note)
    })
}

/// Figure 6 in full: the contiguity matrix, the paper's confusion matrix
/// and ours, side by side; confusions between non-contiguous states (by
/// `contiguity`) get a red frame.
pub fn figure6(
    labels: &[String],
    contiguity: &[Vec<bool>],
    paper: &[Vec<f64>],
    ours: (&str, &[Vec<f64>]),
) -> Result<String, ReportError> {
    let fig = "figure 6";
    check_square(fig, labels, contiguity)?;
    check_square(fig, labels, paper)?;
    check_square(fig, labels, ours.1)?;
    let c = Some(contiguity);
    let cells = [
        contiguity_cells(contiguity),
        percent_cells(paper, c),
        percent_cells(ours.1, c),
    ];
    let titles = [
        "State contiguity (derived)",
        "Paper, Figure 6 (right)",
        ours.0,
    ];
    let notes = ["c: contiguous, n: not", FLAGGED_NOTE, FLAGGED_NOTE];
    panels(
        fig,
        "Figure 6: contiguity and confusion matrices",
        3,
        labels.len(),
        |k, a| panel(a, fig, titles[k], labels, &cells[k], notes[k]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::testing::svg_texts;

    fn labels(n: usize) -> Vec<String> {
        (1..=n).map(|i| i.to_string()).collect()
    }

    #[test]
    fn a_large_matrix_gets_cells_its_values_fit_in() {
        let n = 30;
        let m: Vec<Vec<f64>> = (0..n)
            .map(|r| (0..n).map(|c| if r == c { 97.25 } else { 0.0 }).collect())
            .collect();
        let m = {
            let mut m = m;
            m[1][0] = 2.75;
            m
        };
        let svg = confusion_one("big", &labels(n), ("ours", &m), None).unwrap();
        let width = |svg: &str| -> u32 {
            let at = svg.find("width=\"").unwrap() + 7;
            svg[at..].split('"').next().unwrap().parse().unwrap()
        };
        assert!(width(&svg) as f64 >= CELL * n as f64, "{}", width(&svg));
        let t = svg_texts(&svg);
        // whole percents from 10 on, one decimal below
        assert!(
            t.iter().any(|x| x == "97") && t.iter().any(|x| x == "2.8"),
            "{t:?}"
        );
        // up to SMALL states the fixed panel
        let small = confusion_one(
            "small",
            &labels(9),
            (
                "ours",
                &m[..9].iter().map(|r| r[..9].to_vec()).collect::<Vec<_>>(),
            ),
            None,
        )
        .unwrap();
        assert_eq!(width(&small), PANEL.0);
    }

    #[test]
    fn figure6_is_valid_svg_with_titles_and_values() {
        let c = vec![vec![false, true], vec![true, false]];
        let p = vec![vec![90.0, 0.0], vec![10.0, 100.0]];
        let o = vec![vec![80.0, 5.0], vec![20.0, 95.0]];
        let svg = figure6(&labels(2), &c, &p, ("Ours", &o)).unwrap();
        let t = svg_texts(&svg);
        for want in [
            "Figure 6: contiguity and confusion matrices",
            "Paper, Figure 6 (right)",
            "Ours",
            "90.0",
            "95.0",
            "c",
        ] {
            assert!(t.iter().any(|x| x == want), "missing {want:?} in {t:?}");
        }
        // a zero cell prints nothing
        assert!(!t.iter().any(|x| x == "0.0"));
    }

    #[test]
    fn pair_and_contiguity_alone() {
        let p = vec![vec![100.0]];
        let svg =
            confusion_pair("Confusion", &labels(1), ("Paper", &p), ("Ours", &p), None).unwrap();
        assert!(svg_texts(&svg).iter().any(|x| x == "Confusion"));
        let svg = contiguity_heatmap("Contiguity", &labels(1), &[vec![false]]).unwrap();
        assert!(svg_texts(&svg).iter().any(|x| x == "Contiguity"));
    }

    #[test]
    fn non_square_is_an_error() {
        let p = vec![vec![1.0, 2.0]];
        assert!(confusion_pair("x", &labels(2), ("a", &p), ("b", &p), None).is_err());
        assert!(contiguity_heatmap("x", &[], &[]).is_err());
    }
}
