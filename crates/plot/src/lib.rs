//! # cgtc-plot — a small SVG plotter
//!
//! cgtc's figures (cell fans, fits, plans) are line drawings with axes. This crate writes them as
//! SVG text with no dependencies: a [`Figure`] maps data coordinates to the page, draws axes with
//! round-number ticks, and takes polylines, circles, markers and labels. It was preferred to
//! `plotters` because every figure here is simple, deterministic text output is wanted (figures
//! are committed and compared), and `plotters`' SVG backend pulls in font handling for text.
//! It knows nothing of ships.
//!
//! [`replay`] writes the other view of a run, `replay.html`: one self-contained page with a time
//! slider that moves every body to the same instant (its script and style are files of this
//! crate, `src/replay/`, inlined into the page).
#![deny(missing_docs)]

use std::fmt::Write as _;

pub mod replay;

/// A colour and width for lines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style<'a> {
    /// SVG colour.
    pub color: &'a str,
    /// Stroke width in pixels.
    pub width: f64,
    /// Dash pattern (`""` for solid).
    pub dash: &'a str,
    /// Fill (`"none"` for none).
    pub fill: &'a str,
    /// Fill opacity.
    pub opacity: f64,
}

impl<'a> Style<'a> {
    /// A solid line.
    pub fn line(color: &'a str, width: f64) -> Self {
        Style {
            color,
            width,
            dash: "",
            fill: "none",
            opacity: 1.0,
        }
    }
    /// A dashed line.
    pub fn dashed(color: &'a str, width: f64) -> Self {
        Style {
            dash: "6 4",
            ..Self::line(color, width)
        }
    }
    /// A filled shape.
    pub fn filled(color: &'a str, fill: &'a str, opacity: f64) -> Self {
        Style {
            color,
            width: 1.0,
            dash: "",
            fill,
            opacity,
        }
    }
}

/// An SVG figure with one set of axes.
#[derive(Debug, Clone)]
pub struct Figure {
    width: f64,
    height: f64,
    margin: f64,
    x_range: (f64, f64),
    y_range: (f64, f64),
    equal_aspect: bool,
    body: String,
    title: String,
    x_label: String,
    y_label: String,
    legend: Vec<(String, String)>,
    /// The boxes of the labels placed by [`Figure::label`] (pixels: left, top, right, bottom).
    label_boxes: Vec<[f64; 4]>,
}

/// The font size of every text (px).
pub const FONT_PX: f64 = 11.0;

/// The width a text is taken to need (px): 0.6 em a character, above the average advance of a
/// sans-serif face (Helvetica's and DejaVu Sans's lower case average about 0.5–0.55 em), so a
/// box is never narrower than the text drawn.
pub fn text_width_px(text: &str) -> f64 {
    0.6 * FONT_PX * text.chars().count() as f64
}

fn overlaps(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

fn nice_step(span: f64, target_ticks: f64) -> f64 {
    let raw = span / target_ticks;
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let nice = if norm < 1.5 {
        1.0
    } else if norm < 3.5 {
        2.0
    } else if norm < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Text made safe for SVG (XML 1.0) element content (labels are only ever written there): the
/// markup characters as entities, and control characters — which XML 1.0 forbids even as character references, and
/// which would make the whole file invalid — shown as visible `\u{..}` escapes.
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            c if c.is_control() || matches!(c, '\u{fffe}' | '\u{ffff}') => {
                out.extend(c.escape_unicode());
            }
            c => out.push(c),
        }
    }
    out
}

impl Figure {
    /// A figure of `width` × `height` pixels showing the given data ranges. With
    /// `equal_aspect`, one metre is the same length on both axes (maps and tracks).
    pub fn new(
        width: f64,
        height: f64,
        x_range: (f64, f64),
        y_range: (f64, f64),
        equal_aspect: bool,
    ) -> Figure {
        let mut f = Figure {
            width,
            height,
            margin: 60.0,
            x_range,
            y_range,
            equal_aspect,
            body: String::new(),
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            legend: Vec::new(),
            label_boxes: Vec::new(),
        };
        f.fix_ranges();
        f
    }

    fn fix_ranges(&mut self) {
        let widen = |r: (f64, f64)| {
            if r.1 - r.0 <= 0.0 || !(r.1 - r.0).is_finite() {
                (r.0 - 1.0, r.0 + 1.0)
            } else {
                r
            }
        };
        self.x_range = widen(self.x_range);
        self.y_range = widen(self.y_range);
        if self.equal_aspect {
            let pw = self.width - 2.0 * self.margin;
            let ph = self.height - 2.0 * self.margin;
            let sx = (self.x_range.1 - self.x_range.0) / pw;
            let sy = (self.y_range.1 - self.y_range.0) / ph;
            let s = sx.max(sy);
            let cx = 0.5 * (self.x_range.0 + self.x_range.1);
            let cy = 0.5 * (self.y_range.0 + self.y_range.1);
            self.x_range = (cx - 0.5 * s * pw, cx + 0.5 * s * pw);
            self.y_range = (cy - 0.5 * s * ph, cy + 0.5 * s * ph);
        }
    }

    /// Title and axis labels.
    pub fn labels(&mut self, title: &str, x_label: &str, y_label: &str) -> &mut Self {
        self.title = title.to_string();
        self.x_label = x_label.to_string();
        self.y_label = y_label.to_string();
        self
    }

    /// Page x of a data x.
    pub fn px(&self, x: f64) -> f64 {
        let (a, b) = self.x_range;
        self.margin + (x - a) / (b - a) * (self.width - 2.0 * self.margin)
    }

    /// Page y of a data y (up is positive).
    pub fn py(&self, y: f64) -> f64 {
        let (a, b) = self.y_range;
        self.height - self.margin - (y - a) / (b - a) * (self.height - 2.0 * self.margin)
    }

    fn style_attr(s: &Style<'_>) -> String {
        let dash = if s.dash.is_empty() {
            String::new()
        } else {
            format!(" stroke-dasharray=\"{}\"", s.dash)
        };
        format!(
            "stroke=\"{}\" stroke-width=\"{}\" fill=\"{}\" fill-opacity=\"{}\"{dash}",
            s.color, s.width, s.fill, s.opacity
        )
    }

    /// A polyline through data points.
    pub fn polyline(&mut self, points: &[(f64, f64)], style: Style<'_>) -> &mut Self {
        if points.len() < 2 {
            return self;
        }
        let pts: Vec<String> = points
            .iter()
            .map(|(x, y)| format!("{:.2},{:.2}", self.px(*x), self.py(*y)))
            .collect();
        let _ = writeln!(
            self.body,
            "<polyline points=\"{}\" {} stroke-linejoin=\"round\"/>",
            pts.join(" "),
            Self::style_attr(&style)
        );
        self
    }

    /// A filled polygon of data rings (the first the outer, the others holes: filled by the
    /// even-odd rule), each closed implicitly.
    pub fn polygon(&mut self, rings: &[Vec<(f64, f64)>], style: Style<'_>) -> &mut Self {
        let mut d = String::new();
        for ring in rings.iter().filter(|r| r.len() >= 3) {
            for (k, (x, y)) in ring.iter().enumerate() {
                let _ = write!(
                    d,
                    "{}{:.2},{:.2} ",
                    if k == 0 { "M" } else { "L" },
                    self.px(*x),
                    self.py(*y)
                );
            }
            d.push_str("Z ");
        }
        if d.is_empty() {
            return self;
        }
        let _ = writeln!(
            self.body,
            "<path d=\"{}\" fill-rule=\"evenodd\" {} stroke-linejoin=\"round\"/>",
            d.trim_end(),
            Self::style_attr(&style)
        );
        self
    }

    /// A circle of data radius `r` (equal-aspect figures) at a data point.
    pub fn circle(&mut self, x: f64, y: f64, r: f64, style: Style<'_>) -> &mut Self {
        let rp = (self.px(x + r) - self.px(x)).abs();
        let _ = writeln!(
            self.body,
            "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\" {}/>",
            self.px(x),
            self.py(y),
            rp,
            Self::style_attr(&style)
        );
        self
    }

    /// A dot of `radius_px` pixels.
    pub fn dot(&mut self, x: f64, y: f64, radius_px: f64, color: &str) -> &mut Self {
        let _ = writeln!(
            self.body,
            "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{radius_px}\" fill=\"{color}\" stroke=\"none\"/>",
            self.px(x),
            self.py(y)
        );
        self
    }

    /// A text label at a data point.
    pub fn text(&mut self, x: f64, y: f64, text: &str, color: &str) -> &mut Self {
        let _ = writeln!(
            self.body,
            "<text x=\"{:.2}\" y=\"{:.2}\" font-size=\"11\" fill=\"{color}\" font-family=\"sans-serif\">{}</text>",
            self.px(x) + 4.0,
            self.py(y) - 4.0,
            esc(text)
        );
        self
    }

    /// A label beside the point (`x`, `y`) that overlaps no label placed before: tried to the
    /// upper right, lower right, upper left and lower left of the point, inside the plot area;
    /// left out (false) where every place is taken. Written with `class="label"`.
    pub fn label(&mut self, x: f64, y: f64, text: &str, color: &str) -> bool {
        let (px, py) = (self.px(x), self.py(y));
        let (w, h) = (text_width_px(text), FONT_PX);
        let (l, r) = (self.margin, self.width - self.margin);
        let (t, b) = (self.margin, self.height - self.margin);
        for (dx, dy) in [
            (4.0, -4.0),
            (4.0, 4.0 + h),
            (-4.0 - w, -4.0),
            (-4.0 - w, 4.0 + h),
        ] {
            // (dx, dy): the text's baseline start from the point; its box above the baseline.
            let bx = [px + dx, py + dy - h, px + dx + w, py + dy + 2.0];
            if bx[0] < l || bx[2] > r || bx[1] < t || bx[3] > b {
                continue;
            }
            if self.label_boxes.iter().any(|o| overlaps(o, &bx)) {
                continue;
            }
            self.label_boxes.push(bx);
            let _ = writeln!(
                self.body,
                "<text class=\"label\" x=\"{:.2}\" y=\"{:.2}\" font-size=\"{FONT_PX}\" fill=\"{color}\" font-family=\"sans-serif\">{}</text>",
                px + dx,
                py + dy,
                esc(text)
            );
            return true;
        }
        false
    }

    /// The boxes of the labels placed so far (pixels: left, top, right, bottom).
    pub fn label_boxes(&self) -> &[[f64; 4]] {
        &self.label_boxes
    }

    /// An entry of the legend.
    pub fn legend(&mut self, color: &str, label: &str) -> &mut Self {
        self.legend.push((color.to_string(), label.to_string()));
        self
    }

    fn axes(&self) -> String {
        let mut s = String::new();
        let (x0, x1) = self.x_range;
        let (y0, y1) = self.y_range;
        let (l, r) = (self.margin, self.width - self.margin);
        let (t, b) = (self.margin, self.height - self.margin);
        let _ = writeln!(
            s,
            "<rect x=\"{l}\" y=\"{t}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>",
            r - l,
            b - t
        );
        let grid = |s: &mut String, lo: f64, hi: f64, horizontal: bool| {
            let step = nice_step(hi - lo, 6.0);
            let mut v = (lo / step).ceil() * step;
            while v <= hi + 1e-9 * step {
                if horizontal {
                    let y = self.py(v);
                    let _ = writeln!(s, "<line x1=\"{l}\" y1=\"{y:.2}\" x2=\"{r}\" y2=\"{y:.2}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{:.2}\" font-size=\"11\" text-anchor=\"end\" font-family=\"sans-serif\">{}</text>", l - 4.0, y + 4.0, fmt_num(v));
                } else {
                    let x = self.px(v);
                    let _ = writeln!(s, "<line x1=\"{x:.2}\" y1=\"{t}\" x2=\"{x:.2}\" y2=\"{b}\" stroke=\"#ddd\"/><text x=\"{x:.2}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\" font-family=\"sans-serif\">{}</text>", b + 14.0, fmt_num(v));
                }
                v += step;
            }
        };
        grid(&mut s, x0, x1, false);
        grid(&mut s, y0, y1, true);
        let _ = writeln!(s, "<text x=\"{}\" y=\"{}\" font-size=\"14\" text-anchor=\"middle\" font-family=\"sans-serif\">{}</text>", 0.5 * self.width, 0.5 * self.margin, esc(&self.title));
        let _ = writeln!(s, "<text x=\"{}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\" font-family=\"sans-serif\">{}</text>", 0.5 * self.width, self.height - 0.35 * self.margin, esc(&self.x_label));
        let _ = writeln!(s, "<text transform=\"translate({},{}) rotate(-90)\" font-size=\"12\" text-anchor=\"middle\" font-family=\"sans-serif\">{}</text>", 0.3 * self.margin, 0.5 * self.height, esc(&self.y_label));
        for (i, (c, label)) in self.legend.iter().enumerate() {
            let y = t + 16.0 + 16.0 * i as f64;
            let _ = writeln!(s, "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"{c}\" stroke-width=\"3\"/><text x=\"{}\" y=\"{}\" font-size=\"11\" font-family=\"sans-serif\">{}</text>", l + 10.0, l + 30.0, l + 35.0, y + 4.0, esc(label));
        }
        s
    }

    /// The SVG document.
    pub fn to_svg(&self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<defs><clipPath id=\"plot\"><rect x=\"{m}\" y=\"{m}\" width=\"{}\" height=\"{}\"/></clipPath></defs>\n<g clip-path=\"url(#plot)\">\n{}</g>\n{}</svg>\n",
            self.width,
            self.height,
            self.width,
            self.height,
            self.width - 2.0 * self.margin,
            self.height - 2.0 * self.margin,
            self.body,
            self.axes(),
            m = self.margin
        )
    }
}

/// The x and y ranges of `xs`, `ys`, each widened by `pad` on both sides (for [`Figure::new`]).
pub fn padded_extent(xs: &[f64], ys: &[f64], pad: f64) -> ((f64, f64), (f64, f64)) {
    let range = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo - pad, hi + pad)
    };
    (range(xs), range(ys))
}

/// [`diverging_color`] of a signed value with a dead band and a floor: grey where
/// |`v`| < `zero_below`, else the colour of the sign at no less than `at_least` of the full
/// colour (so a small value is still seen as its sign), full at |`v`| = 1.
pub fn signed_color(v: f64, zero_below: f64, at_least: f64) -> String {
    if v.abs() < zero_below {
        return diverging_color(0.0);
    }
    diverging_color(v.abs().clamp(at_least, 1.0) * v.signum())
}

/// A colour from blue (−1) through grey (0) to red (+1), for values such as rudder angles.
pub fn diverging_color(v: f64) -> String {
    let v = v.clamp(-1.0, 1.0);
    let (r, g, b) = if v < 0.0 {
        let t = -v;
        (
            (150.0 * (1.0 - t)) as u8,
            (150.0 * (1.0 - t) + 60.0 * t) as u8,
            (150.0 + 105.0 * t) as u8,
        )
    } else {
        (
            (150.0 + 105.0 * v) as u8,
            (150.0 * (1.0 - v)) as u8,
            (150.0 * (1.0 - v)) as u8,
        )
    };
    format!("#{r:02x}{g:02x}{b:02x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mapping_and_output() {
        let mut f = Figure::new(400.0, 300.0, (0.0, 10.0), (0.0, 5.0), false);
        assert!((f.px(0.0) - 60.0).abs() < 1e-12 && (f.px(10.0) - 340.0).abs() < 1e-12);
        assert!((f.py(0.0) - 240.0).abs() < 1e-12 && (f.py(5.0) - 60.0).abs() < 1e-12);
        f.labels("t <a>", "x", "y")
            .polyline(&[(0.0, 0.0), (10.0, 5.0)], Style::line("red", 1.0));
        let svg = f.to_svg();
        assert!(svg.starts_with("<svg") && svg.contains("polyline") && svg.contains("t &lt;a&gt;"));
        assert_eq!(nice_step(100.0, 6.0), 20.0);
        assert_eq!(diverging_color(0.0), "#969696");
        assert_eq!(
            padded_extent(&[1.0, -2.0], &[3.0], 0.5),
            ((-2.5, 1.5), (2.5, 3.5))
        );
    }

    #[test]
    fn text_is_escaped_for_xml() {
        let check = |input: &str, expected: &str| assert_eq!(esc(input), expected);
        check("plain", "plain");
        check("a<b>&\"c'", "a&lt;b&gt;&amp;\"c'");
        check("\u{1b}[2J", "\\u{1b}[2J");
        check("nul\0", "nul\\u{0}");
        check("line\nbreak", "line\\u{a}break");
        check("\u{9b}", "\\u{9b}");
        check("ß ⚓", "ß ⚓");
        let mut f = Figure::new(100.0, 100.0, (0.0, 1.0), (0.0, 1.0), false);
        f.labels("\u{1b}]0;title\u{7}", "x", "y")
            .text(0.5, 0.5, "ship\u{0}", "#000");
        let svg = f.to_svg();
        assert!(!svg.chars().any(|c| c.is_control() && c != '\n'), "{svg}");
    }

    #[test]
    fn equal_aspect_keeps_metres_square() {
        let f = Figure::new(500.0, 300.0, (0.0, 100.0), (0.0, 100.0), true);
        let dx = f.px(100.0) - f.px(0.0);
        let dy = f.py(0.0) - f.py(100.0);
        assert!((dx - dy).abs() < 1e-9);
    }
}
