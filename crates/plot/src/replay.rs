//! `replay.html`: one self-contained page that plays a run back in time — every moving body at
//! the same instant with its domain, the planned and the sailed tracks, the marks passed and the
//! events as they happen — with a time slider and a play button.
//!
//! The page needs no network: the data is one JSON block inside it (every `<` written as
//! `\u003c`, so no text of a scenario can close the script), the script and the style are inline,
//! and the drawing is SVG made by the script at load. The script shows text with `textContent`
//! only, never as markup.
//!
//! The world is drawn in one group whose transform maps metres (x east, y north) to page pixels
//! with the same scale on both axes; a body's marker sits at its position linearly interpolated
//! between the two samples around the slider's time (the heading along the shorter arc), the way
//! the tracks' samples are joined by straight lines. `crates/python/tests_replay` checks it in a
//! real browser: no console error, and at a chosen time every marker within a pixel of the
//! position interpolated from the run's CSV.
//!
//! Like the rest of the crate it knows no ship model: callers give bodies, discs, paths and
//! events in world metres and seconds.

use std::fmt::Write as _;

/// One sample of a body's track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t_s: f64,
    /// East (m).
    pub x_east_m: f64,
    /// North (m).
    pub y_north_m: f64,
    /// Heading, clockwise from north (deg).
    pub heading_deg: f64,
    /// Rudder angle (deg, + starboard); 0 where unknown.
    pub rudder_deg: f64,
}

/// A moving body: its track and its domain, drawn at the slider's time.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Its name, shown beside it.
    pub name: String,
    /// Its colour (SVG).
    pub color: String,
    /// The own ship (drawn larger, first in the readout, its distance to every other body shown).
    pub own: bool,
    /// Its domain radius (m), a circle around it; 0 for none.
    pub domain_m: f64,
    /// Its track, in time order. Before the first sample and after the last the body is not
    /// drawn (it has not entered, or has left, the scene).
    pub track: Vec<Sample>,
}

/// A fixed disc: an obstacle with its clearance ring, or the destination with its tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct Disc {
    /// Its name, shown at its centre.
    pub name: String,
    /// Centre east (m).
    pub x_east_m: f64,
    /// Centre north (m).
    pub y_north_m: f64,
    /// Radius (m).
    pub radius_m: f64,
    /// A dashed ring at this radius (m), 0 for none (an obstacle's clearance).
    pub ring_m: f64,
    /// The destination (drawn green, outline only) rather than an obstacle.
    pub goal: bool,
}

/// A fixed polygon (land): an outer ring and holes, filled by the even-odd rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// Its name, shown at its first vertex.
    pub name: String,
    /// Its rings (east, north; m), the outer first, each closed implicitly.
    pub rings: Vec<Vec<(f64, f64)>>,
}

/// A path shown while it is in force: a plan from the time it took over until it was replaced.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    /// What it is ("plan 3, from 420 s").
    pub label: String,
    /// Shown from this time (s)...
    pub from_t_s: f64,
    /// ...until this time (s).
    pub until_t_s: f64,
    /// Its points (east, north; m).
    pub points: Vec<(f64, f64)>,
}

/// A point on a track reached at a time (a cell's end): drawn hollow before, filled after.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mark {
    /// When it is reached (s).
    pub t_s: f64,
    /// East (m).
    pub x_east_m: f64,
    /// North (m).
    pub y_north_m: f64,
}

/// Something that happens at a time, listed once the slider has passed it, the latest
/// highlighted; where it has a place, a ring is drawn there from then on.
#[derive(Debug, Clone, PartialEq)]
pub struct Happening {
    /// When (s).
    pub t_s: f64,
    /// Its kind (a CSS class and a filter: "colregs", "replan", "emergency", "cpa", ...).
    pub kind: String,
    /// What happened, in words.
    pub text: String,
    /// Where (east, north; m), if anywhere.
    pub at: Option<(f64, f64)>,
}

/// Everything a replay shows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Replay {
    /// The page's heading.
    pub title: String,
    /// A line under it (the outcome).
    pub subtitle: String,
    /// The slider's range ends here (s).
    pub end_t_s: f64,
    /// Obstacles and the destination.
    pub discs: Vec<Disc>,
    /// Polygon keep-outs (land).
    pub shapes: Vec<Shape>,
    /// The moving bodies; the own ship first.
    pub bodies: Vec<Body>,
    /// The plans, each while in force (dashed).
    pub paths: Vec<TimedPath>,
    /// The cells' ends.
    pub marks: Vec<Mark>,
    /// The events, in time order.
    pub events: Vec<Happening>,
}

/// A number for the page's JSON: finite values rounded to 1e-4 (well below a pixel and a
/// sample's time), anything else `null`.
fn num(out: &mut String, v: f64) {
    if !v.is_finite() {
        out.push_str("null");
        return;
    }
    let r = (v * 1e4).round() / 1e4;
    let r = if r == 0.0 { 0.0 } else { r };
    let _ = write!(out, "{r}");
}

/// A JSON string, with `<`, `>`, `&` and the line separators as `\u` escapes so the block is
/// safe inside `<script>`, and control characters escaped as JSON requires.
fn string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if c.is_control() || matches!(c, '<' | '>' | '&' | '\u{2028}' | '\u{2029}') => {
                let mut buf = [0u16; 2];
                for u in c.encode_utf16(&mut buf) {
                    let _ = write!(out, "\\u{u:04x}");
                }
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// `key: value` pairs of one JSON object, comma-separated.
struct Obj<'a> {
    out: &'a mut String,
    first: bool,
}

impl<'a> Obj<'a> {
    fn new(out: &'a mut String) -> Self {
        out.push('{');
        Obj { out, first: true }
    }
    fn key(&mut self, k: &str) -> &mut String {
        if !self.first {
            self.out.push(',');
        }
        self.first = false;
        string(self.out, k);
        self.out.push(':');
        self.out
    }
    fn num(&mut self, k: &str, v: f64) -> &mut Self {
        let o = self.key(k);
        num(o, v);
        self
    }
    fn str(&mut self, k: &str, v: &str) -> &mut Self {
        let o = self.key(k);
        string(o, v);
        self
    }
    fn bool(&mut self, k: &str, v: bool) -> &mut Self {
        let o = self.key(k);
        o.push_str(if v { "true" } else { "false" });
        self
    }
    fn end(self) {
        self.out.push('}');
    }
}

/// A JSON array of `items`, each written by `f`.
fn array<T>(out: &mut String, items: &[T], mut f: impl FnMut(&mut String, &T)) {
    out.push('[');
    for (i, it) in items.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        f(out, it);
    }
    out.push(']');
}

fn numbers(out: &mut String, vs: &[f64]) {
    array(out, vs, |o, v| num(o, *v));
}

/// The replay's data as the page's JSON (deterministic text).
pub fn replay_json(r: &Replay) -> String {
    let mut out = String::new();
    let mut o = Obj::new(&mut out);
    o.str("title", &r.title).str("subtitle", &r.subtitle);
    o.num("end_t_s", r.end_t_s);
    array(o.key("discs"), &r.discs, |out, d| {
        let mut o = Obj::new(out);
        o.str("name", &d.name)
            .num("x", d.x_east_m)
            .num("y", d.y_north_m)
            .num("r", d.radius_m)
            .num("ring", d.ring_m)
            .bool("goal", d.goal);
        o.end();
    });
    array(o.key("shapes"), &r.shapes, |out, s| {
        let mut o = Obj::new(out);
        o.str("name", &s.name);
        array(o.key("rings"), &s.rings, |out, ring| {
            let xy: Vec<f64> = ring.iter().flat_map(|&(x, y)| [x, y]).collect();
            numbers(out, &xy);
        });
        o.end();
    });
    array(o.key("bodies"), &r.bodies, |out, b| {
        let mut o = Obj::new(out);
        o.str("name", &b.name)
            .str("color", &b.color)
            .bool("own", b.own)
            .num("domain", b.domain_m);
        // The track as columns: t, x, y, heading, rudder.
        let col = |f: fn(&Sample) -> f64| b.track.iter().map(f).collect::<Vec<_>>();
        numbers(o.key("t"), &col(|s| s.t_s));
        numbers(o.key("x"), &col(|s| s.x_east_m));
        numbers(o.key("y"), &col(|s| s.y_north_m));
        numbers(o.key("h"), &col(|s| s.heading_deg));
        numbers(o.key("rudder"), &col(|s| s.rudder_deg));
        o.end();
    });
    array(o.key("paths"), &r.paths, |out, p| {
        let mut o = Obj::new(out);
        o.str("label", &p.label)
            .num("from", p.from_t_s)
            .num("until", p.until_t_s);
        let xy: Vec<f64> = p.points.iter().flat_map(|&(x, y)| [x, y]).collect();
        numbers(o.key("xy"), &xy);
        o.end();
    });
    // A time that is no number cannot be placed on the slider: such marks and events are left
    // out (the page would otherwise meet a null where it reads a time).
    let marks: Vec<&Mark> = r
        .marks
        .iter()
        .filter(|m| m.t_s.is_finite() && m.x_east_m.is_finite() && m.y_north_m.is_finite())
        .collect();
    let events: Vec<&Happening> = r.events.iter().filter(|e| e.t_s.is_finite()).collect();
    array(o.key("marks"), &marks, |out, m| {
        numbers(out, &[m.t_s, m.x_east_m, m.y_north_m]);
    });
    array(o.key("events"), &events, |out, e| {
        let mut o = Obj::new(out);
        o.num("t", e.t_s).str("kind", &e.kind).str("text", &e.text);
        match e.at {
            Some((x, y)) => numbers(o.key("at"), &[x, y]),
            None => o.key("at").push_str("null"),
        }
        o.end();
    });
    o.end();
    out
}

/// The page's script: builds the SVG from the data block and plays it (`replay.js`).
const SCRIPT: &str = include_str!("replay/replay.js");
/// The page's style (`replay.css`).
const STYLE: &str = include_str!("replay/replay.css");

/// `replay.html` of a replay: one self-contained page (deterministic text).
pub fn replay_html(r: &Replay) -> String {
    let mut out = String::with_capacity(4096);
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str("<meta name=\"generator\" content=\"cgtc\">\n");
    // No favicon request: the page asks for nothing.
    out.push_str("<link rel=\"icon\" href=\"data:,\">\n<title>");
    out.push_str(&crate::esc(&r.title));
    out.push_str(" — replay</title>\n<style>\n");
    out.push_str(STYLE);
    out.push_str("</style>\n</head>\n<body>\n");
    out.push_str(
        "<header><h1 id=\"title\"></h1><p id=\"subtitle\"></p></header>\n\
         <main>\n<div id=\"stage\"></div>\n<aside>\n\
         <div id=\"controls\"><button id=\"play\" type=\"button\">Play</button>\n\
         <label>speed <select id=\"speed\"><option value=\"10\">10×</option>\
         <option value=\"30\" selected>30×</option><option value=\"100\">100×</option>\
         <option value=\"300\">300×</option></select></label></div>\n\
         <input id=\"time\" type=\"range\" min=\"0\" step=\"0.1\" value=\"0\" aria-label=\"time (s)\">\n\
         <div id=\"clock\"></div>\n<table id=\"readout\"></table>\n\
         <h2>Events</h2>\n<ol id=\"events\"></ol>\n</aside>\n</main>\n",
    );
    out.push_str("<script type=\"application/json\" id=\"replay-data\">");
    out.push_str(&replay_json(r));
    out.push_str("</script>\n<script>\n");
    out.push_str(SCRIPT);
    out.push_str("</script>\n</body>\n</html>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_string(input: &str, expected: &str) {
        let mut out = String::new();
        string(&mut out, input);
        assert_eq!(out, expected);
    }

    #[test]
    fn strings_cannot_leave_the_script_block() {
        check_string("plain", "\"plain\"");
        check_string("</script><b>", "\"\\u003c/script\\u003e\\u003cb\\u003e\"");
        check_string("a\"b\\c", "\"a\\\"b\\\\c\"");
        check_string("tab\tx\n", "\"tab\\u0009x\\n\"");
        check_string("\u{2028}", "\"\\u2028\"");
        check_string("café ⚓", "\"café ⚓\"");
    }

    #[test]
    fn numbers_are_rounded_and_never_nan() {
        let check = |v: f64, expected: &str| {
            let mut out = String::new();
            num(&mut out, v);
            assert_eq!(out, expected);
        };
        check(1.23456789, "1.2346");
        check(-0.00001, "0");
        check(f64::NAN, "null");
        check(f64::INFINITY, "null");
        check(1500.0, "1500");
    }

    #[test]
    fn the_page_holds_its_data_and_asks_for_nothing() {
        let r = Replay {
            title: "t </script>".into(),
            end_t_s: 10.0,
            bodies: vec![Body {
                name: "own".into(),
                color: "#000".into(),
                own: true,
                domain_m: 50.0,
                track: vec![
                    Sample {
                        t_s: 0.0,
                        x_east_m: 0.0,
                        y_north_m: 0.0,
                        heading_deg: 0.0,
                        rudder_deg: 0.0,
                    },
                    Sample {
                        t_s: 10.0,
                        x_east_m: 0.0,
                        y_north_m: 50.0,
                        heading_deg: 0.0,
                        rudder_deg: 0.0,
                    },
                ],
            }],
            ..Replay::default()
        };
        let html = replay_html(&r);
        assert_eq!(html.matches("</script>").count(), 2, "{html}");
        assert!(html.contains("\"t\":[0,10]") && html.contains("\"y\":[0,50]"));
        for remote in [
            "<script src",
            "<link rel=\"stylesheet",
            "url(",
            "@import",
            "fetch(",
            "XMLHttpRequest",
        ] {
            assert!(
                !html.contains(remote),
                "the page must ask for nothing: {remote}"
            );
        }
        assert_eq!(html, replay_html(&r), "deterministic");
        // An event or a mark with no time is left out, not written as null.
        let mut odd = r.clone();
        odd.events.push(Happening {
            t_s: f64::NAN,
            kind: "cpa".into(),
            text: "never".into(),
            at: None,
        });
        odd.marks.push(Mark {
            t_s: f64::INFINITY,
            x_east_m: 0.0,
            y_north_m: 0.0,
        });
        let json = replay_json(&odd);
        assert!(
            !json.contains("never") && json.contains("\"marks\":[]"),
            "{json}"
        );
    }
}
