//! Every vector matrix-multiply kernel this machine runs gives the scalar kernel's bits, for
//! every layout, edge tile and block split, and the products are right (against an f64 sum),
//! natively and in wasm (where one tile call runs many row blocks); on
//! x86-64 with AVX the products run through a vector kernel, so the comparison is never the
//! scalar kernel against itself there.

use snakelab::nn::gemm::{KC, Kernel, gemm_with};
use snakelab::rng::Rng;

fn fill(rng: &mut Rng, n: usize) -> Vec<f32> {
    let mut v = vec![0.0; n];
    rng.fill_normal(&mut v);
    v
}

fn reference(m: usize, n: usize, k: usize, a: &[f32], ta: bool, b: &[f32], tb: bool) -> Vec<f64> {
    let mut c = vec![0.0; m * n];
    for i in 0..m {
        for j in 0..n {
            c[i * n + j] = (0..k)
                .map(|kk| {
                    let x = if ta { a[kk * m + i] } else { a[i * k + kk] };
                    let y = if tb { b[j * k + kk] } else { b[kk * n + j] };
                    x as f64 * y as f64
                })
                .sum();
        }
    }
    c
}

const SHAPES: &[(usize, usize, usize)] = &[
    (1, 1, 1),
    (1, 2, 256),
    (3, 5, 7),
    (7, 33, 9),
    (256, 64, 64),
    (33, 31, 17),
    (256, 1, 64),
    (2, 300, 5),
    (17, 40, KC + 3),
    (64, 20, 2 * KC + 1),
    (5, 12, 40),
    (1, 300, 70),
    (1, 256, 256),
    (1, 64, 33),
];

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn all_kernels_give_the_scalar_kernels_bits() {
    let mut rng = Rng::seed(11);
    let kernels: Vec<Kernel> =
        Kernel::available().into_iter().filter(|&k| k != Kernel::Scalar).collect();
    println!("vector kernels here: {kernels:?}; gemm runs {:?}", Kernel::best());
    if kernels.is_empty() {
        println!("no vector kernel on this machine: only the scalar kernel's products are checked");
    }
    for &(m, n, k) in SHAPES {
        let a = fill(&mut rng, m * k);
        let b = fill(&mut rng, k * n);
        let c0 = fill(&mut rng, m * n);
        for (ta, tb, acc) in
            [(false, false, false), (true, false, true), (false, true, false), (true, true, true)]
        {
            let run = |kernel| {
                let mut c = c0.clone();
                gemm_with(kernel, m, n, k, &a, ta, &b, tb, &mut c, acc);
                c
            };
            let scalar = run(Kernel::Scalar);
            let exact = reference(m, n, k, &a, ta, &b, tb);
            for (i, (&got, &want)) in scalar.iter().zip(&exact).enumerate() {
                let want = want + if acc { c0[i] as f64 } else { 0.0 };
                assert!(
                    (got as f64 - want).abs() <= 1e-4 * (k as f64).sqrt() * (1.0 + want.abs()),
                    "{m}x{n}x{k} ta={ta} tb={tb}: {got} vs {want}"
                );
            }
            for &kernel in &kernels {
                let bits: Vec<u32> = run(kernel).iter().map(|x| x.to_bits()).collect();
                let scalar_bits: Vec<u32> = scalar.iter().map(|x| x.to_bits()).collect();
                assert!(
                    bits == scalar_bits,
                    "{kernel:?} differs from the scalar kernel on {m}x{n}x{k} ta={ta} tb={tb} acc={acc}"
                );
            }
        }
    }
}

/// `gemm` (through [`Kernel::best`]) takes the widest vector kernel the CPU has, and that kernel
/// runs rather than falling back to the scalar one.
#[cfg(target_arch = "x86_64")]
#[test]
fn gemm_uses_the_avx_kernels_where_the_cpu_has_them() {
    let want = if std::arch::is_x86_feature_detected!("avx512f") {
        Kernel::Avx512
    } else if std::arch::is_x86_feature_detected!("avx") {
        Kernel::Avx
    } else {
        println!("no AVX on this CPU: gemm runs the scalar kernel");
        Kernel::Scalar
    };
    assert_eq!(Kernel::best(), want);
    assert!(want.supported(), "{want:?} is chosen but would fall back to the scalar kernel");
    assert!(Kernel::available().contains(&want));
}
