//! Rosenbrock coefficient tables, as data.
//!
//! All tables are in Hairer and Wanner's transformed form (Solving ODE II, section IV.7, and
//! their code RODAS): with `W = I/(h gamma) - J`, stage i solves
//! ```text
//! W U_i = f(t + c_i h, y0 + sum_{j<i} A_ij U_j) + sum_{j<i} (C_ij / h) U_j + d_i h df/dt
//! ```
//! The methods are stiffly accurate: the last row of A reproduces the solution without the last
//! stage, so `y1 = y0 + sum_j A_sj U_j + U_s` and `U_s` is the embedded error estimate.
//! Dense output: `k_r = sum_j H_rj U_j` and
//! `y(t0 + theta h) = (1-theta) y0 + theta (y1 + (1-theta) (k_1 + theta (k_2 + theta k_3)))`.
//!
//! Source of the numbers: SciML OrdinaryDiffEq.jl, `lib/OrdinaryDiffEqRosenbrock/src/
//! rosenbrock_tableaus.jl` (Rodas4Tableau, Rodas4PTableau, Rodas5PTableau), which takes Rodas4
//! and Rodas4P from Hairer and Wanner's RODAS and Rodas5P from Steinebach, "Construction of
//! Rosenbrock-Wanner method Rodas5P and numerical benchmarks within the Julia Differential
//! Equations package", BIT Numerical Mathematics 63 (2023). The tests in `solver::tests` check
//! the observed convergence order of each table.

// The digits are kept exactly as published, trailing zeros included.
#![allow(clippy::excessive_precision)]

/// Largest number of stages of any table here.
pub const MAX_STAGES: usize = 8;
/// Largest number of dense-output rows.
pub const MAX_DENSE: usize = 3;

#[derive(Debug, PartialEq)]
pub struct Tableau {
    pub name: &'static str,
    /// Classical order of the solution.
    pub order: u32,
    /// Order of the embedded solution (the error estimate is O(h^(embedded_order + 1))).
    pub embedded_order: u32,
    /// Order of the dense output (its local error inside a step is O(h^(dense_order + 1))):
    /// 3 for Hairer and Wanner's RODAS and RODASP, 4 for Rodas5P (Steinebach 2023).
    pub dense_order: u32,
    pub stages: usize,
    pub gamma: f64,
    pub a: [[f64; MAX_STAGES]; MAX_STAGES],
    pub c_mat: [[f64; MAX_STAGES]; MAX_STAGES],
    /// Stage times c_i.
    pub c: [f64; MAX_STAGES],
    /// Coefficients d_i of the time derivative df/dt.
    pub d: [f64; MAX_STAGES],
    pub dense_rows: usize,
    pub h: [[f64; MAX_STAGES]; MAX_DENSE],
}

const Z: [f64; MAX_STAGES] = [0.0; MAX_STAGES];

/// A row of a table: the given leading entries, the rest zero.
const fn pad<const K: usize>(entries: [f64; K]) -> [f64; MAX_STAGES] {
    let mut row = Z;
    let mut i = 0;
    while i < K {
        row[i] = entries[i];
        i += 1;
    }
    row
}

/// Hairer & Wanner's RODAS (order 4(3), 6 stages, dense output of order 3).
pub static RODAS4: Tableau = Tableau {
    name: "Rodas4",
    order: 4,
    embedded_order: 3,
    dense_order: 3,
    stages: 6,
    gamma: 0.25,
    a: [
        Z,
        pad([1.544]),
        pad([0.9466785280815826, 0.2557011698983284]),
        pad([3.314825187068521, 2.896124015972201, 0.9986419139977817]),
        pad([1.221224509226641, 6.019134481288629, 12.53708332932087, -0.6878860361058950]),
        pad([1.221224509226641, 6.019134481288629, 12.53708332932087, -0.6878860361058950, 1.0]),
        Z,
        Z,
    ],
    c_mat: [
        Z,
        pad([-5.6688]),
        pad([-2.430093356833875, -0.2063599157091915]),
        pad([-0.1073529058151375, -9.594562251023355, -20.47028614809616]),
        pad([7.496443313967647, -10.24680431464352, -33.99990352819905, 11.70890893206160]),
        pad([8.083246795921522, -7.981132988064893, -31.52159432874371, 16.31930543123136, -6.058818238834054]),
        Z,
        Z,
    ],
    c: pad([0.0, 0.386, 0.21, 0.63, 1.0, 1.0]),
    d: pad([0.25, -0.1043, 0.1035, -0.0362]),
    dense_rows: 2,
    h: [
        pad([10.12623508344586, -7.487995877610167, -34.80091861555747, -7.992771707568823, 1.025137723295662]),
        pad([-0.6762803392801253, 6.087714651680015, 16.43084320892478, 24.76722511418386, -6.594389125716872]),
        Z,
    ],
};

/// Hairer & Wanner's RODASP: Rodas4 coefficients chosen for order 4 also on linear parabolic
/// problems (Steinebach 1995).
pub static RODAS4P: Tableau = Tableau {
    name: "Rodas4P",
    order: 4,
    embedded_order: 3,
    dense_order: 3,
    stages: 6,
    gamma: 0.25,
    a: [
        Z,
        pad([3.0]),
        pad([1.831036793486759, 0.4955183967433795]),
        pad([2.304376582692669, -0.05249275245743001, -1.176798761832782]),
        pad([-7.170454962423024, -4.741636671481785, -16.31002631330971, -1.062004044111401]),
        pad([-7.170454962423024, -4.741636671481785, -16.31002631330971, -1.062004044111401, 1.0]),
        Z,
        Z,
    ],
    c_mat: [
        Z,
        pad([-12.0]),
        pad([-8.791795173947035, -2.207865586973518]),
        pad([10.81793056857153, 6.780270611428266, 19.53485944642410]),
        pad([34.19095006749676, 15.49671153725963, 54.74760875964130, 14.16005392148534]),
        pad([34.62605830930532, 15.30084976114473, 56.99955578662667, 18.40807009793095, -5.714285714285717]),
        Z,
        Z,
    ],
    c: pad([0.0, 0.75, 0.21, 0.63, 1.0, 1.0]),
    d: pad([0.25, -0.5, -0.023504, -0.0362]),
    dense_rows: 2,
    h: [
        pad([25.09876703708589, 11.62013104361867, 28.49148307714626, -5.664021568594133]),
        pad([1.638054557396973, -0.7373619806678748, 8.477918219238990, 15.99253148779520, -1.882352941176471]),
        Z,
    ],
};

/// Steinebach's Rodas5P (order 5(4), 8 stages, dense output of order 4).
pub static RODAS5P: Tableau = Tableau {
    name: "Rodas5P",
    order: 5,
    embedded_order: 4,
    dense_order: 4,
    stages: 8,
    gamma: 0.21193756319429014,
    a: [
        Z,
        pad([3.0]),
        pad([2.849394379747939, 0.45842242204463923]),
        pad([-6.954028509809101, 2.489845061869568, -10.358996098473584]),
        pad([2.8029986275628964, 0.5072464736228206, -0.3988312541770524, -0.04721187230404641]),
        pad([-7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256, 0.030198172008377946]),
        pad([
            -7.502846399306121,
            2.561846144803919,
            -11.627539656261098,
            -0.18268767659942256,
            0.030198172008377946,
            1.0,
        ]),
        pad([
            -7.502846399306121,
            2.561846144803919,
            -11.627539656261098,
            -0.18268767659942256,
            0.030198172008377946,
            1.0,
            1.0,
        ]),
    ],
    c_mat: [
        Z,
        pad([-14.155112264123755]),
        pad([-17.97296035885952, -2.859693295451294]),
        pad([147.12150275711716, -1.41221402718213, 71.68940251302358]),
        pad([165.43517024871676, -0.4592823456491126, 42.90938336958603, -5.961986721573306]),
        pad([24.854864614690072, -3.0009227002832186, 47.4931110020768, 5.5814197821558125, -0.6610691825249471]),
        pad([
            30.91273214028599,
            -3.1208243349937974,
            77.79954646070892,
            34.28646028294783,
            -19.097331116725623,
            -28.087943162872662,
        ]),
        pad([
            37.80277123390563,
            -3.2571969029072276,
            112.26918849496327,
            66.9347231244047,
            -40.06618937091002,
            -54.66780262877968,
            -9.48861652309627,
        ]),
    ],
    c: pad([0.0, 0.6358126895828704, 0.4095798393397535, 0.9769306725060716, 0.4288403609558664, 1.0, 1.0, 1.0]),
    d: pad([0.21193756319429014, -0.42387512638858027, -0.3384627126235924, 1.8046452872882734, 2.325825639765069]),
    dense_rows: 3,
    h: [
        pad([
            25.948786856663858,
            -2.5579724845846235,
            10.433815404888879,
            -2.3679251022685204,
            0.524948541321073,
            1.1241088310450404,
            0.4272876194431874,
            -0.17202221070155493,
        ]),
        pad([
            -9.91568850695171,
            -0.9689944594115154,
            3.0438037242978453,
            -24.495224566215796,
            20.176138334709044,
            15.98066361424651,
            -6.789040303419874,
            -6.710236069923372,
        ]),
        pad([
            11.419903575922262,
            2.8879645146136994,
            72.92137995996029,
            80.12511834622643,
            -52.072871366152654,
            -59.78993625266729,
            -0.15582684282751913,
            4.883087185713722,
        ]),
    ],
};

/// Every table, in the order of the `solver_method` parameter (0, 1, 2).
pub static ALL: [&Tableau; 3] = [&RODAS5P, &RODAS4, &RODAS4P];

/// The step assumes stiffly accurate tables (the module docs: `y1` is the last stage's input
/// plus `U_s`, and `U_s` the error estimate). Such tables in the transformed form evaluate their
/// last two stages at the end of the step with no df/dt term: c_s = c_(s-1) = 1 and
/// d_s = d_(s-1) = 0 (Hairer and Wanner, Solving ODE II, section VI.4, RODAS). Checked for every
/// table when the crate is compiled.
const fn is_stiffly_accurate(t: &Tableau) -> bool {
    let s = t.stages;
    s >= 2 && s <= MAX_STAGES && t.c[s - 1] == 1.0 && t.c[s - 2] == 1.0 && t.d[s - 1] == 0.0 && t.d[s - 2] == 0.0
}

const _: () = assert!(is_stiffly_accurate(&RODAS4), "Rodas4 is not stiffly accurate");
const _: () = assert!(is_stiffly_accurate(&RODAS4P), "Rodas4P is not stiffly accurate");
const _: () = assert!(is_stiffly_accurate(&RODAS5P), "Rodas5P is not stiffly accurate");
