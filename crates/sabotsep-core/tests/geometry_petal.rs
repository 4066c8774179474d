//! The petal built from a spec (model.md §5.1–§5.2, §5.5): surfaces,
//! closure of the profile, pivot, side faces, validation, JSON input.

mod geometry_common;

use geometry_common::{hvp_009, hvp_016, paper_sabots, FT};
use sabotsep_core::geometry::{GeometryError, PetalGeometry, PetalSpec};
use std::f64::consts::PI;

#[test]
fn scoop_segments_are_contiguous_from_o() {
    for (name, spec) in paper_sabots() {
        let p = PetalGeometry::new(&spec).unwrap();
        assert_eq!(p.scoop[0].z0, 0.0, "{name}");
        assert_eq!(p.scoop[0].r0, spec.scoop_radii[0], "{name}");
        for pair in p.scoop.windows(2) {
            assert_eq!(pair[1].r0, pair[0].r1, "{name}");
            assert!((pair[1].z0 - pair[0].z1()).abs() < 1e-15, "{name}");
        }
        assert_eq!(p.outer.z1, p.scoop.last().unwrap().z1(), "{name}");
        assert_eq!(
            (p.underside.z0, p.underside.z1),
            (-spec.underside_length, 0.0)
        );
        assert_eq!(p.count, 4);
        assert!((p.half_angle - PI / 4.0).abs() < 1e-15);
    }
}

/// HVP_009's front lip by hand: the 90° face keeps z = 0, the 160° funnel
/// rises cot 20° (R3 − R2) = 2.747477 · 0.028816 ft = 0.079171 ft.
#[test]
fn hvp_009_lip_position_by_hand() {
    let p = PetalGeometry::new(&hvp_009()).unwrap();
    assert!(
        (p.z_lip() / FT - 0.079171).abs() < 1e-6,
        "{}",
        p.z_lip() / FT
    );
}

/// The deck's 0.3125 and 0.34167 ft read as underside and outer lengths
/// close the profile with the 137° base cone to within 1 mm.
#[test]
fn hvp_009_deck_lengths_close_the_base_cone() {
    let p = PetalGeometry::new(&hvp_009()).unwrap();
    let mismatch = p.base_closure_mismatch;
    assert!(mismatch.abs() < 1e-3, "mismatch {mismatch} m");
    // By hand: −0.3125 − cot 137° · 0.047208 = −0.261876 ft against
    // 0.079171 − 0.34167 = −0.262499 ft: 0.000623 ft = 0.19 mm.
    assert!((mismatch / FT - 0.000623).abs() < 2e-6, "{}", mismatch / FT);
}

#[test]
fn hvp_016_adjusted_outer_length_closes_the_profile() {
    let p = PetalGeometry::new(&hvp_016()).unwrap();
    assert!(
        p.base_closure_mismatch.abs() < 1e-5,
        "{}",
        p.base_closure_mismatch
    );
    // With the inferred 0.401 ft the mismatch is 0.04 mm, still small.
    let mut spec = hvp_016();
    spec.outer_length = 0.401 * FT;
    let q = PetalGeometry::new(&spec).unwrap();
    assert!(q.base_closure_mismatch.abs() < 1e-4 && q.base_closure_mismatch.abs() > 1e-5);
}

#[test]
fn hvp_016_forward_ramp_goes_aft_and_underside_starts_at_o() {
    let p = PetalGeometry::new(&hvp_016()).unwrap();
    assert!(
        p.scoop[0].z1() < 0.0,
        "10° ramp runs aft as it goes outward"
    );
    assert_eq!(p.underside.z1, 0.0);
    // The ramp's normal points mostly outward: its pressure pushes inward.
    assert!(p.scoop[0].normal(0.0).y > 0.9);
}

#[test]
fn pivot_cg_and_carried_values() {
    let spec = hvp_009();
    let p = PetalGeometry::new(&spec).unwrap();
    assert_eq!(Some(p.cg.y), spec.cg_radius);
    assert_eq!(Some(p.cg.z), spec.cg_axial);
    assert_eq!(p.pivot.x, 0.0);
    assert_eq!(p.pivot.y, spec.scoop_radii[0]);
    assert!((p.pivot.z - (spec.cg_axial.unwrap() - spec.pivot_offset)).abs() < 1e-15);
    assert!(p.pivot.z > p.underside.z0 && p.pivot.z < p.underside.z1);
    assert_eq!(p.zsep, spec.zsep);
    assert_eq!(p.side_faces.len(), 5);
    assert_eq!(p.side_faces[1].z, spec.side_faces[1].axial);
    assert_eq!(p.side_faces[1].r, spec.side_faces[1].radial);
}

#[test]
fn simple_profile_side_face_is_smaller_than_cylinder_rectangle() {
    for (name, spec) in paper_sabots() {
        let p = PetalGeometry::new(&spec).unwrap();
        let rect = p.cylinder_side_faces()[0];
        let (aft, front) = p.axial_extent();
        let (r0, r1) = (spec.scoop_radii[0], *spec.scoop_radii.last().unwrap());
        assert!(
            (rect.area - (r1 - r0) * (front - aft)).abs() < 1e-15,
            "{name}"
        );
        let face = p.profile_side_face();
        assert!(face.area > 0.0 && face.area < rect.area, "{name}");
        assert!(
            face.r > r0 && face.r < r1 && face.z > aft && face.z < front,
            "{name}"
        );
    }
}

/// The profile polygon's area against an independent decomposition: the
/// rectangle minus the triangles the scoop and the base cut from it (HVP_009).
#[test]
fn hvp_009_profile_area_by_decomposition() {
    let p = PetalGeometry::new(&hvp_009()).unwrap();
    let [r1, r2, r3] = [0.009875, 0.028267, 0.057083].map(|r| r * FT);
    let lip = p.z_lip();
    let (aft_outer, aft_inner) = (p.outer.z0, p.underside.z0);
    // Region between r = R1 and R3: front boundary z = 0 on [R1,R2], the
    // funnel line on [R2,R3]; aft boundary the straight line from
    // (R1, aft_inner) to (R3, aft_outer).
    let front = 0.0 * (r2 - r1) + 0.5 * lip * (r3 - r2);
    let aft = 0.5 * (aft_inner + aft_outer) * (r3 - r1);
    assert!((p.profile_side_face().area - (front - aft)).abs() < 1e-12);
}

fn expect_err(spec: &PetalSpec, check: impl Fn(&GeometryError) -> bool) {
    match PetalGeometry::new(spec) {
        Err(e) => {
            assert!(check(&e), "unexpected error: {e}");
            assert!(!e.to_string().is_empty());
        }
        Ok(_) => panic!("accepted a bad spec"),
    }
}

#[test]
fn bad_specs_are_rejected_with_the_quantity_named() {
    use GeometryError as E;
    let base = hvp_009;
    let mut s = base();
    s.scoop_radii[1] = s.scoop_radii[0] * 0.5;
    expect_err(&s, |e| matches!(e, E::RadiiNotIncreasing { index: 1, .. }));
    let mut s = base();
    s.scoop_radii[2] = s.scoop_radii[1];
    expect_err(&s, |e| matches!(e, E::ZeroLengthSegment { index: 1, .. }));
    let mut s = base();
    s.scoop_angles[1] = PI;
    expect_err(&s, |e| {
        matches!(
            e,
            E::AngleOutOfRange {
                field: "scoop_angles",
                index: 1,
                ..
            }
        )
    });
    let mut s = base();
    s.base_angle = 0.0;
    expect_err(&s, |e| {
        matches!(
            e,
            E::AngleOutOfRange {
                field: "base_angle",
                ..
            }
        )
    });
    let mut s = base();
    s.mass = Some(-1.0);
    expect_err(&s, |e| matches!(e, E::NotPositive { field: "mass", .. }));
    let mut s = base();
    s.underside_length = 0.0;
    expect_err(&s, |e| {
        matches!(
            e,
            E::NotPositive {
                field: "underside_length",
                ..
            }
        )
    });
    let mut s = base();
    s.outer_length = f64::NAN;
    expect_err(&s, |e| {
        matches!(
            e,
            E::NotFinite {
                field: "outer_length",
                ..
            }
        )
    });
    let mut s = base();
    s.iyz = Some(1.0);
    expect_err(&s, |e| matches!(e, E::Mass(_)));
    let mut s = base();
    (s.count, s.half_angle) = (Some(1), None);
    expect_err(&s, |e| matches!(e, E::TooFewPetals(1)));
    let mut s = base();
    s.count = Some(3);
    expect_err(&s, |e| {
        matches!(e, E::CountHalfAngleMismatch { count: 3, .. })
    });
    let mut s = base();
    (s.count, s.half_angle) = (None, Some(0.7));
    expect_err(&s, |e| matches!(e, E::HalfAngleNotDivision(_)));
    let mut s = base();
    (s.count, s.half_angle) = (None, None);
    expect_err(&s, |e| matches!(e, E::NoPetalCount));
    let mut s = base();
    s.side_faces[3].area = 0.0;
    expect_err(&s, |e| matches!(e, E::SideFaceArea { index: 3, .. }));
    let mut s = base();
    s.profile = Some(vec![[0.01, 0.0], [0.02, 0.1], [0.02, 0.0], [0.01, 0.1]]);
    expect_err(&s, |e| {
        matches!(e, E::ProfileSelfIntersecting { which: "given", .. })
    });
    let mut s = base();
    s.profile = Some(vec![[0.01, 0.0], [0.02, 0.0], [0.03, 0.0]]);
    expect_err(&s, |e| {
        matches!(e, E::ProfileSelfIntersecting { .. } | E::ProfileArea { .. })
    });
    let mut s = base();
    s.cg_radius = Some(0.1);
    expect_err(&s, |e| {
        matches!(
            e,
            E::OutsidePetal {
                field: "cg_radius",
                ..
            }
        )
    });
    let mut s = base();
    s.cg_axial = Some(0.1);
    expect_err(&s, |e| {
        matches!(
            e,
            E::OutsidePetal {
                field: "cg_axial",
                ..
            }
        )
    });
    let mut s = base();
    s.pivot_offset = 0.2;
    expect_err(&s, |e| matches!(e, E::OutsidePetal { .. }));
    let mut s = base();
    s.scoop_angles = vec![];
    s.scoop_radii = vec![0.01];
    expect_err(&s, |e| matches!(e, E::ScoopSegmentCount(0)));
    let mut s = base();
    s.scoop_angles = vec![1.5; 4];
    s.scoop_radii = vec![0.01, 0.02, 0.03, 0.04, 0.05];
    expect_err(&s, |e| matches!(e, E::ScoopSegmentCount(4)));
    let mut s = base();
    s.scoop_radii.pop();
    expect_err(&s, |e| {
        matches!(
            e,
            E::ScoopRadiiCount {
                expected: 3,
                found: 2
            }
        )
    });
    let mut s = base();
    s.mass_properties = "computed".into();
    expect_err(&s, |e| matches!(e, E::GivenWithComputed("mass")));
    clear_given_mass(&mut s);
    expect_err(&s, |e| matches!(e, E::ComputedWithoutDensity));
    let mut s = base();
    s.izz = None;
    expect_err(&s, |e| matches!(e, E::GivenMassMissing("izz")));
    let mut s = base();
    s.mass_properties = "measured".into();
    expect_err(&s, |e| matches!(e, E::UnknownMassSource(_)));
    let mut s = base();
    s.density = Some(-5.0);
    s.mass_properties = "computed".into();
    clear_given_mass(&mut s);
    expect_err(&s, |e| {
        matches!(
            e,
            E::NotPositive {
                field: "density",
                ..
            }
        )
    });
}

#[test]
fn error_message_names_field_value_and_expectation() {
    let mut s = hvp_009();
    s.scoop_angles[0] = 4.0;
    let msg = PetalGeometry::new(&s).unwrap_err().to_string();
    assert!(
        msg.contains("scoop_angles[0]") && msg.contains('4') && msg.contains("(0, π)"),
        "{msg}"
    );
}

#[test]
fn half_angle_alone_gives_the_count() {
    let mut s = hvp_009();
    s.count = None;
    assert_eq!(PetalGeometry::new(&s).unwrap().count, 4);
    s.count = Some(4);
    s.half_angle = None;
    assert!((PetalGeometry::new(&s).unwrap().half_angle - PI / 4.0).abs() < 1e-15);
}

#[test]
fn computed_mass_properties_use_the_profile_solid() {
    let mut s = hvp_009();
    s.mass_properties = "computed".into();
    clear_given_mass(&mut s);
    s.density = Some(2700.0);
    let p = PetalGeometry::new(&s).unwrap();
    let solid = p.solid().at_density(2700.0).unwrap();
    assert_eq!(p.mass_properties, solid.mass_properties);
    assert_eq!((p.cg.y, p.cg.z), (solid.cg_radius, solid.cg_axial));
    assert!((p.pivot.z - (solid.cg_axial - s.pivot_offset)).abs() < 1e-15);
    // A given profile replaces the simple one: a plain annular-sector block.
    let (r1, r3) = (s.scoop_radii[0], s.scoop_radii[2]);
    s.profile = Some(vec![[r1, -0.09], [r3, -0.09], [r3, 0.0], [r1, 0.0]]);
    let q = PetalGeometry::new(&s).unwrap();
    assert!((q.cg.z + 0.045).abs() < 1e-12);
}

/// A spec whose mass properties are to be computed gives none of them.
fn clear_given_mass(s: &mut PetalSpec) {
    s.mass = None;
    s.cg_radius = None;
    s.cg_axial = None;
    s.ixx = None;
    s.iyy = None;
    s.izz = None;
    s.iyz = None;
}

/// JSON as the case layer writes it (SI, radians).
const JSON: &str = r#"{
  "count": 4, "half_angle": null,
  "scoop_angles": [1.5707963267948966, 2.792526803190927],
  "scoop_radii": [0.00301, 0.00862, 0.0174],
  "base_angle": 2.391, "underside_length": 0.09525, "outer_length": 0.10414,
  "mass": 0.0456, "cg_radius": 0.01076, "cg_axial": -0.0582,
  "ixx": 5.26e-5, "iyy": 5.33e-5, "izz": 1.92e-6, "iyz": 1.2e-6,
  "pivot_offset": 0.02556, "zsep": 0.033,
  "side_faces": [{"area": 2.7e-4, "axial": 0.002, "radial": 0.0128}],
  "profile": null, "density": null, "mass_properties": "given"
}"#;

#[test]
fn spec_reads_from_json_and_refuses_unknown_fields() {
    let spec: PetalSpec = serde_json::from_str(JSON).unwrap();
    assert_eq!(spec.count, Some(4));
    assert_eq!(spec.side_faces[0].radial, 0.0128);
    let p = PetalGeometry::new(&spec).unwrap();
    assert_eq!(p.scoop.len(), 2);
    let bad = JSON.replacen("\"zsep\"", "\"z_sep\"", 1);
    assert!(serde_json::from_str::<PetalSpec>(&bad).is_err());
    let extra = JSON.replacen('{', "{\"colour\":1,", 1);
    let err = serde_json::from_str::<PetalSpec>(&extra)
        .unwrap_err()
        .to_string();
    assert!(err.contains("colour"), "{err}");
    let extra_face = JSON.replacen("\"radial\": 0.0128", "\"radial\": 0.0128, \"x\": 0", 1);
    assert!(serde_json::from_str::<PetalSpec>(&extra_face).is_err());
}

/// A profile that does not close is refused, naming the fields and the gap
/// (model.md §5.1); the outer length that closes it is given.
#[test]
fn a_profile_that_does_not_close_is_refused() {
    let closed = PetalGeometry::new(&hvp_009()).unwrap();
    for outer_ft in [0.001, 0.3, 3.0] {
        let mut spec = hvp_009();
        spec.outer_length = outer_ft * FT;
        let err = PetalGeometry::new(&spec).unwrap_err();
        let GeometryError::ProfileNotClosed {
            gap,
            allowed,
            closing_outer_length,
            ..
        } = err
        else {
            panic!("{outer_ft} ft: {err}")
        };
        // the gap is the change of outer length plus the data's own 0.19 mm
        let expected = (outer_ft - 0.34167) * FT + closed.base_closure_mismatch;
        assert!((gap - expected).abs() < 1e-9, "{gap} vs {expected}");
        assert!((allowed - 0.01 * 0.3125 * FT).abs() < 1e-12);
        let closing = 0.34167 * FT - closed.base_closure_mismatch;
        assert!((closing_outer_length - closing).abs() < 1e-9);
        let msg = err.to_string();
        for field in [
            "base_angle",
            "underside_length",
            "outer_length",
            "scoop_radii",
        ] {
            assert!(msg.contains(field), "{msg}");
        }
    }
    // the base angle closes the profile as much as the lengths do
    let mut spec = hvp_009();
    spec.base_angle = 120f64.to_radians();
    assert!(matches!(
        PetalGeometry::new(&spec),
        Err(GeometryError::ProfileNotClosed { .. })
    ));
}
