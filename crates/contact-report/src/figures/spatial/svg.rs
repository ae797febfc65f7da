//! SVG written by hand, for figures plotters has no element for (faces
//! painted in order with their own opacity, clipped panels, hover titles,
//! tagged elements a test can find). Text goes through
//! [`crate::figures::xml_escape`].

use crate::figures::xml_escape;
use plotters::style::RGBColor;
use std::fmt::Write;

/// A colour as `#rrggbb`.
pub fn hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// `c` mixed towards white by `t` in [0, 1] (0: `c`, 1: white).
pub fn lighten(c: RGBColor, t: f64) -> RGBColor {
    let m = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * t).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

/// `c` scaled by `k` in [0, 1] (a face's shading).
pub fn scale(c: RGBColor, k: f64) -> RGBColor {
    let m = |v: u8| (f64::from(v) * k).round().clamp(0.0, 255.0) as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

/// How a shape is painted: its attributes, each once (a later value of a
/// name replaces the earlier).
#[derive(Clone, Debug, Default)]
pub struct Paint {
    attrs: Vec<(String, String)>,
}

impl Paint {
    /// Filled with `c`, no stroke.
    pub fn fill(c: RGBColor) -> Paint {
        Paint::default()
            .with("fill", &hex(c))
            .with("stroke", "none")
    }

    /// Stroked with `c` at `width` px, no fill.
    pub fn stroke(c: RGBColor, width: f64) -> Paint {
        Paint::default()
            .with("fill", "none")
            .with("stroke", &hex(c))
            .with("stroke-width", &format!("{width:.2}"))
            .with("stroke-linejoin", "round")
            .with("stroke-linecap", "round")
    }

    /// One more attribute, or a new value of one (the value is escaped).
    pub fn with(mut self, name: &str, value: &str) -> Paint {
        match self.attrs.iter_mut().find(|(n, _)| n == name) {
            Some(a) => a.1 = value.to_string(),
            None => self.attrs.push((name.to_string(), value.to_string())),
        }
        self
    }

    /// The attributes as written in an element.
    fn attrs(&self) -> String {
        let mut out = String::new();
        for (n, v) in &self.attrs {
            let _ = write!(out, " {n}=\"{}\"", xml_escape(v));
        }
        out
    }
}

/// An SVG document being written.
pub struct Svg {
    out: String,
}

impl Svg {
    /// A document of `width` by `height` px on white.
    pub fn new(width: f64, height: f64) -> Svg {
        let mut out = String::new();
        let _ = write!(
            out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
             viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\">\n\
             <rect x=\"0\" y=\"0\" width=\"{width:.0}\" height=\"{height:.0}\" fill=\"#ffffff\"/>\n"
        );
        Svg { out }
    }

    /// Open a group with `paint`'s attributes (e.g. an id, a clip path).
    pub fn open(&mut self, paint: &Paint) {
        let _ = writeln!(self.out, "<g{}>", paint.attrs());
    }

    /// Close the innermost group.
    pub fn close(&mut self) {
        self.out.push_str("</g>\n");
    }

    /// A hover title for the enclosing group.
    pub fn title(&mut self, text: &str) {
        let _ = writeln!(self.out, "<title>{}</title>", xml_escape(text));
    }

    /// A rectangular clip path named `id`.
    pub fn clip_rect(&mut self, id: &str, x: f64, y: f64, w: f64, h: f64) {
        let _ = writeln!(
            self.out,
            "<clipPath id=\"{}\"><rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" height=\"{h:.1}\"/></clipPath>",
            xml_escape(id)
        );
    }

    /// A closed polygon.
    pub fn polygon(&mut self, pts: &[(f64, f64)], paint: &Paint) {
        let mut p = String::new();
        for (x, y) in pts {
            let _ = write!(p, "{x:.2},{y:.2} ");
        }
        let _ = writeln!(
            self.out,
            "<polygon points=\"{}\"{}/>",
            p.trim_end(),
            paint.attrs()
        );
    }

    /// A straight line.
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), paint: &Paint) {
        let _ = writeln!(
            self.out,
            "<line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\"{}/>",
            a.0,
            a.1,
            b.0,
            b.1,
            paint.attrs()
        );
    }

    /// A circle.
    pub fn circle(&mut self, c: (f64, f64), r: f64, paint: &Paint) {
        let _ = writeln!(
            self.out,
            "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{r:.2}\"{}/>",
            c.0,
            c.1,
            paint.attrs()
        );
    }

    /// A slice of the disc of centre `c` and radius `r`, from angle `a0`
    /// to `a1` (rad, clockwise on the page from straight up); the whole
    /// disc when they are a turn apart.
    pub fn slice(&mut self, c: (f64, f64), r: f64, a0: f64, a1: f64, paint: &Paint) {
        if a1 - a0 >= std::f64::consts::TAU - 1e-9 {
            self.circle(c, r, paint);
            return;
        }
        let at = |a: f64| (c.0 + r * a.sin(), c.1 - r * a.cos());
        let (p, q) = (at(a0), at(a1));
        let large = u8::from(a1 - a0 > std::f64::consts::PI);
        let _ = writeln!(
            self.out,
            "<path d=\"M{:.2},{:.2} L{:.2},{:.2} A{r:.2},{r:.2} 0 {large} 1 {:.2},{:.2} Z\"{}/>",
            c.0,
            c.1,
            p.0,
            p.1,
            q.0,
            q.1,
            paint.attrs()
        );
    }

    /// A rectangle.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, paint: &Paint) {
        let _ = writeln!(
            self.out,
            "<rect x=\"{x:.2}\" y=\"{y:.2}\" width=\"{w:.2}\" height=\"{h:.2}\"{}/>",
            paint.attrs()
        );
    }

    /// Text at `(x, y)` (its baseline), `size` px; `paint` sets e.g. the
    /// anchor or the weight.
    pub fn text(&mut self, x: f64, y: f64, size: f64, text: &str, paint: &Paint) {
        let _ = writeln!(
            self.out,
            "<text x=\"{x:.1}\" y=\"{y:.1}\" font-size=\"{size:.1}\"{}>{}</text>",
            paint.attrs(),
            xml_escape(text)
        );
    }

    /// Elements written by the caller, as they are (already escaped).
    pub fn raw(&mut self, elements: &str) {
        self.out.push_str(elements);
    }

    /// The finished document.
    pub fn finish(mut self) -> String {
        self.out.push_str("</svg>\n");
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_document_is_well_formed_and_escapes_its_text() {
        let mut s = Svg::new(100.0, 50.0);
        s.open(&Paint::default().with("id", "a<b"));
        s.title("A & B");
        s.polygon(
            &[(0.0, 0.0), (10.0, 0.0), (5.0, 5.0)],
            &Paint::fill(RGBColor(1, 2, 3)),
        );
        s.text(1.0, 2.0, 10.0, "x < y", &Paint::default());
        s.close();
        s.circle(
            (1.0, 1.0),
            1.0,
            &Paint::fill(RGBColor(0, 0, 0)).with("stroke", "#ffffff"),
        );
        let svg = s.finish();
        let doc = roxmltree::Document::parse(&svg).expect("well formed");
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        assert!(svg.contains("fill=\"#010203\""));
        assert_eq!(hex(lighten(RGBColor(0, 0, 0), 1.0)), "#ffffff");
        assert_eq!(hex(scale(RGBColor(200, 100, 0), 0.5)), "#643200");
    }
}
