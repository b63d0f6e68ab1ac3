//! The layers' element-wise passes over a whole batch (bias and activation forward, the
//! activation's derivative and the bias gradient backward), compiled for the widest lanes the
//! machine has. An x86-64 build targets SSE2, so without this these loops ran 4 lanes wide
//! beside AVX-512 products and took about a fifth of a (64, 64) SAC update. Every element sees
//! the same operations in the same order whatever the lanes (an add, a select, a sum over the
//! rows in order), so the bits are those of the plain loops.

use crate::nn::activation::Activation;

/// Defines `fn $name` whose body runs compiled with AVX-512F, else AVX, when this x86-64
/// machine has them, and as plain code elsewhere (wasm's simd128 is a build setting). For loops
/// whose bits do not depend on the lanes (also Adam's update).
macro_rules! widest {
    ($(#[$doc:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $body:block) => {
        $(#[$doc])*
        $vis fn $name($($arg: $ty),*) {
            #[inline(always)]
            fn body($($arg: $ty),*) $body
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                unsafe fn avx512($($arg: $ty),*) {
                    body($($arg),*)
                }
                #[target_feature(enable = "avx")]
                unsafe fn avx($($arg: $ty),*) {
                    body($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: this machine has AVX-512F.
                    return unsafe { avx512($($arg),*) };
                }
                if std::arch::is_x86_feature_detected!("avx") {
                    // SAFETY: this machine has AVX.
                    return unsafe { avx($($arg),*) };
                }
            }
            body($($arg),*)
        }
    };
}
pub(crate) use widest;

widest! {
    /// Adds `bias` to every row of `y` (rows `bias.len()` wide), then applies `activation` when
    /// given (a hidden layer; the output layer is linear).
    pub(crate) fn bias_activation(y: &mut [f32], bias: &[f32], activation: Option<Activation>) {
        // One pass per row.
        for row in y.chunks_exact_mut(bias.len()) {
            let pairs = row.iter_mut().zip(bias);
            match activation {
                Some(activation) => pairs.for_each(|(y, b)| *y = activation.of(*y + b)),
                None => pairs.for_each(|(y, b)| *y += b),
            }
        }
    }
}

widest! {
    /// [`Activation::backprop`] over a whole batch.
    pub(crate) fn backprop(activation: Activation, y: &[f32], d: &mut [f32]) {
        activation.backprop(y, d)
    }
}

widest! {
    /// Adds each row of `rows` (rows `sum.len()` wide) into `sum`, first row first: a bias's
    /// gradient over a batch.
    pub(crate) fn add_rows(sum: &mut [f32], rows: &[f32]) {
        for row in rows.chunks_exact(sum.len()) {
            sum.iter_mut().zip(row).for_each(|(s, r)| *s += r);
        }
    }
}
