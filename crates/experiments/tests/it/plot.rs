//! `plot.svg` of a plan, as a reader sees it: the labels, read back from the SVG text itself.

use cgtc_plot::{text_width_px, FONT_PX};

/// Every `<text class="label" x=… y=…>…</text>` of an SVG: (x, y, text).
fn labels(svg: &str) -> Vec<(f64, f64, String)> {
    let mut out = Vec::new();
    for line in svg
        .lines()
        .filter(|l| l.starts_with("<text class=\"label\""))
    {
        let attr = |name: &str| -> f64 {
            let at = line.find(&format!(" {name}=\"")).expect("attribute") + name.len() + 3;
            let end = line[at..].find('"').expect("quote") + at;
            line[at..end].parse().expect("number")
        };
        let start = line.find('>').expect("tag") + 1;
        let end = line.rfind("</text>").expect("end");
        out.push((attr("x"), attr("y"), line[start..end].to_string()));
    }
    out
}

#[test]
fn the_three_ships_plot_has_no_two_labels_overlapping_and_names_every_ship() {
    let s = cgtc_planner::bundled_scenario("three-ships").expect("scenario");
    let lib = cgtc_cells::default_library().expect("library");
    let radius = lib.settings().radius_m;
    let plan = cgtc_planner::plan_scenario(s.clone(), Some(lib), "three-ships").expect("plan");
    let domain = s.own_ship.domain_radius_m.unwrap_or(radius);
    let svg = cgtc_experiments::plot_svg(&plan, &s, radius, domain);
    let ls = labels(&svg);
    // Each label's box as drawn: from its baseline start, the text's width at 0.6 em a
    // character (wider than the sans-serif average), a font size above the baseline, 2 px of
    // descender below.
    let boxes: Vec<[f64; 4]> = ls
        .iter()
        .map(|(x, y, t)| [*x, y - FONT_PX, x + text_width_px(t), y + 2.0])
        .collect();
    for i in 0..boxes.len() {
        for j in i + 1..boxes.len() {
            let (a, b) = (&boxes[i], &boxes[j]);
            let overlap = a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
            assert!(!overlap, "labels {:?} and {:?} overlap", ls[i], ls[j]);
        }
    }
    // Every ship is named, the destination too, and some time marks are left.
    for sh in &s.ships {
        assert!(
            ls.iter().any(|(_, _, t)| *t == sh.name),
            "{} not named",
            sh.name
        );
    }
    assert!(ls.iter().any(|(_, _, t)| t == "destination"));
    assert!(ls.iter().filter(|(_, _, t)| t.ends_with(" s")).count() >= 6);
    // The track's rudder colours are those the legend promises: every sample sailed with the
    // rudder at 0.5° or more is drawn in its side's colour (not the amidships grey), and the
    // plan has such samples.
    let grey = cgtc_experiments::rudder_color(0.0);
    let turning: Vec<f64> = plan
        .steps
        .iter()
        .flat_map(|st| st.track.iter())
        .map(|p| p.rudder_deg)
        .filter(|d| d.abs() >= 0.5)
        .collect();
    assert!(!turning.is_empty(), "the plan turns");
    for d in turning {
        let c = cgtc_experiments::rudder_color(d);
        assert_ne!(c, grey, "{d}°");
        // The side's hue: blue above red to port (the legend's port colour), red above blue
        // to starboard.
        let hex = |c: &str| -> Option<(u8, u8)> {
            let h = c.strip_prefix('#')?;
            Some((
                u8::from_str_radix(h.get(0..2)?, 16).ok()?,
                u8::from_str_radix(h.get(4..6)?, 16).ok()?,
            ))
        };
        let (r, b) = hex(&c).expect("a #rrggbb colour");
        assert!(if d < 0.0 { b > r } else { r > b }, "{d}°: {c}");
        assert!(
            svg.contains(&format!("stroke=\"{c}\"")),
            "{d}° not drawn in {c}"
        );
    }
}
