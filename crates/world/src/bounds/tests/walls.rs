//! Walled-off destinations: a closed ring of circles, a gap, an arrival disc.

use super::*;

// walling_group: the ring of `shortest_path_among_circles`'s test (12 circles of radius 700 m on
// a circle of radius 2000 m about (0, 8000)): neighbouring centres are 2 · 2000 · sin 15° =
// 1035.3 m apart, less than 2 · 700, so the ring is closed; its inner edge keeps 2000 − 700 =
// 1300 m from the centre.
fn ring(skip: Option<usize>) -> Vec<Circle> {
    (0..12)
        .filter(|&k| Some(k) != skip)
        .map(|k| {
            let a = f64::from(k as u32) * TAU / 12.0;
            circle(2000.0 * a.cos(), 8000.0 + 2000.0 * a.sin(), 700.0)
        })
        .collect()
}

#[test]
fn a_closed_ring_walls_its_centre_off_from_outside_and_outside_from_its_centre() {
    let (out, centre) = (Point2::origin(), Point2::new(0.0, 8000.0));
    let all: Vec<usize> = (0..12).collect();
    assert_eq!(
        walling_group(&out, &centre, 300.0, &ring(None)),
        Some(all.clone())
    );
    // Started inside, bound for the outside: walled off the same.
    assert_eq!(walling_group(&centre, &out, 300.0, &ring(None)), Some(all));
    // Both inside the ring: one region.
    let inner = Point2::new(500.0, 8200.0);
    assert_eq!(walling_group(&inner, &centre, 300.0, &ring(None)), None);
}

#[test]
fn a_ring_with_a_gap_or_an_arrival_disc_reaching_it_walls_nothing_off() {
    let (out, centre) = (Point2::origin(), Point2::new(0.0, 8000.0));
    // One circle left out: its neighbours' centres are 2 · 2000 · sin 30° = 2000 m apart, a gap
    // of 2000 − 1400 = 600 m.
    assert_eq!(walling_group(&out, &centre, 300.0, &ring(Some(3))), None);
    // An arrival tolerance of 1300 m or more reaches the ring's inner edge: no verdict.
    assert_eq!(walling_group(&out, &centre, 1300.0, &ring(None)), None);
    assert!(walling_group(&out, &centre, 1299.0, &ring(None)).is_some());
    // Two overlapping circles across the way enclose nothing.
    let two = [circle(-300.0, 4000.0, 500.0), circle(300.0, 4000.0, 500.0)];
    assert_eq!(walling_group(&out, &centre, 300.0, &two), None);
}
