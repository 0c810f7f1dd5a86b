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
    // The track's rudder colours are those the legend promises: the legend's port and
    // starboard colours are drawn on the track.
    let port = cgtc_experiments::rudder_color(-35.0);
    let stbd = cgtc_experiments::rudder_color(35.0);
    let turns: Vec<f64> = plan.steps.iter().map(|st| st.rudder_deg).collect();
    assert!(
        turns.iter().any(|d| *d <= -0.5 || *d >= 0.5),
        "the plan turns"
    );
    let drawn = |c: &str| svg.contains(&format!("stroke=\"{c}\""));
    let any_color = |pred: &dyn Fn(f64) -> bool| {
        plan.steps
            .iter()
            .flat_map(|st| st.track.iter())
            .filter(|p| pred(p.rudder_deg))
            .any(|p| drawn(&cgtc_experiments::rudder_color(p.rudder_deg)))
    };
    assert!(any_color(&|d| d >= 0.5) || any_color(&|d| d <= -0.5));
    assert!(svg.contains(&port) && svg.contains(&stbd), "legend colours");
}
