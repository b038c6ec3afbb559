//! The Butcher tableau of DOP853: the explicit Runge-Kutta pair of order 8(5,3) of Dormand and
//! Prince, with its continuous extension of order 7.
//!
//! Source: E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I.
//! Nonstiff Problems*, 2nd ed., Springer 1993, Section II.10, and the authors' Fortran code
//! `dop853.f` (version of 2004), whose coefficient names `c_i`, `a_ij`, `b_i`, `bhh_i`, `er_i`
//! and `d_ij` are kept in the comments below (1-based there, 0-based in the arrays here).
//!
//! A step of size `h` from `(t, y)` evaluates the stages
//!
//! ```text
//!     k_i = f(t + c_i h, y + h sum_{j<i} a_ij k_j),      i = 0..12,
//!     y_new = y + h sum_i b_i k_i                         (order 8),
//! ```
//!
//! Stage 12 (`c = 1`, row `a_12j = b_j`) is `f(t + h, y_new)`: the first stage of the next step
//! (FSAL). Stages 13, 14, 15 are evaluated only when dense output is requested.
//!
//! The error estimate (module `dop853`) combines two embedded solutions:
//! - `ER`: the coefficients of `y_new - y_hat5` divided by `h`, where `y_hat5` is of order 5;
//! - `BHH`: a third-order solution using stages 0, 8 and 11.
//!
//! The continuous extension is (`s` in `[0, 1]`, `s1 = 1 - s`)
//!
//! ```text
//!     y(t + s h) = r0 + s (r1 + s1 (r2 + s (r3 + s1 (r4 + s (r5 + s1 (r6 + s r7))))))
//!     r0 = y, r1 = y_new - y, r2 = h k_0 - r1, r3 = r1 - h k_12 - r2,
//!     r_{4+q} = h sum_j D[q][j] k_j,   q = 0..3.
//! ```
//!
//! The tests below check `c_i = sum_j a_ij`, all 200 order conditions of order up to 8 for `b`,
//! order 5 for the fifth-order estimator, order 3 for the third-order one, and order 7 for the
//! continuous extension at several `s`, by enumerating rooted trees.

// The literals keep all the digits of `dop853.f`, so that they can be checked against it digit
// by digit; the compiler rounds them to the nearest `f64`.
#![allow(clippy::excessive_precision)]

/// Number of stages of one step (the FSAL stage excluded).
pub const STAGES: usize = 12;

/// Index of the FSAL stage `f(t + h, y_new)`.
pub const FSAL: usize = 12;

/// Number of stages including the three extra stages of the dense output.
pub const STAGES_DENSE: usize = 16;

/// Nodes `c_i` (`c1 .. c16` in `dop853.f`).
pub const C: [f64; STAGES_DENSE] = [
    0.0,
    0.526001519587677318785587544488e-1,
    0.789002279381515978178381316732e-1,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
    1.0,
    0.1,
    0.2,
    0.777777777777777777777777777778,
];

/// Weights `b_i` of the eighth-order solution (`b1, b6 .. b12`; the others vanish).
pub const B: [f64; STAGES] = [
    5.42937341165687622380535766363e-2,
    0.0,
    0.0,
    0.0,
    0.0,
    4.45031289275240888144113950566,
    1.89151789931450038304281599044,
    -5.8012039600105847814672114227,
    3.1116436695781989440891606237e-1,
    -1.52160949662516078556178806805e-1,
    2.01365400804030348374776537501e-1,
    4.47106157277725905176885569043e-2,
];

/// Weights of the third-order solution (`bhh1, bhh2, bhh3` of `dop853.f`, at stages 0, 8, 11).
pub const BHH: [f64; STAGES] = [
    0.244094488188976377952755905512,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.733846688281611857341361741547,
    0.0,
    0.0,
    0.220588235294117647058823529412e-1,
];

/// `b - b_hat5`: the fifth-order error estimator (`er1, er6 .. er12`).
pub const ER: [f64; STAGES] = [
    0.1312004499419488073250102996e-1,
    0.0,
    0.0,
    0.0,
    0.0,
    -0.1225156446376204440720569753e1,
    -0.4957589496572501915214079952,
    0.1664377182454986536961530415e1,
    -0.3503288487499736816886487290,
    0.3341791187130174790297318841,
    0.8192320648511571246570742613e-1,
    -0.2235530786388629525884427845e-1,
];

/// Coupling coefficients `a_ij` (row `i` is stage `i`; only `j < i` are non-zero). Row 12 is the
/// FSAL stage, whose coefficients are the weights `b`.
pub const A: [[f64; STAGES_DENSE]; STAGES_DENSE] = {
    let mut a = [[0.0; STAGES_DENSE]; STAGES_DENSE];
    // a21
    a[1][0] = 5.26001519587677318785587544488e-2;
    // a31, a32
    a[2][0] = 1.97250569845378994544595329183e-2;
    a[2][1] = 5.91751709536136983633785987549e-2;
    // a41, a43
    a[3][0] = 2.95875854768068491816892993775e-2;
    a[3][2] = 8.87627564304205475450678981324e-2;
    // a51, a53, a54
    a[4][0] = 2.41365134159266685502369798665e-1;
    a[4][2] = -8.84549479328286085344864962717e-1;
    a[4][3] = 9.24834003261792003115737966543e-1;
    // a61, a64, a65
    a[5][0] = 3.7037037037037037037037037037e-2;
    a[5][3] = 1.70828608729473871279604482173e-1;
    a[5][4] = 1.25467687566822425016691814123e-1;
    // a71, a74, a75, a76
    a[6][0] = 3.7109375e-2;
    a[6][3] = 1.70252211019544039314978060272e-1;
    a[6][4] = 6.02165389804559606850219397283e-2;
    a[6][5] = -1.7578125e-2;
    // a81, a84 .. a87
    a[7][0] = 3.70920001185047927108779319836e-2;
    a[7][3] = 1.70383925712239993810214054705e-1;
    a[7][4] = 1.07262030446373284651809199168e-1;
    a[7][5] = -1.53194377486244017527936158236e-2;
    a[7][6] = 8.27378916381402288758473766002e-3;
    // a91, a94 .. a98
    a[8][0] = 6.24110958716075717114429577812e-1;
    a[8][3] = -3.36089262944694129406857109825;
    a[8][4] = -8.68219346841726006818189891453e-1;
    a[8][5] = 2.75920996994467083049415600797e1;
    a[8][6] = 2.01540675504778934086186788979e1;
    a[8][7] = -4.34898841810699588477366255144e1;
    // a101, a104 .. a109
    a[9][0] = 4.77662536438264365890433908527e-1;
    a[9][3] = -2.48811461997166764192642586468;
    a[9][4] = -5.90290826836842996371446475743e-1;
    a[9][5] = 2.12300514481811942347288949897e1;
    a[9][6] = 1.52792336328824235832596922938e1;
    a[9][7] = -3.32882109689848629194453265587e1;
    a[9][8] = -2.03312017085086261358222928593e-2;
    // a111, a114 .. a1110
    a[10][0] = -9.3714243008598732571704021658e-1;
    a[10][3] = 5.18637242884406370830023853209;
    a[10][4] = 1.09143734899672957818500254654;
    a[10][5] = -8.14978701074692612513997267357;
    a[10][6] = -1.85200656599969598641566180701e1;
    a[10][7] = 2.27394870993505042818970056734e1;
    a[10][8] = 2.49360555267965238987089396762;
    a[10][9] = -3.0467644718982195003823669022;
    // a121, a124 .. a1211
    a[11][0] = 2.27331014751653820792359768449;
    a[11][3] = -1.05344954667372501984066689879e1;
    a[11][4] = -2.00087205822486249909675718444;
    a[11][5] = -1.79589318631187989172765950534e1;
    a[11][6] = 2.79488845294199600508499808837e1;
    a[11][7] = -2.85899827713502369474065508674;
    a[11][8] = -8.87285693353062954433549289258;
    a[11][9] = 1.23605671757943030647266201528e1;
    a[11][10] = 6.43392746015763530355970484046e-1;
    // FSAL stage: y_new.
    let mut j = 0;
    while j < STAGES {
        a[FSAL][j] = B[j];
        j += 1;
    }
    // a141, a147 .. a1413 (dense output)
    a[13][0] = 5.61675022830479523392909219681e-2;
    a[13][6] = 2.53500210216624811088794765333e-1;
    a[13][7] = -2.46239037470802489917441475441e-1;
    a[13][8] = -1.24191423263816360469010140626e-1;
    a[13][9] = 1.5329179827876569731206322685e-1;
    a[13][10] = 8.20105229563468988491666602057e-3;
    a[13][11] = 7.56789766054569976138603589584e-3;
    a[13][12] = -8.298e-3;
    // a151, a156 .. a158, a1511 .. a1514
    a[14][0] = 3.18346481635021405060768473261e-2;
    a[14][5] = 2.83009096723667755288322961402e-2;
    a[14][6] = 5.35419883074385676223797384372e-2;
    a[14][7] = -5.49237485713909884646569340306e-2;
    a[14][10] = -1.08347328697249322858509316994e-4;
    a[14][11] = 3.82571090835658412954920192323e-4;
    a[14][12] = -3.40465008687404560802977114492e-4;
    a[14][13] = 1.41312443674632500278074618366e-1;
    // a161, a166 .. a169, a1613 .. a1615
    a[15][0] = -4.28896301583791923408573538692e-1;
    a[15][5] = -4.69762141536116384314449447206;
    a[15][6] = 7.68342119606259904184240953878;
    a[15][7] = 4.06898981839711007970213554331;
    a[15][8] = 3.56727187455281109270669543021e-1;
    a[15][12] = -1.39902416515901462129418009734e-3;
    a[15][13] = 2.9475147891527723389556272149;
    a[15][14] = -9.15095847217987001081870187138;
    a
};

/// Dense-output coefficients `d4j, d5j, d6j, d7j` (rows), over all 16 stages.
pub const D: [[f64; STAGES_DENSE]; 4] = {
    let mut d = [[0.0; STAGES_DENSE]; 4];
    d[0][0] = -0.84289382761090128651353491142e1;
    d[0][5] = 0.56671495351937776962531783590;
    d[0][6] = -0.30689499459498916912797304727e1;
    d[0][7] = 0.23846676565120698287728149680e1;
    d[0][8] = 0.21170345824450282767155149946e1;
    d[0][9] = -0.87139158377797299206789907490;
    d[0][10] = 0.22404374302607882758541771650e1;
    d[0][11] = 0.63157877876946881815570249290;
    d[0][12] = -0.88990336451333310820698117400e-1;
    d[0][13] = 0.18148505520854727256656404962e2;
    d[0][14] = -0.91946323924783554000451984436e1;
    d[0][15] = -0.44360363875948939664310572000e1;

    d[1][0] = 0.10427508642579134603413151009e2;
    d[1][5] = 0.24228349177525818288430175319e3;
    d[1][6] = 0.16520045171727028198505394887e3;
    d[1][7] = -0.37454675472269020279518312152e3;
    d[1][8] = -0.22113666853125306036270938578e2;
    d[1][9] = 0.77334326684722638389603898808e1;
    d[1][10] = -0.30674084731089398182061213626e2;
    d[1][11] = -0.93321305264302278729567221706e1;
    d[1][12] = 0.15697238121770843886131091075e2;
    d[1][13] = -0.31139403219565177677282850411e2;
    d[1][14] = -0.93529243588444783865713862664e1;
    d[1][15] = 0.35816841486394083752465898540e2;

    d[2][0] = 0.19985053242002433820987653617e2;
    d[2][5] = -0.38703730874935176555105901742e3;
    d[2][6] = -0.18917813819516756882830838328e3;
    d[2][7] = 0.52780815920542364900561016686e3;
    d[2][8] = -0.11573902539959630126141871134e2;
    d[2][9] = 0.68812326946963000169666922661e1;
    d[2][10] = -0.10006050966910838403183860980e1;
    d[2][11] = 0.77771377980534432092869265740;
    d[2][12] = -0.27782057523535084065932004339e1;
    d[2][13] = -0.60196695231264120758267380846e2;
    d[2][14] = 0.84320405506677161018159903784e2;
    d[2][15] = 0.11992291136182789328035130030e2;

    d[3][0] = -0.25693933462703749003312586129e2;
    d[3][5] = -0.15418974869023643374053993627e3;
    d[3][6] = -0.23152937917604549567536039109e3;
    d[3][7] = 0.35763911791061412378285349910e3;
    d[3][8] = 0.93405324183624310003907691704e2;
    d[3][9] = -0.37458323136451633156875139351e2;
    d[3][10] = 0.10409964950896230045147246184e3;
    d[3][11] = 0.29840293426660503123344363579e2;
    d[3][12] = -0.43533456590011143754432175058e2;
    d[3][13] = 0.96324553959188282948394950600e2;
    d[3][14] = -0.39177261675615439165231486172e2;
    d[3][15] = -0.14972683625798562581422125276e3;
    d
};

#[cfg(test)]
mod tests {
    use super::*;

    /// A rooted tree: its order and the indices (into the enumeration) of its children.
    struct Tree {
        order: usize,
        children: Vec<usize>,
    }

    /// All rooted trees of order `1..=max`, each listed once: a tree is a multiset of subtrees,
    /// enumerated with non-decreasing child indices.
    fn rooted_trees(max: usize) -> Vec<Tree> {
        fn extend(trees: &[Tree], start: usize, remaining: usize, current: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
            if remaining == 0 {
                out.push(current.clone());
                return;
            }
            for (idx, tree) in trees.iter().enumerate().skip(start) {
                if tree.order <= remaining {
                    current.push(idx);
                    extend(trees, idx, remaining - tree.order, current, out);
                    current.pop();
                }
            }
        }
        let mut trees: Vec<Tree> = vec![];
        for order in 1..=max {
            let mut found = vec![];
            extend(&trees, 0, order - 1, &mut vec![], &mut found);
            trees.extend(found.into_iter().map(|children| Tree { order, children }));
        }
        trees
    }

    /// Per-stage elementary differentials' weights `u_i(t) = prod_children (A u(child))_i`,
    /// and the density `gamma(t)`, for a tableau with `s` stages.
    fn stage_weights(trees: &[Tree], a: &[[f64; STAGES_DENSE]; STAGES_DENSE], s: usize) -> Vec<Vec<f64>> {
        let mut u: Vec<Vec<f64>> = vec![];
        for tree in trees {
            let mut w = vec![1.0; s];
            for &child in &tree.children {
                for (i, wi) in w.iter_mut().enumerate() {
                    let au: f64 = (0..s).map(|j| a[i][j] * u[child][j]).sum();
                    *wi *= au;
                }
            }
            u.push(w);
        }
        u
    }

    fn gammas(trees: &[Tree]) -> Vec<f64> {
        let mut g: Vec<f64> = vec![];
        for tree in trees {
            let prod: f64 = tree.children.iter().map(|&c| g[c]).product();
            g.push(tree.order as f64 * prod);
        }
        g
    }

    #[test]
    fn tree_counts_are_the_known_ones() {
        let trees = rooted_trees(8);
        let counts: Vec<usize> = (1..=8).map(|p| trees.iter().filter(|t| t.order == p).count()).collect();
        assert_eq!(counts, [1, 1, 2, 4, 9, 20, 48, 115]);
    }

    #[test]
    fn nodes_are_row_sums() {
        for (i, row) in A.iter().enumerate() {
            let sum: f64 = row.iter().sum();
            assert!((sum - C[i]).abs() < 1e-14, "row {i}: sum {sum} vs c {}", C[i]);
            // Explicit: nothing on or above the diagonal.
            assert!(row[i..].iter().all(|&a| a == 0.0), "row {i} is not strictly lower");
        }
    }

    #[test]
    fn eighth_order_weights_satisfy_all_order_conditions_up_to_eight() {
        let trees = rooted_trees(8);
        let u = stage_weights(&trees, &A, STAGES);
        let g = gammas(&trees);
        for (t, tree) in trees.iter().enumerate() {
            let phi: f64 = (0..STAGES).map(|i| B[i] * u[t][i]).sum();
            let want = 1.0 / g[t];
            // The coefficients are given to ~30 digits; sums of products of O(10..100)
            // coefficients lose a few digits in f64.
            assert!(
                (phi - want).abs() < 1e-12,
                "tree {t} of order {}: {phi} vs {want}",
                tree.order
            );
        }
    }

    #[test]
    fn eighth_order_weights_fail_some_ninth_order_condition() {
        // Sanity check of the test itself: the method is of order 8, not 9.
        let trees = rooted_trees(9);
        let u = stage_weights(&trees, &A, STAGES);
        let g = gammas(&trees);
        let worst = trees
            .iter()
            .enumerate()
            .filter(|(_, tree)| tree.order == 9)
            .map(|(t, _)| ((0..STAGES).map(|i| B[i] * u[t][i]).sum::<f64>() * g[t] - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(worst > 1e-6, "worst ninth-order defect {worst}");
    }

    #[test]
    fn fifth_order_estimator_annihilates_trees_up_to_five() {
        let trees = rooted_trees(5);
        let u = stage_weights(&trees, &A, STAGES);
        for (t, _) in trees.iter().enumerate() {
            let phi: f64 = (0..STAGES).map(|i| ER[i] * u[t][i]).sum();
            assert!(phi.abs() < 1e-12, "tree {t}: {phi}");
        }
    }

    #[test]
    fn third_order_solution_has_order_three() {
        let trees = rooted_trees(3);
        let u = stage_weights(&trees, &A, STAGES);
        let g = gammas(&trees);
        for (t, _) in trees.iter().enumerate() {
            let phi: f64 = (0..STAGES).map(|i| BHH[i] * u[t][i]).sum();
            assert!((phi - 1.0 / g[t]).abs() < 1e-12, "tree {t}: {phi}");
        }
    }

    #[test]
    fn continuous_extension_has_order_seven() {
        let trees = rooted_trees(7);
        let u = stage_weights(&trees, &A, STAGES_DENSE);
        let g = gammas(&trees);
        for &s in &[0.1, 0.25, 0.5, 0.7, 0.93] {
            let w = super::super::dense::weights(s);
            for (t, tree) in trees.iter().enumerate() {
                let phi: f64 = (0..STAGES_DENSE).map(|i| w[i] * u[t][i]).sum();
                let want = s.powi(tree.order as i32) / g[t];
                assert!(
                    (phi - want).abs() < 1e-11,
                    "s = {s}, tree {t} of order {}: {phi} vs {want}",
                    tree.order
                );
            }
        }
    }
}
