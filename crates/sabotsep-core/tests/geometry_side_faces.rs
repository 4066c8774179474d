//! Side faces computed from the profile (model.md §5.5.1): closed forms for
//! a rectangle and a triangle, the pieces summing to the profile, and the
//! paper's A1..A5 (Tables 2–4) against the faces cut from each sabot's
//! simple profile, with the differences printed (run with --nocapture).

mod geometry_common;

use geometry_common::{paper_sabots, FT};
use sabotsep_core::geometry::{
    profile_side_faces, PetalGeometry, Polygon, SideFacesSource, COMPUTED_SIDE_FACE_COUNT,
};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn a_rectangle_cuts_into_equal_slabs() {
    let (ri, ro, z0, z1) = (0.01, 0.05, -0.3, 0.1);
    let p = Polygon::new("test", &[[ri, z0], [ro, z0], [ro, z1], [ri, z1]]).unwrap();
    let faces = profile_side_faces(&p, 5);
    assert_eq!(faces.len(), 5);
    let h = (z1 - z0) / 5.0;
    for (i, f) in faces.iter().enumerate() {
        assert!(close(f.area, (ro - ri) * h, 1e-15), "{i}: {}", f.area);
        assert!(close(f.r, 0.5 * (ri + ro), 1e-15));
        assert!(close(f.z, z1 - h * (i as f64 + 0.5), 1e-15), "front to aft");
    }
}

#[test]
fn a_triangle_cuts_by_the_similar_triangles() {
    // Right triangle (0, 0), (b, 0), (0, H): the width at height z is
    // b (1 − z/H). A slab [z_a, z_b] is a trapezoid with area
    // ∫ b (1 − z/H) dz and centroids from the same integrals.
    let (b, height) = (0.04, 0.2);
    let p = Polygon::new("test", &[[0.0, 0.0], [b, 0.0], [0.0, height]]).unwrap();
    let n = 4;
    let faces = profile_side_faces(&p, n);
    let width = |z: f64| b * (1.0 - z / height);
    for (i, f) in faces.iter().enumerate() {
        let zb = height * (1.0 - i as f64 / n as f64);
        let za = zb - height / n as f64;
        let (wa, wb) = (width(za), width(zb));
        let area = 0.5 * (wa + wb) * (zb - za);
        // ∫ z w dz and ∫ w²/2 dz for w linear in z, by Simpson (exact for cubics).
        let zm = 0.5 * (za + zb);
        let wm = width(zm);
        let simpson = |g: &dyn Fn(f64, f64) -> f64| {
            (zb - za) / 6.0 * (g(za, wa) + 4.0 * g(zm, wm) + g(zb, wb))
        };
        let z_moment = simpson(&|z, w| z * w);
        let r_moment = simpson(&|_, w| 0.5 * w * w);
        assert!(close(f.area, area, 1e-15), "{i}");
        assert!(
            close(f.z, z_moment / area, 1e-14),
            "{i}: {} {}",
            f.z,
            z_moment / area
        );
        assert!(close(f.r, r_moment / area, 1e-14), "{i}");
    }
}

#[test]
fn the_pieces_sum_to_the_profile_and_are_used_when_none_are_given() {
    for (name, mut spec) in paper_sabots() {
        spec.side_faces.clear();
        let g = PetalGeometry::new(&spec).unwrap();
        assert_eq!(g.side_faces_source, SideFacesSource::Computed);
        assert_eq!(g.side_faces.len(), COMPUTED_SIDE_FACE_COUNT);
        let area: f64 = g.side_faces.iter().map(|f| f.area).sum();
        let z: f64 = g.side_faces.iter().map(|f| f.area * f.z).sum();
        let r: f64 = g.side_faces.iter().map(|f| f.area * f.r).sum();
        let p = &g.profile;
        assert!((area / p.area() - 1.0).abs() < 1e-12, "{name}");
        assert!((z / p.moment(0, 1) - 1.0).abs() < 1e-12, "{name}");
        assert!((r / p.moment(1, 0) - 1.0).abs() < 1e-12, "{name}");
    }
}

/// The tables' real petals are not full solids of the simple profile
/// (model.md §5.6: their ΣA is 26–34 % smaller for HVP_009/015), so the
/// computed faces are compared in what loads them at a uniform pressure:
/// the total area within 35 % and its centroid (ΣA X/ΣA, ΣA Y/ΣA) within
/// 0.025 ft axially and 0.004 ft radially of the tables'.
#[test]
fn computed_faces_against_the_tables() {
    const AREA_TOLERANCE: f64 = 0.35;
    const AXIAL_TOLERANCE_FT: f64 = 0.025;
    const RADIAL_TOLERANCE_FT: f64 = 0.004;
    for (name, spec) in paper_sabots() {
        let given = PetalGeometry::new(&spec).unwrap().side_faces;
        let mut bare = spec.clone();
        bare.side_faces.clear();
        let computed = PetalGeometry::new(&bare).unwrap().side_faces;
        println!("{name}: face, computed A (ft²) X Y (ft), table A X Y, ΔA/A");
        for (i, (c, t)) in computed.iter().zip(&given).enumerate() {
            println!(
                "  A{}: {:.5} {:+.4} {:.4} | {:.5} {:+.4} {:.4} | {:+.0} %",
                i + 1,
                c.area / (FT * FT),
                c.z / FT,
                c.r / FT,
                t.area / (FT * FT),
                t.z / FT,
                t.r / FT,
                100.0 * (c.area / t.area - 1.0)
            );
        }
        let totals = |faces: &[sabotsep_core::geometry::SideFace]| {
            let a: f64 = faces.iter().map(|f| f.area).sum();
            let z = faces.iter().map(|f| f.area * f.z).sum::<f64>() / a;
            let r = faces.iter().map(|f| f.area * f.r).sum::<f64>() / a;
            (a, z, r)
        };
        let (ca, cz, cr) = totals(&computed);
        let (ta, tz, tr) = totals(&given);
        println!(
            "  ΣA {:.5} against {:.5} ft² ({:+.1} %), centroid X {:+.4} against {:+.4} ft, \
             Y {:.4} against {:.4} ft",
            ca / (FT * FT),
            ta / (FT * FT),
            100.0 * (ca / ta - 1.0),
            cz / FT,
            tz / FT,
            cr / FT,
            tr / FT
        );
        assert!((ca / ta - 1.0).abs() < AREA_TOLERANCE, "{name}: ΣA");
        assert!(((cz - tz) / FT).abs() < AXIAL_TOLERANCE_FT, "{name}: X");
        assert!(((cr - tr) / FT).abs() < RADIAL_TOLERANCE_FT, "{name}: Y");
    }
}
