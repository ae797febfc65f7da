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

pub mod atlas;
pub mod episode;
pub mod fig3;
pub mod heatmap;
pub mod lines;
pub mod tracking;

pub use atlas::{contiguity_graph, state_atlas};
pub use episode::episode_figure;
pub use fig3::{Figure3Config, figure3};
pub use heatmap::{confusion_pair, contiguity_heatmap, figure6};
pub use lines::{Legend, LineChart, LineStyle, Series, line_chart};
pub use tracking::{closed_loop_chart, tracking_figure};

use crate::error::ReportError;
use plotters::style::RGBColor;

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
