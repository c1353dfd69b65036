//! The network: linear layers with Tanh between them (PyTorch's layout: a weight is
//! `[out, in]`, row-major), forward and backward over a batch, and the masked categorical
//! distribution of sb3-contrib (`where(mask, logits, -1e8)`; entropy over legal actions).

use crate::rng::Rng;

/// The logit given to an illegal action, as sb3-contrib's `MaskableCategorical`.
pub const MASK_FILL: f32 = -1e8;

#[derive(Clone, Debug, PartialEq)]
pub struct Linear {
    pub n_in: usize,
    pub n_out: usize,
    /// `[n_out, n_in]`, row-major.
    pub w: Vec<f32>,
    pub b: Vec<f32>,
}

/// Whether the kernels may run their AVX2 build (std caches the CPUID answer: one load).
///
/// The binary is built for baseline x86-64 (SSE2), so that it runs anywhere; the hot loops
/// ([`Linear::forward_batch`], [`Linear::backward_batch`], and Adam's step in ppo.rs) are
/// compiled a second time with AVX2 enabled and chosen at run time (on other
/// architectures there is only the portable build). Both builds are the same Rust code (but
/// for [`dot4_avx2`], written with intrinsics in place of [`dot4`]), and Rust never fuses a
/// multiply and an add (FMA is not enabled either), so the AVX2 build performs the same
/// IEEE operations in the same order, only eight lanes to a register instead of four: the
/// bits are the same on every CPU.
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

/// The dot product, eight lanes at a time (so the compiler vectorises it).
#[inline(always)]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    // Hidden from the optimiser: seeing the pairwise sum below, LLVM vectorised the loop
    // into half-used registers and shuffles (2 instructions per product, 1 without). The
    // lanes and their order of additions are the same either way.
    let acc = std::hint::black_box(acc);
    let mut s = sum_lanes(acc);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// The eight lanes of a dot product's accumulator, added pairwise (the order both [`dot`]
/// and [`dot4`] keep).
#[inline(always)]
fn sum_lanes(a: [f32; 8]) -> f32 {
    ((a[0] + a[4]) + (a[1] + a[5])) + ((a[2] + a[6]) + (a[3] + a[7]))
}

/// [`dot`] of `w` with four vectors at once: `w` is loaded once for the four. Each result
/// is computed exactly as `dot` computes it (the same lanes, the same order of additions),
/// so a batch gives the numbers one sample at a time gives.
#[inline(always)]
fn dot4(w: &[f32], x: [&[f32]; 4]) -> [f32; 4] {
    let mut acc = [[0.0f32; 8]; 4];
    let full = w.len() / 8 * 8;
    // Chunks zipped rather than indexed: no bounds checks in the loop.
    let [x0, x1, x2, x3] = x.map(|x| x.chunks_exact(8));
    let chunks = w.chunks_exact(8).zip(x0).zip(x1).zip(x2).zip(x3);
    for ((((wc, x0), x1), x2), x3) in chunks {
        for (acc, xc) in acc.iter_mut().zip([x0, x1, x2, x3]) {
            for k in 0..8 {
                acc[k] += wc[k] * xc[k];
            }
        }
    }
    let acc = std::hint::black_box(acc);
    let mut out = [0.0f32; 4];
    for ((out, a), x) in out.iter_mut().zip(acc).zip(x) {
        let mut s = sum_lanes(a);
        for (wi, xi) in w[full..].iter().zip(&x[full..]) {
            s += wi * xi;
        }
        *out = s;
    }
    out
}

/// [`dot4`] in AVX2 intrinsics (no FMA): the same lanes and order of additions, so the
/// same bits. The compiler vectorises [`dot4`]'s loop well but not what follows it, which
/// runs once per weight row and four samples: the sums of the accumulators' lanes take ten
/// instructions here for the four, against about forty, and the elements past the last
/// chunk are added for the four samples at once.
///
/// # Safety
///
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn dot4_avx2(w: &[f32], x: [&[f32]; 4]) -> [f32; 4] {
    use std::arch::x86_64::*;
    let n = w.len();
    let full = n / 8 * 8;
    let x = [&x[0][..n], &x[1][..n], &x[2][..n], &x[3][..n]];
    let mut acc = [_mm256_setzero_ps(); 4];
    for c in (0..full).step_by(8) {
        // SAFETY: c + 8 <= full <= n, the length of w and of each x.
        let wc = unsafe { _mm256_loadu_ps(w.as_ptr().add(c)) };
        for (acc, x) in acc.iter_mut().zip(x) {
            let xc = unsafe { _mm256_loadu_ps(x.as_ptr().add(c)) };
            *acc = _mm256_add_ps(*acc, _mm256_mul_ps(wc, xc));
        }
    }
    // sum_lanes of each accumulator a: t = [a0+a4, a1+a5, a2+a6, a3+a7] (accumulators 0 and
    // 1 in the halves of one register, 2 and 3 in another), then (t0+t1) + (t2+t3) by two
    // horizontal adds, which leave the four sums in the order 0, 2 | 1, 3.
    let halves = |a, b| {
        let lo = _mm256_permute2f128_ps::<0x20>(a, b);
        let hi = _mm256_permute2f128_ps::<0x31>(a, b);
        _mm256_add_ps(lo, hi)
    };
    let h = _mm256_hadd_ps(halves(acc[0], acc[1]), halves(acc[2], acc[3]));
    let h = _mm256_hadd_ps(h, h);
    let mut sums = _mm_unpacklo_ps(_mm256_castps256_ps128(h), _mm256_extractf128_ps::<1>(h));
    // The elements past the last chunk, one after another (as dot), the four samples side
    // by side.
    for i in full..n {
        let xi = _mm_setr_ps(x[0][i], x[1][i], x[2][i], x[3][i]);
        sums = _mm_add_ps(sums, _mm_mul_ps(_mm_set1_ps(w[i]), xi));
    }
    let mut out = [0.0f32; 4];
    // SAFETY: out has room for four.
    unsafe { _mm_storeu_ps(out.as_mut_ptr(), sums) };
    out
}

#[inline(always)]
fn axpy(y: &mut [f32], a: f32, x: &[f32]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += a * x;
    }
}

impl Linear {
    pub fn zeros(n_in: usize, n_out: usize) -> Linear {
        Linear {
            n_in,
            n_out,
            w: vec![0.0; n_in * n_out],
            b: vec![0.0; n_out],
        }
    }

    /// Orthogonal weights with `gain` (as `torch.nn.init.orthogonal_`), zero bias.
    pub fn orthogonal(n_in: usize, n_out: usize, gain: f32, rng: &mut Rng) -> Linear {
        let mut l = Linear::zeros(n_in, n_out);
        l.w = orthogonal(n_out, n_in, gain, rng);
        l
    }

    /// `y = W x + b` for one input.
    pub fn forward(&self, x: &[f32], y: &mut [f32]) {
        self.forward_batch(x, 1, y);
    }

    /// `y = W x + b` for each of `batch` inputs (rows of `x`, rows of `y`), in the AVX2
    /// build when the CPU has it (see `avx2` in this module).
    pub fn forward_batch(&self, x: &[f32], batch: usize, y: &mut [f32]) {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            #[target_feature(enable = "avx2")]
            unsafe fn build(l: &Linear, x: &[f32], batch: usize, y: &mut [f32]) {
                // SAFETY (of dot4_avx2): this build runs only on a CPU with AVX2.
                l.forward_rows(x, batch, y, |w, x| unsafe { dot4_avx2(w, x) })
            }
            // SAFETY: the CPU has AVX2.
            return unsafe { build(self, x, batch, y) };
        }
        self.forward_rows(x, batch, y, dot4)
    }

    /// [`Linear::forward_batch`]'s body. Four samples at a time share each weight row's
    /// loads (`dot4`: [`dot4`] or [`dot4_avx2`], which give the same bits); the rest go one
    /// by one ([`dot`]), with the same bits again.
    #[inline(always)]
    fn forward_rows(
        &self,
        x: &[f32],
        batch: usize,
        y: &mut [f32],
        dot4: impl Fn(&[f32], [&[f32]; 4]) -> [f32; 4],
    ) {
        let (n_in, n_out) = (self.n_in, self.n_out);
        let row = |s: usize| &x[s * n_in..(s + 1) * n_in];
        let w = |o: usize| &self.w[o * n_in..(o + 1) * n_in];
        let blocked = batch / 4 * 4;
        for s in (0..blocked).step_by(4) {
            let x = [row(s), row(s + 1), row(s + 2), row(s + 3)];
            for o in 0..n_out {
                let d = dot4(w(o), x);
                for (j, d) in d.into_iter().enumerate() {
                    y[(s + j) * n_out + o] = self.b[o] + d;
                }
            }
        }
        for s in blocked..batch {
            let (x, y) = (row(s), &mut y[s * n_out..(s + 1) * n_out]);
            for (o, y) in y.iter_mut().enumerate() {
                *y = self.b[o] + dot(w(o), x);
            }
        }
    }

    /// Adds the gradient of `batch` samples into `grad` (`x`: the inputs, `g`: d loss / d
    /// output, both rows per sample) and, if `gin` is given, d loss / d input into it; in the
    /// AVX2 build when the CPU has it (see `avx2` in this module).
    pub fn backward_batch(
        &self,
        x: &[f32],
        g: &[f32],
        batch: usize,
        grad: &mut Linear,
        gin: Option<&mut [f32]>,
    ) {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            #[target_feature(enable = "avx2")]
            unsafe fn build(
                l: &Linear,
                x: &[f32],
                g: &[f32],
                batch: usize,
                grad: &mut Linear,
                gin: Option<&mut [f32]>,
            ) {
                l.backward_batch_portable(x, g, batch, grad, gin)
            }
            // SAFETY: the CPU has AVX2.
            return unsafe { build(self, x, g, batch, grad, gin) };
        }
        self.backward_batch_portable(x, g, batch, grad, gin)
    }

    /// [`Linear::backward_batch`]'s body: each weight row `W[o]` gets `g[s][o] x_s` sample
    /// after sample, and each sample's input gradient gets `g[s][o] W[o]` output after
    /// output, one [`axpy`] each. (The two loops run apart: each sum keeps its order, and
    /// iterating over whole rows needs no bounds checks.) A zero `g[s][o]` (an illegal
    /// action's logit) adds nothing and is skipped.
    #[inline(always)]
    fn backward_batch_portable(
        &self,
        x: &[f32],
        g: &[f32],
        batch: usize,
        grad: &mut Linear,
        gin: Option<&mut [f32]>,
    ) {
        let (n_in, n_out) = (self.n_in, self.n_out);
        let (x, g) = (&x[..batch * n_in], &g[..batch * n_out]);
        if n_in == 0 || n_out == 0 {
            // No weights (and no chunks of no elements): only the bias has a gradient.
            for (o, b) in grad.b.iter_mut().enumerate() {
                for gs in g.chunks_exact(n_out) {
                    if gs[o] != 0.0 {
                        *b += gs[o];
                    }
                }
            }
            return;
        }
        for (xs, gs) in x.chunks_exact(n_in).zip(g.chunks_exact(n_out)) {
            let rows = grad.w.chunks_exact_mut(n_in).zip(&mut grad.b).zip(gs);
            for ((w, b), &go) in rows {
                if go != 0.0 {
                    *b += go;
                    axpy(w, go, xs);
                }
            }
        }
        if let Some(gin) = gin {
            for (gi, gs) in gin.chunks_exact_mut(n_in).zip(g.chunks_exact(n_out)) {
                for (w, &go) in self.w.chunks_exact(n_in).zip(gs) {
                    if go != 0.0 {
                        axpy(gi, go, w);
                    }
                }
            }
        }
    }

    pub fn params(&self) -> usize {
        self.w.len() + self.b.len()
    }
}

/// A rows × cols matrix with orthonormal rows (or columns, whichever are fewer), times gain:
/// Gram–Schmidt of a Gaussian matrix, as the QR that torch uses (up to the signs, which torch
/// also fixes to make the factor unique).
pub fn orthogonal(rows: usize, cols: usize, gain: f32, rng: &mut Rng) -> Vec<f32> {
    // Orthonormalise the longer side's vectors of length `short`... work on the transpose
    // when there are more rows than columns.
    let (n, len, transpose) = if rows <= cols {
        (rows, cols, false)
    } else {
        (cols, rows, true)
    };
    let mut q: Vec<Vec<f64>> = Vec::with_capacity(n);
    while q.len() < n {
        let mut v: Vec<f64> = (0..len).map(|_| rng.normal()).collect();
        for u in &q {
            let d: f64 = v.iter().zip(u).map(|(a, b)| a * b).sum();
            for (a, b) in v.iter_mut().zip(u) {
                *a -= d * b;
            }
        }
        let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        if norm > 1e-8 {
            v.iter_mut().for_each(|a| *a /= norm);
            q.push(v);
        }
    }
    let mut w = vec![0.0f32; rows * cols];
    for (i, v) in q.iter().enumerate() {
        for (j, x) in v.iter().enumerate() {
            let (r, c) = if transpose { (j, i) } else { (i, j) };
            w[r * cols + c] = (*x as f32) * gain;
        }
    }
    w
}

/// Linear layers with Tanh after every one but the last (SB3's `policy_net` or `value_net`
/// tower followed by `action_net` or `value_net`).
#[derive(Clone, Debug, PartialEq)]
pub struct Mlp {
    pub layers: Vec<Linear>,
}

/// The activations of a batch through an [`Mlp`], kept for the backward pass.
#[derive(Default, Clone)]
pub struct Trace {
    /// `acts[0]` is the input; `acts[k]` the output of layer k-1 (after Tanh except the last).
    pub acts: Vec<Vec<f32>>,
    pub batch: usize,
}

impl Mlp {
    pub fn n_in(&self) -> usize {
        self.layers[0].n_in
    }

    pub fn n_out(&self) -> usize {
        self.layers[self.layers.len() - 1].n_out
    }

    /// One input through the network; `scratch` avoids allocation.
    pub fn forward_one(&self, x: &[f32], scratch: &mut [Vec<f32>; 2]) -> Vec<f32> {
        let last = self.layers.len() - 1;
        let [a, b] = scratch;
        a.clear();
        a.extend_from_slice(x);
        for (k, l) in self.layers.iter().enumerate() {
            b.clear();
            b.resize(l.n_out, 0.0);
            l.forward(a, b);
            if k < last {
                b.iter_mut().for_each(|v| *v = v.tanh());
            }
            std::mem::swap(a, b);
        }
        a.clone()
    }

    /// A batch (`batch` rows of `n_in`) through the network, keeping every activation.
    pub fn forward(&self, x: &[f32], batch: usize, t: &mut Trace) {
        let last = self.layers.len() - 1;
        t.batch = batch;
        t.acts.resize(self.layers.len() + 1, Vec::new());
        t.acts[0].clear();
        t.acts[0].extend_from_slice(x);
        for (k, l) in self.layers.iter().enumerate() {
            let (before, after) = t.acts.split_at_mut(k + 1);
            let input = &before[k];
            let out = &mut after[0];
            out.clear();
            out.resize(batch * l.n_out, 0.0);
            l.forward_batch(input, batch, out);
            if k < last {
                out.iter_mut().for_each(|v| *v = v.tanh());
            }
        }
    }

    /// The output of the last [`Mlp::forward`].
    pub fn output<'t>(&self, t: &'t Trace) -> &'t [f32] {
        &t.acts[self.layers.len()]
    }

    /// Adds the gradient of the loss into `grads` (one [`Linear`] of gradients per layer),
    /// given d loss / d output (`batch` rows).
    pub fn backward(&self, t: &Trace, d_out: &[f32], grads: &mut [Linear]) {
        let mut g = d_out.to_vec();
        let mut gin = Vec::new();
        for k in (0..self.layers.len()).rev() {
            let l = &self.layers[k];
            let input = &t.acts[k];
            let gl = &mut grads[k];
            gin.clear();
            if k > 0 {
                gin.resize(t.batch * l.n_in, 0.0);
            }
            l.backward_batch(input, &g, t.batch, gl, (k > 0).then_some(&mut gin[..]));
            if k > 0 {
                // Through the Tanh that produced this layer's input: d/dz = 1 - tanh².
                for (gi, a) in gin.iter_mut().zip(input) {
                    *gi *= 1.0 - a * a;
                }
                std::mem::swap(&mut g, &mut gin);
            }
        }
    }

    pub fn zeros_like(&self) -> Vec<Linear> {
        self.layers
            .iter()
            .map(|l| Linear::zeros(l.n_in, l.n_out))
            .collect()
    }
}

/// The masked categorical distribution over one row of logits.
pub struct Masked {
    /// log-probabilities (masked actions get the log-probability of `MASK_FILL`, ≈ -1e8).
    pub logp: Vec<f32>,
    /// `logp[k].exp()` for every k (the entropy needs them, and so do the gradients).
    pub prob: Vec<f32>,
    pub entropy: f32,
}

/// log-softmax of `where(mask, logits, -1e8)` and the entropy over legal actions.
///
/// Every masked action has the same logit, `MASK_FILL`, so the exponentials that depend only
/// on it are taken once for the row rather than once per masked action: the same numbers,
/// summed in the same order, for a fraction of the calls to `exp`.
pub fn masked(logits: &[f32], mask: &[bool]) -> Masked {
    let ml = logits
        .iter()
        .zip(mask)
        .map(|(l, m)| if *m { *l } else { MASK_FILL });
    let max = ml.clone().fold(f32::NEG_INFINITY, f32::max);
    let fill_exp = (MASK_FILL - max).exp();
    let sum: f32 = ml
        .clone()
        .zip(mask)
        .map(|(l, m)| if *m { (l - max).exp() } else { fill_exp })
        .sum();
    let lse = max + sum.ln();
    let logp: Vec<f32> = ml.map(|l| l - lse).collect();
    let fill_prob = (MASK_FILL - lse).exp();
    let prob: Vec<f32> = logp
        .iter()
        .zip(mask)
        .map(|(lp, m)| if *m { lp.exp() } else { fill_prob })
        .collect();
    let entropy = -logp
        .iter()
        .zip(&prob)
        .zip(mask)
        .filter(|(_, m)| **m)
        .map(|((lp, p), _)| p * lp)
        .sum::<f32>();
    Masked {
        logp,
        prob,
        entropy,
    }
}

/// The legal action with the highest logit (the first among equals); None if none is legal.
pub fn argmax_masked(logits: &[f32], mask: &[bool]) -> Option<usize> {
    let mut best: Option<usize> = None;
    for (i, (l, m)) in logits.iter().zip(mask).enumerate() {
        if *m && best.is_none_or(|b| *l > logits[b]) {
            best = Some(i);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_dots_at_once_give_the_bits_of_one_at_a_time() {
        let mut rng = Rng::new(7);
        for len in [0, 1, 7, 8, 9, 36, 64, 67] {
            let w: Vec<f32> = (0..len).map(|_| rng.normal() as f32).collect();
            let xs: Vec<Vec<f32>> = (0..4)
                .map(|_| (0..len).map(|_| rng.normal() as f32).collect())
                .collect();
            let xs4 = [&xs[0][..], &xs[1], &xs[2], &xs[3]];
            let four = dot4(&w, xs4);
            #[cfg(target_arch = "x86_64")]
            if avx2() {
                // SAFETY: the CPU has AVX2.
                let simd = unsafe { dot4_avx2(&w, xs4) };
                let bits = |v: [f32; 4]| v.map(f32::to_bits);
                assert_eq!(bits(simd), bits(four), "length {len}: AVX2");
            }
            for (j, x) in xs.iter().enumerate() {
                assert_eq!(
                    four[j].to_bits(),
                    dot(&w, x).to_bits(),
                    "length {len}, vector {j}"
                );
            }
        }
    }

    #[test]
    fn a_batch_forward_gives_the_bits_of_single_samples() {
        let mut rng = Rng::new(3);
        let mut layer = |n_in: usize, n_out: usize| Linear {
            n_in,
            n_out,
            w: (0..n_in * n_out)
                .map(|_| rng.normal() as f32 * 0.3)
                .collect(),
            b: (0..n_out).map(|_| rng.normal() as f32 * 0.1).collect(),
        };
        let mlp = Mlp {
            layers: vec![layer(13, 9), layer(9, 5)],
        };
        for batch in [1, 3, 4, 6, 9] {
            let x: Vec<f32> = (0..batch * 13).map(|_| rng.normal() as f32).collect();
            let mut t = Trace::default();
            mlp.forward(&x, batch, &mut t);
            let mut scratch = [Vec::new(), Vec::new()];
            for s in 0..batch {
                let one = mlp.forward_one(&x[s * 13..(s + 1) * 13], &mut scratch);
                let row = &mlp.output(&t)[s * 5..(s + 1) * 5];
                let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(row), bits(&one), "batch {batch}, sample {s}");
            }
        }
    }

    /// A layer of normal weights (and biases, when `biased`).
    fn random_layer(rng: &mut Rng, n_in: usize, n_out: usize, biased: bool) -> Linear {
        Linear {
            n_in,
            n_out,
            w: (0..n_in * n_out).map(|_| rng.normal() as f32).collect(),
            b: (0..n_out)
                .map(|_| if biased { rng.normal() as f32 } else { 0.0 })
                .collect(),
        }
    }

    /// Gradients of a layer's output for a batch, some of them zero (as illegal actions'
    /// logits give).
    fn output_gradients(rng: &mut Rng, batch: usize, n_out: usize) -> Vec<f32> {
        (0..batch * n_out)
            .map(|i| if i % 3 == 1 { 0.0 } else { rng.normal() as f32 })
            .collect()
    }

    /// The dispatched backward pass against `reference` (given the layer, inputs, output
    /// gradients and batch, it adds into gradients and input gradients), over layers of
    /// several shapes (`biased` or not) and batches: the same bits.
    fn backward_matches(
        seed: u64,
        shapes: &[(usize, usize)],
        biased: bool,
        reference: impl Fn(&Linear, &[f32], &[f32], usize, &mut Linear, &mut [f32]),
    ) {
        let mut rng = Rng::new(seed);
        let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        for &(n_in, n_out) in shapes {
            let l = random_layer(&mut rng, n_in, n_out, biased);
            for batch in [1, 3, 4, 6, 9] {
                let x: Vec<f32> = (0..batch * n_in).map(|_| rng.normal() as f32).collect();
                let g = output_gradients(&mut rng, batch, n_out);
                let (mut grad, mut want) = (Linear::zeros(n_in, n_out), Linear::zeros(n_in, n_out));
                let (mut gin, mut want_gin) = (vec![0.0; batch * n_in], vec![0.0; batch * n_in]);
                l.backward_batch(&x, &g, batch, &mut grad, Some(&mut gin));
                reference(&l, &x, &g, batch, &mut want, &mut want_gin);
                let what = format!("backward {n_in}x{n_out}, batch {batch}");
                assert_eq!(bits(&grad.w), bits(&want.w), "{what}: w");
                assert_eq!(bits(&grad.b), bits(&want.b), "{what}: b");
                assert_eq!(bits(&gin), bits(&want_gin), "{what}: input");
            }
        }
    }

    /// The kernels as dispatched (the AVX2 build on a CPU that has it) against their
    /// portable build: the same bits, over lengths that leave remainders.
    #[test]
    fn the_dispatched_kernels_give_the_bits_of_the_portable_ones() {
        let shapes = [(1, 1), (7, 5), (9, 3), (13, 9), (36, 64), (67, 46)];
        let mut rng = Rng::new(11);
        let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        for (n_in, n_out) in shapes {
            let l = random_layer(&mut rng, n_in, n_out, true);
            for batch in [1, 3, 4, 6, 9] {
                let x: Vec<f32> = (0..batch * n_in).map(|_| rng.normal() as f32).collect();
                let (mut y, mut want) = (vec![0.0; batch * n_out], vec![0.0; batch * n_out]);
                l.forward_batch(&x, batch, &mut y);
                l.forward_rows(&x, batch, &mut want, dot4);
                assert_eq!(
                    bits(&y),
                    bits(&want),
                    "forward {n_in}x{n_out}, batch {batch}"
                );
            }
        }
        backward_matches(12, &shapes, true, |l, x, g, batch, want, want_gin| {
            l.backward_batch_portable(x, g, batch, want, Some(want_gin))
        });
    }

    /// The backward pass against the plain loop it reorders (sample after sample, output
    /// after output, one `axpy` each): the same bits.
    #[test]
    fn the_backward_pass_gives_the_bits_of_one_axpy_at_a_time() {
        let shapes = [(0, 3), (3, 0), (1, 1), (7, 5), (13, 9), (36, 64), (67, 46)];
        backward_matches(5, &shapes, false, |l, x, g, batch, want, want_gin| {
            let (n_in, n_out) = (l.n_in, l.n_out);
            for s in 0..batch {
                for o in 0..n_out {
                    let go = g[s * n_out + o];
                    if go == 0.0 {
                        continue;
                    }
                    want.b[o] += go;
                    let (xs, wo) = (&x[s * n_in..][..n_in], &l.w[o * n_in..][..n_in]);
                    axpy(&mut want.w[o * n_in..][..n_in], go, xs);
                    axpy(&mut want_gin[s * n_in..][..n_in], go, wo);
                }
            }
        });
    }

    #[test]
    fn orthogonal_rows_are_orthonormal_times_gain() {
        let mut rng = Rng::new(1);
        for (r, c) in [(4, 9), (9, 4), (5, 5)] {
            let w = orthogonal(r, c, 2.0, &mut rng);
            let (n, len) = if r <= c { (r, c) } else { (c, r) };
            for i in 0..n {
                for j in 0..n {
                    let d: f32 = (0..len)
                        .map(|k| {
                            let (a, b) = if r <= c {
                                (w[i * c + k], w[j * c + k])
                            } else {
                                (w[k * c + i], w[k * c + j])
                            };
                            a * b
                        })
                        .sum();
                    let want = if i == j { 4.0 } else { 0.0 };
                    assert!((d - want).abs() < 1e-4, "{r}x{c} ({i},{j}) = {d}");
                }
            }
        }
    }

    #[test]
    fn masked_distribution_ignores_illegal_actions() {
        let m = masked(&[1.0, 5.0, 1.0], &[true, false, true]);
        assert!((m.logp[0] - 0.5f32.ln()).abs() < 1e-6);
        assert!(m.logp[1] < -1e7);
        assert!((m.entropy - 2.0f32.ln()).abs() < 1e-6);
        assert_eq!(
            argmax_masked(&[1.0, 5.0, 2.0], &[true, false, true]),
            Some(2)
        );
        assert_eq!(argmax_masked(&[1.0], &[false]), None);
    }

    /// [`masked`] against the formula it shortens (an `exp` per action): the same bits.
    #[test]
    fn masked_gives_the_bits_of_one_exp_per_action() {
        let mut rng = Rng::new(9);
        for n in [1, 2, 5, 46, 80] {
            for legal in [0.0, 0.2, 0.7, 1.0] {
                let logits: Vec<f32> = (0..n).map(|_| 3.0 * rng.normal() as f32).collect();
                let mask: Vec<bool> = (0..n).map(|_| rng.uniform() < legal).collect();
                let ml: Vec<f32> = logits
                    .iter()
                    .zip(&mask)
                    .map(|(l, m)| if *m { *l } else { MASK_FILL })
                    .collect();
                let max = ml.iter().cloned().fold(f32::NEG_INFINITY, f32::max);
                let sum: f32 = ml.iter().map(|l| (l - max).exp()).sum();
                let lse = max + sum.ln();
                let logp: Vec<f32> = ml.iter().map(|l| l - lse).collect();
                let entropy = -logp
                    .iter()
                    .zip(&mask)
                    .filter(|(_, m)| **m)
                    .map(|(lp, _)| lp.exp() * lp)
                    .sum::<f32>();
                let m = masked(&logits, &mask);
                let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
                let exp: Vec<f32> = logp.iter().map(|lp| lp.exp()).collect();
                assert_eq!(bits(&m.logp), bits(&logp), "{n} actions, {legal} legal");
                assert_eq!(bits(&m.prob), bits(&exp), "{n} actions, {legal} legal");
                assert_eq!(m.entropy.to_bits(), entropy.to_bits());
            }
        }
    }

    /// The backward pass against finite differences.
    #[test]
    fn gradients_match_finite_differences() {
        let mut rng = Rng::new(7);
        let mlp = Mlp {
            layers: vec![
                Linear::orthogonal(3, 4, 1.0, &mut rng),
                Linear::orthogonal(4, 2, 1.0, &mut rng),
            ],
        };
        let x = [0.3f32, -0.2, 0.9, 0.1, 0.5, -0.7];
        let loss = |m: &Mlp| {
            let mut t = Trace::default();
            m.forward(&x, 2, &mut t);
            let o = m.output(&t);
            (o[0] * 2.0 + o[1] * o[1] - o[2] + 3.0 * o[3]) as f64
        };
        let mut t = Trace::default();
        mlp.forward(&x, 2, &mut t);
        let o = mlp.output(&t).to_vec();
        let d_out = [2.0, 2.0 * o[1], -1.0, 3.0];
        let mut grads = mlp.zeros_like();
        mlp.backward(&t, &d_out, &mut grads);
        for (k, grad) in grads.iter().enumerate() {
            for (i, g) in grad.w.iter().enumerate() {
                let mut p = mlp.clone();
                p.layers[k].w[i] += 1e-3;
                let mut m = mlp.clone();
                m.layers[k].w[i] -= 1e-3;
                let fd = (loss(&p) - loss(&m)) / 2e-3;
                assert!((fd - *g as f64).abs() < 1e-2, "layer {k} w{i}");
            }
        }
    }
}
