//! Adaptive explicit Runge–Kutta integration for hybrid (event-driven) simulation.
//!
//! # Methods
//!
//! Two embedded pairs are available, chosen with [`IntegratorOptions::method`] ([`Method`]). Both
//! share the driver: tolerances and error scale, PI step-size controller, starting-step heuristic,
//! step bounds, fixed-step mode, the event machinery below and the [`DenseStep`] handed to the
//! observer.
//!
//! ## Dormand–Prince 5(4) (default)
//!
//! The Dormand–Prince 5(4) embedded pair (J. R. Dormand & P. J. Prince, "A family of embedded
//! Runge–Kutta formulae", *J. Comput. Appl. Math.* 6 (1980) 19–26), with the coefficients, the
//! error estimate, the step-size controller, the starting-step heuristic and the continuous
//! extension of E. Hairer, S. P. Nørsett & G. Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, §II.4 (error estimation, step-size selection, starting step), §II.5
//! (the DOPRI5 tableau) and §II.6 (dense output), as implemented in their code `DOPRI5`:
//!
//! * 7 stages, *first same as last* (FSAL): the 7th stage is the derivative at the new point, so an
//!   accepted step costs 6 right-hand-side evaluations. The 5th-order solution is propagated (local
//!   extrapolation); the embedded 4th-order one only serves the error estimate.
//! * Error norm: the **RMS norm** `err = sqrt(1/D · Σ (e_i / sc_i)²)` with the mixed scale
//!   `sc_i = atol + rtol · max(|x_i|, |x_new_i|)`; a step is accepted when `err ≤ 1`.
//! * Step-size controller: the PI ("Lund-stabilised") controller of `DOPRI5` (HNW II §IV.2),
//!   `h_new = h · safety · err^-(1/5 − 0.75 β) · err_prev^β`, with β = [`IntegratorOptions::pi_beta`]
//!   (β = 0 gives the classical I controller), clamped to `[fac_min, fac_max]·h`, and never
//!   increased directly after a rejection.
//! * Starting step: the heuristic of HNW I §II.4 ("Starting step size") unless
//!   [`IntegratorOptions::h_initial`] is given (it costs one extra evaluation).
//! * Dense output: the 4th-order continuous extension of `DOPRI5` (HNW I §II.6, coefficients
//!   `d1…d7` of Hairer's code), exposed per accepted step as a [`DenseStep`]; it costs no extra
//!   evaluation.
//!
//! Cost: 2 evaluations at the start (1 with `h_initial`), then 6 per step attempt.
//!
//! ## Dormand–Prince 8(5,3)
//!
//! The 8th-order method of Dormand & Prince (P. J. Prince & J. R. Dormand, "High order embedded
//! Runge–Kutta formulae", *J. Comput. Appl. Math.* 7 (1981) 67–75) in the form of Hairer's code
//! `DOP853` (HNW I §II.10 and the 1996/2002 `dop853.f`, from which the coefficients are taken
//! digit for digit):
//!
//! * 12 stages give the 8th-order solution, which is propagated. The derivative at the new point
//!   is evaluated only once a step is accepted and becomes the first stage of the next step (the
//!   FSAL-like reuse of `dop853.f`), so a rejected step costs 11 evaluations and an accepted one 12,
//!   plus the dense output below.
//! * Error estimate: two embedded estimates, of order 5 (`e5 = h Σ er_i k_i`) and order 3
//!   (`e3 = h (Σ b_i k_i − bhh1 k1 − bhh2 k9 − bhh3 k12)`), combined as in `dop853.f` into
//!   `err = ‖e5‖² / sqrt(‖e5‖² + 0.01 ‖e3‖²)` with the same RMS norm and scale as above. For small
//!   steps `err ≈ 10 ‖e5‖² / ‖e3‖ = O(h⁸)`, hence the controller exponent 1/8; the 3rd-order term
//!   makes the estimate more reliable for large steps (HNW I §II.10).
//! * Step-size controller: the same PI controller with the exponents of `dop853.f`,
//!   `h_new = h · safety · err^-(1/8 − 0.2 β) · err_prev^β`, the same `safety`, `fac_min`,
//!   `fac_max`, `pi_beta`, `h_min`, `h_max` options and the same no-growth-after-rejection rule.
//!   (The defaults are those of `DOPRI5`; `dop853.f` itself defaults to `fac_min = 0.333`,
//!   `fac_max = 6`, β = 0.)
//! * Starting step: the same heuristic with exponent 1/8.
//! * Dense output: the 7th-order continuous extension of `dop853.f` (coefficients `d4…d7`), which
//!   needs 3 further stages (14–16) per accepted step. They are always computed (the observer and
//!   the event functions both need the interpolant), so an accepted step costs 15 evaluations in
//!   all, 3 of them (20 %) for the dense output. They are counted in [`Stats::rhs_evals`].
//!
//! Cost: 2 evaluations at the start (1 with `h_initial`), then 15 per accepted and 11 per rejected
//! step. With 2.5 times the evaluations per step, DOP853 pays off from moderate tolerances on,
//! because the step size scales like `tol^(1/8)` instead of `tol^(1/5)`: on the smooth problems
//! of the tests and benchmarks it needs fewer evaluations from about `1e-6` and is 2–5 times
//! faster at `1e-8…1e-10` (it also has far fewer steps, so less per-step and event overhead);
//! at loose tolerances (`1e-4`) DP5(4) is cheaper. Neither path has stiffness detection.
//!
//! ## Fixed-step mode
//!
//! A fixed-step mode ([`IntegratorOptions::fixed_step`]) takes steps of exactly `h_initial` without
//! error control (used to verify the order of the methods).
//!
//! # Events
//!
//! Up to [`MAX_EVENTS`] event functions `g_i(t, x)` (an [`EventSet`]) are monitored. For every
//! accepted step `[t, t + h]` the event functions are evaluated on the dense output at
//! [`IntegratorOptions::event_samples`] equally spaced interior points and at the step's end, and
//! each consecutive pair of samples is checked for a sign change in the event's [`Direction`]:
//!
//! * *falling*: `g(a) ≥ 0` and `g(b) < 0` (the value becomes negative);
//! * *rising*: `g(a) ≤ 0` and `g(b) > 0` (the value becomes positive).
//!
//! The first bracketing pair is refined with the Illinois variant of regula falsi on the dense
//! output until the bracket is shorter than [`IntegratorOptions::event_tolerance`]; the reported
//! time is the bracket end *past* the crossing, so the event condition already holds there (for a
//! falling event `g(t_event) < 0` on the interpolant) and the root of the interpolant lies at most
//! `event_tolerance` earlier. Sampling the interior matters for hybrid walking: a swing foot that
//! scuffs the ground and lifts again within one step (`g` goes `+, −, +` between the step's end
//! points) would be invisible to end-point checks alone.
//!
//! An event with [`EventSpec::arm_when_positive`] is *armed* only once its value has been observed
//! strictly positive at a sample point; before that it cannot fire. This is how a swing-foot height,
//! which is zero at the start of a step, is prevented from triggering at `t0` or while the foot is
//! still on or below the ground before lift-off. A firing disarms such an event again.
//!
//! When several crossings fall in the same sample interval, they are handled in time order; the
//! earliest *terminal* event stops the integration at its located time with the state taken from
//! the dense output. Non-terminal events are reported through [`EventSet::on_event`] and counted in
//! [`Solution::event_counts`].
//!
//! **Limitation.** The sampling is a heuristic: a dip (or a positive excursion that would arm an
//! event) narrower than the sample spacing `h / (event_samples + 1)` can fall between two samples
//! and be missed, and two crossings between the same pair of samples cancel. Bound the step with
//! [`IntegratorOptions::h_max`] (or raise `event_samples`) to resolve the narrowest excursion that
//! matters. The location is exact for the interpolant, which is 4th-order accurate with DP5(4) and
//! 7th-order accurate with DOP853.
//!
//! # Allocation
//!
//! All workspace is fixed size (stage vectors `SVector<f64, D>`, event buffers
//! `[f64; MAX_EVENTS]`) and lives on the stack; nothing on the stepping path allocates. Only the
//! error path of [`IntegratorOptions::validate`] builds a `String`.
//!
//! # Example
//!
//! ```
//! use biped_hybrid::integrator::{
//!     integrate, no_observer, Direction, EventSpec, FnEvent, FnSystem, IntegratorOptions,
//! };
//! use nalgebra::Vector2;
//!
//! // Projectile: height and vertical velocity; stop when it hits the ground.
//! let mut sys = FnSystem(|_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -9.81));
//! let mut ground = FnEvent::new(EventSpec::terminal(Direction::Falling), |_t, x: &Vector2<f64>| x[0]);
//! let opts = IntegratorOptions::default();
//! let sol = integrate(&mut sys, &mut ground, 0.0, Vector2::new(1.0, 0.0), 10.0, &opts, &mut no_observer)
//!     .unwrap();
//! let hit = sol.event.unwrap();
//! assert!((hit.t - (2.0_f64 / 9.81).sqrt()).abs() < 1e-11);
//! ```

use nalgebra::SVector;
use thiserror::Error;

/// Maximum number of event functions an [`EventSet`] may report.
pub const MAX_EVENTS: usize = 8;

/// Largest allowed [`IntegratorOptions::event_samples`].
pub const MAX_EVENT_SAMPLES: usize = 1024;

// ---------------------------------------------------------------------------------------------
// Dormand–Prince 5(4) coefficients (Dormand & Prince 1980; HNW I, Table II.5.2).
// ---------------------------------------------------------------------------------------------

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights = last row of A (FSAL); b2 = b7 = 0.
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights b_i − b̂_i (5th minus embedded 4th order); e2 = 0.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (HNW I §II.6; Hairer's DOPRI5, d2 = 0).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// ---------------------------------------------------------------------------------------------
// Dormand–Prince 8(5,3) coefficients, transcribed from E. Hairer's `dop853.f` (version of
// April 25, 1996, with the corrections of March 4, 2002; HNW I §II.10). Stages are numbered
// 1..=16 as in the paper: 1..=12 form the 8th-order step, 13 is f at the new point (the first
// stage of the next step), 14..=16 serve only the dense output. Zero entries are omitted.
// ---------------------------------------------------------------------------------------------

#[allow(clippy::excessive_precision)]
mod dop853 {
    pub(super) const C2: f64 = 0.526001519587677318785587544488e-01;
    pub(super) const C3: f64 = 0.789002279381515978178381316732e-01;
    pub(super) const C4: f64 = 0.118350341907227396726757197510e+00;
    pub(super) const C5: f64 = 0.281649658092772603273242802490e+00;
    pub(super) const C6: f64 = 0.333333333333333333333333333333e+00;
    pub(super) const C7: f64 = 0.25e+00;
    pub(super) const C8: f64 = 0.307692307692307692307692307692e+00;
    pub(super) const C9: f64 = 0.651282051282051282051282051282e+00;
    pub(super) const C10: f64 = 0.6e+00;
    pub(super) const C11: f64 = 0.857142857142857142857142857142e+00;
    pub(super) const C14: f64 = 0.1e+00;
    pub(super) const C15: f64 = 0.2e+00;
    pub(super) const C16: f64 = 0.777777777777777777777777777778e+00;

    // 8th-order weights (b2 = … = b5 = 0).
    pub(super) const B1: f64 = 5.42937341165687622380535766363e-2;
    pub(super) const B6: f64 = 4.45031289275240888144113950566e0;
    pub(super) const B7: f64 = 1.89151789931450038304281599044e0;
    pub(super) const B8: f64 = -5.8012039600105847814672114227e0;
    pub(super) const B9: f64 = 3.1116436695781989440891606237e-1;
    pub(super) const B10: f64 = -1.52160949662516078556178806805e-1;
    pub(super) const B11: f64 = 2.01365400804030348374776537501e-1;
    pub(super) const B12: f64 = 4.47106157277725905176885569043e-2;

    // 3rd-order embedded weights on stages 1, 9 and 12 (`bhh1..3`).
    pub(super) const BHH1: f64 = 0.244094488188976377952755905512e+00;
    pub(super) const BHH2: f64 = 0.733846688281611857341361741547e+00;
    pub(super) const BHH3: f64 = 0.220588235294117647058823529412e-01;

    // Weights of the 5th-order error estimate (`er1..er12`; er2 = … = er5 = 0).
    pub(super) const ER1: f64 = 0.1312004499419488073250102996e-01;
    pub(super) const ER6: f64 = -0.1225156446376204440720569753e+01;
    pub(super) const ER7: f64 = -0.4957589496572501915214079952e+00;
    pub(super) const ER8: f64 = 0.1664377182454986536961530415e+01;
    pub(super) const ER9: f64 = -0.3503288487499736816886487290e+00;
    pub(super) const ER10: f64 = 0.3341791187130174790297318841e+00;
    pub(super) const ER11: f64 = 0.8192320648511571246570742613e-01;
    pub(super) const ER12: f64 = -0.2235530786388629525884427845e-01;

    pub(super) const A21: f64 = 5.26001519587677318785587544488e-2;
    pub(super) const A31: f64 = 1.97250569845378994544595329183e-2;
    pub(super) const A32: f64 = 5.91751709536136983633785987549e-2;
    pub(super) const A41: f64 = 2.95875854768068491816892993775e-2;
    pub(super) const A43: f64 = 8.87627564304205475450678981324e-2;
    pub(super) const A51: f64 = 2.41365134159266685502369798665e-1;
    pub(super) const A53: f64 = -8.84549479328286085344864962717e-1;
    pub(super) const A54: f64 = 9.24834003261792003115737966543e-1;
    pub(super) const A61: f64 = 3.7037037037037037037037037037e-2;
    pub(super) const A64: f64 = 1.70828608729473871279604482173e-1;
    pub(super) const A65: f64 = 1.25467687566822425016691814123e-1;
    pub(super) const A71: f64 = 3.7109375e-2;
    pub(super) const A74: f64 = 1.70252211019544039314978060272e-1;
    pub(super) const A75: f64 = 6.02165389804559606850219397283e-2;
    pub(super) const A76: f64 = -1.7578125e-2;
    pub(super) const A81: f64 = 3.70920001185047927108779319836e-2;
    pub(super) const A84: f64 = 1.70383925712239993810214054705e-1;
    pub(super) const A85: f64 = 1.07262030446373284651809199168e-1;
    pub(super) const A86: f64 = -1.53194377486244017527936158236e-2;
    pub(super) const A87: f64 = 8.27378916381402288758473766002e-3;
    pub(super) const A91: f64 = 6.24110958716075717114429577812e-1;
    pub(super) const A94: f64 = -3.36089262944694129406857109825e0;
    pub(super) const A95: f64 = -8.68219346841726006818189891453e-1;
    pub(super) const A96: f64 = 2.75920996994467083049415600797e1;
    pub(super) const A97: f64 = 2.01540675504778934086186788979e1;
    pub(super) const A98: f64 = -4.34898841810699588477366255144e1;
    pub(super) const A101: f64 = 4.77662536438264365890433908527e-1;
    pub(super) const A104: f64 = -2.48811461997166764192642586468e0;
    pub(super) const A105: f64 = -5.90290826836842996371446475743e-1;
    pub(super) const A106: f64 = 2.12300514481811942347288949897e1;
    pub(super) const A107: f64 = 1.52792336328824235832596922938e1;
    pub(super) const A108: f64 = -3.32882109689848629194453265587e1;
    pub(super) const A109: f64 = -2.03312017085086261358222928593e-2;
    pub(super) const A111: f64 = -9.3714243008598732571704021658e-1;
    pub(super) const A114: f64 = 5.18637242884406370830023853209e0;
    pub(super) const A115: f64 = 1.09143734899672957818500254654e0;
    pub(super) const A116: f64 = -8.14978701074692612513997267357e0;
    pub(super) const A117: f64 = -1.85200656599969598641566180701e1;
    pub(super) const A118: f64 = 2.27394870993505042818970056734e1;
    pub(super) const A119: f64 = 2.49360555267965238987089396762e0;
    pub(super) const A1110: f64 = -3.0467644718982195003823669022e0;
    pub(super) const A121: f64 = 2.27331014751653820792359768449e0;
    pub(super) const A124: f64 = -1.05344954667372501984066689879e1;
    pub(super) const A125: f64 = -2.00087205822486249909675718444e0;
    pub(super) const A126: f64 = -1.79589318631187989172765950534e1;
    pub(super) const A127: f64 = 2.79488845294199600508499808837e1;
    pub(super) const A128: f64 = -2.85899827713502369474065508674e0;
    pub(super) const A129: f64 = -8.87285693353062954433549289258e0;
    pub(super) const A1210: f64 = 1.23605671757943030647266201528e1;
    pub(super) const A1211: f64 = 6.43392746015763530355970484046e-1;

    // Dense-output stages 14..=16.
    pub(super) const A141: f64 = 5.61675022830479523392909219681e-2;
    pub(super) const A147: f64 = 2.53500210216624811088794765333e-1;
    pub(super) const A148: f64 = -2.46239037470802489917441475441e-1;
    pub(super) const A149: f64 = -1.24191423263816360469010140626e-1;
    pub(super) const A1410: f64 = 1.5329179827876569731206322685e-1;
    pub(super) const A1411: f64 = 8.20105229563468988491666602057e-3;
    pub(super) const A1412: f64 = 7.56789766054569976138603589584e-3;
    pub(super) const A1413: f64 = -8.298e-3;
    pub(super) const A151: f64 = 3.18346481635021405060768473261e-2;
    pub(super) const A156: f64 = 2.83009096723667755288322961402e-2;
    pub(super) const A157: f64 = 5.35419883074385676223797384372e-2;
    pub(super) const A158: f64 = -5.49237485713909884646569340306e-2;
    pub(super) const A1511: f64 = -1.08347328697249322858509316994e-4;
    pub(super) const A1512: f64 = 3.82571090835658412954920192323e-4;
    pub(super) const A1513: f64 = -3.40465008687404560802977114492e-4;
    pub(super) const A1514: f64 = 1.41312443674632500278074618366e-1;
    pub(super) const A161: f64 = -4.28896301583791923408573538692e-1;
    pub(super) const A166: f64 = -4.69762141536116384314449447206e0;
    pub(super) const A167: f64 = 7.68342119606259904184240953878e0;
    pub(super) const A168: f64 = 4.06898981839711007970213554331e0;
    pub(super) const A169: f64 = 3.56727187455281109270669543021e-1;
    pub(super) const A1613: f64 = -1.39902416515901462129418009734e-3;
    pub(super) const A1614: f64 = 2.9475147891527723389556272149e0;
    pub(super) const A1615: f64 = -9.15095847217987001081870187138e0;

    // Dense output: rows d4, d5, d6, d7 of `dop853.f` (stages 1, 6..=16).
    pub(super) const D41: f64 = -0.84289382761090128651353491142e+01;
    pub(super) const D46: f64 = 0.56671495351937776962531783590e+00;
    pub(super) const D47: f64 = -0.30689499459498916912797304727e+01;
    pub(super) const D48: f64 = 0.23846676565120698287728149680e+01;
    pub(super) const D49: f64 = 0.21170345824450282767155149946e+01;
    pub(super) const D410: f64 = -0.87139158377797299206789907490e+00;
    pub(super) const D411: f64 = 0.22404374302607882758541771650e+01;
    pub(super) const D412: f64 = 0.63157877876946881815570249290e+00;
    pub(super) const D413: f64 = -0.88990336451333310820698117400e-01;
    pub(super) const D414: f64 = 0.18148505520854727256656404962e+02;
    pub(super) const D415: f64 = -0.91946323924783554000451984436e+01;
    pub(super) const D416: f64 = -0.44360363875948939664310572000e+01;

    pub(super) const D51: f64 = 0.10427508642579134603413151009e+02;
    pub(super) const D56: f64 = 0.24228349177525818288430175319e+03;
    pub(super) const D57: f64 = 0.16520045171727028198505394887e+03;
    pub(super) const D58: f64 = -0.37454675472269020279518312152e+03;
    pub(super) const D59: f64 = -0.22113666853125306036270938578e+02;
    pub(super) const D510: f64 = 0.77334326684722638389603898808e+01;
    pub(super) const D511: f64 = -0.30674084731089398182061213626e+02;
    pub(super) const D512: f64 = -0.93321305264302278729567221706e+01;
    pub(super) const D513: f64 = 0.15697238121770843886131091075e+02;
    pub(super) const D514: f64 = -0.31139403219565177677282850411e+02;
    pub(super) const D515: f64 = -0.93529243588444783865713862664e+01;
    pub(super) const D516: f64 = 0.35816841486394083752465898540e+02;

    pub(super) const D61: f64 = 0.19985053242002433820987653617e+02;
    pub(super) const D66: f64 = -0.38703730874935176555105901742e+03;
    pub(super) const D67: f64 = -0.18917813819516756882830838328e+03;
    pub(super) const D68: f64 = 0.52780815920542364900561016686e+03;
    pub(super) const D69: f64 = -0.11573902539959630126141871134e+02;
    pub(super) const D610: f64 = 0.68812326946963000169666922661e+01;
    pub(super) const D611: f64 = -0.10006050966910838403183860980e+01;
    pub(super) const D612: f64 = 0.77771377980534432092869265740e+00;
    pub(super) const D613: f64 = -0.27782057523535084065932004339e+01;
    pub(super) const D614: f64 = -0.60196695231264120758267380846e+02;
    pub(super) const D615: f64 = 0.84320405506677161018159903784e+02;
    pub(super) const D616: f64 = 0.11992291136182789328035130030e+02;

    pub(super) const D71: f64 = -0.25693933462703749003312586129e+02;
    pub(super) const D76: f64 = -0.15418974869023643374053993627e+03;
    pub(super) const D77: f64 = -0.23152937917604549567536039109e+03;
    pub(super) const D78: f64 = 0.35763911791061412378285349910e+03;
    pub(super) const D79: f64 = 0.93405324183624310003907691704e+02;
    pub(super) const D710: f64 = -0.37458323136451633156875139351e+02;
    pub(super) const D711: f64 = 0.10409964950896230045147246184e+03;
    pub(super) const D712: f64 = 0.29840293426660503123344363579e+02;
    pub(super) const D713: f64 = -0.43533456590011143754432175058e+02;
    pub(super) const D714: f64 = 0.96324553959188282948394950600e+02;
    pub(super) const D715: f64 = -0.39177261675615439165231486172e+02;
    pub(super) const D716: f64 = -0.14972683625798562581422125276e+03;
}

// ---------------------------------------------------------------------------------------------
// Systems and events
// ---------------------------------------------------------------------------------------------

/// A first-order system `x' = f(t, x)` of fixed dimension `D`.
pub trait OdeSystem<const D: usize> {
    /// Error the right-hand side may report (e.g. a singular decoupling matrix); the integration
    /// stops with it ([`IntegrationError::Rhs`]).
    type Error;
    /// Evaluate `f(t, x)`.
    ///
    /// It is also called at trial stages of steps that may later be rejected, so an `Err` (or a
    /// non-finite value, which instead leads to a smaller step) can arise from a state the accepted
    /// trajectory never visits.
    fn rhs(&mut self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, Self::Error>;
}

impl<const D: usize, S: OdeSystem<D> + ?Sized> OdeSystem<D> for &mut S {
    type Error = S::Error;
    fn rhs(&mut self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, Self::Error> {
        (**self).rhs(t, x)
    }
}

/// Adapter turning an infallible closure `f(t, &x) -> x'` into an [`OdeSystem`].
#[derive(Clone, Copy, Debug)]
pub struct FnSystem<F>(pub F);

impl<const D: usize, F> OdeSystem<D> for FnSystem<F>
where
    F: FnMut(f64, &SVector<f64, D>) -> SVector<f64, D>,
{
    type Error = std::convert::Infallible;
    fn rhs(&mut self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, Self::Error> {
        Ok((self.0)(t, x))
    }
}

/// Which sign changes of an event function count as a crossing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From `g ≥ 0` to `g < 0` (e.g. a swing foot reaching the ground).
    Falling,
    /// From `g ≤ 0` to `g > 0`.
    Rising,
    /// Either of the above.
    Either,
}

/// Direction, arming and terminal flags of one event function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EventSpec {
    /// Which crossings count.
    pub direction: Direction,
    /// If set, the event is inactive until its value has been observed strictly positive (at `t0`
    /// or at a sample point of an accepted step), and it is disarmed again after each firing.
    pub arm_when_positive: bool,
    /// If set, the first crossing stops the integration.
    pub terminal: bool,
    /// If set (the default), the event is also checked at the interior sample points of each
    /// step, so a double crossing inside one step is found. If not, it is bracketed between the
    /// step's end points only (for expensive functions that cannot cross twice within a step,
    /// such as contact forces); [`EventSet::sample_values`] then need not compute it.
    pub sampled: bool,
}

impl EventSpec {
    /// A terminal, always-armed event.
    pub const fn terminal(direction: Direction) -> Self {
        Self {
            direction,
            arm_when_positive: false,
            terminal: true,
            sampled: true,
        }
    }

    /// A non-terminal, always-armed event.
    pub const fn non_terminal(direction: Direction) -> Self {
        Self {
            direction,
            arm_when_positive: false,
            terminal: false,
            sampled: true,
        }
    }

    /// The same event, bracketed between step end points only (see [`EventSpec::sampled`]).
    pub const fn endpoints_only(mut self) -> Self {
        self.sampled = false;
        self
    }

    /// The same event, armed only after its value has been strictly positive.
    pub const fn armed_when_positive(mut self) -> Self {
        self.arm_when_positive = true;
        self
    }
}

/// A set of at most [`MAX_EVENTS`] event functions `g_i(t, x)`.
pub trait EventSet<const D: usize> {
    /// Number of event functions (at most [`MAX_EVENTS`]).
    fn len(&self) -> usize;
    /// Whether there are no event functions.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Write the values `g_i(t, x)` into `out[..len()]` (`out` has exactly `len()` entries).
    ///
    /// Called at `t0`, at the sample points and end of every accepted step, and by the root
    /// finder at points inside a step, so calls are not monotone in `t`; it should be a pure
    /// function of `(t, x)`. A non-finite value stops the integration
    /// ([`IntegrationError::NonFiniteEvent`]).
    fn values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]);
    /// Values at the interior sample points of an accepted step (scuff detection). The default
    /// is [`EventSet::values`]; a set whose functions are expensive and cannot cross twice
    /// within a step may return the last computed value for those entries (a crossing is then
    /// found between the last sample and the step's end, where `values` is used).
    fn sample_values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        self.values(t, x, out)
    }
    /// Values at the end of an accepted step, where the integrator already has the rate
    /// `ẋ = f(t, x)`: a set whose functions need ẋ (contact forces need q̈) can take it from
    /// here instead of evaluating the system again. Must equal [`EventSet::values`]; the
    /// default calls it.
    fn values_with_rate(
        &mut self,
        t: f64,
        x: &SVector<f64, D>,
        rate: &SVector<f64, D>,
        out: &mut [f64],
    ) {
        let _ = rate;
        self.values(t, x, out)
    }
    /// Direction, arming and terminal flags of event `i`. Read once at the start of each
    /// integration.
    fn spec(&self, i: usize) -> EventSpec;
    /// Called for every located crossing, terminal or not, in time order, with the located time
    /// and the dense-output state there. The default does nothing.
    fn on_event(&mut self, i: usize, t: f64, x: &SVector<f64, D>) {
        let _ = (i, t, x);
    }
}

impl<const D: usize, E: EventSet<D> + ?Sized> EventSet<D> for &mut E {
    fn len(&self) -> usize {
        (**self).len()
    }
    fn values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        (**self).values(t, x, out)
    }
    fn sample_values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        (**self).sample_values(t, x, out)
    }
    fn values_with_rate(
        &mut self,
        t: f64,
        x: &SVector<f64, D>,
        rate: &SVector<f64, D>,
        out: &mut [f64],
    ) {
        (**self).values_with_rate(t, x, rate, out)
    }
    fn spec(&self, i: usize) -> EventSpec {
        (**self).spec(i)
    }
    fn on_event(&mut self, i: usize, t: f64, x: &SVector<f64, D>) {
        (**self).on_event(i, t, x)
    }
}

/// The empty event set.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoEvents;

impl<const D: usize> EventSet<D> for NoEvents {
    fn len(&self) -> usize {
        0
    }
    fn values(&mut self, _t: f64, _x: &SVector<f64, D>, _out: &mut [f64]) {}
    fn spec(&self, _i: usize) -> EventSpec {
        EventSpec::terminal(Direction::Either)
    }
}

/// A single event function given by a closure `g(t, &x) -> f64`.
#[derive(Clone, Copy, Debug)]
pub struct FnEvent<F> {
    /// Flags of the event.
    pub spec: EventSpec,
    /// The event function.
    pub g: F,
}

impl<F> FnEvent<F> {
    /// Wrap `g` with the given flags.
    pub const fn new(spec: EventSpec, g: F) -> Self {
        Self { spec, g }
    }
}

impl<const D: usize, F> EventSet<D> for FnEvent<F>
where
    F: FnMut(f64, &SVector<f64, D>) -> f64,
{
    fn len(&self) -> usize {
        1
    }
    fn values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        out[0] = (self.g)(t, x);
    }
    fn spec(&self, _i: usize) -> EventSpec {
        self.spec
    }
}

/// An observer that ignores every step.
pub fn no_observer<const D: usize>(_step: &DenseStep<D>) {}

// ---------------------------------------------------------------------------------------------
// Options and errors
// ---------------------------------------------------------------------------------------------

/// The Runge–Kutta method (see the module documentation for the details of each).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Method {
    /// Dormand–Prince 5(4) as in Hairer's `DOPRI5`: order 5 with an embedded order-4 error
    /// estimate, 4th-order dense output, 6 evaluations per step (FSAL). The default; the cheaper
    /// choice at moderate tolerances.
    #[default]
    DormandPrince54,
    /// Dormand–Prince 8(5,3) as in Hairer's `DOP853`: order 8 with embedded order-5 and order-3
    /// error estimates, 7th-order dense output, 11 evaluations per rejected and 15 per accepted
    /// step (12 for the step, 3 for the dense output). Far fewer steps at tight tolerances.
    DormandPrince853,
}

impl Method {
    /// Classical order of the propagated solution (5 or 8).
    pub const fn order(self) -> u32 {
        match self {
            Method::DormandPrince54 => 5,
            Method::DormandPrince853 => 8,
        }
    }

    /// Order of the continuous extension [`DenseStep::eval`] (4 or 7): its error on a step of
    /// size `h` is `O(h^(order + 1))`.
    pub const fn dense_order(self) -> u32 {
        match self {
            Method::DormandPrince54 => 4,
            Method::DormandPrince853 => 7,
        }
    }
}

/// Tolerances and limits of the integrator. Check them with [`IntegratorOptions::validate`]
/// (done by [`Integrator::new`] and [`integrate`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegratorOptions {
    /// The Runge–Kutta pair (default [`Method::DormandPrince54`]). All other options apply to
    /// both methods.
    pub method: Method,
    /// Relative tolerance, `≥ 0` and finite (default `1e-8`).
    pub rtol: f64,
    /// Absolute tolerance, `≥ 0` and finite; `rtol + atol > 0` (default `1e-10`).
    pub atol: f64,
    /// First step size; `None` chooses it automatically (HNW I §II.4). Required in fixed-step mode.
    pub h_initial: Option<f64>,
    /// Smallest step allowed, `≥ 0` (default 0). A rejected step at the minimum stops the
    /// integration with [`IntegrationError::StepUnderflow`]. The effective minimum is never below
    /// `16 ε max(|t|, |t_end|)`, where time can no longer be resolved.
    pub h_min: f64,
    /// Largest step allowed, `> 0`, may be `+∞` (default `+∞`). Also bounds the width of an event
    /// excursion that sampling can miss (see the module documentation).
    pub h_max: f64,
    /// Maximum number of step attempts, accepted plus rejected, `≥ 1` (default 100 000).
    pub max_steps: usize,
    /// Width in time to which event crossings are located, `> 0` and finite (default `1e-12`).
    pub event_tolerance: f64,
    /// Number of interior sample points per accepted step at which the event functions are
    /// evaluated on the dense output, `0..=MAX_EVENT_SAMPLES` (default 6).
    pub event_samples: usize,
    /// Safety factor of the step-size controller, in `(0, 1]` (default 0.9).
    pub safety: f64,
    /// Smallest factor by which one step may shrink the step size, in `(0, 1)` (default 0.2).
    pub fac_min: f64,
    /// Largest factor by which one step may grow the step size, in `(1, 100]` (default 10).
    pub fac_max: f64,
    /// β of the PI controller, in `[0, 0.2]`; 0 gives the I controller (default 0.04, as `DOPRI5`).
    pub pi_beta: f64,
    /// Fixed-step mode: every step is exactly `h_initial` (the last one is shortened, or stretched
    /// by at most 1 %, to end on `t_end`), accepted without error control; `h_min`, `h_max`,
    /// `rtol`, `atol` and the controller are ignored (default `false`).
    pub fixed_step: bool,
}

impl Default for IntegratorOptions {
    fn default() -> Self {
        Self {
            method: Method::DormandPrince54,
            rtol: 1e-8,
            atol: 1e-10,
            h_initial: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            event_tolerance: 1e-12,
            event_samples: 6,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            pi_beta: 0.04,
            fixed_step: false,
        }
    }
}

/// An option outside its allowed range.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("invalid integrator option `{field}` = {value}: must be {allowed}")]
pub struct OptionsError {
    /// Name of the offending field of [`IntegratorOptions`].
    pub field: &'static str,
    /// Its value, formatted.
    pub value: String,
    /// The allowed range.
    pub allowed: &'static str,
}

fn check(
    ok: bool,
    field: &'static str,
    value: impl std::fmt::Debug,
    allowed: &'static str,
) -> Result<(), OptionsError> {
    if ok {
        Ok(())
    } else {
        Err(OptionsError {
            field,
            value: format!("{value:?}"),
            allowed,
        })
    }
}

impl IntegratorOptions {
    /// Check every field against its allowed range; the error names the first offending field.
    pub fn validate(&self) -> Result<(), OptionsError> {
        let finite_nonneg = |v: f64| v.is_finite() && v >= 0.0;
        check(
            finite_nonneg(self.rtol),
            "rtol",
            self.rtol,
            "finite and >= 0",
        )?;
        check(
            finite_nonneg(self.atol),
            "atol",
            self.atol,
            "finite and >= 0",
        )?;
        check(
            self.rtol + self.atol > 0.0,
            "atol",
            self.atol,
            "> 0 when rtol = 0 (rtol + atol must be positive)",
        )?;
        if let Some(h) = self.h_initial {
            check(
                h.is_finite() && h > 0.0,
                "h_initial",
                h,
                "finite and > 0, or None",
            )?;
        }
        check(
            finite_nonneg(self.h_min),
            "h_min",
            self.h_min,
            "finite and >= 0",
        )?;
        check(self.h_max > 0.0, "h_max", self.h_max, "> 0 (may be +inf)")?;
        check(self.h_max >= self.h_min, "h_max", self.h_max, ">= h_min")?;
        check(self.max_steps >= 1, "max_steps", self.max_steps, ">= 1")?;
        check(
            self.event_tolerance.is_finite() && self.event_tolerance > 0.0,
            "event_tolerance",
            self.event_tolerance,
            "finite and > 0",
        )?;
        check(
            self.event_samples <= MAX_EVENT_SAMPLES,
            "event_samples",
            self.event_samples,
            "in 0..=1024 (MAX_EVENT_SAMPLES)",
        )?;
        check(
            self.safety > 0.0 && self.safety <= 1.0,
            "safety",
            self.safety,
            "in (0, 1]",
        )?;
        check(
            self.fac_min > 0.0 && self.fac_min < 1.0,
            "fac_min",
            self.fac_min,
            "in (0, 1)",
        )?;
        check(
            self.fac_max > 1.0 && self.fac_max <= 100.0,
            "fac_max",
            self.fac_max,
            "in (1, 100]",
        )?;
        check(
            (0.0..=0.2).contains(&self.pi_beta),
            "pi_beta",
            self.pi_beta,
            "in [0, 0.2]",
        )?;
        if self.fixed_step {
            check(
                self.h_initial.is_some(),
                "h_initial",
                self.h_initial,
                "set (Some(h) with h > 0) when fixed_step is true",
            )?;
        }
        Ok(())
    }
}

/// Why an integration failed. `E` is the right-hand side's error type.
#[derive(Debug, Error)]
pub enum IntegrationError<E> {
    /// The options failed [`IntegratorOptions::validate`].
    #[error("invalid integrator options: {0}")]
    InvalidOptions(#[from] OptionsError),
    /// `t0` or `t_end` is not finite, or `t_end < t0` (backward integration is not supported).
    #[error("invalid time interval: t0 = {t0}, t_end = {t_end} (need finite t0 <= t_end)")]
    InvalidInterval {
        /// Start time.
        t0: f64,
        /// End time.
        t_end: f64,
    },
    /// The event set reports more than [`MAX_EVENTS`] functions.
    #[error("the event set has {len} event functions; at most {max} are supported")]
    TooManyEvents {
        /// Reported number of events.
        len: usize,
        /// [`MAX_EVENTS`].
        max: usize,
    },
    /// The right-hand side returned an error.
    #[error("right-hand side failed at t = {t}")]
    Rhs {
        /// Time of the failing evaluation (possibly a trial stage).
        t: f64,
        /// The error it returned.
        #[source]
        source: E,
    },
    /// The initial state, or the right-hand side at an accepted state, is not finite, or a
    /// non-finite trial step persisted down to the minimum step size. `t` is the last finite
    /// accepted time.
    #[error("non-finite state or derivative at t = {t}")]
    NonFinite {
        /// Last accepted time with a finite state.
        t: f64,
    },
    /// An event function returned NaN or ±∞.
    #[error("event function {index} returned a non-finite value at t = {t}")]
    NonFiniteEvent {
        /// Index of the event.
        index: usize,
        /// Time of the evaluation.
        t: f64,
    },
    /// A step at the minimum step size was rejected by the error control.
    #[error(
        "step size underflow at t = {t}: step h = {h} rejected at the minimum step size {h_min}"
    )]
    StepUnderflow {
        /// Last accepted time.
        t: f64,
        /// The rejected step size.
        h: f64,
        /// The effective minimum step size there.
        h_min: f64,
    },
    /// [`IntegratorOptions::max_steps`] attempts did not reach `t_end`.
    #[error("maximum number of steps ({max_steps}) exceeded at t = {t}")]
    MaxSteps {
        /// Last accepted time.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
}

// ---------------------------------------------------------------------------------------------
// Results
// ---------------------------------------------------------------------------------------------

/// Work counters of one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps (error too large or non-finite trial).
    pub rejected: usize,
    /// Right-hand-side evaluations, including the starting-step heuristic and (for
    /// [`Method::DormandPrince853`]) the three dense-output stages of every accepted step.
    pub rhs_evals: usize,
    /// Evaluations of the event set (each evaluates all event functions).
    pub event_evals: usize,
}

/// A located event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventHit<const D: usize> {
    /// Index of the event in the [`EventSet`].
    pub index: usize,
    /// Located time (see the module documentation for its side of the crossing).
    pub t: f64,
    /// State there, from the dense output.
    pub x: SVector<f64, D>,
}

/// Outcome of a successful integration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<const D: usize> {
    /// Final time: `t_end`, or the time of the terminal event.
    pub t: f64,
    /// Final state.
    pub x: SVector<f64, D>,
    /// The terminal event that stopped the integration, if any.
    pub event: Option<EventHit<D>>,
    /// Work counters.
    pub stats: Stats,
    /// Step size the controller proposes for continuing from `t` (usable as `h_initial`).
    pub h_next: f64,
    /// Number of located crossings of each event (terminal and non-terminal).
    pub event_counts: [usize; MAX_EVENTS],
}

/// Dense output of one accepted step: the continuous extension of the method, 4th order for
/// Dormand–Prince 5(4) (HNW I §II.6) and 7th order for DOP853 (HNW I §II.10, `dop853.f`).
///
/// With `θ = (t − t_start)/h` and `θ' = 1 − θ`, both are evaluated in Hairer's nested form
/// `u(θ) = r0 + θ (r1 + θ' (r2 + θ (r3 + θ' p(θ))))`, where `r0 = x_start`, `r1 = x_new − x_start`,
/// `r2 = h f_start − r1`, `r3 = r1 − h f_new − r2`, and
///
/// * Dormand–Prince 5(4): `p = r4 = h Σ d_i k_i`;
/// * DOP853: `p(θ) = r4 + θ (r5 + θ' (r6 + θ r7))` with `r4…r7 = h Σ d_{4…7,i} k_i` over the 16
///   stages.
///
/// It interpolates both end points and their derivatives. The representation is the same for
/// both methods (a fixed array of coefficient vectors, unused ones zero), so a `DenseStep` is
/// `Copy` and never allocates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DenseStep<const D: usize> {
    t_start: f64,
    h: f64,
    t_end: f64,
    truncated: bool,
    method: Method,
    r: [SVector<f64, D>; 8],
    x_end: SVector<f64, D>,
}

impl<const D: usize> DenseStep<D> {
    /// Start of the step.
    pub fn t_start(&self) -> f64 {
        self.t_start
    }
    /// End of the valid range: the step's end, or the located time of the terminal event that
    /// cut it short.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }
    /// Full size of the step the polynomial was built on (`t_end − t_start` unless truncated).
    pub fn h(&self) -> f64 {
        self.h
    }
    /// Whether a terminal event cut this step short.
    pub fn is_truncated(&self) -> bool {
        self.truncated
    }
    /// The method whose continuous extension this is.
    pub fn method(&self) -> Method {
        self.method
    }
    /// State at [`t_start`](Self::t_start).
    pub fn x_start(&self) -> &SVector<f64, D> {
        &self.r[0]
    }
    /// State at [`t_end`](Self::t_end): the Runge–Kutta solution, or for a truncated step the
    /// dense-output state at the event.
    pub fn x_end(&self) -> &SVector<f64, D> {
        &self.x_end
    }
    /// Evaluate the interpolant at `t`. Meant for `t` in `[t_start, t_end]`; outside it the
    /// polynomial is extrapolated without any accuracy guarantee.
    #[inline]
    pub fn eval(&self, t: f64) -> SVector<f64, D> {
        match self.method {
            Method::DormandPrince54 => self.eval_dp54(t),
            Method::DormandPrince853 => self.eval_dop853(t),
        }
    }

    /// [`eval`](Self::eval) for a Dormand–Prince 5(4) step (the event machinery calls the
    /// method's own evaluation directly, without the dispatch).
    #[inline(always)]
    fn eval_dp54(&self, t: f64) -> SVector<f64, D> {
        let theta = (t - self.t_start) / self.h;
        let theta1 = 1.0 - theta;
        let [r0, r1, r2, r3, r4, ..] = &self.r;
        r0 + (r1 + (r2 + (r3 + r4 * theta1) * theta) * theta1) * theta
    }

    /// [`eval`](Self::eval) for a DOP853 step (`CONTD8` of `dop853.f`).
    #[inline(always)]
    fn eval_dop853(&self, t: f64) -> SVector<f64, D> {
        let theta = (t - self.t_start) / self.h;
        let theta1 = 1.0 - theta;
        let [r0, r1, r2, r3, r4, r5, r6, r7] = &self.r;
        let p = r4 + (r5 + (r6 + r7 * theta) * theta1) * theta;
        r0 + (r1 + (r2 + (r3 + p * theta1) * theta) * theta1) * theta
    }
}

// ---------------------------------------------------------------------------------------------
// Integrator
// ---------------------------------------------------------------------------------------------

/// Embedded Runge–Kutta integrator (Dormand–Prince 5(4) or 8(5,3), see [`Method`]) with validated
/// options. Cheap to copy; all step workspace is on the stack of [`Integrator::integrate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integrator {
    opts: IntegratorOptions,
}

/// Integrate `sys` from `(t0, x0)` to `t_end` or to the first terminal event, calling `observer`
/// after every accepted step. Validates `opts` on each call; see [`Integrator`] to validate once.
pub fn integrate<const D: usize, S, E, O>(
    sys: &mut S,
    events: &mut E,
    t0: f64,
    x0: SVector<f64, D>,
    t_end: f64,
    opts: &IntegratorOptions,
    observer: &mut O,
) -> Result<Solution<D>, IntegrationError<S::Error>>
where
    S: OdeSystem<D> + ?Sized,
    E: EventSet<D> + ?Sized,
    O: FnMut(&DenseStep<D>) + ?Sized,
{
    Integrator::new(*opts)?.integrate(sys, events, t0, x0, t_end, observer)
}

fn all_finite<const D: usize>(v: &SVector<f64, D>) -> bool {
    v.iter().all(|c| c.is_finite())
}

/// RMS norm of `e` scaled by `atol + rtol·max(|x|, |y|)` (HNW I eq. (II.4.11)).
fn error_norm<const D: usize>(
    e: &SVector<f64, D>,
    x: &SVector<f64, D>,
    y: &SVector<f64, D>,
    atol: f64,
    rtol: f64,
) -> f64 {
    if D == 0 {
        return 0.0;
    }
    let mut sum = 0.0;
    for i in 0..D {
        let sc = atol + rtol * x[i].abs().max(y[i].abs());
        let r = if sc > 0.0 {
            e[i] / sc
        } else if e[i] == 0.0 {
            0.0
        } else {
            f64::INFINITY
        };
        sum += r * r;
    }
    (sum / D as f64).sqrt()
}

impl Integrator {
    /// Validate `opts` and build the integrator.
    pub fn new(opts: IntegratorOptions) -> Result<Self, OptionsError> {
        opts.validate()?;
        Ok(Self { opts })
    }

    /// The options.
    pub fn options(&self) -> &IntegratorOptions {
        &self.opts
    }

    /// Integrate `sys` from `(t0, x0)` to `t_end` (`t_end ≥ t0`) or to the first terminal event.
    ///
    /// `observer` is called after every accepted step with its dense output (for the step cut
    /// short by a terminal event, after truncation to the event time). Nothing on this path
    /// allocates.
    pub fn integrate<const D: usize, S, E, O>(
        &self,
        sys: &mut S,
        events: &mut E,
        t0: f64,
        x0: SVector<f64, D>,
        t_end: f64,
        observer: &mut O,
    ) -> Result<Solution<D>, IntegrationError<S::Error>>
    where
        S: OdeSystem<D> + ?Sized,
        E: EventSet<D> + ?Sized,
        O: FnMut(&DenseStep<D>) + ?Sized,
    {
        // One monomorphised driver per method: no per-stage dispatch on the hot path.
        match self.opts.method {
            Method::DormandPrince54 => {
                self.run::<D, Dp54, S, E, O>(sys, events, t0, x0, t_end, observer)
            }
            Method::DormandPrince853 => {
                self.run::<D, Dop853, S, E, O>(sys, events, t0, x0, t_end, observer)
            }
        }
    }

    /// The driver shared by both methods: validation, starting step, controller, events.
    fn run<const D: usize, M, S, E, O>(
        &self,
        sys: &mut S,
        events: &mut E,
        t0: f64,
        x0: SVector<f64, D>,
        t_end: f64,
        observer: &mut O,
    ) -> Result<Solution<D>, IntegrationError<S::Error>>
    where
        M: Scheme<D>,
        S: OdeSystem<D> + ?Sized,
        E: EventSet<D> + ?Sized,
        O: FnMut(&DenseStep<D>) + ?Sized,
    {
        let o = &self.opts;
        if !(t0.is_finite() && t_end.is_finite() && t_end >= t0) {
            return Err(IntegrationError::InvalidInterval { t0, t_end });
        }
        let n_ev = events.len();
        if n_ev > MAX_EVENTS {
            return Err(IntegrationError::TooManyEvents {
                len: n_ev,
                max: MAX_EVENTS,
            });
        }
        if !all_finite(&x0) {
            return Err(IntegrationError::NonFinite { t: t0 });
        }
        let mut stats = Stats::default();
        let mut ev = EventState::new(events, n_ev, t0, &x0, &mut stats)?;
        if t_end == t0 {
            return Ok(Solution {
                t: t0,
                x: x0,
                event: None,
                stats,
                h_next: o.h_initial.unwrap_or(0.0),
                event_counts: ev.counts,
            });
        }

        let mut rhs = |stats: &mut Stats, t: f64, x: &SVector<f64, D>| {
            stats.rhs_evals += 1;
            sys.rhs(t, x)
                .map_err(|source| IntegrationError::Rhs { t, source })
        };

        let mut k1 = rhs(&mut stats, t0, &x0)?;
        if !all_finite(&k1) {
            return Err(IntegrationError::NonFinite { t: t0 });
        }

        // Below this step size time itself is no longer resolved (or the user's h_min is hit).
        let floor_at = |t: f64| o.h_min.max(16.0 * f64::EPSILON * t.abs().max(t_end.abs()));
        let h_fixed = o.h_initial.unwrap_or(t_end - t0);
        let mut h = if o.fixed_step {
            h_fixed
        } else {
            let h = match o.h_initial {
                Some(h) => h,
                None => initial_step(
                    &mut rhs,
                    &mut stats,
                    t0,
                    &x0,
                    &k1,
                    t_end - t0,
                    M::METHOD.order(),
                    o,
                )?,
            };
            h.min(o.h_max).max(floor_at(t0))
        };
        let mut t = t0;
        let mut x = x0;

        // PI controller state (DOPRI5 / DOP853): previous accepted error, exponent α0 − α1 β.
        let expo1 = M::EXPONENT.0 - M::EXPONENT.1 * o.pi_beta;
        let mut err_old = 1e-4_f64;
        let mut prev_rejected = false;
        // A trial stage left the domain or overflowed: retry with a smaller step; if that is
        // impossible the non-finiteness is genuine.
        let shrink_non_finite = |h: f64, floor: f64, t: f64| {
            if h <= floor {
                Err(IntegrationError::NonFinite { t })
            } else {
                Ok((h * o.fac_min).max(floor))
            }
        };

        loop {
            if stats.accepted + stats.rejected >= o.max_steps {
                return Err(IntegrationError::MaxSteps {
                    t,
                    max_steps: o.max_steps,
                });
            }
            // Land exactly on t_end: take the remainder if it is at most 1 % more than the
            // planned step (avoids a sliver of a last step), but never exceed h_max in adaptive
            // mode beyond rounding.
            let remaining = t_end - t;
            let last =
                remaining <= 1.01 * h && (o.fixed_step || remaining <= o.h_max * (1.0 + 1e-9));
            if last {
                h = remaining;
            }
            let t_new = if last { t_end } else { t + h };

            let trial = M::trial(&mut rhs, &mut stats, t, t_new, h, &x, &k1, o)?;
            // Error of the step (for the PI controller) and the proposed next step size.
            let (err, h_next) = if o.fixed_step {
                if !trial.finite {
                    return Err(IntegrationError::NonFinite { t });
                }
                (0.0, h_fixed)
            } else {
                let floor = floor_at(t);
                if !trial.finite {
                    stats.rejected += 1;
                    h = shrink_non_finite(h, floor, t)?;
                    prev_rejected = true;
                    continue;
                }
                let err = trial.err;
                let fac11 = err.powf(expo1);
                if err > 1.0 {
                    stats.rejected += 1;
                    if h <= floor {
                        return Err(IntegrationError::StepUnderflow { t, h, h_min: floor });
                    }
                    h = (h / (fac11 / o.safety).min(1.0 / o.fac_min)).max(floor);
                    prev_rejected = true;
                    continue;
                }
                // Lund stabilisation: divide by err_old^β (HNW II §IV.2, DOPRI5, DOP853).
                let fac = (fac11 / err_old.powf(o.pi_beta) / o.safety)
                    .clamp(1.0 / o.fac_max, 1.0 / o.fac_min);
                let mut h_next = h / fac;
                if prev_rejected {
                    // Do not grow right after a rejection (HNW I §II.4).
                    h_next = h_next.min(h);
                }
                (err, h_next.min(o.h_max).max(o.h_min))
            };

            // Accepted by the error test: derivative at the new point and dense output.
            let Some((k_new, r)) = M::complete(&mut rhs, &mut stats, t, t_new, h, &x, &k1, &trial)?
            else {
                // Only DOP853 evaluates after the error test; a non-finite value there is
                // handled like a non-finite trial stage.
                if o.fixed_step {
                    return Err(IntegrationError::NonFinite { t });
                }
                stats.rejected += 1;
                h = shrink_non_finite(h, floor_at(t), t)?;
                prev_rejected = true;
                continue;
            };
            if !o.fixed_step {
                err_old = err.max(1e-4);
                prev_rejected = false;
            }

            stats.accepted += 1;
            let x_new = trial.x_new;
            let mut dense = DenseStep {
                t_start: t,
                h,
                t_end: t_new,
                truncated: false,
                method: M::METHOD,
                r,
                x_end: x_new,
            };

            if n_ev > 0
                && let Some(hit) =
                    ev.process_step::<D, M, E, _>(events, &dense, &x_new, &k_new, o, &mut stats)?
            {
                dense.t_end = hit.t;
                dense.x_end = hit.x;
                dense.truncated = true;
                observer(&dense);
                return Ok(Solution {
                    t: hit.t,
                    x: hit.x,
                    event: Some(hit),
                    stats,
                    h_next,
                    event_counts: ev.counts,
                });
            }
            observer(&dense);

            t = t_new;
            x = x_new;
            k1 = k_new; // FSAL (DP5(4)) / first stage of the next step (DOP853)
            if last {
                return Ok(Solution {
                    t,
                    x,
                    event: None,
                    stats,
                    h_next,
                    event_counts: ev.counts,
                });
            }
            h = h_next;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The two Runge–Kutta schemes
// ---------------------------------------------------------------------------------------------

/// The result of the trial stages of one step.
struct Trial<const D: usize, K> {
    /// The propagated solution at `t + h`.
    x_new: SVector<f64, D>,
    /// Scaled error norm (accept when `≤ 1`); 0 in fixed-step mode.
    err: f64,
    /// Whether the solution and the error estimate are finite.
    finite: bool,
    /// Stage derivatives kept for [`Scheme::complete`].
    k: K,
}

/// Dense-output coefficient vectors `r0…r7` of a [`DenseStep`].
type DenseCoeffs<const D: usize> = [SVector<f64, D>; 8];

/// The method-specific part of a step.
trait Scheme<const D: usize> {
    /// The method implemented.
    const METHOD: Method;
    /// `(α0, α1)`: the controller exponent of `err` is `α0 − α1 β`.
    const EXPONENT: (f64, f64);
    /// Stage derivatives the completion needs besides `k1`.
    type Stages;

    /// [`DenseStep::eval`] of a step of this method, without the dispatch on the method.
    fn eval(dense: &DenseStep<D>, t: f64) -> SVector<f64, D>;

    /// Evaluate the stages of a step of size `h` from `(t, x)` with `k1 = f(t, x)` (ending at
    /// `t_new`, which is `t + h` up to rounding), the solution and, unless in fixed-step mode,
    /// the error estimate.
    fn trial<Er>(
        rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        stats: &mut Stats,
        t: f64,
        t_new: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        o: &IntegratorOptions,
    ) -> Result<Trial<D, Self::Stages>, Er>;

    /// Complete a step accepted by the error test: the derivative at the new point (the first
    /// stage of the next step) and the dense-output coefficients; `None` if a value needed for
    /// them is not finite.
    fn complete<Er>(
        rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        stats: &mut Stats,
        t: f64,
        t_new: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        trial: &Trial<D, Self::Stages>,
    ) -> Result<Option<(SVector<f64, D>, DenseCoeffs<D>)>, Er>;
}

/// Dormand–Prince 5(4), `DOPRI5`.
struct Dp54;

impl<const D: usize> Scheme<D> for Dp54 {
    const METHOD: Method = Method::DormandPrince54;
    const EXPONENT: (f64, f64) = (0.2, 0.75);
    /// `k3…k7` (`k2` has zero weight in the solution, the error and the dense output).
    type Stages = [SVector<f64, D>; 5];

    #[inline(always)]
    fn eval(dense: &DenseStep<D>, t: f64) -> SVector<f64, D> {
        dense.eval_dp54(t)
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
        let k2 = rhs(stats, t + C2 * h, &(x + k1 * (A21 * h)))?;
        let k3 = rhs(stats, t + C3 * h, &(x + (k1 * A31 + k2 * A32) * h))?;
        let k4 = rhs(
            stats,
            t + C4 * h,
            &(x + (k1 * A41 + k2 * A42 + k3 * A43) * h),
        )?;
        let k5 = rhs(
            stats,
            t + C5 * h,
            &(x + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
        )?;
        let k6 = rhs(
            stats,
            t_new,
            &(x + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
        )?;
        let x_new = x + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h;
        // FSAL: the 7th stage is f at the new point, needed by the error estimate.
        let k7 = rhs(stats, t_new, &x_new)?;
        let mut finite = all_finite(&x_new) && all_finite(&k7);
        let mut err = 0.0;
        if !o.fixed_step {
            let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
            if finite && all_finite(&e) {
                err = error_norm(&e, x, &x_new, o.atol, o.rtol);
            } else {
                finite = false;
            }
        }
        Ok(Trial {
            x_new,
            err,
            finite,
            k: [k3, k4, k5, k6, k7],
        })
    }

    #[inline(always)]
    fn complete<Er>(
        _rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        _stats: &mut Stats,
        _t: f64,
        _t_new: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        trial: &Trial<D, Self::Stages>,
    ) -> Result<Option<(SVector<f64, D>, DenseCoeffs<D>)>, Er> {
        let [k3, k4, k5, k6, k7] = &trial.k;
        let ydiff = trial.x_new - x;
        let bspl = k1 * h - ydiff;
        let zero = SVector::<f64, D>::zeros();
        Ok(Some((
            *k7,
            [
                *x,
                ydiff,
                bspl,
                ydiff - k7 * h - bspl,
                (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h,
                zero,
                zero,
                zero,
            ],
        )))
    }
}

/// Dormand–Prince 8(5,3), `DOP853`.
struct Dop853;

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
        use dop853::*;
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

    #[inline(always)]
    fn complete<Er>(
        rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        stats: &mut Stats,
        t: f64,
        t_new: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        trial: &Trial<D, Self::Stages>,
    ) -> Result<Option<(SVector<f64, D>, DenseCoeffs<D>)>, Er> {
        use dop853::*;
        let [k6, k7, k8, k9, k10, k11, k12] = &trial.k;
        let x_new = &trial.x_new;
        // Stage 13: f at the new point, the first stage of the next step.
        let k13 = rhs(stats, t_new, x_new)?;
        if !all_finite(&k13) {
            return Ok(None);
        }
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
            return Ok(None);
        }
        let ydiff = x_new - x;
        let bspl = k1 * h - ydiff;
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
        Ok(Some((
            k13,
            [*x, ydiff, bspl, ydiff - k13 * h - bspl, r4, r5, r6, r7],
        )))
    }
}

/// The combined error of `dop853.f`: with the RMS norms `n5 = ‖h e5‖` and `n3 = ‖h e3‖` (scale
/// `atol + rtol·max(|x|, |y|)`), `err = n5² / sqrt(n5² + 0.01 n3²)`.
fn dop853_error_norm<const D: usize>(
    e5: &SVector<f64, D>,
    e3: &SVector<f64, D>,
    h: f64,
    x: &SVector<f64, D>,
    y: &SVector<f64, D>,
    atol: f64,
    rtol: f64,
) -> f64 {
    if D == 0 {
        return 0.0;
    }
    let (mut s5, mut s3) = (0.0, 0.0);
    for i in 0..D {
        let sc = atol + rtol * x[i].abs().max(y[i].abs());
        let scaled = |e: f64| {
            if sc > 0.0 {
                e / sc
            } else if e == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        };
        s5 += scaled(e5[i]).powi(2);
        s3 += scaled(e3[i]).powi(2);
    }
    let deno = s5 + 0.01 * s3;
    if deno == 0.0 {
        0.0
    } else if !deno.is_finite() {
        // A component with zero scale and nonzero error, or overflow: reject.
        f64::INFINITY
    } else {
        h.abs() * s5 / (D as f64 * deno).sqrt()
    }
}

/// Starting step size, HNW I §II.4 (algorithm "(a)–(f)") with exponent `1/order` (1/5 as in
/// `DOPRI5`, 1/8 as in `DOP853`). The norms are RMS norms for both methods (`dop853.f` uses
/// unnormalised sums in part of it, which changes the guess by at most a factor `D^(1/16)`).
fn initial_step<const D: usize, Er>(
    rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
    stats: &mut Stats,
    t0: f64,
    x0: &SVector<f64, D>,
    f0: &SVector<f64, D>,
    span: f64,
    order: u32,
    o: &IntegratorOptions,
) -> Result<f64, Er> {
    // Components with a zero scale (atol = 0 and x = 0) are left out of these rough norms.
    let norm = |v: &SVector<f64, D>| {
        let mut s = 0.0;
        for i in 0..D {
            let sc = o.atol + o.rtol * x0[i].abs();
            if sc > 0.0 {
                s += (v[i] / sc).powi(2);
            }
        }
        (s / D.max(1) as f64).sqrt()
    };
    let d0 = norm(x0);
    let d1 = norm(f0);
    let mut h0 = 0.01 * d0 / d1;
    if d0 < 1e-5 || d1 < 1e-5 || !(h0.is_finite() && h0 > 0.0) {
        h0 = 1e-6;
    }
    h0 = h0.min(o.h_max).min(span);
    let f1 = rhs(stats, t0 + h0, &(x0 + f0 * h0))?;
    if !all_finite(&f1) {
        return Ok(h0);
    }
    let d2 = norm(&(f1 - f0)) / h0;
    let dmax = d1.max(d2);
    let h1 = if dmax <= 1e-15 || !dmax.is_finite() {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dmax).powf(1.0 / f64::from(order))
    };
    Ok((100.0 * h0).min(h1).min(o.h_max).min(span))
}

// ---------------------------------------------------------------------------------------------
// Event bookkeeping
// ---------------------------------------------------------------------------------------------

struct EventState {
    n: usize,
    specs: [EventSpec; MAX_EVENTS],
    armed: [bool; MAX_EVENTS],
    /// Values at the end of the last accepted step.
    g: [f64; MAX_EVENTS],
    counts: [usize; MAX_EVENTS],
}

/// For a crossing between values `ga` and `gb` in `dir`, the sign σ making `σ g` fall from
/// `≥ 0` to `< 0`.
fn crossing(dir: Direction, ga: f64, gb: f64) -> Option<f64> {
    let falling = ga >= 0.0 && gb < 0.0;
    let rising = ga <= 0.0 && gb > 0.0;
    match dir {
        Direction::Falling if falling => Some(1.0),
        Direction::Rising if rising => Some(-1.0),
        Direction::Either if falling => Some(1.0),
        Direction::Either if rising => Some(-1.0),
        _ => None,
    }
}

fn eval_events<const D: usize, E: EventSet<D> + ?Sized, Er>(
    events: &mut E,
    n: usize,
    t: f64,
    x: &SVector<f64, D>,
    out: &mut [f64; MAX_EVENTS],
    stats: &mut Stats,
) -> Result<(), IntegrationError<Er>> {
    eval_events_with(events, n, t, x, None, out, stats, None)
}

/// [`eval_events`], through [`EventSet::sample_values`] at an interior sample point when the
/// specs are given (then only the sampled events' values must be finite).
fn eval_events_with<const D: usize, E: EventSet<D> + ?Sized, Er>(
    events: &mut E,
    n: usize,
    t: f64,
    x: &SVector<f64, D>,
    rate: Option<&SVector<f64, D>>,
    out: &mut [f64; MAX_EVENTS],
    stats: &mut Stats,
    sample: Option<&[EventSpec; MAX_EVENTS]>,
) -> Result<(), IntegrationError<Er>> {
    stats.event_evals += 1;
    if let Some(specs) = sample {
        events.sample_values(t, x, &mut out[..n]);
        for i in 0..n {
            if !specs[i].sampled {
                out[i] = 0.0;
            }
        }
    } else if let Some(r) = rate {
        events.values_with_rate(t, x, r, &mut out[..n]);
    } else {
        events.values(t, x, &mut out[..n]);
    }
    match out[..n].iter().position(|g| !g.is_finite()) {
        Some(index) => Err(IntegrationError::NonFiniteEvent { index, t }),
        None => Ok(()),
    }
}

impl EventState {
    fn new<const D: usize, E: EventSet<D> + ?Sized, Er>(
        events: &mut E,
        n: usize,
        t0: f64,
        x0: &SVector<f64, D>,
        stats: &mut Stats,
    ) -> Result<Self, IntegrationError<Er>> {
        let mut s = EventState {
            n,
            specs: [EventSpec::terminal(Direction::Either); MAX_EVENTS],
            armed: [false; MAX_EVENTS],
            g: [0.0; MAX_EVENTS],
            counts: [0; MAX_EVENTS],
        };
        if n == 0 {
            return Ok(s);
        }
        eval_events(events, n, t0, x0, &mut s.g, stats)?;
        for i in 0..n {
            s.specs[i] = events.spec(i);
            s.armed[i] = !s.specs[i].arm_when_positive || s.g[i] > 0.0;
        }
        Ok(s)
    }

    /// Scan one accepted step for crossings; report non-terminal ones and return the earliest
    /// terminal one.
    fn process_step<const D: usize, M: Scheme<D>, E: EventSet<D> + ?Sized, Er>(
        &mut self,
        events: &mut E,
        dense: &DenseStep<D>,
        x_new: &SVector<f64, D>,
        k_new: &SVector<f64, D>,
        o: &IntegratorOptions,
        stats: &mut Stats,
    ) -> Result<Option<EventHit<D>>, IntegrationError<Er>> {
        let n = self.n;
        let m = o.event_samples;
        let mut ta = dense.t_start;
        let mut ga = self.g;
        let mut gb = [0.0; MAX_EVENTS];
        // End-point-only events: bracket over the whole step first, so their crossings can be
        // merged in time order with the sampled ones below.
        let mut g_end = [0.0; MAX_EVENTS];
        eval_events_with(
            events,
            n,
            dense.t_end,
            x_new,
            Some(k_new),
            &mut g_end,
            stats,
            None,
        )?;
        let mut unsampled = [(0.0_f64, 0_usize); MAX_EVENTS];
        let mut nu = 0;
        for i in 0..n {
            if self.specs[i].sampled || !self.armed[i] {
                continue;
            }
            if let Some(sigma) = crossing(self.specs[i].direction, ga[i], g_end[i]) {
                let tr = locate::<D, M, E, Er>(
                    events,
                    n,
                    i,
                    sigma,
                    (dense.t_start, ga[i]),
                    (dense.t_end, g_end[i]),
                    dense,
                    o,
                    stats,
                )?;
                unsampled[nu] = (tr, i);
                nu += 1;
            }
        }
        for j in 1..=m + 1 {
            let (tb, xb) = if j == m + 1 {
                (dense.t_end, *x_new)
            } else {
                let tb = dense.t_start + dense.h * (j as f64 / (m + 1) as f64);
                (tb, M::eval(dense, tb))
            };
            if j == m + 1 {
                gb = g_end;
            } else {
                eval_events_with(events, n, tb, &xb, None, &mut gb, stats, Some(&self.specs))?;
            }

            // Crossings in [ta, tb], located and sorted by time (ties: lower index first).
            let mut found = [(0.0_f64, 0_usize); MAX_EVENTS];
            let mut nf = 0;
            let insert =
                |found: &mut [(f64, usize); MAX_EVENTS], nf: &mut usize, tr: f64, i: usize| {
                    let mut k = *nf;
                    while k > 0 && found[k - 1].0 > tr {
                        found[k] = found[k - 1];
                        k -= 1;
                    }
                    found[k] = (tr, i);
                    *nf += 1;
                };
            for &(tr, i) in &unsampled[..nu] {
                if tr > ta && tr <= tb || (j == 1 && tr == ta) {
                    insert(&mut found, &mut nf, tr, i);
                }
            }
            for i in 0..n {
                if !self.armed[i] || !self.specs[i].sampled {
                    continue;
                }
                if let Some(sigma) = crossing(self.specs[i].direction, ga[i], gb[i]) {
                    let tr = locate::<D, M, E, Er>(
                        events,
                        n,
                        i,
                        sigma,
                        (ta, ga[i]),
                        (tb, gb[i]),
                        dense,
                        o,
                        stats,
                    )?;
                    insert(&mut found, &mut nf, tr, i);
                }
            }
            for &(tr, i) in &found[..nf] {
                self.counts[i] += 1;
                let xr = if tr == tb { xb } else { M::eval(dense, tr) };
                events.on_event(i, tr, &xr);
                if self.specs[i].terminal {
                    return Ok(Some(EventHit {
                        index: i,
                        t: tr,
                        x: xr,
                    }));
                }
                if self.specs[i].arm_when_positive {
                    self.armed[i] = false;
                }
            }
            for i in 0..n {
                if gb[i] > 0.0 && (self.specs[i].sampled || j == m + 1) {
                    self.armed[i] = true;
                }
            }
            ta = tb;
            ga = gb;
        }
        self.g = ga;
        Ok(None)
    }
}

/// Illinois regula falsi on `u = σ g_i` along the dense output, keeping `u(a) ≥ 0 > u(b)`, until
/// `b − a ≤ event_tolerance`; returns `b` (the first point known to be past the crossing).
fn locate<const D: usize, M: Scheme<D>, E: EventSet<D> + ?Sized, Er>(
    events: &mut E,
    n: usize,
    i: usize,
    sigma: f64,
    (mut a, ga): (f64, f64),
    (mut b, gb): (f64, f64),
    dense: &DenseStep<D>,
    o: &IntegratorOptions,
    stats: &mut Stats,
) -> Result<f64, IntegrationError<Er>> {
    let tol = o.event_tolerance;
    let (mut ua, mut ub) = (sigma * ga, sigma * gb);
    let mut buf = [0.0; MAX_EVENTS];
    // Which end was replaced last: +1 = a, −1 = b.
    let mut side = 0;
    for iter in 0..200 {
        if b - a <= tol {
            break;
        }
        let mid = 0.5 * (a + b);
        // Regula falsi (ub < 0 ≤ ua, so the denominator is negative) kept at least tol/2 inside
        // the bracket so that it shrinks by at least that much; plain bisection as a fallback.
        let mut t = if iter < 60 {
            (b - ub * (b - a) / (ub - ua)).clamp(a + 0.5 * tol, b - 0.5 * tol)
        } else {
            mid
        };
        if !(t > a && t < b) {
            t = mid;
            if !(t > a && t < b) {
                break; // bracket at floating-point resolution
            }
        }
        eval_events(events, n, t, &M::eval(dense, t), &mut buf, stats)?;
        let u = sigma * buf[i];
        if u < 0.0 {
            b = t;
            ub = u;
            if side == -1 {
                ua *= 0.5; // a retained twice: Illinois modification
            }
            side = -1;
        } else {
            a = t;
            ua = u;
            if side == 1 {
                ub *= 0.5;
            }
            side = 1;
        }
    }
    Ok(b)
}

#[cfg(test)]
mod tableau_tests {
    //! The DOP853 coefficients against the Runge–Kutta order conditions, tree by tree (Butcher):
    //! every rooted tree `τ` with `ρ(τ) ≤ 8` gives `Σ b_i Φ_i(τ) = 1/γ(τ)`. This checks each
    //! transcribed digit that matters in double precision, independently of any ODE.

    use super::dop853::*;

    const S: usize = 16;

    struct Tree {
        order: usize,
        gamma: f64,
        /// `Φ_i(τ) = Π_children (A Φ(child))_i` for the stages i.
        phi: [f64; S],
    }

    /// All rooted trees with at most `max` vertices (1, 1, 2, 4, 9, 20, 48, 115 of each order).
    fn trees(a: &[[f64; S]; S], max: usize) -> Vec<Tree> {
        fn multisets(
            trees: &[Tree],
            remaining: usize,
            first: usize,
            current: &mut Vec<usize>,
            out: &mut Vec<Vec<usize>>,
        ) {
            if remaining == 0 {
                out.push(current.clone());
                return;
            }
            for k in first..trees.len() {
                if trees[k].order <= remaining {
                    current.push(k);
                    multisets(trees, remaining - trees[k].order, k, current, out);
                    current.pop();
                }
            }
        }
        let mut all: Vec<Tree> = Vec::new();
        for n in 1..=max {
            let mut children = Vec::new();
            multisets(&all, n - 1, 0, &mut Vec::new(), &mut children);
            for ch in children {
                let mut gamma = n as f64;
                let mut phi = [1.0; S];
                for &k in &ch {
                    gamma *= all[k].gamma;
                    for i in 0..S {
                        phi[i] *= (0..S).map(|j| a[i][j] * all[k].phi[j]).sum::<f64>();
                    }
                }
                all.push(Tree {
                    order: n,
                    gamma,
                    phi,
                });
            }
        }
        all
    }

    fn weights(entries: &[(usize, f64)]) -> [f64; S] {
        let mut w = [0.0; S];
        for &(i, v) in entries {
            w[i - 1] = v;
        }
        w
    }

    fn dot(x: &[f64; S], y: &[f64; S]) -> f64 {
        x.iter().zip(y).map(|(p, q)| p * q).sum()
    }

    #[test]
    fn dop853_tableau_satisfies_the_order_conditions() {
        let a_entries = [
            (2, 1, A21),
            (3, 1, A31),
            (3, 2, A32),
            (4, 1, A41),
            (4, 3, A43),
            (5, 1, A51),
            (5, 3, A53),
            (5, 4, A54),
            (6, 1, A61),
            (6, 4, A64),
            (6, 5, A65),
            (7, 1, A71),
            (7, 4, A74),
            (7, 5, A75),
            (7, 6, A76),
            (8, 1, A81),
            (8, 4, A84),
            (8, 5, A85),
            (8, 6, A86),
            (8, 7, A87),
            (9, 1, A91),
            (9, 4, A94),
            (9, 5, A95),
            (9, 6, A96),
            (9, 7, A97),
            (9, 8, A98),
            (10, 1, A101),
            (10, 4, A104),
            (10, 5, A105),
            (10, 6, A106),
            (10, 7, A107),
            (10, 8, A108),
            (10, 9, A109),
            (11, 1, A111),
            (11, 4, A114),
            (11, 5, A115),
            (11, 6, A116),
            (11, 7, A117),
            (11, 8, A118),
            (11, 9, A119),
            (11, 10, A1110),
            (12, 1, A121),
            (12, 4, A124),
            (12, 5, A125),
            (12, 6, A126),
            (12, 7, A127),
            (12, 8, A128),
            (12, 9, A129),
            (12, 10, A1210),
            (12, 11, A1211),
            (14, 1, A141),
            (14, 7, A147),
            (14, 8, A148),
            (14, 9, A149),
            (14, 10, A1410),
            (14, 11, A1411),
            (14, 12, A1412),
            (14, 13, A1413),
            (15, 1, A151),
            (15, 6, A156),
            (15, 7, A157),
            (15, 8, A158),
            (15, 11, A1511),
            (15, 12, A1512),
            (15, 13, A1513),
            (15, 14, A1514),
            (16, 1, A161),
            (16, 6, A166),
            (16, 7, A167),
            (16, 8, A168),
            (16, 9, A169),
            (16, 13, A1613),
            (16, 14, A1614),
            (16, 15, A1615),
        ];
        let c_entries = [
            (2, C2),
            (3, C3),
            (4, C4),
            (5, C5),
            (6, C6),
            (7, C7),
            (8, C8),
            (9, C9),
            (10, C10),
            (11, C11),
            (14, C14),
            (15, C15),
            (16, C16),
        ];
        let b_entries = [
            (1, B1),
            (6, B6),
            (7, B7),
            (8, B8),
            (9, B9),
            (10, B10),
            (11, B11),
            (12, B12),
        ];
        let er_entries = [
            (1, ER1),
            (6, ER6),
            (7, ER7),
            (8, ER8),
            (9, ER9),
            (10, ER10),
            (11, ER11),
            (12, ER12),
        ];
        let d4_entries = [
            (1, D41),
            (6, D46),
            (7, D47),
            (8, D48),
            (9, D49),
            (10, D410),
            (11, D411),
            (12, D412),
            (13, D413),
            (14, D414),
            (15, D415),
            (16, D416),
        ];
        let d5_entries = [
            (1, D51),
            (6, D56),
            (7, D57),
            (8, D58),
            (9, D59),
            (10, D510),
            (11, D511),
            (12, D512),
            (13, D513),
            (14, D514),
            (15, D515),
            (16, D516),
        ];
        let d6_entries = [
            (1, D61),
            (6, D66),
            (7, D67),
            (8, D68),
            (9, D69),
            (10, D610),
            (11, D611),
            (12, D612),
            (13, D613),
            (14, D614),
            (15, D615),
            (16, D616),
        ];
        let d7_entries = [
            (1, D71),
            (6, D76),
            (7, D77),
            (8, D78),
            (9, D79),
            (10, D710),
            (11, D711),
            (12, D712),
            (13, D713),
            (14, D714),
            (15, D715),
            (16, D716),
        ];

        let mut a = [[0.0; S]; S];
        for (i, j, v) in a_entries {
            a[i - 1][j - 1] = v;
        }
        let mut c = weights(&c_entries);
        c[11] = 1.0; // stage 12 at t + h
        c[12] = 1.0; // stage 13: f at the new point
        let b = weights(&b_entries);
        a[12] = b;
        let er = weights(&er_entries);
        let bhh = weights(&[(1, BHH1), (9, BHH2), (12, BHH3)]);
        let d = [
            weights(&d4_entries),
            weights(&d5_entries),
            weights(&d6_entries),
            weights(&d7_entries),
        ];

        // Row sums give the nodes.
        for i in 1..S {
            let sum: f64 = a[i].iter().sum();
            assert!(
                (sum - c[i]).abs() < 1e-13,
                "stage {}: Σa = {sum}, c = {}",
                i + 1,
                c[i]
            );
        }
        let trees = trees(&a, 8);
        assert_eq!(trees.len(), 200);
        for (k, t) in trees.iter().enumerate() {
            // Order 8 of the propagated solution (b has weights on stages 1..=12 only).
            let r = dot(&b, &t.phi) - 1.0 / t.gamma;
            assert!(
                r.abs() < 1e-13,
                "tree {k} (order {}): residual {r}",
                t.order
            );
            // The 5th-order estimate vanishes on trees up to order 5, and not beyond.
            let r5 = dot(&er, &t.phi);
            if t.order <= 5 {
                assert!(r5.abs() < 1e-13, "er, tree {k} (order {}): {r5}", t.order);
            }
            // The 3rd-order embedded weights.
            if t.order <= 3 {
                let r3 = dot(&bhh, &t.phi) - 1.0 / t.gamma;
                assert!(r3.abs() < 1e-14, "bhh, tree {k}: {r3}");
            }
        }
        assert!(
            trees
                .iter()
                .any(|t| t.order == 6 && dot(&er, &t.phi).abs() > 1e-6)
        );

        // The continuous extension u(θ) = x + h Σ b_i(θ) k_i (see DenseStep) has order 7:
        // Σ b_i(θ) Φ_i(τ) = θ^ρ/γ for ρ(τ) ≤ 7, and not for all trees of order 8.
        let mut e1 = [0.0; S];
        e1[0] = 1.0;
        let mut e13 = [0.0; S];
        e13[12] = 1.0;
        for theta in [0.1, 0.3, 0.5, 0.7, 0.9] {
            let t1 = 1.0 - theta;
            let mut bt = [0.0; S];
            for i in 0..S {
                let p = d[0][i] + theta * (d[1][i] + t1 * (d[2][i] + theta * d[3][i]));
                let r2 = e1[i] - b[i];
                let r3 = b[i] - e13[i] - r2;
                bt[i] = theta * (b[i] + t1 * (r2 + theta * (r3 + t1 * p)));
            }
            let mut worst8 = 0.0f64;
            for (k, t) in trees.iter().enumerate() {
                let r = dot(&bt, &t.phi) - theta.powi(t.order as i32) / t.gamma;
                if t.order <= 7 {
                    assert!(
                        r.abs() < 1e-13,
                        "dense θ = {theta}, tree {k} (order {}): {r}",
                        t.order
                    );
                } else {
                    worst8 = worst8.max(r.abs());
                }
            }
            assert!(
                worst8 > 1e-7,
                "θ = {theta}: dense output unexpectedly of order 8"
            );
        }
    }
}
