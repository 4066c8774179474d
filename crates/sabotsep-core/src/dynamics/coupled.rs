//! The rod's coupled contact solve in asymmetric discard (model.md §7.6.4):
//! the rod with its held petals as one rigid body, Newton–Euler about the
//! rod cg, coupled to the normal forces of the petals resting on it by the
//! condition that each contact point's normal acceleration relative to the
//! rod vanishes. Everything here is in the inertial frame N.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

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

#[derive(Debug, Clone)]
pub struct RodSolution {
    pub accel: Vector3<f64>,
    pub alpha: Vector3<f64>,
    /// Normal force per petal (0 where no contact is active).
    pub normal: Vec<f64>,
}

/// The rod with its held petals as one rigid body (Newton–Euler about the
/// rod cg), coupled to the active contacts' normal forces by the condition
/// that each contact point's normal acceleration relative to the rod
/// vanishes (model.md §7.6.4). Unknowns: a_R, α_R, N_k; `None` if the
/// equations are singular.
pub fn solve_rod(
    rod: &BodyState,
    rod_mp: &MassProperties,
    mp: &MassProperties,
    parts: &[Part],
    held: &[bool],
    active: &[bool],
) -> Option<RodSolution> {
    let contacts: Vec<usize> = (0..parts.len()).filter(|&k| active[k]).collect();
    let dim = 6 + contacts.len();
    let mut a = DMatrix::<f64>::zeros(dim, dim);
    let mut b = DVector::<f64>::zeros(dim);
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
    a.view_mut((0, 0), (3, 3))
        .copy_from(&(Matrix3::identity() * mass));
    a.view_mut((0, 3), (3, 3)).copy_from(&(-coupling));
    a.view_mut((3, 0), (3, 3)).copy_from(&coupling);
    a.view_mut((3, 3), (3, 3)).copy_from(&j_sum);
    b.rows_mut(0, 3).copy_from(&force);
    b.rows_mut(3, 3).copy_from(&moment);
    for (i, &k) in contacts.iter().enumerate() {
        let c = parts[k]
            .contact
            .as_ref()
            .expect("an active contact has terms");
        let qn = c.q.cross(&c.normal);
        let col = 6 + i;
        for j in 0..3 {
            // The contact pushes the rod with −N n̂ at C.
            a[(j, col)] = c.normal[j];
            a[(3 + j, col)] = qn[j];
            a[(col, j)] = -c.normal[j];
            a[(col, 3 + j)] = -qn[j];
        }
        a[(col, col)] = c.per_unit;
        b[col] = c.normal.dot(&w.cross(&w.cross(&c.q))) - c.free_accel;
    }
    let z = a.lu().solve(&b)?;
    let mut normal = vec![0.0; parts.len()];
    for (i, &k) in contacts.iter().enumerate() {
        normal[k] = z[6 + i];
    }
    Some(RodSolution {
        accel: Vector3::new(z[0], z[1], z[2]),
        alpha: Vector3::new(z[3], z[4], z[5]),
        normal,
    })
}
