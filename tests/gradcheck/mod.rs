//! What the gradient checks share: central finite differences of an f64 reference, and the
//! comparison |g − fd| ≤ 1e-3·max(|fd|, 1e-3·max|fd|).

use snakelab::rng::Rng;

const H: f64 = 1e-6;

/// Checks `analytic` against `fd` element-wise with the bound in the module docs.
pub fn assert_close(what: &str, analytic: &[f32], fd: &[f64]) {
    assert_eq!(analytic.len(), fd.len(), "{what}: lengths");
    let scale = fd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0, "{what}: all finite differences are zero, the check would be empty");
    for (i, (&g, &f)) in analytic.iter().zip(fd).enumerate() {
        let err = (g as f64 - f).abs();
        let bound = 1e-3 * f.abs().max(1e-3 * scale);
        assert!(
            err <= bound,
            "{what}[{i}]: analytic {g} vs finite difference {f} (error {err:.3e} > {bound:.3e})"
        );
    }
}

/// Central difference of `f` at `x` along every coordinate.
pub fn finite_diff(x: &[f64], mut f: impl FnMut(&[f64]) -> f64) -> Vec<f64> {
    let mut x = x.to_vec();
    (0..x.len())
        .map(|i| {
            let orig = x[i];
            x[i] = orig + H;
            let up = f(&x);
            x[i] = orig - H;
            let down = f(&x);
            x[i] = orig;
            (up - down) / (2.0 * H)
        })
        .collect()
}

pub fn randn(rng: &mut Rng, n: usize, scale: f32) -> Vec<f32> {
    let mut v = vec![0.0; n];
    rng.fill_normal(&mut v);
    v.iter_mut().for_each(|x| *x *= scale);
    v
}

pub fn f64s(v: &[f32]) -> Vec<f64> {
    v.iter().map(|&x| x as f64).collect()
}
