//! The rod's coupled contact solve in asymmetric discard (model.md §7.6.4):
//! the rod with its held petals as one rigid body, Newton–Euler about the
//! rod cg, coupled to the normal forces of the petals resting on it by the
//! condition that each contact point's normal acceleration relative to the
//! rod vanishes. Everything here is in the inertial frame N.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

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
    /// n̂ · (acceleration of C per unit normal force on the petal).
    pub per_unit: f64,
    /// n̂ · (acceleration of C without the contact force).
    pub free_accel: f64,
}

pub fn contact_terms(
    mp: &MassProperties,
    s: &BodyState,
    part: &Part,
    c: &Vector3<f64>,
    normal: Vector3<f64>,
    q: Vector3<f64>,
) -> ContactTerms {
    let n_b = part.att.transpose() * normal;
    let w = s.omega_body(mp);
    let a_cg = part.att.transpose() * part.force * mp.inv_mass();
    let m_b = part.att.transpose() * part.moment;
    let w_dot = mp.omega_from_h(&(m_b - w.cross(&s.h_body)));
    let a_c = a_cg + w_dot.cross(c) + w.cross(&w.cross(c));
    let per = n_b * mp.inv_mass() + mp.omega_from_h(&c.cross(&n_b)).cross(c);
    ContactTerms {
        normal,
        q,
        per_unit: n_b.dot(&per),
        free_accel: n_b.dot(&a_c),
    }
}

/// The rod's acceleration and angular acceleration, N frame.
#[derive(Debug, Clone, Copy)]
pub struct RodSolution {
    pub accel: Vector3<f64>,
    pub alpha: Vector3<f64>,
}

/// The rod with its held petals as one rigid body (Newton–Euler about the
/// rod cg), coupled to the active contacts' normal forces by the condition
/// that each contact point's normal acceleration relative to the rod
/// vanishes (model.md §7.6.4). Unknowns: z = (a_R, α_R) and N_k. Each
/// contact's row gives N_k in terms of z, so substituting them leaves a
/// 6×6 system for z alone (its Schur complement), solved on the stack
/// whatever the number of petals. Writes N_k into `normal` (0 where no
/// contact is active); `None` if the equations are singular.
pub fn solve_rod(
    rod: &BodyState,
    rod_mp: &MassProperties,
    mp: &MassProperties,
    parts: &[Part],
    held: &[bool],
    active: &[bool],
    normal: &mut [f64],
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
    // The rod's rows A z + Σ B_k N_k = b, B_k = (n̂_k, q_k × n̂_k): the
    // contact pushes the rod with −N n̂ at C.
    let mut a = Matrix6::zeros();
    a.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * mass));
    a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-coupling));
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&coupling);
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&j_sum);
    let mut b = Vector6::zeros();
    b.fixed_rows_mut::<3>(0).copy_from(&force);
    b.fixed_rows_mut::<3>(3).copy_from(&moment);
    // Contact k's row −B_kᵀ z + d_k N_k = c_k (d_k its per-unit normal
    // acceleration, > 0): N_k = (c_k + B_kᵀ z)/d_k.
    let rows = |k: usize| {
        let c = parts[k]
            .contact
            .as_ref()
            .expect("an active contact has terms");
        let mut bk = Vector6::zeros();
        bk.fixed_rows_mut::<3>(0).copy_from(&c.normal);
        bk.fixed_rows_mut::<3>(3).copy_from(&c.q.cross(&c.normal));
        let ck = c.normal.dot(&w.cross(&w.cross(&c.q))) - c.free_accel;
        (bk, c.per_unit, ck)
    };
    for k in (0..parts.len()).filter(|&k| active[k]) {
        let (bk, dk, ck) = rows(k);
        if dk <= 0.0 || !dk.is_finite() {
            return None;
        }
        a += bk * bk.transpose() / dk;
        b -= bk * (ck / dk);
    }
    let z = a.lu().solve(&b)?;
    for (k, nk) in normal.iter_mut().enumerate() {
        *nk = if active[k] {
            let (bk, dk, ck) = rows(k);
            (ck + bk.dot(&z)) / dk
        } else {
            0.0
        };
    }
    Some(RodSolution {
        accel: z.fixed_rows::<3>(0).into_owned(),
        alpha: z.fixed_rows::<3>(3).into_owned(),
    })
}
