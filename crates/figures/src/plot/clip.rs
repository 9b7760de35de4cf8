//! Clipping polylines to a chart's frame, and fitting ranges to data, so
//! nothing is drawn outside a chart and a blow-up does not flatten the rest.

/// Split a polyline into the pieces inside `lo ≤ y ≤ hi`, interpolating
/// the crossing points, so nothing is drawn outside a chart's frame.
/// Non-finite points break the line.
pub fn clip_polyline(points: &[(f64, f64)], (lo, hi): (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let finish = |cur: &mut Vec<(f64, f64)>, pieces: &mut Vec<Vec<(f64, f64)>>| {
        if cur.len() > 1 {
            pieces.push(std::mem::take(cur));
        }
        cur.clear();
    };
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
            finish(&mut cur, &mut pieces);
            continue;
        }
        // parameter interval [t0, t1] of the segment a + t (b - a) inside the band
        let (t0, t1) = if a.1 == b.1 {
            if (lo..=hi).contains(&a.1) {
                (0.0, 1.0)
            } else {
                (1.0, 0.0)
            }
        } else {
            let (ta, tb) = ((lo - a.1) / (b.1 - a.1), (hi - a.1) / (b.1 - a.1));
            (ta.min(tb).max(0.0), ta.max(tb).min(1.0))
        };
        if t0 > t1 {
            finish(&mut cur, &mut pieces);
            continue;
        }
        let at = |t: f64| {
            if t == 0.0 {
                a
            } else if t == 1.0 {
                b
            } else {
                (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
            }
        };
        if t0 > 0.0 || cur.is_empty() {
            finish(&mut cur, &mut pieces);
            cur.push(at(t0));
        }
        cur.push(at(t1));
        if t1 < 1.0 {
            finish(&mut cur, &mut pieces);
        }
    }
    finish(&mut cur, &mut pieces);
    pieces
}

/// `(min, max)` of finite values, padded by `pad` of the span on each side;
/// a degenerate span becomes ±1 around the value, an empty set (-1, 1).
pub fn padded_range(values: impl IntoIterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1.0) {
        return (lo - 1.0, hi + 1.0);
    }
    (lo - pad * span, hi + pad * span)
}

/// Split a polyline into the pieces inside the rectangle
/// `[x0, x1] × [y0, y1]`, cutting each segment at the frame
/// (Liang–Barsky clipping), so nothing is drawn outside a chart.
pub fn clip_polyline_2d(
    points: &[(f64, f64)],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut flush = |cur: &mut Vec<(f64, f64)>| {
        if cur.len() > 1 {
            pieces.push(std::mem::take(cur));
        }
        cur.clear();
    };
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        let mut inside = a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite();
        for (p, q) in [
            (-dx, a.0 - x0),
            (dx, x1 - a.0),
            (-dy, a.1 - y0),
            (dy, y1 - a.1),
        ] {
            if !inside {
                break;
            }
            if p == 0.0 {
                inside = q >= 0.0;
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                inside = t0 <= t1;
            }
        }
        if !inside {
            flush(&mut cur);
            continue;
        }
        let at = |t: f64| {
            if t == 0.0 {
                a
            } else if t == 1.0 {
                b
            } else {
                (a.0 + t * dx, a.1 + t * dy)
            }
        };
        if t0 > 0.0 || cur.is_empty() {
            flush(&mut cur);
            cur.push(at(t0));
        }
        cur.push(at(t1));
        if t1 < 1.0 {
            flush(&mut cur);
        }
    }
    flush(&mut cur);
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_interpolates_exits_and_reentries() {
        let pts = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, -3.0), (4.0, 0.5)];
        let pieces = clip_polyline(&pts, (-1.0, 1.0));
        let expected = vec![
            vec![(0.0, 0.0), (0.5, 1.0)],
            vec![(1.5, 1.0), (2.0, 0.0), (2.0 + 1.0 / 3.0, -1.0)],
            vec![(3.0 + 2.0 / 3.5, -1.0), (4.0, 0.5)],
        ];
        assert_eq!(pieces.len(), expected.len());
        for (p, e) in pieces.iter().zip(&expected) {
            assert_eq!(p.len(), e.len());
            for (a, b) in p.iter().zip(e) {
                assert!(
                    (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                    "{p:?} vs {e:?}"
                );
            }
        }
        // a segment crossing the whole band keeps its middle part
        assert_eq!(
            clip_polyline(&[(0.0, -2.0), (4.0, 2.0)], (-1.0, 1.0)),
            vec![vec![(1.0, -1.0), (3.0, 1.0)]]
        );
    }

    #[test]
    fn clipping_drops_non_finite_points() {
        let pts = [(0.0, 0.0), (1.0, f64::NAN), (2.0, 0.0), (3.0, 0.5)];
        assert_eq!(
            clip_polyline(&pts, (-1.0, 1.0)),
            vec![vec![(2.0, 0.0), (3.0, 0.5)]]
        );
    }

    #[test]
    fn clipping_cuts_at_every_edge() {
        let pts = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 0.5), (-0.5, -3.0)];
        let pieces = clip_polyline_2d(&pts, (-1.0, 1.0), (-1.0, 1.0));
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        assert_eq!(pieces[0], vec![(0.0, 0.0), (1.0, 0.0)]);
        // (2, 2) → (0, 0.5) crosses x = 1 at y = 1.25, still outside, and
        // enters through y = 1 at x = 2/3
        let p1 = &pieces[1];
        assert!((p1[0].0 - 2.0 / 3.0).abs() < 1e-12 && (p1[0].1 - 1.0).abs() < 1e-12);
        assert_eq!(p1[1], (0.0, 0.5));
        let last = p1[2];
        // (0, 0.5) → (−0.5, −3) leaves through y = −1 at x = −0.5·1.5/3.5
        assert!((last.1 + 1.0).abs() < 1e-12 && (last.0 + 0.75 / 3.5).abs() < 1e-12);
        // non-finite points break the line; a fully outside segment is dropped
        assert!(clip_polyline_2d(&[(5.0, 5.0), (6.0, 6.0)], (0.0, 1.0), (0.0, 1.0)).is_empty());
        assert!(
            clip_polyline_2d(&[(0.0, 0.0), (f64::NAN, 0.5)], (0.0, 1.0), (0.0, 1.0)).is_empty()
        );
    }

    #[test]
    fn ranges_are_padded() {
        assert_eq!(padded_range([1.0, 3.0], 0.05), (0.9, 3.1));
        assert_eq!(padded_range([], 0.05), (-1.0, 1.0));
    }
}
