//! Reference quadrature for the aero verification tests: an independent code
//! path that integrates −∫P n̂ dA and ∫ x × (−P n̂) dA numerically over a
//! parametrised surface x(u, v). Nodes, normals and area elements come from
//! the parametrisation and its tangents here, never from the code under test.
#![allow(dead_code)]

use nalgebra::Vector3;

pub type V3 = Vector3<f64>;

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton iteration on the
/// three-term recurrence of the Legendre polynomials).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut rule = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            // p1 = P_n(x), p0 = P_{n−1}(x).
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let step = p1 / dp;
            x -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        rule.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    rule
}

/// A surface patch x(u, v), u ∈ [u0, u1] (the direction in which the
/// integrand is a low-degree polynomial: r or z), v ∈ [v0, v1] (azimuth).
pub trait Patch {
    fn point(&self, u: f64, v: f64) -> V3;
    /// (∂x/∂u, ∂x/∂v).
    fn tangents(&self, u: f64, v: f64) -> (V3, V3);
    /// True if `n` (a unit normal at x) points into the air.
    fn is_air_side(&self, x: &V3, n: &V3) -> bool;
    fn u_range(&self) -> (f64, f64);
    fn v_range(&self) -> (f64, f64);
}

/// Integrated load about the origin, plus scales ∫|P| dA and ∫|P||x| dA to
/// judge relative agreement when a component vanishes.
#[derive(Debug, Clone, Copy, Default)]
pub struct QuadLoad {
    pub force: V3,
    pub moment: V3,
    pub force_scale: f64,
    pub moment_scale: f64,
}

type Acc = [f64; 8];
type Rule = [(f64, f64)];

fn add_scaled(acc: &mut Acc, w: f64, x: &Acc) {
    for (a, b) in acc.iter_mut().zip(x) {
        *a += w * b;
    }
}

/// The u-integral at fixed v (fixed Gauss rule, exact for polynomials).
fn u_line<P: Patch, F: Fn(&V3, &V3) -> f64>(
    patch: &P,
    pressure: &F,
    v: f64,
    rule: &[(f64, f64)],
) -> Acc {
    let (u0, u1) = patch.u_range();
    let (mid, half) = (0.5 * (u0 + u1), 0.5 * (u1 - u0));
    let mut acc = [0.0; 8];
    for &(t, w) in rule {
        let u = mid + half * t;
        let x = patch.point(u, v);
        let (xu, xv) = patch.tangents(u, v);
        let cross = xu.cross(&xv);
        let jac = cross.norm();
        let mut n = cross / jac;
        if !patch.is_air_side(&x, &n) {
            n = -n;
        }
        let p = pressure(&x, &n);
        let f = -p * n;
        let m = x.cross(&f);
        let sample = [f.x, f.y, f.z, m.x, m.y, m.z, p.abs(), p.abs() * x.norm()];
        add_scaled(&mut acc, w * half * jac, &sample);
    }
    acc
}

fn v_panel<P: Patch, F: Fn(&V3, &V3) -> f64>(
    patch: &P,
    pressure: &F,
    a: f64,
    b: f64,
    u_rule: &[(f64, f64)],
    v_rule: &[(f64, f64)],
) -> Acc {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let mut acc = [0.0; 8];
    for &(t, w) in v_rule {
        let line = u_line(patch, pressure, mid + half * t, u_rule);
        add_scaled(&mut acc, w * half, &line);
    }
    acc
}

#[allow(clippy::too_many_arguments)]
fn adapt<P: Patch, F: Fn(&V3, &V3) -> f64>(
    patch: &P,
    pressure: &F,
    a: f64,
    b: f64,
    whole: Acc,
    tol: f64,
    depth: u32,
    budget: &mut u32,
    rules: (&Rule, &Rule),
) -> Acc {
    let m = 0.5 * (a + b);
    let left = v_panel(patch, pressure, a, m, rules.0, rules.1);
    let right = v_panel(patch, pressure, m, b, rules.0, rules.1);
    let mut halves = left;
    add_scaled(&mut halves, 1.0, &right);
    let err = (0..6)
        .map(|i| (halves[i] - whole[i]).abs())
        .fold(0.0, f64::max);
    // Below ~1e-14 of the panel's own magnitude the difference is round-off.
    let floor = 1e-14 * (halves[6] + halves[7]);
    // The budget bounds the work where the error does not fall with v (a
    // kink across u that the fixed u rule cannot resolve): a surface the
    // rule cannot reach then fails its comparison instead of never ending.
    if err <= tol.max(floor) || depth >= 30 || *budget == 0 {
        return halves;
    }
    *budget -= 1;
    let mut l = adapt(
        patch,
        pressure,
        a,
        m,
        left,
        0.5 * tol,
        depth + 1,
        budget,
        rules,
    );
    let r = adapt(
        patch,
        pressure,
        m,
        b,
        right,
        0.5 * tol,
        depth + 1,
        budget,
        rules,
    );
    add_scaled(&mut l, 1.0, &r);
    l
}

/// Adaptive Gauss–Legendre quadrature in v (it finds a shadow-boundary
/// kink by itself), fixed 8-point Gauss in u, to a tolerance `rel_tol`
/// relative to ∫|P| dA + ∫|P||x| dA.
///
/// The v-range starts as 512 panels: a wetted sliver of width w at a panel
/// end that falls short of the first Gauss node (w < 0.013 h) is invisible
/// to the error estimate, and its load ~ (V·n̂)'² w³/3 must stay below the
/// 1e-10 the tests ask for; with h ≤ 2π/512 it is ~1e-12 of the total.
pub fn integrate<P: Patch, F: Fn(&V3, &V3) -> f64>(
    patch: &P,
    pressure: F,
    rel_tol: f64,
) -> QuadLoad {
    let u_rule = gauss_legendre(8);
    let v_rule = gauss_legendre(10);
    let (v0, v1) = patch.v_range();
    let panels = 512;
    let h = (v1 - v0) / panels as f64;
    let mut coarse = Vec::with_capacity(panels);
    let mut scale = [0.0; 8];
    for i in 0..panels {
        let (a, b) = (v0 + i as f64 * h, v0 + (i + 1) as f64 * h);
        let p = v_panel(patch, &pressure, a, b, &u_rule, &v_rule);
        add_scaled(&mut scale, 1.0, &p);
        coarse.push((a, b, p));
    }
    let tol = rel_tol * (scale[6] + scale[7]) / panels as f64;
    let mut total = [0.0; 8];
    let mut budget = 1 << 18;
    for (a, b, p) in coarse {
        let part = adapt(
            patch,
            &pressure,
            a,
            b,
            p,
            tol,
            0,
            &mut budget,
            (&u_rule, &v_rule),
        );
        add_scaled(&mut total, 1.0, &part);
    }
    QuadLoad {
        force: V3::new(total[0], total[1], total[2]),
        moment: V3::new(total[3], total[4], total[5]),
        force_scale: total[6],
        moment_scale: total[7],
    }
}

/// A conical strip as its own parametrisation: x = (r sin φ, r cos φ, z(r))
/// with z linear in r, through (r0, z0) with slope dz/dr = −cot θ; the air
/// side is the one whose normal has an axial component of sign `outward_sign`
/// (front scoop: +, base cone: −).
pub struct StripPatch {
    pub theta: f64,
    pub r0: f64,
    pub r1: f64,
    pub z0: f64,
    pub outward_sign: f64,
    pub phi_o: f64,
}

impl Patch for StripPatch {
    fn point(&self, r: f64, phi: f64) -> V3 {
        let z = self.z0 - (r - self.r0) * self.theta.cos() / self.theta.sin();
        V3::new(r * phi.sin(), r * phi.cos(), z)
    }
    fn tangents(&self, r: f64, phi: f64) -> (V3, V3) {
        let dz = -self.theta.cos() / self.theta.sin();
        (
            V3::new(phi.sin(), phi.cos(), dz),
            V3::new(r * phi.cos(), -r * phi.sin(), 0.0),
        )
    }
    fn is_air_side(&self, _x: &V3, n: &V3) -> bool {
        n.z * self.outward_sign > 0.0
    }
    fn u_range(&self) -> (f64, f64) {
        (self.r0, self.r1)
    }
    fn v_range(&self) -> (f64, f64) {
        (-self.phi_o, self.phi_o)
    }
}

/// A cylindrical band x = (r sin φ, r cos φ, z); air outside if `outward`.
pub struct CylinderPatch {
    pub r: f64,
    pub z0: f64,
    pub z1: f64,
    pub outward: bool,
    pub phi_o: f64,
}

impl Patch for CylinderPatch {
    fn point(&self, z: f64, phi: f64) -> V3 {
        V3::new(self.r * phi.sin(), self.r * phi.cos(), z)
    }
    fn tangents(&self, _z: f64, phi: f64) -> (V3, V3) {
        (
            V3::new(0.0, 0.0, 1.0),
            V3::new(self.r * phi.cos(), -self.r * phi.sin(), 0.0),
        )
    }
    fn is_air_side(&self, x: &V3, n: &V3) -> bool {
        let radial = x.x * n.x + x.y * n.y;
        (radial > 0.0) == self.outward
    }
    fn u_range(&self) -> (f64, f64) {
        (self.z0, self.z1)
    }
    fn v_range(&self) -> (f64, f64) {
        (-self.phi_o, self.phi_o)
    }
}

/// A flat rectangle centre + u e1 + v e2, |u| ≤ a, |v| ≤ b; air on the side
/// of `air_normal`.
pub struct RectPatch {
    pub centre: V3,
    pub e1: V3,
    pub e2: V3,
    pub a: f64,
    pub b: f64,
    pub air_normal: V3,
}

impl Patch for RectPatch {
    fn point(&self, u: f64, v: f64) -> V3 {
        self.centre + u * self.e1 + v * self.e2
    }
    fn tangents(&self, _u: f64, _v: f64) -> (V3, V3) {
        (self.e1, self.e2)
    }
    fn is_air_side(&self, _x: &V3, n: &V3) -> bool {
        n.dot(&self.air_normal) > 0.0
    }
    fn u_range(&self) -> (f64, f64) {
        (-self.a, self.a)
    }
    fn v_range(&self) -> (f64, f64) {
        (-self.b, self.b)
    }
}

/// Newtonian gauge pressure written out afresh for the reference:
/// ½ ρ Cp_max (V·n̂)² where the air moves into the face, else 0.
pub fn newtonian_pressure(rho: f64, cp_max: f64, wind: V3) -> impl Fn(&V3, &V3) -> f64 {
    move |_x, n| {
        let vn = wind.dot(n);
        if vn < 0.0 {
            0.5 * rho * cp_max * vn * vn
        } else {
            0.0
        }
    }
}

/// ∫ over t ∈ [t0, t1] of (½ x × x', ½ |x|² x') dt by composite Gauss: the
/// boundary terms of ∫ n̂ dA = ½∮ x × dl and ∫ x × n̂ dA = −½∮|x|² dl.
pub fn boundary_terms<C: Fn(f64) -> (V3, V3)>(curve: C, t0: f64, t1: f64) -> (V3, V3) {
    let rule = gauss_legendre(20);
    let panels = 16;
    let h = (t1 - t0) / panels as f64;
    let (mut area, mut sq) = (V3::zeros(), V3::zeros());
    for i in 0..panels {
        let mid = t0 + (i as f64 + 0.5) * h;
        for &(t, w) in &rule {
            let (x, dx) = curve(mid + 0.5 * h * t);
            area += 0.5 * w * 0.5 * h * x.cross(&dx);
            sq += 0.5 * w * 0.5 * h * x.norm_squared() * dx;
        }
    }
    (area, sq)
}

/// |a − b| ≤ tol · scale, component-wise in the vector norm, with a message.
pub fn assert_close(what: &str, got: &V3, want: &V3, scale: f64, tol: f64) {
    let err = (got - want).norm();
    assert!(
        err <= tol * scale,
        "{what}: got {got:?}, want {want:?}, |Δ| = {err:e} > {tol:e} × {scale:e}"
    );
}
