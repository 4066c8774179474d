//! The rod's coupled contact solve in asymmetric discard (model.md §7.6.4):
//! the rod with its held petals as one rigid body, Newton–Euler about the
//! rod cg, coupled to the normal forces of the petals resting on it by the
//! condition that each contact point's normal acceleration relative to the
//! rod vanishes. Everything here is in the inertial frame N.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::contact::{accel_per_unit_force, accel_per_unit_force_matrix, free_accel};
use super::mass::MassProperties;
use super::state::BodyState;

/// A petal as the coupled solve sees it, N frame.
#[derive(Debug, Clone)]
pub struct Part {
    /// Body → N.
    pub att: Matrix3<f64>,
    /// cg position.
    pub x: Vector3<f64>,
    /// Aerodynamic force and moment about the cg.
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
    /// Angular velocity and angular momentum about the cg.
    pub omega: Vector3<f64>,
    pub h: Vector3<f64>,
    /// The rod's share of the channel: force, and moment about the rod cg.
    pub share: Option<(Vector3<f64>, Vector3<f64>)>,
    pub contact: Option<ContactTerms>,
}

/// A resting petal's contact, N frame (model.md §4.4 with the rod moving).
#[derive(Debug, Clone, Copy)]
pub struct ContactTerms {
    /// Outward rod normal at C.
    pub normal: Vector3<f64>,
    /// C − rod cg.
    pub q: Vector3<f64>,
    pub constraint: Constraint,
}

/// What the contact holds at C (model.md §7.6.4).
#[derive(Debug, Clone, Copy)]
pub enum Constraint {
    /// The frictionless contact: C's normal acceleration only (§4.4).
    /// n̂ · (acceleration of C per unit normal force on the petal) and
    /// n̂ · (acceleration of C without the contact force).
    Slide { per_unit: f64, free_accel: f64 },
    /// The hinge: C's whole acceleration (§4.4.2). The inverse of the 3×3
    /// map from the reaction on the petal to C's acceleration (D_i⁻¹,
    /// symmetric positive definite), and C's acceleration without the
    /// reaction.
    Pin {
        inverse: Matrix3<f64>,
        free_accel: Vector3<f64>,
    },
}

/// The contact terms of a petal resting (`pinned` false) or pinned at C
/// (`c` = C − cg, body axes); `None` where rounding left the map from the
/// contact force to C's acceleration singular.
pub fn contact_terms(
    mp: &MassProperties,
    s: &BodyState,
    part: &Part,
    c: &Vector3<f64>,
    normal: Vector3<f64>,
    q: Vector3<f64>,
    pinned: bool,
) -> Option<ContactTerms> {
    let (f_b, m_b) = (
        part.att.transpose() * part.force,
        part.att.transpose() * part.moment,
    );
    let a_c = free_accel(mp, &s.h_body, &f_b, &m_b, c);
    let constraint = if pinned {
        let per_unit = part.att * accel_per_unit_force_matrix(mp, c) * part.att.transpose();
        Constraint::Pin {
            inverse: per_unit
                .try_inverse()
                .filter(|m| m.iter().all(|v| v.is_finite()))?,
            free_accel: part.att * a_c,
        }
    } else {
        let n_b = part.att.transpose() * normal;
        let per_unit = n_b.dot(&accel_per_unit_force(mp, c, &n_b));
        if per_unit <= 0.0 || !per_unit.is_finite() {
            return None;
        }
        Constraint::Slide {
            per_unit,
            free_accel: n_b.dot(&a_c),
        }
    };
    Some(ContactTerms {
        normal,
        q,
        constraint,
    })
}

/// The rod's acceleration and angular acceleration, N frame.
#[derive(Debug, Clone, Copy)]
pub struct RodSolution {
    pub accel: Vector3<f64>,
    pub alpha: Vector3<f64>,
}

/// The rod with its held petals as one rigid body (Newton–Euler about the
/// rod cg), coupled to the active contacts' reactions by the condition
/// that each contact point's acceleration relative to the rod vanishes
/// (normal component for a sliding contact, all three for a pin;
/// model.md §7.6.4). Unknowns: z = (a_R, α_R) and the reactions. Each
/// contact's rows give its reaction in terms of z, so substituting them
/// leaves a 6×6 system for z alone (its Schur complement), solved on the
/// stack whatever the number of petals. Writes each reaction on its petal
/// (N frame) into `reaction` (0 where no contact is active); `None` if the
/// equations are singular.
pub fn solve_rod(
    rod: &BodyState,
    rod_mp: &MassProperties,
    mp: &MassProperties,
    parts: &[Part],
    held: &[bool],
    active: &[bool],
    reaction: &mut [Vector3<f64>],
) -> Option<RodSolution> {
    let w = rod.omega_inertial(rod_mp);
    let r_rod = rod.attitude.to_rotation_matrix().into_inner();
    let j_rod = r_rod * rod_mp.tensor() * r_rod.transpose();
    let mut mass = rod_mp.mass;
    let mut j_sum = j_rod;
    let mut force = Vector3::zeros();
    let mut moment = -w.cross(&(j_rod * w));
    let mut coupling = Matrix3::zeros(); // Σ m_k [r_k]×
    for (k, part) in parts.iter().enumerate() {
        if let Some((f, m)) = part.share {
            force += f;
            moment += m;
        }
        if held[k] {
            let r = part.x - rod.position;
            let j = part.att * mp.tensor() * part.att.transpose();
            let centripetal = w.cross(&w.cross(&r));
            mass += mp.mass;
            coupling += mp.mass * r.cross_matrix();
            j_sum += j - mp.mass * r.cross_matrix() * r.cross_matrix();
            force += part.force - mp.mass * centripetal;
            // The held petal's own ω × h: with ḣ_B = J Rᵀα this is its
            // d/dt(R h) exactly, even where its ω has drifted from the rod's.
            moment += part.moment + r.cross(&part.force)
                - part.omega.cross(&part.h)
                - mp.mass * r.cross(&centripetal);
        }
    }
    // The rod's rows A z + Σ B_k R_k = b, B_k = (I, [q_k]×) (6×3): the
    // contact pushes the rod with −R_k at C.
    let mut a = Matrix6::zeros();
    a.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * mass));
    a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-coupling));
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&coupling);
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&j_sum);
    let mut b = Vector6::zeros();
    b.fixed_rows_mut::<3>(0).copy_from(&force);
    b.fixed_rows_mut::<3>(3).copy_from(&moment);
    // Contact k's rows −B_kᵀ z + D_k R_k = c_k, with c_k the rod point's
    // centripetal acceleration less C's free one and D_k the per-unit map
    // (positive definite). A sliding contact's reaction is N n̂: its rows
    // are these projected on n̂ (B_k n̂, scalar d_k). Either way
    // R_k = D_k⁻¹ (c_k + B_kᵀ z), so A gains B_k D_k⁻¹ B_kᵀ and b loses
    // B_k D_k⁻¹ c_k; with B_k = (I, Q), Q = [q_k]× (Qᵀ = −Q), written by
    // its 3×3 blocks.
    let terms = |k: usize| {
        parts[k]
            .contact
            .as_ref()
            .expect("an active contact has terms")
    };
    for k in (0..parts.len()).filter(|&k| active[k]) {
        let c = terms(k);
        let centripetal = w.cross(&w.cross(&c.q));
        match c.constraint {
            Constraint::Slide {
                per_unit,
                free_accel,
            } => {
                let bk = Vector6::from_iterator(
                    c.normal.iter().chain(c.q.cross(&c.normal).iter()).copied(),
                );
                let ck = c.normal.dot(&centripetal) - free_accel;
                a += bk * bk.transpose() / per_unit;
                b -= bk * (ck / per_unit);
            }
            Constraint::Pin {
                inverse: m,
                free_accel,
            } => {
                let q = c.q.cross_matrix();
                let (mq, qm) = (m * q, q * m);
                let mut block = |r: usize, col: usize, v: Matrix3<f64>| {
                    let mut view = a.fixed_view_mut::<3, 3>(r, col);
                    view += v;
                };
                block(0, 0, m);
                block(0, 3, -mq);
                block(3, 0, qm);
                block(3, 3, -(q * mq));
                let mc = m * (centripetal - free_accel);
                let mut top = b.fixed_rows_mut::<3>(0);
                top -= mc;
                let mut bottom = b.fixed_rows_mut::<3>(3);
                bottom -= c.q.cross(&mc);
            }
        }
    }
    let z = a.cholesky()?.solve(&b);
    let (z_a, z_alpha) = (z.fixed_rows::<3>(0), z.fixed_rows::<3>(3));
    for (k, rk) in reaction.iter_mut().enumerate() {
        *rk = if active[k] {
            let c = terms(k);
            let centripetal = w.cross(&w.cross(&c.q));
            // B_kᵀ z = z_a + Qᵀ z_α = z_a + z_α × q.
            let bz = z_a + z_alpha.cross(&c.q);
            match c.constraint {
                Constraint::Slide {
                    per_unit,
                    free_accel,
                } => {
                    let ck = c.normal.dot(&centripetal) - free_accel;
                    c.normal * ((ck + c.normal.dot(&bz)) / per_unit)
                }
                Constraint::Pin {
                    inverse,
                    free_accel,
                } => inverse * (centripetal - free_accel + bz),
            }
        } else {
            Vector3::zeros()
        };
    }
    Some(RodSolution {
        accel: z.fixed_rows::<3>(0).into_owned(),
        alpha: z.fixed_rows::<3>(3).into_owned(),
    })
}
