//! The 5-DOF mechanics: `Mass(q) qdd = rhs(q, qd, torque)` (model-notes section 3).
//!
//! q = (x1, y1, phi1, phi2, phi3). The mass matrix depends on phi2 only. Gravity is either the
//! consistent form (from the potential g (m2 y2 + m3 y3)) or the paper's printed (2.20).

use super::params::Params;
use super::Base;
use crate::math;
use nalgebra::{Matrix4, Matrix5, SMatrix, Vector4, Vector5};

pub type Vec5 = Vector5<f64>;
pub type Mat5 = Matrix5<f64>;

pub const X1: usize = 0;
pub const Y1: usize = 1;
pub const PHI1: usize = 2;
pub const PHI2: usize = 3;
pub const PHI3: usize = 4;

/// The angles on which the mass matrix depends, as indices into q.
pub const ANGLES: [usize; 3] = [PHI1, PHI2, PHI3];

/// The mass matrix with its first derivatives by the angles (phi1, phi2, phi3).
pub struct MassTerms {
    /// (sin, cos) of phi1, phi2, phi3, computed once per evaluation (gravity needs them too).
    pub trig: Trig,
    pub m: Mat5,
    /// d M / d angle_k.
    pub d: [Mat5; 3],
    /// Angles the matrix depends on at all (the small-angle matrix: phi2 only).
    pub active: [bool; 3],
}

/// Second derivatives d^2 M / d angle_k d angle_l (for the Jacobian only).
pub type MassHessian = [[Mat5; 3]; 3];

/// One entry of the mass matrix as a function of the angles: value, gradient, Hessian.
struct Entry {
    value: f64,
    grad: [f64; 3],
    /// The Hessian is curvature * w w^T (zero for constants).
    curvature: f64,
    w: [f64; 3],
}

impl Entry {
    fn constant(value: f64) -> Entry {
        Entry { value, grad: [0.0; 3], curvature: 0.0, w: [0.0; 3] }
    }

    /// amp sin(arg) or amp cos(arg) with arg = sum_k w_k angle_k, given (sin arg, cos arg):
    /// derivatives by the chain rule.
    fn trig(amp: f64, w: [f64; 3], (s, c): (f64, f64), cosine: bool) -> Entry {
        // f = amp sin(arg) or amp cos(arg); f' = amp cos / -amp sin; f'' = -f.
        let (value, slope) = if cosine { (amp * c, -amp * s) } else { (amp * s, amp * c) };
        let grad = [slope * w[0], slope * w[1], slope * w[2]];
        // f'' = -f: the Hessian is -value w w^T, formed where it is used.
        Entry { value, grad, curvature: -value, w }
    }
}

/// The entries of the upper triangle of the mass matrix (model-notes section 3: the small-angle
/// matrix depends on phi2 only; with `exact_kinematics` it is the matrix of the un-linearised
/// coordinates (2.3), depending on phi1, phi2 and phi3), and which angles it depends on.
fn mass_entries(p: &Params, q: &Vec5, trig: &Trig, mut visit: impl FnMut(usize, usize, &Entry)) -> [bool; 3] {
    let m23 = p.m2 + p.m3;
    let m = p.table_mass() + m23;
    let (a, b, e) = (m23 * p.H12, p.m3 * p.eps, p.m3 * p.H23);
    let (f, k, l) = (p.m3 * p.eps * p.H12, p.m3 * p.H12 * p.H23, p.m3 * p.eps * p.H23);
    const P1: [f64; 3] = [1.0, 0.0, 0.0];
    const P2: [f64; 3] = [0.0, 1.0, 0.0];
    const P3: [f64; 3] = [0.0, 0.0, 1.0];
    // Each distinct argument's sine and cosine once per evaluation.
    let sc2 = trig[1];
    // Each entry goes to `visit` as it is made: this runs in every evaluation of f, so there is
    // no allocation and no array of entries to copy around.
    visit(X1, X1, &Entry::constant(m));
    visit(Y1, Y1, &Entry::constant(m));
    visit(PHI1, PHI1, &Entry::constant(p.J1 + m23 * p.H12 * p.H12));
    visit(PHI2, PHI2, &Entry::constant(p.J2 + p.m3 * p.eps * p.eps));
    visit(PHI3, PHI3, &Entry::constant(p.J3 + p.m3 * p.H23 * p.H23));
    visit(X1, PHI2, &Entry::trig(b, P2, sc2, false));
    visit(Y1, PHI2, &Entry::trig(-b, P2, sc2, true));
    if p.exact_kinematics {
        let (sc1, sc3) = (trig[0], trig[2]);
        let sc12 = math::sin_cos(q[PHI1] - q[PHI2]);
        let (sc13, sc23) = (math::sin_cos(q[PHI1] + q[PHI3]), math::sin_cos(q[PHI2] + q[PHI3]));
        visit(X1, PHI1, &Entry::trig(-a, P1, sc1, true));
        visit(Y1, PHI1, &Entry::trig(-a, P1, sc1, false));
        visit(X1, PHI3, &Entry::trig(e, P3, sc3, true));
        visit(Y1, PHI3, &Entry::trig(-e, P3, sc3, false));
        visit(PHI1, PHI2, &Entry::trig(f, [1.0, -1.0, 0.0], sc12, false));
        visit(PHI1, PHI3, &Entry::trig(-k, [1.0, 0.0, 1.0], sc13, true));
        visit(PHI2, PHI3, &Entry::trig(l, [0.0, 1.0, 1.0], sc23, false));
        [true; 3]
    } else {
        visit(X1, PHI1, &Entry::constant(-a));
        visit(X1, PHI3, &Entry::constant(e));
        visit(PHI1, PHI2, &Entry::trig(-f, P2, sc2, false));
        visit(PHI1, PHI3, &Entry::constant(-k));
        visit(PHI2, PHI3, &Entry::trig(l, P2, sc2, false));
        [false, true, false]
    }
}

/// The symmetric positive definite mass matrix and its first derivatives by the angles.
pub fn mass_terms(p: &Params, q: &Vec5) -> MassTerms {
    let trig = trig_of(q);
    let mut m = Mat5::zeros();
    let mut d = [Mat5::zeros(); 3];
    let active = mass_entries(p, q, &trig, |i, j, entry| {
        m[(i, j)] = entry.value;
        m[(j, i)] = entry.value;
        for (k, dk) in d.iter_mut().enumerate() {
            if entry.grad[k] != 0.0 {
                dk[(i, j)] = entry.grad[k];
                dk[(j, i)] = entry.grad[k];
            }
        }
    });
    MassTerms { trig, m, d, active }
}

/// The coordinates other than phi2, as indices into q: the block of the small-angle mass matrix
/// that does not move.
const REST: [usize; 4] = [X1, Y1, PHI1, PHI3];

/// The small-angle mass matrix taken apart once per parameter set. Only row and column phi2
/// depend on the state (model-notes section 3): `M = [[A, u], [u^T, d]]` over (REST, phi2) with A
/// and d constant and `u = u_s sin phi2 + u_c cos phi2`. Block elimination then solves
/// `M x = r` with one constant 4 x 4 product and a scalar Schur complement
/// `d - u^T A^-1 u = d - (alpha s^2 + 2 beta s c + gamma c^2)`, no factorisation per call; and
/// the velocity terms reduce to `c_REST = phi2'^2 du/dphi2`, `c_phi2 = 0` (from
/// `inertial_forces` with `dM/dphi2 = e2 g^T + g e2^T`, `g = du/dphi2`: the `g phi2'^2` term
/// stays and the two `e2 (g . q') phi2'` terms cancel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmallAngleMass {
    a_inv: Matrix4<f64>,
    d: f64,
    u_s: Vector4<f64>,
    u_c: Vector4<f64>,
    /// A^-1 u_s and A^-1 u_c.
    z_s: Vector4<f64>,
    z_c: Vector4<f64>,
    /// u_s^T A^-1 u_s, u_s^T A^-1 u_c, u_c^T A^-1 u_c.
    alpha: f64,
    beta: f64,
    gamma: f64,
}

impl SmallAngleMass {
    /// Taken from [`mass_terms`] at phi2 = 0, where the sine terms vanish and their slope is
    /// their amplitude: `u_c = M[REST, phi2]` and `u_s = dM[REST, phi2]/dphi2` there, exactly.
    /// None for the exact kinematics (the matrix moves with phi1 and phi3 too) and where the
    /// constant block is not positive definite (inadmissible parameters).
    pub fn new(p: &Params) -> Option<SmallAngleMass> {
        if p.exact_kinematics {
            return None;
        }
        let terms = mass_terms(p, &Vec5::zeros());
        let a = Matrix4::from_fn(|i, j| terms.m[(REST[i], REST[j])]);
        let a_inv = a.cholesky()?.inverse();
        let u_s = Vector4::from_fn(|i, _| terms.d[1][(REST[i], PHI2)]);
        let u_c = Vector4::from_fn(|i, _| terms.m[(REST[i], PHI2)]);
        let (z_s, z_c) = (a_inv * u_s, a_inv * u_c);
        Some(SmallAngleMass {
            a_inv,
            d: terms.m[(PHI2, PHI2)],
            u_s,
            u_c,
            z_s,
            z_c,
            alpha: u_s.dot(&z_s),
            beta: u_s.dot(&z_c),
            gamma: u_c.dot(&z_c),
        })
    }

    /// u and du/dphi2 at (sin phi2, cos phi2).
    fn coupling(&self, (s, c): (f64, f64)) -> (Vector4<f64>, Vector4<f64>) {
        (self.u_s * s + self.u_c * c, self.u_s * c - self.u_c * s)
    }

    /// Solve `M(phi2) x = r` for C right-hand sides. A non-finite phi2 gives NaN.
    pub fn solve<const C: usize>(&self, (s, c): (f64, f64), r: &SMatrix<f64, 5, C>) -> SMatrix<f64, 5, C> {
        let (u, _) = self.coupling((s, c));
        let z_u = self.z_s * s + self.z_c * c;
        let schur = self.d - (self.alpha * s * s + 2.0 * self.beta * s * c + self.gamma * c * c);
        let mut x = SMatrix::<f64, 5, C>::zeros();
        for col in 0..C {
            let r_rest = Vector4::from_fn(|i, _| r[(REST[i], col)]);
            let z = self.a_inv * r_rest;
            let x2 = (r[(PHI2, col)] - u.dot(&z)) / schur;
            x[(PHI2, col)] = x2;
            for (i, &row) in REST.iter().enumerate() {
                x[(row, col)] = z[i] - z_u[i] * x2;
            }
        }
        x
    }

    /// The generalised accelerations: [`forces`] solved with the mass matrix.
    pub fn accelerations(&self, p: &Params, q: &Vec5, qd: &Vec5, torque: f64, base: &Base) -> Vec5 {
        let trig = trig_of(q);
        let (_, g) = self.coupling(trig[1]);
        let mut rhs = applied_forces(p, &trig, q, qd, torque, base);
        let w2 = qd[PHI2] * qd[PHI2];
        for (i, &row) in REST.iter().enumerate() {
            rhs[row] -= g[i] * w2;
        }
        self.solve(trig[1], &rhs)
    }

    /// d qdd / d(q, qd) given the accelerations `qdd` at (q, qd): the partial derivatives of the
    /// right-hand side minus `dM/dphi2 qdd` in the phi2 column, solved with the mass matrix; the
    /// torque's own column (`torque_column` of the right-hand side, zero for none) is solved
    /// along as column 10 of the result.
    pub fn jacobian(&self, p: &Params, q: &Vec5, qd: &Vec5, qdd: &Vec5, torque_column: f64) -> SMatrix<f64, 5, 11> {
        let trig = trig_of(q);
        let (u, g) = self.coupling(trig[1]);
        let (aq, aqd) = applied_forces_jacobian(p, &trig);
        let mut drhs = SMatrix::<f64, 5, 11>::zeros();
        drhs.fixed_view_mut::<5, 5>(0, 0).copy_from(&aq);
        drhs.fixed_view_mut::<5, 5>(0, 5).copy_from(&aqd);
        let w = qd[PHI2];
        let g_qdd = (0..4).map(|i| g[i] * qdd[REST[i]]).sum::<f64>();
        for (i, &row) in REST.iter().enumerate() {
            // -d(g w^2)/dphi2 = u w^2, -d(g w^2)/dw = -2 g w, and -(dM/dphi2 qdd)_row = -g qdd2.
            drhs[(row, PHI2)] += u[i] * w * w - g[i] * qdd[PHI2];
            drhs[(row, 5 + PHI2)] -= 2.0 * g[i] * w;
        }
        drhs[(PHI2, PHI2)] -= g_qdd;
        drhs[(PHI2, 10)] = torque_column;
        self.solve(trig[1], &drhs)
    }
}

/// (sin, cos) of the three angles phi1, phi2, phi3.
pub type Trig = [(f64, f64); 3];

pub(super) fn trig_of(q: &Vec5) -> Trig {
    [small_angle_sin_cos(q[PHI1]), math::sin_cos(q[PHI2]), small_angle_sin_cos(q[PHI3])]
}

/// sin and cos of an angle that is small in operation (the table's rocking phi1 ~ 2e-4 rad, the
/// pendulum's swing phi3 ~ 3e-3 rad) by their Taylor series, a few multiplications instead of a
/// library call: below 1/64 rad to x^7 / x^6 (the first term left out is below 1e-19 of the
/// value there), below 1/8 rad to x^17 / x^16 (below 1e-22); elsewhere the library's sin_cos.
fn small_angle_sin_cos(x: f64) -> (f64, f64) {
    let a = x.abs();
    if a < 1.0 / 64.0 {
        taylor_sin_cos::<3>(x)
    } else if a < 0.125 {
        taylor_sin_cos::<8>(x)
    } else {
        math::sin_cos(x)
    }
}

/// Horner forms of sum (-1)^k x^(2k+1)/(2k+1)! and sum (-1)^k x^(2k)/(2k)!, k = 0..K.
fn taylor_sin_cos<const K: usize>(x: f64) -> (f64, f64) {
    let x2 = x * x;
    let mut s = 0.0;
    let mut c = 0.0;
    for k in (1..=K).rev() {
        let k = k as f64;
        s = (1.0 - s) * x2 * (1.0 / ((2.0 * k) * (2.0 * k + 1.0)));
        c = (1.0 - c) * x2 * (1.0 / ((2.0 * k - 1.0) * (2.0 * k)));
    }
    (x * (1.0 - s), 1.0 - c)
}

/// The second derivatives of the mass matrix by the angles.
pub(super) fn mass_hessian_with(p: &Params, q: &Vec5, trig: &Trig) -> MassHessian {
    let mut dd = [[Mat5::zeros(); 3]; 3];
    mass_entries(p, q, trig, |i, j, entry| {
        for (k, row) in dd.iter_mut().enumerate() {
            for (l, ddkl) in row.iter_mut().enumerate() {
                let v = entry.curvature * entry.w[k] * entry.w[l];
                ddkl[(i, j)] = v;
                ddkl[(j, i)] = v;
            }
        }
    });
    dd
}

/// The mass matrix alone.
pub fn mass_matrix(p: &Params, q: &Vec5) -> Mat5 {
    mass_terms(p, q).m
}

/// Generalised gravity forces (Fg1, Fg2, Fg3) on phi1, phi2, phi3 and their partial derivatives
/// with respect to (phi1, phi2, phi3): `grad[k][l] = d F_k / d phi_l`.
struct Gravity {
    force: [f64; 3],
    grad: [[f64; 3]; 3],
}

fn gravity(p: &Params, trig: &Trig) -> Gravity {
    let [(s1, c1), (s2, c2), (s3, c3)] = *trig;
    let m23 = p.m2 + p.m3;
    // The pendulum's own restoring moment is the same in both versions.
    let f3 = -p.m3 * p.g * p.H23 * s3;
    let d3_3 = -p.m3 * p.g * p.H23 * c3;
    let k = p.m3 * p.g * p.eps;
    if p.gravity_as_printed {
        Gravity {
            force: [-p.m3 * p.g * p.H12 * s1 - k * c2 * c3, -k * c2 * c3, f3],
            grad: [
                [-p.m3 * p.g * p.H12 * c1, k * s2 * c3, k * c2 * s3],
                [0.0, k * s2 * c3, k * c2 * s3],
                [0.0, 0.0, d3_3],
            ],
        }
    } else {
        Gravity {
            force: [-m23 * p.g * p.H12 * s1, -k * c2, f3],
            grad: [[-m23 * p.g * p.H12 * c1, 0.0, 0.0], [0.0, k * s2, 0.0], [0.0, 0.0, d3_3]],
        }
    }
}

/// The table's translation and rocking (x1, y1, phi1 of `v`, coordinates or rates) relative to
/// the foundation's (`base`, the same kind): what the isolators stretch by (model-notes 3b;
/// coordinates absolute, so a fixed foundation is `base` at zero).
fn relative(v: &Vec5, base: &[f64; 3]) -> [f64; 3] {
    [v[X1] - base[0], v[Y1] - base[1], v[PHI1] - base[2]]
}

/// The isolators' stretch and its rate.
fn isolator_stretch(q: &Vec5, qd: &Vec5, base: &Base) -> ([f64; 3], [f64; 3]) {
    (relative(q, &base.q), relative(qd, &base.qd))
}

/// The applied generalised forces: isolators (on the motion relative to the foundation),
/// bearing friction, drive torque and gravity.
fn applied_forces(p: &Params, trig: &Trig, q: &Vec5, qd: &Vec5, torque: f64, base: &Base) -> Vec5 {
    let w = qd[PHI2];
    let hi3_sq = p.Hi3 * p.Hi3;
    let grav = gravity(p, trig);
    let (r, rd) = isolator_stretch(q, qd, base);
    Vec5::new(
        -2.0 * p.cx * r[0] - 2.0 * p.mux * rd[0],
        -2.0 * p.cy * r[1] - 2.0 * p.muy * rd[1],
        -2.0 * p.cy * hi3_sq * r[2] - 2.0 * p.muy * hi3_sq * rd[2] - p.mu2 * (qd[PHI1] - w) + grav.force[0],
        torque - p.mu2 * (w - qd[PHI1]) - p.mu3 * (w - qd[PHI3]) + grav.force[1],
        -p.mu3 * (qd[PHI3] - w) + grav.force[2],
    )
}

/// d(applied forces)/d(base): the foundation's coordinates (x0, y0, phi0) and rates, as the
/// three rows (X1, Y1, PHI1) they act on with their coefficients: (row, d/d coordinate, d/d rate).
pub fn base_coefficients(p: &Params) -> [(usize, f64, f64); 3] {
    let hi3_sq = p.Hi3 * p.Hi3;
    [(X1, 2.0 * p.cx, 2.0 * p.mux), (Y1, 2.0 * p.cy, 2.0 * p.muy), (PHI1, 2.0 * p.cy * hi3_sq, 2.0 * p.muy * hi3_sq)]
}

fn applied_forces_jacobian(p: &Params, trig: &Trig) -> (Mat5, Mat5) {
    let grav = gravity(p, trig);
    let mut dq = Mat5::zeros();
    let mut dqd = Mat5::zeros();
    // The isolators act on the stretch q - base: by q, minus their coefficients by the base.
    for (row, d_coordinate, d_rate) in base_coefficients(p) {
        dq[(row, row)] = -d_coordinate;
        dqd[(row, row)] = -d_rate;
    }
    dqd[(PHI1, PHI1)] -= p.mu2;
    dqd[(PHI1, PHI2)] = p.mu2;
    dqd[(PHI2, PHI2)] = -p.mu2 - p.mu3;
    dqd[(PHI2, PHI1)] = p.mu2;
    dqd[(PHI2, PHI3)] = p.mu3;
    dqd[(PHI3, PHI2)] = p.mu3;
    dqd[(PHI3, PHI3)] = -p.mu3;
    for (k, row) in ANGLES.into_iter().enumerate() {
        for (l, col) in ANGLES.into_iter().enumerate() {
            dq[(row, col)] += grav.grad[k][l];
        }
    }
    (dq, dqd)
}

/// The velocity-dependent inertial terms c(q, q') of Lagrange's equations,
/// `c = M' q' - 1/2 d(q'^T M q')/dq` with `M' = sum_k dM/dangle_k angle_k'`: centrifugal and
/// Coriolis forces, all from the mass matrix (so the power balance holds by construction).
fn inertial_forces(terms: &MassTerms, qd: &Vec5) -> Vec5 {
    let mut c = Vec5::zeros();
    for (k, &a) in ANGLES.iter().enumerate().filter(|(k, _)| terms.active[*k]) {
        let dq = terms.d[k] * qd;
        c += dq * qd[a];
        c[a] -= 0.5 * qd.dot(&dq);
    }
    c
}

/// d c / d q (only the angle columns are non-zero) and d c / d q'.
fn inertial_forces_jacobian(terms: &MassTerms, hessian: &MassHessian, qd: &Vec5) -> (Mat5, Mat5) {
    let mut dq = Mat5::zeros();
    let mut dqd = Mat5::zeros();
    for (k, &a) in ANGLES.iter().enumerate().filter(|(k, _)| terms.active[*k]) {
        let d_qd = terms.d[k] * qd;
        dqd += terms.d[k] * qd[a];
        for r in 0..5 {
            dqd[(r, a)] += d_qd[r];
            dqd[(a, r)] -= d_qd[r];
        }
        for (l, &b) in ANGLES.iter().enumerate().filter(|(l, _)| terms.active[*l]) {
            let h_qd = hessian[k][l] * qd;
            for r in 0..5 {
                dq[(r, b)] += h_qd[r] * qd[a];
            }
            dq[(a, b)] -= 0.5 * qd.dot(&h_qd);
        }
    }
    (dq, dqd)
}

/// Right-hand side of the mechanics for coordinates `q`, velocities `qd` and shaft torque:
/// applied forces minus the inertial terms.
pub fn forces(p: &Params, q: &Vec5, qd: &Vec5, torque: f64, base: &Base) -> Vec5 {
    let terms = mass_terms(p, q);
    applied_forces(p, &terms.trig, q, qd, torque, base) - inertial_forces(&terms, qd)
}

/// The same, reusing mass terms already computed.
pub fn forces_with(p: &Params, terms: &MassTerms, q: &Vec5, qd: &Vec5, torque: f64, base: &Base) -> Vec5 {
    applied_forces(p, &terms.trig, q, qd, torque, base) - inertial_forces(terms, qd)
}

/// Partial derivatives of [`forces`]: (d rhs/d q, d rhs/d qd). The torque enters rhs4 with
/// coefficient one, which the caller adds.
pub fn forces_jacobian(p: &Params, terms: &MassTerms, q: &Vec5, qd: &Vec5) -> (Mat5, Mat5) {
    let (aq, aqd) = applied_forces_jacobian(p, &terms.trig);
    let (cq, cqd) = inertial_forces_jacobian(terms, &mass_hessian_with(p, q, &terms.trig), qd);
    (aq - cq, aqd - cqd)
}

/// Potential energy of the isolators (on their stretch relative to the foundation) and of
/// gravity, consistent with [`forces`] when the consistent gravity is selected (zero at rest with
/// phi2 = 0 up to the constant m3 g eps sin 0).
pub fn potential_energy(p: &Params, q: &Vec5, base: &Base) -> f64 {
    let m23 = p.m2 + p.m3;
    let r = relative(q, &base.q);
    p.cx * r[0] * r[0]
        + p.cy * r[1] * r[1]
        + p.cy * p.Hi3 * p.Hi3 * r[2] * r[2]
        + m23 * p.g * p.H12 * (1.0 - math::cos(q[PHI1]))
        + p.m3 * p.g * p.eps * math::sin(q[PHI2])
        + p.m3 * p.g * p.H23 * (1.0 - math::cos(q[PHI3]))
}

/// Gradient of [`potential_energy`] by q (its exact derivative, term by term); by the
/// foundation's coordinates it is minus the isolator terms.
pub fn potential_gradient(p: &Params, q: &Vec5, base: &Base) -> Vec5 {
    let m23 = p.m2 + p.m3;
    let r = relative(q, &base.q);
    Vec5::new(
        2.0 * p.cx * r[0],
        2.0 * p.cy * r[1],
        2.0 * p.cy * p.Hi3 * p.Hi3 * r[2] + m23 * p.g * p.H12 * math::sin(q[PHI1]),
        p.m3 * p.g * p.eps * math::cos(q[PHI2]),
        p.m3 * p.g * p.H23 * math::sin(q[PHI3]),
    )
}

/// Kinetic energy 1/2 qd^T Mass(q) qd.
pub fn kinetic_energy(p: &Params, q: &Vec5, qd: &Vec5) -> f64 {
    0.5 * qd.dot(&(mass_matrix(p, q) * qd))
}

/// Dissipated power of each damper: (isolators x, isolators y, rocking, bearing table-shaft,
/// bearing shaft-pendulum), all in W and non-negative; the isolators on the rates relative to
/// the foundation.
pub fn dissipation(p: &Params, qd: &Vec5, base: &Base) -> [f64; 5] {
    let rd = relative(qd, &base.qd);
    let rel2 = qd[PHI2] - qd[PHI1];
    let rel3 = qd[PHI2] - qd[PHI3];
    [
        2.0 * p.mux * rd[0] * rd[0],
        2.0 * p.muy * rd[1] * rd[1],
        2.0 * p.muy * p.Hi3 * p.Hi3 * rd[2] * rd[2],
        p.mu2 * rel2 * rel2,
        p.mu3 * rel3 * rel3,
    ]
}

/// Directional derivative of [`dissipation`] along a change `dqd` of the velocities and
/// `dbase_rates` of the foundation's rates.
pub fn dissipation_derivative(p: &Params, qd: &Vec5, dqd: &Vec5, base: &Base, dbase_rates: &[f64; 3]) -> [f64; 5] {
    let (rd, drd) = (relative(qd, &base.qd), relative(dqd, dbase_rates));
    let (rel2, drel2) = (qd[PHI2] - qd[PHI1], dqd[PHI2] - dqd[PHI1]);
    let (rel3, drel3) = (qd[PHI2] - qd[PHI3], dqd[PHI2] - dqd[PHI3]);
    [
        4.0 * p.mux * rd[0] * drd[0],
        4.0 * p.muy * rd[1] * drd[1],
        4.0 * p.muy * p.Hi3 * p.Hi3 * rd[2] * drd[2],
        2.0 * p.mu2 * rel2 * drel2,
        2.0 * p.mu3 * rel3 * drel3,
    ]
}

/// Forces and moment that the isolators pass to the foundation: (Fx, Fy, M), positive along the
/// table's coordinates, from the stretch and its rate relative to the foundation (model-notes 3b).
pub fn foundation_loads(p: &Params, q: &Vec5, qd: &Vec5, base: &Base) -> [f64; 3] {
    let hi3_sq = p.Hi3 * p.Hi3;
    let (r, rd) = isolator_stretch(q, qd, base);
    [
        2.0 * (p.cx * r[0] + p.mux * rd[0]),
        2.0 * (p.cy * r[1] + p.muy * rd[1]),
        2.0 * hi3_sq * (p.cy * r[2] + p.muy * rd[2]),
    ]
}

#[cfg(test)]
mod tests {
    // Compared with the platform's own sin and cos: an independent implementation.
    #![allow(clippy::disallowed_methods)]

    #[test]
    fn small_angle_sin_cos_is_the_library_value_to_round_off() {
        // Both series: steps of 1.249e-4 up to 0.1249 rad, and finer ones across 1/64.
        let across = (-1000..=1000).map(|k| 1.0 / 64.0 + k as f64 * 1.1e-7);
        for x in (-1000..=1000).map(|k| k as f64 * 1.249e-4).chain(across) {
            let (s, c) = super::small_angle_sin_cos(x);
            assert!((s - x.sin()).abs() <= 2.0 * f64::EPSILON * x.abs(), "sin {x}: {s} vs {}", x.sin());
            assert!((c - x.cos()).abs() <= 2.0 * f64::EPSILON, "cos {x}: {c} vs {}", x.cos());
        }
        assert_eq!(super::small_angle_sin_cos(0.3), crate::math::sin_cos(0.3));
    }
}
