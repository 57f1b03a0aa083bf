use super::*;

#[test]
fn rationals_reduce() {
    assert_eq!(Q::new(2, -4), Q::new(-1, 2));
    assert_eq!(Q::new(1, 3).add(Q::new(1, 6)), Q::HALF);
    assert_eq!(Q::new(2, 3).mul(Q::new(3, 4)), Q::HALF);
    assert_eq!(Q::HALF.literal(), "0.5");
    assert_eq!(Q::int(-3).literal(), "-3.0");
}

#[test]
fn hash_consing_shares_equal_expressions() {
    let mut a = Arena::new();
    let x = a.sym("x");
    let y = a.sym("y");
    let e1 = a.add(x, y);
    let e2 = a.add(y, x);
    assert_eq!(e1, e2);
    let p1 = a.mul(e1, x);
    let p2 = a.mul(x, e2);
    assert_eq!(p1, p2);
}

#[test]
fn trig_identities_collapse() {
    let mut a = Arena::new();
    let x = a.sym("x");
    let y = a.sym("y");
    let (sx, cx, sy, cy) = (a.sin(x), a.cos(x), a.sin(y), a.cos(y));
    // sin x sin y + cos x cos y = cos(x − y)
    let l = {
        let p = a.mul(sx, sy);
        let q = a.mul(cx, cy);
        a.add(p, q)
    };
    let xmy = a.sub(x, y);
    let r = a.cos(xmy);
    assert_eq!(l, r);
    // sin² + cos² = 1
    let s2 = a.mul(sx, sx);
    let c2 = a.mul(cx, cx);
    let one = a.add(s2, c2);
    assert_eq!(a.as_const(one), Some(Q::ONE));
    // sin(−x) = −sin x
    let mx = a.neg(x);
    let smx = a.sin(mx);
    let nsx = a.neg(sx);
    assert_eq!(smx, nsx);
}

#[test]
fn derivatives_match_finite_differences() {
    let mut a = Arena::new();
    let x = a.sym("x");
    let y = a.sym("y");
    let xy = a.add(x, y);
    let s = a.sin(xy);
    let c = a.cos(x);
    let x2 = a.mul(x, x);
    let e = {
        let t = a.mul(s, c);
        let t = a.mul(t, x2);
        a.add(t, y)
    };
    let de = a.diff(e, x);
    let f = |a: &Arena, id: Id, xv: f64| a.eval(id, &|n: &str| if n == "x" { xv } else { 0.7 });
    let x0 = 0.3;
    let h = 1e-6;
    let fd = (f(&a, e, x0 + h) - f(&a, e, x0 - h)) / (2.0 * h);
    assert!(
        (f(&a, de, x0) - fd).abs() < 1e-8,
        "{} vs {}",
        f(&a, de, x0),
        fd
    );
    // memoised: same id twice
    assert_eq!(a.diff(e, x), de);
}
