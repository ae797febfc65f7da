//! The report's figures, drawn with plotters' SVG backend into strings.
//!
//! Every function returns the SVG text; nothing here touches files (the
//! caller, or [`crate::Outputs::write_dir`], writes them). Titles
//! are SVG `<text>` elements, so a figure's title can be checked by
//! searching its text.
//!
//! * [`heatmap`]: Figure 6 (the contiguity matrix; the paper's and our
//!   confusion matrices side by side).
//! * [`lines`]: line charts: Figure 4 (misclassification per epoch), the
//!   sweeps (mean with a spread bar), error against uncertainty size.
//! * [`fig3`]: Figure 3, from the analytical domains.
//! * [`tracking`]: one held-out motion as the trackers saw it, and the
//!   closed loop's outcomes per decider.
//! * [`atlas`]: the state atlas (the part in every derived state) and the
//!   contiguity graph, for any task.
//! * [`spatial`]: a spatial task's formation atlas (small multiples of the
//!   part in each formation, in an axonometric view) and its contiguity
//!   matrix.

pub mod atlas;
pub mod episode;
pub mod fig3;
pub mod heatmap;
pub mod lines;
pub mod spatial;
pub mod tracking;

pub use atlas::{contiguity_graph, state_atlas};
pub use episode::episode_figure;
pub use fig3::{Figure3Config, figure3};
pub use heatmap::{confusion_one, confusion_pair, contiguity_heatmap, figure6};
pub use lines::{Legend, LineChart, LineStyle, Series, line_chart};
pub use spatial::{formation_atlas, formation_contiguity};
pub use tracking::{closed_loop_chart, tracking_figure};

use crate::error::ReportError;
use plotters::prelude::*;

/// A colour-blind-safe palette (Okabe and Ito), in series order.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
    RGBColor(240, 228, 66),  // yellow
];

/// Map a plotters error to ours, naming the figure.
pub(crate) fn plot_err<E: std::fmt::Display>(figure: &str) -> impl Fn(E) -> ReportError + '_ {
    move |e| ReportError::Plot {
        figure: figure.to_string(),
        message: e.to_string(),
    }
}

/// Escape text placed into SVG by hand (plotters escapes its own).
pub fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The colour of state `number` in every figure: [`PALETTE`]'s for 1 to 7
/// (the colour-blind-safe set), then hues a golden angle apart at four
/// lightnesses, so no two states of a task share a colour however many it
/// has (the palette alone repeated every 8: states 11 and 19 were one
/// colour on the peg).
pub(crate) fn state_color(number: u32) -> RGBColor {
    if (1..PALETTE.len() as u32).contains(&number) {
        return PALETTE[number as usize];
    }
    let k = f64::from(number);
    let hue = (k * 137.507_764).rem_euclid(360.0);
    let light = [0.3, 0.45, 0.6, 0.72][number as usize % 4];
    hsl(hue, 0.7, light)
}

/// An HSL colour (hue in degrees, saturation and lightness in [0, 1]).
fn hsl(hue: f64, sat: f64, light: f64) -> RGBColor {
    let c = (1.0 - (2.0 * light - 1.0).abs()) * sat;
    let h = hue / 60.0;
    let x = c * (1.0 - (h.rem_euclid(2.0) - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = light - c / 2.0;
    let to = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    RGBColor(to(r), to(g), to(b))
}

/// The state band of a motion: a rectangle per run of equal states (from
/// time 0; grey: none), numbered when wide.
pub(crate) fn state_band<DB: DrawingBackend>(
    b: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    t: &[f64],
    states: &[Option<u32>],
    t1: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut k = 0;
    while k < t.len() {
        let s = states[k];
        let mut j = k;
        while j + 1 < t.len() && states[j + 1] == s {
            j += 1;
        }
        let ta = if k == 0 { 0.0 } else { t[k - 1] };
        let tb = t[j];
        let fill = match s {
            Some(n) => state_color(n).mix(0.7).filled(),
            None => RGBColor(230, 230, 230).filled(),
        };
        b.draw_series(std::iter::once(Rectangle::new(
            [(ta, 0.0), (tb, 1.0)],
            fill,
        )))?;
        if let Some(n) = s
            && tb - ta > 0.03 * t1
        {
            b.draw_series(std::iter::once(Text::new(
                n.to_string(),
                ((ta + tb) / 2.0, 0.7),
                ("sans-serif", 12),
            )))?;
        }
        k = j + 1;
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod testing {
    /// Parse an SVG string as XML and return every text node's content.
    pub fn svg_texts(svg: &str) -> Vec<String> {
        let doc =
            roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("invalid SVG: {e}\n{svg}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        doc.descendants()
            .filter(|n| n.is_text())
            .filter_map(|n| n.text().map(|t| t.trim().to_string()))
            .filter(|t| !t.is_empty())
            .collect()
    }
}

#[cfg(test)]
mod colour_tests {
    use super::*;

    #[test]
    fn no_two_states_share_a_colour() {
        let colours: Vec<(u8, u8, u8)> = (1..=60)
            .map(|n| {
                let c = state_color(n);
                (c.0, c.1, c.2)
            })
            .collect();
        for (i, a) in colours.iter().enumerate() {
            for b in &colours[i + 1..] {
                // apart by more than a rounding step in some channel
                let d = (a.0 as i32 - b.0 as i32).abs()
                    + (a.1 as i32 - b.1 as i32).abs()
                    + (a.2 as i32 - b.2 as i32).abs();
                assert!(d > 24, "states {} share a colour: {a:?} {b:?}", i + 1);
            }
        }
        // the first seven keep the colour-blind-safe palette
        assert_eq!(state_color(1), PALETTE[1]);
        assert_eq!(state_color(7), PALETTE[7]);
    }
}
