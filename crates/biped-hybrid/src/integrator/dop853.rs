//! Dormand–Prince 8(5,3), `DOP853`: its tableau, error estimate and continuous extension.

use super::norm::{all_finite, dop853_error_norm};
use super::options::{IntegratorOptions, Method};
use super::results::{DenseStep, Stats};
use super::scheme::{DenseCoeffs, Scheme, Trial, hermite};

use nalgebra::SVector;

// ---------------------------------------------------------------------------------------------
// Dormand–Prince 8(5,3) coefficients, transcribed from E. Hairer's `dop853.f` (version of
// April 25, 1996, with the corrections of March 4, 2002; HNW I §II.10). Stages are numbered
// 1..=16 as in the paper: 1..=12 form the 8th-order step, 13 is f at the new point (the first
// stage of the next step), 14..=16 serve only the dense output. Zero entries are omitted.
// ---------------------------------------------------------------------------------------------

#[allow(clippy::excessive_precision)]
pub(crate) mod coeffs {
    pub(crate) const C2: f64 = 0.526001519587677318785587544488e-01;
    pub(crate) const C3: f64 = 0.789002279381515978178381316732e-01;
    pub(crate) const C4: f64 = 0.118350341907227396726757197510e+00;
    pub(crate) const C5: f64 = 0.281649658092772603273242802490e+00;
    pub(crate) const C6: f64 = 0.333333333333333333333333333333e+00;
    pub(crate) const C7: f64 = 0.25e+00;
    pub(crate) const C8: f64 = 0.307692307692307692307692307692e+00;
    pub(crate) const C9: f64 = 0.651282051282051282051282051282e+00;
    pub(crate) const C10: f64 = 0.6e+00;
    pub(crate) const C11: f64 = 0.857142857142857142857142857142e+00;
    pub(crate) const C14: f64 = 0.1e+00;
    pub(crate) const C15: f64 = 0.2e+00;
    pub(crate) const C16: f64 = 0.777777777777777777777777777778e+00;

    // 8th-order weights (b2 = … = b5 = 0).
    pub(crate) const B1: f64 = 5.42937341165687622380535766363e-2;
    pub(crate) const B6: f64 = 4.45031289275240888144113950566e0;
    pub(crate) const B7: f64 = 1.89151789931450038304281599044e0;
    pub(crate) const B8: f64 = -5.8012039600105847814672114227e0;
    pub(crate) const B9: f64 = 3.1116436695781989440891606237e-1;
    pub(crate) const B10: f64 = -1.52160949662516078556178806805e-1;
    pub(crate) const B11: f64 = 2.01365400804030348374776537501e-1;
    pub(crate) const B12: f64 = 4.47106157277725905176885569043e-2;

    // 3rd-order embedded weights on stages 1, 9 and 12 (`bhh1..3`).
    pub(crate) const BHH1: f64 = 0.244094488188976377952755905512e+00;
    pub(crate) const BHH2: f64 = 0.733846688281611857341361741547e+00;
    pub(crate) const BHH3: f64 = 0.220588235294117647058823529412e-01;

    // Weights of the 5th-order error estimate (`er1..er12`; er2 = … = er5 = 0).
    pub(crate) const ER1: f64 = 0.1312004499419488073250102996e-01;
    pub(crate) const ER6: f64 = -0.1225156446376204440720569753e+01;
    pub(crate) const ER7: f64 = -0.4957589496572501915214079952e+00;
    pub(crate) const ER8: f64 = 0.1664377182454986536961530415e+01;
    pub(crate) const ER9: f64 = -0.3503288487499736816886487290e+00;
    pub(crate) const ER10: f64 = 0.3341791187130174790297318841e+00;
    pub(crate) const ER11: f64 = 0.8192320648511571246570742613e-01;
    pub(crate) const ER12: f64 = -0.2235530786388629525884427845e-01;

    pub(crate) const A21: f64 = 5.26001519587677318785587544488e-2;
    pub(crate) const A31: f64 = 1.97250569845378994544595329183e-2;
    pub(crate) const A32: f64 = 5.91751709536136983633785987549e-2;
    pub(crate) const A41: f64 = 2.95875854768068491816892993775e-2;
    pub(crate) const A43: f64 = 8.87627564304205475450678981324e-2;
    pub(crate) const A51: f64 = 2.41365134159266685502369798665e-1;
    pub(crate) const A53: f64 = -8.84549479328286085344864962717e-1;
    pub(crate) const A54: f64 = 9.24834003261792003115737966543e-1;
    pub(crate) const A61: f64 = 3.7037037037037037037037037037e-2;
    pub(crate) const A64: f64 = 1.70828608729473871279604482173e-1;
    pub(crate) const A65: f64 = 1.25467687566822425016691814123e-1;
    pub(crate) const A71: f64 = 3.7109375e-2;
    pub(crate) const A74: f64 = 1.70252211019544039314978060272e-1;
    pub(crate) const A75: f64 = 6.02165389804559606850219397283e-2;
    pub(crate) const A76: f64 = -1.7578125e-2;
    pub(crate) const A81: f64 = 3.70920001185047927108779319836e-2;
    pub(crate) const A84: f64 = 1.70383925712239993810214054705e-1;
    pub(crate) const A85: f64 = 1.07262030446373284651809199168e-1;
    pub(crate) const A86: f64 = -1.53194377486244017527936158236e-2;
    pub(crate) const A87: f64 = 8.27378916381402288758473766002e-3;
    pub(crate) const A91: f64 = 6.24110958716075717114429577812e-1;
    pub(crate) const A94: f64 = -3.36089262944694129406857109825e0;
    pub(crate) const A95: f64 = -8.68219346841726006818189891453e-1;
    pub(crate) const A96: f64 = 2.75920996994467083049415600797e1;
    pub(crate) const A97: f64 = 2.01540675504778934086186788979e1;
    pub(crate) const A98: f64 = -4.34898841810699588477366255144e1;
    pub(crate) const A101: f64 = 4.77662536438264365890433908527e-1;
    pub(crate) const A104: f64 = -2.48811461997166764192642586468e0;
    pub(crate) const A105: f64 = -5.90290826836842996371446475743e-1;
    pub(crate) const A106: f64 = 2.12300514481811942347288949897e1;
    pub(crate) const A107: f64 = 1.52792336328824235832596922938e1;
    pub(crate) const A108: f64 = -3.32882109689848629194453265587e1;
    pub(crate) const A109: f64 = -2.03312017085086261358222928593e-2;
    pub(crate) const A111: f64 = -9.3714243008598732571704021658e-1;
    pub(crate) const A114: f64 = 5.18637242884406370830023853209e0;
    pub(crate) const A115: f64 = 1.09143734899672957818500254654e0;
    pub(crate) const A116: f64 = -8.14978701074692612513997267357e0;
    pub(crate) const A117: f64 = -1.85200656599969598641566180701e1;
    pub(crate) const A118: f64 = 2.27394870993505042818970056734e1;
    pub(crate) const A119: f64 = 2.49360555267965238987089396762e0;
    pub(crate) const A1110: f64 = -3.0467644718982195003823669022e0;
    pub(crate) const A121: f64 = 2.27331014751653820792359768449e0;
    pub(crate) const A124: f64 = -1.05344954667372501984066689879e1;
    pub(crate) const A125: f64 = -2.00087205822486249909675718444e0;
    pub(crate) const A126: f64 = -1.79589318631187989172765950534e1;
    pub(crate) const A127: f64 = 2.79488845294199600508499808837e1;
    pub(crate) const A128: f64 = -2.85899827713502369474065508674e0;
    pub(crate) const A129: f64 = -8.87285693353062954433549289258e0;
    pub(crate) const A1210: f64 = 1.23605671757943030647266201528e1;
    pub(crate) const A1211: f64 = 6.43392746015763530355970484046e-1;

    // Dense-output stages 14..=16.
    pub(crate) const A141: f64 = 5.61675022830479523392909219681e-2;
    pub(crate) const A147: f64 = 2.53500210216624811088794765333e-1;
    pub(crate) const A148: f64 = -2.46239037470802489917441475441e-1;
    pub(crate) const A149: f64 = -1.24191423263816360469010140626e-1;
    pub(crate) const A1410: f64 = 1.5329179827876569731206322685e-1;
    pub(crate) const A1411: f64 = 8.20105229563468988491666602057e-3;
    pub(crate) const A1412: f64 = 7.56789766054569976138603589584e-3;
    pub(crate) const A1413: f64 = -8.298e-3;
    pub(crate) const A151: f64 = 3.18346481635021405060768473261e-2;
    pub(crate) const A156: f64 = 2.83009096723667755288322961402e-2;
    pub(crate) const A157: f64 = 5.35419883074385676223797384372e-2;
    pub(crate) const A158: f64 = -5.49237485713909884646569340306e-2;
    pub(crate) const A1511: f64 = -1.08347328697249322858509316994e-4;
    pub(crate) const A1512: f64 = 3.82571090835658412954920192323e-4;
    pub(crate) const A1513: f64 = -3.40465008687404560802977114492e-4;
    pub(crate) const A1514: f64 = 1.41312443674632500278074618366e-1;
    pub(crate) const A161: f64 = -4.28896301583791923408573538692e-1;
    pub(crate) const A166: f64 = -4.69762141536116384314449447206e0;
    pub(crate) const A167: f64 = 7.68342119606259904184240953878e0;
    pub(crate) const A168: f64 = 4.06898981839711007970213554331e0;
    pub(crate) const A169: f64 = 3.56727187455281109270669543021e-1;
    pub(crate) const A1613: f64 = -1.39902416515901462129418009734e-3;
    pub(crate) const A1614: f64 = 2.9475147891527723389556272149e0;
    pub(crate) const A1615: f64 = -9.15095847217987001081870187138e0;

    // Dense output: rows d4, d5, d6, d7 of `dop853.f` (stages 1, 6..=16).
    pub(crate) const D41: f64 = -0.84289382761090128651353491142e+01;
    pub(crate) const D46: f64 = 0.56671495351937776962531783590e+00;
    pub(crate) const D47: f64 = -0.30689499459498916912797304727e+01;
    pub(crate) const D48: f64 = 0.23846676565120698287728149680e+01;
    pub(crate) const D49: f64 = 0.21170345824450282767155149946e+01;
    pub(crate) const D410: f64 = -0.87139158377797299206789907490e+00;
    pub(crate) const D411: f64 = 0.22404374302607882758541771650e+01;
    pub(crate) const D412: f64 = 0.63157877876946881815570249290e+00;
    pub(crate) const D413: f64 = -0.88990336451333310820698117400e-01;
    pub(crate) const D414: f64 = 0.18148505520854727256656404962e+02;
    pub(crate) const D415: f64 = -0.91946323924783554000451984436e+01;
    pub(crate) const D416: f64 = -0.44360363875948939664310572000e+01;

    pub(crate) const D51: f64 = 0.10427508642579134603413151009e+02;
    pub(crate) const D56: f64 = 0.24228349177525818288430175319e+03;
    pub(crate) const D57: f64 = 0.16520045171727028198505394887e+03;
    pub(crate) const D58: f64 = -0.37454675472269020279518312152e+03;
    pub(crate) const D59: f64 = -0.22113666853125306036270938578e+02;
    pub(crate) const D510: f64 = 0.77334326684722638389603898808e+01;
    pub(crate) const D511: f64 = -0.30674084731089398182061213626e+02;
    pub(crate) const D512: f64 = -0.93321305264302278729567221706e+01;
    pub(crate) const D513: f64 = 0.15697238121770843886131091075e+02;
    pub(crate) const D514: f64 = -0.31139403219565177677282850411e+02;
    pub(crate) const D515: f64 = -0.93529243588444783865713862664e+01;
    pub(crate) const D516: f64 = 0.35816841486394083752465898540e+02;

    pub(crate) const D61: f64 = 0.19985053242002433820987653617e+02;
    pub(crate) const D66: f64 = -0.38703730874935176555105901742e+03;
    pub(crate) const D67: f64 = -0.18917813819516756882830838328e+03;
    pub(crate) const D68: f64 = 0.52780815920542364900561016686e+03;
    pub(crate) const D69: f64 = -0.11573902539959630126141871134e+02;
    pub(crate) const D610: f64 = 0.68812326946963000169666922661e+01;
    pub(crate) const D611: f64 = -0.10006050966910838403183860980e+01;
    pub(crate) const D612: f64 = 0.77771377980534432092869265740e+00;
    pub(crate) const D613: f64 = -0.27782057523535084065932004339e+01;
    pub(crate) const D614: f64 = -0.60196695231264120758267380846e+02;
    pub(crate) const D615: f64 = 0.84320405506677161018159903784e+02;
    pub(crate) const D616: f64 = 0.11992291136182789328035130030e+02;

    pub(crate) const D71: f64 = -0.25693933462703749003312586129e+02;
    pub(crate) const D76: f64 = -0.15418974869023643374053993627e+03;
    pub(crate) const D77: f64 = -0.23152937917604549567536039109e+03;
    pub(crate) const D78: f64 = 0.35763911791061412378285349910e+03;
    pub(crate) const D79: f64 = 0.93405324183624310003907691704e+02;
    pub(crate) const D710: f64 = -0.37458323136451633156875139351e+02;
    pub(crate) const D711: f64 = 0.10409964950896230045147246184e+03;
    pub(crate) const D712: f64 = 0.29840293426660503123344363579e+02;
    pub(crate) const D713: f64 = -0.43533456590011143754432175058e+02;
    pub(crate) const D714: f64 = 0.96324553959188282948394950600e+02;
    pub(crate) const D715: f64 = -0.39177261675615439165231486172e+02;
    pub(crate) const D716: f64 = -0.14972683625798562581422125276e+03;
}

/// Dormand–Prince 8(5,3), `DOP853`.
pub(crate) struct Dop853;

impl<const D: usize> Scheme<D> for Dop853 {
    const METHOD: Method = Method::DormandPrince853;
    const EXPONENT: (f64, f64) = (1.0 / 8.0, 0.2);
    /// `k6…k12` (`k2…k5` have zero weight in the solution, the error and the dense output).
    type Stages = [SVector<f64, D>; 7];

    #[inline(always)]
    fn eval(dense: &DenseStep<D>, t: f64) -> SVector<f64, D> {
        dense.eval_dop853(t)
    }

    #[inline(always)]
    fn trial<Er>(
        rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        stats: &mut Stats,
        t: f64,
        t_new: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        o: &IntegratorOptions,
    ) -> Result<Trial<D, Self::Stages>, Er> {
        use coeffs::*;
        let k2 = rhs(stats, t + C2 * h, &(x + k1 * (A21 * h)))?;
        let k3 = rhs(stats, t + C3 * h, &(x + (k1 * A31 + k2 * A32) * h))?;
        let k4 = rhs(stats, t + C4 * h, &(x + (k1 * A41 + k3 * A43) * h))?;
        let k5 = rhs(
            stats,
            t + C5 * h,
            &(x + (k1 * A51 + k3 * A53 + k4 * A54) * h),
        )?;
        let k6 = rhs(
            stats,
            t + C6 * h,
            &(x + (k1 * A61 + k4 * A64 + k5 * A65) * h),
        )?;
        let k7 = rhs(
            stats,
            t + C7 * h,
            &(x + (k1 * A71 + k4 * A74 + k5 * A75 + k6 * A76) * h),
        )?;
        let k8 = rhs(
            stats,
            t + C8 * h,
            &(x + (k1 * A81 + k4 * A84 + k5 * A85 + k6 * A86 + k7 * A87) * h),
        )?;
        let k9 = rhs(
            stats,
            t + C9 * h,
            &(x + (k1 * A91 + k4 * A94 + k5 * A95 + k6 * A96 + k7 * A97 + k8 * A98) * h),
        )?;
        let k10 = rhs(
            stats,
            t + C10 * h,
            &(x + (k1 * A101
                + k4 * A104
                + k5 * A105
                + k6 * A106
                + k7 * A107
                + k8 * A108
                + k9 * A109)
                * h),
        )?;
        let k11 = rhs(
            stats,
            t + C11 * h,
            &(x + (k1 * A111
                + k4 * A114
                + k5 * A115
                + k6 * A116
                + k7 * A117
                + k8 * A118
                + k9 * A119
                + k10 * A1110)
                * h),
        )?;
        let k12 = rhs(
            stats,
            t_new,
            &(x + (k1 * A121
                + k4 * A124
                + k5 * A125
                + k6 * A126
                + k7 * A127
                + k8 * A128
                + k9 * A129
                + k10 * A1210
                + k11 * A1211)
                * h),
        )?;
        let bk =
            k1 * B1 + k6 * B6 + k7 * B7 + k8 * B8 + k9 * B9 + k10 * B10 + k11 * B11 + k12 * B12;
        let x_new = x + bk * h;
        let mut finite = all_finite(&x_new);
        let mut err = 0.0;
        if !o.fixed_step {
            // Embedded estimates of `dop853.f` (without the factor h, applied in the norm).
            let e5 = k1 * ER1
                + k6 * ER6
                + k7 * ER7
                + k8 * ER8
                + k9 * ER9
                + k10 * ER10
                + k11 * ER11
                + k12 * ER12;
            let e3 = bk - k1 * BHH1 - k9 * BHH2 - k12 * BHH3;
            if finite && all_finite(&e5) && all_finite(&e3) {
                err = dop853_error_norm(&e5, &e3, h, x, &x_new, o.atol, o.rtol);
            } else {
                finite = false;
            }
        }
        Ok(Trial {
            x_new,
            err,
            finite,
            k: [k6, k7, k8, k9, k10, k11, k12],
        })
    }

    const DENSE_NEEDS_STAGES: bool = true;

    #[inline(always)]
    fn complete_end<Er>(
        rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        stats: &mut Stats,
        t_new: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        trial: &Trial<D, Self::Stages>,
    ) -> Result<Option<(SVector<f64, D>, DenseCoeffs<D>)>, Er> {
        let x_new = &trial.x_new;
        // Stage 13: f at the new point, the first stage of the next step.
        let k13 = rhs(stats, t_new, x_new)?;
        if !all_finite(&k13) {
            return Ok(None);
        }
        Ok(Some((k13, hermite(x, x_new, k1, &k13, h))))
    }

    #[inline(always)]
    fn complete_dense<Er>(
        rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        stats: &mut Stats,
        t: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        trial: &Trial<D, Self::Stages>,
        k13: &SVector<f64, D>,
        r: &mut DenseCoeffs<D>,
    ) -> Result<bool, Er> {
        use coeffs::*;
        let [k6, k7, k8, k9, k10, k11, k12] = &trial.k;
        // The three extra stages of the 7th-order continuous extension.
        let k14 = rhs(
            stats,
            t + C14 * h,
            &(x + (k1 * A141
                + k7 * A147
                + k8 * A148
                + k9 * A149
                + k10 * A1410
                + k11 * A1411
                + k12 * A1412
                + k13 * A1413)
                * h),
        )?;
        let k15 = rhs(
            stats,
            t + C15 * h,
            &(x + (k1 * A151
                + k6 * A156
                + k7 * A157
                + k8 * A158
                + k11 * A1511
                + k12 * A1512
                + k13 * A1513
                + k14 * A1514)
                * h),
        )?;
        let k16 = rhs(
            stats,
            t + C16 * h,
            &(x + (k1 * A161
                + k6 * A166
                + k7 * A167
                + k8 * A168
                + k9 * A169
                + k13 * A1613
                + k14 * A1614
                + k15 * A1615)
                * h),
        )?;
        if !(all_finite(&k14) && all_finite(&k15) && all_finite(&k16)) {
            return Ok(false);
        }
        let r4 = (k1 * D41
            + k6 * D46
            + k7 * D47
            + k8 * D48
            + k9 * D49
            + k10 * D410
            + k11 * D411
            + k12 * D412
            + k13 * D413
            + k14 * D414
            + k15 * D415
            + k16 * D416)
            * h;
        let r5 = (k1 * D51
            + k6 * D56
            + k7 * D57
            + k8 * D58
            + k9 * D59
            + k10 * D510
            + k11 * D511
            + k12 * D512
            + k13 * D513
            + k14 * D514
            + k15 * D515
            + k16 * D516)
            * h;
        let r6 = (k1 * D61
            + k6 * D66
            + k7 * D67
            + k8 * D68
            + k9 * D69
            + k10 * D610
            + k11 * D611
            + k12 * D612
            + k13 * D613
            + k14 * D614
            + k15 * D615
            + k16 * D616)
            * h;
        let r7 = (k1 * D71
            + k6 * D76
            + k7 * D77
            + k8 * D78
            + k9 * D79
            + k10 * D710
            + k11 * D711
            + k12 * D712
            + k13 * D713
            + k14 * D714
            + k15 * D715
            + k16 * D716)
            * h;
        r[4] = r4;
        r[5] = r5;
        r[6] = r6;
        r[7] = r7;
        Ok(true)
    }
}
