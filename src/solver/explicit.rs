//! Dormand and Prince's explicit Runge-Kutta pair of order 8 with its error estimators of orders
//! 5 and 3 and its continuous extension of order 7: DOP853 of Hairer, Norsett and Wanner
//! ("Solving Ordinary Differential Equations I", 2nd ed., Springer 1993, section II.10, and the
//! code dop853.f of that book, https://www.unige.ch/~hairer/software.html). The coefficients are
//! data, as the Rosenbrock tables in [`super::tableau`], read by one step routine
//! ([`step`]) and one dense-output formula ([`super::DenseSegment`]). Their values are those of
//! dop853.f (as printed there to 30 digits; the book gives them as fractions for the nodes);
//! `tests.rs` checks the order conditions they must meet and the observed orders 8 and 7.
//!
//! Stages, 0-based: 0..=11 the method's twelve, 12 = f(t + h, y1) (first same as last: the next
//! step's stage 0), 13..=15 the three extra stages of the continuous extension.
//!
//! `accepted_step` is the stepper: dop853.f's step-size control on a [`Stepping`];
//! [`super::Auto`] takes its steps while the problem is not stiff (and `Dop853`, built for the
//! solver's tests only, on a stepping of its own).

// The coefficients are written as dop853.f prints them (30 digits), so that they can be checked
// against it digit for digit; the compiler rounds each to the nearest double.
#![allow(clippy::excessive_precision)]

#[cfg(test)]
use super::Stepper;
use super::{add_scaled, DenseSegment, Fsal, Goal, OdeSystem, StepError, Stepping, Tolerances, SAFETY};
use nalgebra::SVector;

pub const STAGES: usize = 16;
/// The method's own stages (the solution and error estimates use these).
pub const METHOD_STAGES: usize = 12;

pub struct ExplicitTableau {
    pub name: &'static str,
    /// Nodes of all 16 stages.
    pub c: [f64; STAGES],
    /// a[i][j]: stage i's weight of stage j's derivative (j < i).
    pub a: [[f64; STAGES]; STAGES],
    /// a's nonzero columns per row (computed from a).
    pub sparsity: [([u8; STAGES], u8); STAGES],
    /// Weights of the solution of order 8 (stages 0..12).
    pub b: [f64; METHOD_STAGES],
    /// b - bhat for the estimator of order 5, as dop853.f's BHH (stages 0, 8, 11 of the b-sum's
    /// complement): err5 = sum b k - (bhh[0] k0 + bhh[1] k8 + bhh[2] k11).
    pub bhh: [f64; 3],
    /// The estimator of order 3 (dop853.f's ER).
    pub er: [f64; METHOD_STAGES],
    /// The continuous extension's rows 4..7 of dop853.f (D4j..D7j), over all 16 stages.
    pub d: [[f64; STAGES]; 4],
    /// The method's order.
    pub order: u32,
}

const fn row<const K: usize>(entries: [(usize, f64); K]) -> [f64; STAGES] {
    let mut r = [0.0; STAGES];
    let mut i = 0;
    while i < K {
        r[entries[i].0] = entries[i].1;
        i += 1;
    }
    r
}

/// DOP853's a (dop853.f's A), a constant so that [`sparsity`] can read it.
const A: [[f64; STAGES]; STAGES] = [
    [0.0; STAGES],
    row([(0, 5.26001519587677318785587544488e-2)]),
    row([(0, 1.97250569845378994544595329183e-2), (1, 5.91751709536136983633785987549e-2)]),
    row([(0, 2.95875854768068491816892993775e-2), (2, 8.87627564304205475450678981324e-2)]),
    row([
        (0, 2.41365134159266685502369798665e-1),
        (2, -8.84549479328286085344864962717e-1),
        (3, 9.24834003261792003115737966543e-1),
    ]),
    row([
        (0, 3.7037037037037037037037037037e-2),
        (3, 1.70828608729473871279604482173e-1),
        (4, 1.25467687566822425016691814123e-1),
    ]),
    row([
        (0, 3.7109375e-2),
        (3, 1.70252211019544039314978060272e-1),
        (4, 6.02165389804559606850219397283e-2),
        (5, -1.7578125e-2),
    ]),
    row([
        (0, 3.70920001185047927108779319836e-2),
        (3, 1.70383925712239993810214054705e-1),
        (4, 1.07262030446373284651809199168e-1),
        (5, -1.53194377486244017527936158236e-2),
        (6, 8.27378916381402288758473766002e-3),
    ]),
    row([
        (0, 6.24110958716075717114429577812e-1),
        (3, -3.36089262944694129406857109825e0),
        (4, -8.68219346841726006818189891453e-1),
        (5, 2.75920996994467083049415600797e1),
        (6, 2.01540675504778934086186788979e1),
        (7, -4.34898841810699588477366255144e1),
    ]),
    row([
        (0, 4.77662536438264365890433908527e-1),
        (3, -2.48811461997166764192642586468e0),
        (4, -5.90290826836842996371446475743e-1),
        (5, 2.12300514481811942347288949897e1),
        (6, 1.52792336328824235832596922938e1),
        (7, -3.32882109689848629194453265587e1),
        (8, -2.03312017085086261358222928593e-2),
    ]),
    row([
        (0, -9.3714243008598732571704021658e-1),
        (3, 5.18637242884406370830023853209e0),
        (4, 1.09143734899672957818500254654e0),
        (5, -8.14978701074692612513997267357e0),
        (6, -1.85200656599969598641566180701e1),
        (7, 2.27394870993505042818970056734e1),
        (8, 2.49360555267965238987089396762e0),
        (9, -3.0467644718982195003823669022e0),
    ]),
    row([
        (0, 2.27331014751653820792359768449e0),
        (3, -1.05344954667372501984066689879e1),
        (4, -2.00087205822486249909675718444e0),
        (5, -1.79589318631187989172765950534e1),
        (6, 2.79488845294199600508499808837e1),
        (7, -2.85899827713502369474065508674e0),
        (8, -8.87285693353062954433549289258e0),
        (9, 1.23605671757943030647266201528e1),
        (10, 6.43392746015763530355970484046e-1),
    ]),
    // Stage 12 is f(t + h, y1): its row is b.
    row([
        (0, 5.42937341165687622380535766363e-2),
        (5, 4.45031289275240888144113950566e0),
        (6, 1.89151789931450038304281599044e0),
        (7, -5.8012039600105847814672114227e0),
        (8, 3.1116436695781989440891606237e-1),
        (9, -1.52160949662516078556178806805e-1),
        (10, 2.01365400804030348374776537501e-1),
        (11, 4.47106157277725905176885569043e-2),
    ]),
    row([
        (0, 5.61675022830479523392909219681e-2),
        (6, 2.53500210216624811088794765333e-1),
        (7, -2.46239037470802489917441475441e-1),
        (8, -1.24191423263816360469010140626e-1),
        (9, 1.5329179827876569731206322685e-1),
        (10, 8.20105229563468988491666602057e-3),
        (11, 7.56789766054569976138603589584e-3),
        (12, -8.298e-3),
    ]),
    row([
        (0, 3.18346481635021405060768473261e-2),
        (5, 2.83009096723667755288322961402e-2),
        (6, 5.35419883074385676223797384372e-2),
        (7, -5.49237485713909884646569340306e-2),
        (10, -1.08347328697249322858509316994e-4),
        (11, 3.82571090835658412954920192323e-4),
        (12, -3.40465008687404560802977114492e-4),
        (13, 1.41312443674632500278074618366e-1),
    ]),
    row([
        (0, -4.28896301583791923408573538692e-1),
        (5, -4.69762141536116384314449447206e0),
        (6, 7.68342119606259904184240953878e0),
        (7, 4.06898981839711007970213554331e0),
        (8, 3.56727187455281109270669543021e-1),
        (12, -1.39902416515901462129418009734e-3),
        (13, 2.9475147891527723389556272149e0),
        (14, -9.15095847217987001081870187138e0),
    ]),
];

/// Each row's nonzero columns, in order, and their number: the stage sums add only these, in the
/// order a dense sum skipping zeros would (the same bits), without testing every entry.
const fn sparsity(a: &[[f64; STAGES]; STAGES]) -> [([u8; STAGES], u8); STAGES] {
    let mut out = [([0u8; STAGES], 0u8); STAGES];
    let mut i = 0;
    while i < STAGES {
        let mut j = 0;
        while j < STAGES {
            if a[i][j] != 0.0 {
                out[i].0[out[i].1 as usize] = j as u8;
                out[i].1 += 1;
            }
            j += 1;
        }
        i += 1;
    }
    out
}

/// DOP853 (dop853.f, Hairer and Wanner). Stage numbers below are dop853.f's minus one.
pub static DOP853: ExplicitTableau = ExplicitTableau {
    name: "DOP853",
    c: [
        0.0,
        0.526001519587677318785587544488e-01,
        0.789002279381515978178381316732e-01,
        0.118350341907227396726757197510e+00,
        0.281649658092772603273242802490e+00,
        0.333333333333333333333333333333e+00,
        0.25e+00,
        0.307692307692307692307692307692e+00,
        0.651282051282051282051282051282e+00,
        0.6e+00,
        0.857142857142857142857142857142e+00,
        1.0,
        1.0,
        0.1e+00,
        0.2e+00,
        0.777777777777777777777777777778e+00,
    ],
    a: A,
    sparsity: sparsity(&A),
    b: [
        5.42937341165687622380535766363e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        4.45031289275240888144113950566e0,
        1.89151789931450038304281599044e0,
        -5.8012039600105847814672114227e0,
        3.1116436695781989440891606237e-1,
        -1.52160949662516078556178806805e-1,
        2.01365400804030348374776537501e-1,
        4.47106157277725905176885569043e-2,
    ],
    bhh: [
        0.244094488188976377952755905512e+00,
        0.733846688281611857341361741547e+00,
        0.220588235294117647058823529412e-01,
    ],
    er: [
        0.1312004499419488073250102996e-01,
        0.0,
        0.0,
        0.0,
        0.0,
        -0.1225156446376204440720569753e+01,
        -0.4957589496572501915214079952e+00,
        0.1664377182454986536961530415e+01,
        -0.3503288487499736816886487290e+00,
        0.3341791187130174790297318841e+00,
        0.8192320648511571246570742613e-01,
        -0.2235530786388629525884427845e-01,
    ],
    d: [
        row([
            (0, -0.84289382761090128651353491142e+01),
            (5, 0.56671495351937776962531783590e+00),
            (6, -0.30689499459498916912797304727e+01),
            (7, 0.23846676565120698287728149680e+01),
            (8, 0.21170345824450282767155149946e+01),
            (9, -0.87139158377797299206789907490e+00),
            (10, 0.22404374302607882758541771650e+01),
            (11, 0.63157877876946881815570249290e+00),
            (12, -0.88990336451333310820698117400e-01),
            (13, 0.18148505520854727256656404962e+02),
            (14, -0.91946323924783554000451984436e+01),
            (15, -0.44360363875948939664310572000e+01),
        ]),
        row([
            (0, 0.10427508642579134603413151009e+02),
            (5, 0.24228349177525818288430175319e+03),
            (6, 0.16520045171727028198505394887e+03),
            (7, -0.37454675472269020279518312152e+03),
            (8, -0.22113666853125306036270938578e+02),
            (9, 0.77334326684722638389603898808e+01),
            (10, -0.30674084731089398182061213626e+02),
            (11, -0.93321305264302278729567221706e+01),
            (12, 0.15697238121770843886131091075e+02),
            (13, -0.31139403219565177677282850411e+02),
            (14, -0.93529243588444783865713862664e+01),
            (15, 0.35816841486394083752465898540e+02),
        ]),
        row([
            (0, 0.19985053242002433820987653617e+02),
            (5, -0.38703730874935176555105901742e+03),
            (6, -0.18917813819516756882830838328e+03),
            (7, 0.52780815920542364900561016686e+03),
            (8, -0.11573902539959630126141871134e+02),
            (9, 0.68812326946963000169666922661e+01),
            (10, -0.10006050966910838403183860980e+01),
            (11, 0.77771377980534432092869265740e+00),
            (12, -0.27782057523535084065932004339e+01),
            (13, -0.60196695231264120758267380846e+02),
            (14, 0.84320405506677161018159903784e+02),
            (15, 0.11992291136182789328035130030e+02),
        ]),
        row([
            (0, -0.25693933462703749003312586129e+02),
            (5, -0.15418974869023643374053993627e+03),
            (6, -0.23152937917604549567536039109e+03),
            (7, 0.35763911791061412378285349910e+03),
            (8, 0.93405324183624310003907691704e+02),
            (9, -0.37458323136451633156875139351e+02),
            (10, 0.10409964950896230045147246184e+03),
            (11, 0.29840293426660503123344363579e+02),
            (12, -0.43533456590011143754432175058e+02),
            (13, 0.96324553959188282948394950600e+02),
            (14, -0.39177261675615439165231486172e+02),
            (15, -0.14972683625798562581422125276e+03),
        ]),
    ],
    order: 8,
};

/// One explicit step's outcome.
pub struct ExplicitStep<const N: usize> {
    pub y1: SVector<f64, N>,
    /// f(t + h, y1): the next step's first stage.
    pub f1: SVector<f64, N>,
    /// dop853.f's error measure (<= 1: accept).
    pub err: f64,
    /// |h lambda| estimated from the last stages (dop853.f's HLAMB): above about 6 the step size
    /// is limited by stability, not accuracy.
    pub h_lambda: f64,
    /// Rows 3..8 of the continuous extension (dop853.f's RCONT3..RCONT8), when asked for.
    pub dense: Option<[SVector<f64, N>; 6]>,
    /// f evaluations made.
    pub evaluations: u64,
}

fn stage_arg<const N: usize>(
    tab: &ExplicitTableau,
    i: usize,
    y: &SVector<f64, N>,
    k: &[SVector<f64, N>; STAGES],
    h: f64,
) -> SVector<f64, N> {
    let mut sum = SVector::<f64, N>::zeros();
    let (columns, n) = &tab.sparsity[i];
    for &j in &columns[..*n as usize] {
        add_scaled(&mut sum, tab.a[i][j as usize], &k[j as usize]);
    }
    let mut arg = *y;
    add_scaled(&mut arg, h, &sum);
    arg
}

/// One step of size h from (t, y) with f0 = f(t, y); the error measured with `tol`'s weights.
#[allow(clippy::too_many_arguments)]
pub fn step<const N: usize, S: OdeSystem<N>>(
    tab: &ExplicitTableau,
    sys: &S,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h: f64,
    tol: &Tolerances<N>,
    dense_output: bool,
) -> ExplicitStep<N> {
    let mut k = [SVector::<f64, N>::zeros(); STAGES];
    k[0] = *f0;
    let mut last_arg = *y;
    for i in 1..METHOD_STAGES {
        last_arg = stage_arg(tab, i, y, &k, h);
        k[i] = sys.rhs(t + tab.c[i] * h, &last_arg);
    }
    let mut bk = SVector::<f64, N>::zeros();
    let mut e3 = SVector::<f64, N>::zeros();
    for ((kj, &b), &er) in k.iter().zip(&tab.b).zip(&tab.er) {
        if b != 0.0 {
            add_scaled(&mut bk, b, kj);
        }
        if er != 0.0 {
            add_scaled(&mut e3, er, kj);
        }
    }
    // y1 = y + h sum b k: stage 12's argument (first same as last), whose row of a is b, from the
    // very sum the error estimate takes (the same terms in the same order as stage_arg's).
    let mut y1 = *y;
    add_scaled(&mut y1, h, &bk);
    let mut e5 = bk;
    add_scaled(&mut e5, -tab.bhh[0], &k[0]);
    add_scaled(&mut e5, -tab.bhh[1], &k[8]);
    add_scaled(&mut e5, -tab.bhh[2], &k[11]);
    // dop853.f: ERR = |h| err3 sqrt(1 / (n (err3 + 0.01 err5))) with the weighted sums of squares.
    let (mut err5, mut err3) = (0.0, 0.0);
    for i in 0..N {
        let scale = tol.atol[i] + tol.rtol[i] * y[i].abs().max(y1[i].abs());
        err5 += (e5[i] / scale) * (e5[i] / scale);
        err3 += (e3[i] / scale) * (e3[i] / scale);
    }
    let deno = if err3 + 0.01 * err5 > 0.0 { err3 + 0.01 * err5 } else { 1.0 };
    let finite = y1.iter().all(|v| v.is_finite());
    let err = if finite { h.abs() * err3 * (1.0 / (N as f64 * deno)).sqrt() } else { f64::INFINITY };
    let mut evaluations = (METHOD_STAGES - 1) as u64;
    if err.is_nan() || err > 1.0 {
        return ExplicitStep { y1, f1: k[0], err, h_lambda: 0.0, dense: None, evaluations };
    }
    k[12] = sys.rhs(t + h, &y1);
    evaluations += 1;
    // dop853.f's stiffness test: both points at t + h.
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..N {
        num += (k[12][i] - k[11][i]) * (k[12][i] - k[11][i]);
        den += (y1[i] - last_arg[i]) * (y1[i] - last_arg[i]);
    }
    let h_lambda = if den > 0.0 { h.abs() * (num / den).sqrt() } else { 0.0 };
    let dense = dense_output.then(|| {
        for i in 13..STAGES {
            let arg = stage_arg(tab, i, y, &k, h);
            k[i] = sys.rhs(t + tab.c[i] * h, &arg);
        }
        evaluations += 3;
        let ydiff = y1 - y;
        let bspl = k[0] * h - ydiff;
        let mut rows = [SVector::<f64, N>::zeros(); 6];
        rows[0] = bspl;
        rows[1] = ydiff - k[12] * h - bspl;
        for (r, d) in rows[2..].iter_mut().zip(&tab.d) {
            for (j, &dj) in d.iter().enumerate() {
                if dj != 0.0 {
                    add_scaled(r, h * dj, &k[j]);
                }
            }
        }
        rows
    });
    ExplicitStep { y1, f1: k[12], err, h_lambda, dense, evaluations }
}

/// The explicit stepper DOP853 on a [`Stepping`] of its own: the pair alone, for the solver's
/// tests (the FMU takes DOP853's steps inside [`super::Auto`]).
#[cfg(test)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dop853<const N: usize> {
    pub stepping: Stepping<N>,
}

#[cfg(test)]
impl<const N: usize> Dop853<N> {
    pub fn new(tol: Tolerances<N>, t0: f64, y0: SVector<f64, N>) -> Self {
        Dop853 { stepping: Stepping::new(tol, t0, y0) }
    }
}

/// One accepted DOP853 step on `st` (after any rejected attempts), leaving f at the new point in
/// `fsal`; returns |h lambda| of the accepted step (dop853.f's stiffness measure). The step-size
/// control is dop853.f's with its defaults (beta = 0: exponent 1/8, factors limited to
/// [1/3, 6], safety 0.9).
pub(super) fn accepted_step<const N: usize, S: OdeSystem<N>>(
    st: &mut Stepping<N>,
    sys: &S,
    goal: Goal,
    fsal: &mut Fsal<N>,
) -> Result<f64, StepError> {
    let Goal { t_end, land_at, dense_output } = goal;
    const FAC1: f64 = 0.333;
    const FAC2: f64 = 6.0;
    let f0 = match fsal.take() {
        Some(f) => f,
        None => st.f_here(sys)?,
    };
    let tab = &DOP853;
    let mut h = st.first_size(sys, &f0, t_end - st.t, tab.order);
    let mut rejected_before = false;
    loop {
        let planned = h;
        let (size, last, h_min) = st.attempt_size(st.spread(h, land_at), land_at)?;
        h = size;
        let step = step(tab, sys, st.t, &st.y, &f0, h, &st.tol, dense_output);
        st.stats.rhs_evaluations += step.evaluations;
        let err = step.err;
        if err <= 1.0 {
            let fac = (crate::math::powf(err, 1.0 / 8.0) / SAFETY).clamp(1.0 / FAC2, 1.0 / FAC1);
            st.dense = step.dense.map(|k| DenseSegment { t0: st.t, h, y0: st.y, y1: step.y1, k, explicit: true });
            st.accept(h, h / fac, planned, last, rejected_before, land_at, step.y1);
            *fsal = Some(step.f1);
            return Ok(step.h_lambda);
        }
        h = st.rejected(err, h, h_min, |h| h / (crate::math::powf(err, 1.0 / 8.0) / SAFETY).min(1.0 / FAC1))?;
        rejected_before = true;
    }
}

#[cfg(test)]
impl<const N: usize> Stepper<N> for Dop853<N> {
    fn stepping(&self) -> &Stepping<N> {
        &self.stepping
    }

    fn stepping_mut(&mut self) -> &mut Stepping<N> {
        &mut self.stepping
    }

    fn step<S: OdeSystem<N>>(&mut self, sys: &S, goal: Goal, fsal: &mut Fsal<N>) -> Result<(), StepError> {
        accepted_step(&mut self.stepping, sys, goal, fsal).map(|_| ())
    }

    /// dop853.f's controller keeps no error history.
    fn forget_history(&mut self) {}
}
