//! Side faces computed from the profile (model.md §5.5.1): the petal's
//! side at φ = ±φo is its meridional profile, cut here into equal-length
//! axial pieces, each loaded at its own centroid like a table's A_i.

use super::polygon::{signed_moment, Polygon};
use super::SideFace;

/// How many pieces a computed side face is cut into: the tables' five
/// (A1..A5 of Tables 2–4).
pub const COMPUTED_SIDE_FACE_COUNT: usize = 5;

/// The profile cut at `count` equal axial intervals over its z extent,
/// front (A1) to aft, as side faces (area, centroid z, centroid r). Pieces
/// that hold no area are left out; the pieces' areas and first moments sum
/// to the profile's.
pub fn profile_side_faces(profile: &Polygon, count: usize) -> Vec<SideFace> {
    let (_, [z_min, z_max]) = profile.bounds();
    let step = (z_max - z_min) / count as f64;
    (0..count)
        .filter_map(|i| {
            let front = z_max - step * i as f64;
            let aft = if i + 1 == count { z_min } else { front - step };
            let piece = clip(
                &clip(profile.vertices(), aft, Keep::Above),
                front,
                Keep::Below,
            );
            let area = signed_moment(&piece, 0, 0);
            (area > 0.0).then(|| SideFace {
                area,
                z: signed_moment(&piece, 0, 1) / area,
                r: signed_moment(&piece, 1, 0) / area,
            })
        })
        .collect()
}

#[derive(Clone, Copy)]
enum Keep {
    Above,
    Below,
}

/// Sutherland–Hodgman clip of a closed polygon to the half-plane z ≥ level
/// (`Above`) or z ≤ level (`Below`). The orientation is kept; a non-convex
/// polygon may come back with zero-width bridges, which carry no area and
/// no moment.
fn clip(vs: &[[f64; 2]], level: f64, keep: Keep) -> Vec<[f64; 2]> {
    let inside = |v: &[f64; 2]| match keep {
        Keep::Above => v[1] >= level,
        Keep::Below => v[1] <= level,
    };
    let n = vs.len();
    let mut out = Vec::with_capacity(n + 2);
    for i in 0..n {
        let (p, q) = (vs[i], vs[(i + 1) % n]);
        if inside(&p) {
            out.push(p);
        }
        if inside(&p) != inside(&q) {
            let t = (level - p[1]) / (q[1] - p[1]);
            out.push([p[0] + t * (q[0] - p[0]), level]);
        }
    }
    out
}
