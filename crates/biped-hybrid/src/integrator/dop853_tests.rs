//! The DOP853 coefficients against the Runge–Kutta order conditions, tree by tree (Butcher):
//! every rooted tree `τ` with `ρ(τ) ≤ 8` gives `Σ b_i Φ_i(τ) = 1/γ(τ)`. This checks each
//! transcribed digit that matters in double precision, independently of any ODE.

use super::dop853::coeffs::*;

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
