//! Dense fused mat-vec kernels of the linear fast path.
//!
//! One step is `out = Σ_j M[:, j] z_j` with `z = [x; w]` (`x`: the `n` states, `w`: the input
//! values of this step) and `M` stored column by column, each column padded to a multiple of 4
//! rows. For the common sizes the number of row groups of four `RV` and the state count `NC`
//! are compile-time constants and the state-column loop is written out, so `x` and the
//! accumulators stay in vector registers and every operation is on whole groups of four rows
//! (the axpy form: no horizontal sums). Two or four interleaved accumulator sets shorten the
//! dependency chain.
//!
//! On x86-64 CPUs with AVX2 the same code is also compiled with 256-bit vectors and selected at
//! run time. Multiplies and adds are never fused (Rust does not contract `a*b + c`), and the
//! order of operations per output element is fixed by the source, so the AVX2 and portable
//! versions give bit-identical results: runs stay reproducible across machines.

/// A linear-step kernel holding the state `x` between steps.
pub(crate) trait Kernel: Send + Sync + std::fmt::Debug {
    /// Set the state.
    fn load(&mut self, x: &[f64]);
    /// The state (first `n` entries of the last output).
    fn state(&self) -> &[f64];
    /// One step with the step kernel: `out = M [x; w]`, then `x ← out[..n]`. Returns `out`
    /// (`x⁺` then the output rows).
    fn step(&mut self, w: &[f64]) -> &[f64];
    /// Input-sequence run with the `[Φ Γ; C D]` kernel: for each step, `u_k = u[k·m..]`,
    /// `out = M_io [x; u_k]`, `y[k·p..] = out[n..n+p]`, `x ← out[..n]`. Returns `false` (and
    /// stops) as soon as the state is not finite, after `k + 1` steps with `k` in `Err`.
    fn run_io(&mut self, u: &[f64], y: &mut [f64]) -> Result<(), usize>;
}

/// Four consecutive rows of a column (one 256-bit vector with AVX2).
type V4 = [f64; 4];

/// Fixed-size kernel: `RV` groups of four padded rows (`4·RV` rows), `NC` state columns.
#[derive(Debug)]
struct Fixed<const RV: usize, const NC: usize> {
    cols: Vec<[V4; RV]>,
    cols_io: Vec<[V4; RV]>,
    m: usize,
    p: usize,
    x: [V4; RV],
    isa: Isa,
}

/// Instruction-set level of a kernel, detected once at construction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Isa {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2,
}

fn detect_isa() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            return Isa::Avx2;
        }
    }
    Isa::Portable
}

/// Number of interleaved accumulator sets for `rp` padded rows: four while they fit in the 16
/// vector registers of AVX2 next to `x` and the products (`rp ≤ 8`), else two. Part of the
/// operation order, hence of the results: changing it changes every fast-path run's numbers
/// in the last bits.
const fn sets(rp: usize) -> usize {
    if rp <= 8 { 4 } else { 2 }
}

/// `c·v`, row by row.
#[inline(always)]
fn mul<const RV: usize>(c: &[V4; RV], v: f64) -> [V4; RV] {
    let mut o = [[0.0; 4]; RV];
    for r in 0..RV {
        for l in 0..4 {
            o[r][l] = c[r][l] * v;
        }
    }
    o
}

/// `acc += c·v`, row by row (a multiply, then an add: never fused).
#[inline(always)]
fn axpy<const RV: usize>(acc: &mut [V4; RV], c: &[V4; RV], v: f64) {
    for r in 0..RV {
        for l in 0..4 {
            acc[r][l] += c[r][l] * v;
        }
    }
}

/// Element `j` of a vector stored as groups of four.
#[inline(always)]
fn at<const RV: usize>(x: &[V4; RV], j: usize) -> f64 {
    x[j / 4][j % 4]
}

/// `$body` once for each `$J` in `0..32` (a `const`), in order: the state-column loop of
/// [`mv`] written out, so that every column index, accumulator set and element of `x` is a
/// compile-time constant (`x` and the accumulators stay in vector registers, and the compiler's
/// unrolling heuristics, which gave up at 16 states, play no part). Iterations with `$J ≥ NC`
/// are removed at compile time.
macro_rules! unroll32 {
    ($J:ident => $body:block) => {
        unroll32!(@ $J $body; 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15
                              16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31)
    };
    (@ $J:ident $body:block; $($k:literal)*) => {
        $( { const $J: usize = $k; $body } )*
    };
}

/// `M [x; w]` with `S = sets(4·RV)` interleaved accumulator sets (column `j` of `z = [x; w]`
/// goes to set `j mod S`, each set summing its columns in increasing `j`, the first `S` columns
/// initialising the sets when `NC ≥ S`), summed as `(a0 + a1) + (a2 + a3)` (or `a0 + a1`): the
/// dependency chain per step is about `(NC + m)/S` adds. The sets are separate locals so that
/// they stay in registers; the operation order per output element depends only on `RV` and
/// `NC`, never on the instruction set, and is the one of [`Dyn::mv`].
#[inline(always)]
fn mv<const RV: usize, const NC: usize>(cols: &[[V4; RV]], x: &[V4; RV], w: &[f64]) -> [V4; RV] {
    const {
        assert!(
            NC <= 32 && NC <= 4 * RV,
            "unroll32 covers at most 32 state columns"
        )
    };
    let s = sets(4 * RV);
    let m = w.len();
    let (xc, wc) = cols[..NC + m].split_at(NC);
    let Ok::<&[[V4; RV]; NC], _>(xc) = xc.try_into() else {
        unreachable!("split_at(NC) gives NC columns")
    };
    let zero = [[0.0f64; 4]; RV];
    let (mut a0, mut a1, mut a2, mut a3) = (zero, zero, zero, zero);
    macro_rules! acc {
        ($set:expr, $c:expr, $v:expr) => {
            match $set {
                0 => axpy(&mut a0, $c, $v),
                1 => axpy(&mut a1, $c, $v),
                2 => axpy(&mut a2, $c, $v),
                _ => axpy(&mut a3, $c, $v),
            }
        };
    }
    unroll32!(J => {
        if J < NC {
            let v = at(x, J);
            if J < s && NC >= s {
                // The first group initialises the sets (0 + v = v: the same values, one add
                // fewer).
                match J {
                    0 => a0 = mul(&xc[J], v),
                    1 => a1 = mul(&xc[J], v),
                    2 => a2 = mul(&xc[J], v),
                    _ => a3 = mul(&xc[J], v),
                }
            } else {
                acc!(J % s, &xc[J], v);
            }
        }
    });
    // The input columns, continuing the j mod S rotation: groups of S (constant sets within a
    // group), then the rest.
    let base = NC % s;
    let mut i = 0;
    while i + s <= m {
        for t in 0..s {
            acc!((base + t) % s, &wc[i + t], w[i + t]);
        }
        i += s;
    }
    for t in 0..s - 1 {
        if i + t < m {
            acc!((base + t) % s, &wc[i + t], w[i + t]);
        }
    }
    let mut out = zero;
    for r in 0..RV {
        for l in 0..4 {
            out[r][l] = if s == 4 {
                (a0[r][l] + a1[r][l]) + (a2[r][l] + a3[r][l])
            } else {
                a0[r][l] + a1[r][l]
            };
        }
    }
    out
}

/// [`mv`] compiled once per size for the baseline instruction set, not inlined: the portable
/// step and the (rare) replay of a block that went non-finite. The results are those of the
/// inlined [`mv`] with any instruction set, bit for bit (same operations in the same order,
/// never fused), so the replay may use it from a loop compiled for AVX2.
#[inline(never)]
fn mv_outlined<const RV: usize, const NC: usize>(
    cols: &[[V4; RV]],
    x: &[V4; RV],
    w: &[f64],
) -> [V4; RV] {
    mv::<RV, NC>(cols, x, w)
}

/// Steps per non-finiteness check block (see [`run_io_body`]).
const CHECK_BLOCK: usize = 64;

/// Copy rows `NC..NC + y.len()` of `out` into `y`, element by element (a slice copy of the
/// flattened `out` takes its address, which kept it out of registers and halved the speed).
#[inline(always)]
fn put_y<const RV: usize, const NC: usize>(out: &[V4; RV], y: &mut [f64]) {
    for (i, yi) in y.iter_mut().enumerate() {
        *yi = at(out, NC + i);
    }
}

/// Whether the `NC` states are all finite.
#[inline(always)]
fn finite<const RV: usize, const NC: usize>(x: &[V4; RV]) -> bool {
    (0..NC).all(|j| at(x, j).is_finite())
}

/// The input-sequence loop. Non-finiteness is absorbing in this dense kernel (every output
/// row multiplies every state column, and `NaN·c`, `inf·0` are NaN), so the state is checked
/// once per block of [`CHECK_BLOCK`] steps; on a hit the block is replayed from its saved start
/// state with a per-step check, so the failing step is found exactly and the outputs written
/// are the same. No per-step cost.
#[inline(always)]
fn run_io_body<const RV: usize, const NC: usize>(
    cols: &[[V4; RV]],
    x: &mut [V4; RV],
    m: usize,
    p: usize,
    u: &[f64],
    y: &mut [f64],
) -> Result<(), usize> {
    let steps = u.len() / m;
    let mut xl = *x;
    let mut k0 = 0;
    while k0 < steps {
        let k1 = (k0 + CHECK_BLOCK).min(steps);
        let snap = xl;
        let (ub, yb) = (&u[k0 * m..k1 * m], &mut y[k0 * p..k1 * p]);
        for (uk, yk) in ub.chunks_exact(m).zip(yb.chunks_exact_mut(p)) {
            let out = mv::<RV, NC>(cols, &xl, uk);
            put_y::<RV, NC>(&out, yk);
            xl = out;
        }
        if !finite::<RV, NC>(&xl) {
            xl = snap;
            for k in k0..k1 {
                let out = mv_outlined::<RV, NC>(cols, &xl, &u[k * m..(k + 1) * m]);
                put_y::<RV, NC>(&out, &mut y[k * p..(k + 1) * p]);
                xl = out;
                if !finite::<RV, NC>(&xl) {
                    *x = xl;
                    return Err(k);
                }
            }
        }
        k0 = k1;
    }
    *x = xl;
    Ok(())
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn step_avx2<const RV: usize, const NC: usize>(cols: &[[V4; RV]], x: &mut [V4; RV], w: &[f64]) {
    *x = mv::<RV, NC>(cols, x, w);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_io_avx2<const RV: usize, const NC: usize>(
    cols: &[[V4; RV]],
    x: &mut [V4; RV],
    m: usize,
    p: usize,
    u: &[f64],
    y: &mut [f64],
) -> Result<(), usize> {
    run_io_body::<RV, NC>(cols, x, m, p, u, y)
}

impl<const RV: usize, const NC: usize> Kernel for Fixed<RV, NC> {
    fn load(&mut self, x: &[f64]) {
        self.x.as_flattened_mut()[..NC].copy_from_slice(x);
    }
    fn state(&self) -> &[f64] {
        &self.x.as_flattened()[..NC]
    }
    #[inline]
    #[allow(unsafe_code)]
    fn step(&mut self, w: &[f64]) -> &[f64] {
        match self.isa {
            // SAFETY: the ISA level was set by `detect_isa`, which checked with
            // `is_x86_feature_detected!` that this CPU has every feature the called function
            // enables; the functions have no other precondition.
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe { step_avx2::<RV, NC>(&self.cols, &mut self.x, w) },
            Isa::Portable => self.x = mv_outlined::<RV, NC>(&self.cols, &self.x, w),
        }
        self.x.as_flattened()
    }
    #[allow(unsafe_code)]
    fn run_io(&mut self, u: &[f64], y: &mut [f64]) -> Result<(), usize> {
        let (m, p) = (self.m, self.p);
        match self.isa {
            // SAFETY: as in `step`.
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe { run_io_avx2::<RV, NC>(&self.cols_io, &mut self.x, m, p, u, y) },
            Isa::Portable => run_io_body::<RV, NC>(&self.cols_io, &mut self.x, m, p, u, y),
        }
    }
}

/// Runtime-size fallback (same operation order as [`Fixed`], so the same results bit for bit).
#[derive(Debug)]
struct Dyn {
    rp: usize,
    n: usize,
    m: usize,
    p: usize,
    cols: Vec<f64>,
    cols_io: Vec<f64>,
    x: Vec<f64>,
    out: Vec<f64>,
    /// Four accumulator sets of `rp` rows.
    acc: Vec<f64>,
}

impl Dyn {
    fn mv(&mut self, io: bool, w: &[f64]) {
        let rp = self.rp;
        let s = sets(rp);
        let cols = if io { &self.cols_io } else { &self.cols };
        self.acc.fill(0.0);
        let zlen = self.n + w.len();
        for j in 0..zlen {
            let zj = if j < self.n { self.x[j] } else { w[j - self.n] };
            let c = &cols[j * rp..(j + 1) * rp];
            let set = j % s;
            let acc = &mut self.acc[set * rp..(set + 1) * rp];
            if j < s && self.n >= s {
                for (o, &cv) in acc.iter_mut().zip(c) {
                    *o = cv * zj;
                }
            } else {
                for (o, &cv) in acc.iter_mut().zip(c) {
                    *o += cv * zj;
                }
            }
        }
        let a = &self.acc;
        for r in 0..rp {
            self.out[r] = if s == 4 {
                (a[r] + a[rp + r]) + (a[2 * rp + r] + a[3 * rp + r])
            } else {
                a[r] + a[rp + r]
            };
        }
        self.x.copy_from_slice(&self.out[..self.n]);
    }
}

impl Kernel for Dyn {
    fn load(&mut self, x: &[f64]) {
        self.x.copy_from_slice(x);
    }
    fn state(&self) -> &[f64] {
        &self.x
    }
    fn step(&mut self, w: &[f64]) -> &[f64] {
        self.mv(false, w);
        &self.out
    }
    fn run_io(&mut self, u: &[f64], y: &mut [f64]) -> Result<(), usize> {
        let (m, p, n) = (self.m, self.p, self.n);
        for (k, (uk, yk)) in u
            .chunks_exact(m.max(1))
            .zip(y.chunks_exact_mut(p.max(1)))
            .enumerate()
        {
            self.mv(true, uk);
            yk.copy_from_slice(&self.out[n..n + p]);
            if !self.x.iter().sum::<f64>().is_finite() {
                return Err(k);
            }
        }
        Ok(())
    }
}

fn to_cols<const RV: usize>(v: &[f64]) -> Vec<[V4; RV]> {
    v.chunks_exact(4 * RV)
        .map(|c| {
            let mut a = [[0.0; 4]; RV];
            a.as_flattened_mut().copy_from_slice(c);
            a
        })
        .collect()
}

fn fixed<const RV: usize, const NC: usize>(
    m: usize,
    p: usize,
    cols: &[f64],
    cols_io: &[f64],
    isa: Isa,
) -> Box<dyn Kernel> {
    Box::new(Fixed::<RV, NC> {
        cols: to_cols::<RV>(cols),
        cols_io: to_cols::<RV>(cols_io),
        m,
        p,
        x: [[0.0; 4]; RV],
        isa,
    })
}

/// Which kernel to build: the best for the size and the CPU, or (tests) the runtime-size kernel
/// even where a fixed one exists, or the fixed one without AVX2.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum KernelChoice {
    Best,
    #[allow(dead_code)]
    Dynamic,
    #[allow(dead_code)]
    Portable,
}

macro_rules! dispatch {
    ($rv:expr, $n:expr, $m:expr, $p:expr, $c:expr, $cio:expr, $isa:expr; $( ($R:literal; $($N:literal),*) ),* ) => {
        match ($rv, $n) {
            $( $( ($R, $N) => return fixed::<$R, $N>($m, $p, $c, $cio, $isa), )* )*
            _ => {}
        }
    };
}

/// Build the kernel for `n` states, `mw` step inputs (`m_io` for the io kernel), `p` outputs,
/// with column-major matrices padded to `rp` rows.
pub(crate) fn make_kernel(
    rp: usize,
    n: usize,
    m_io: usize,
    p: usize,
    cols: &[f64],
    cols_io: &[f64],
    choice: KernelChoice,
) -> Box<dyn Kernel> {
    if choice != KernelChoice::Dynamic && n > 0 && rp.is_multiple_of(4) {
        let isa = match choice {
            KernelChoice::Portable => Isa::Portable,
            _ => detect_isa(),
        };
        // (row groups of four; state counts)
        dispatch!(rp / 4, n, m_io, p, cols, cols_io, isa;
            (1; 1, 2, 3),
            (2; 2, 3, 4, 5, 6, 7),
            (3; 6, 7, 8, 9, 10, 11),
            (4; 10, 11, 12, 13, 14, 15),
            (5; 14, 15, 16, 17, 18, 19),
            (6; 18, 19, 20, 21, 22, 23),
            (8; 24, 26, 28, 30, 31)
        );
    }
    Box::new(Dyn {
        rp,
        n,
        m: m_io,
        p,
        cols: cols.to_vec(),
        cols_io: cols_io.to_vec(),
        x: vec![0.0; n],
        out: vec![0.0; rp],
        acc: vec![0.0; 4 * rp],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fixed-size kernels (with whatever instruction set this CPU selects, and without
    /// AVX2) and the runtime fallback give bit-identical results, which agree with a plain
    /// mat-vec to rounding. The sizes cover every row-group count of the fixed kernels, fewer
    /// states than accumulator sets, and input counts that fill the input-column groups of
    /// [`mv`] exactly, partly, and more than once.
    #[test]
    fn fixed_and_dynamic_kernels_are_bit_identical() {
        let s = padsim_random::StreamSeed::new(1, "kernel-test");
        for (n, m, p) in [
            (1usize, 1usize, 1usize),
            (2, 1, 1),
            (3, 5, 1),
            (4, 1, 2),
            (6, 2, 2),
            (7, 5, 2),
            (8, 1, 2),
            (9, 3, 1),
            (12, 4, 4),
            (16, 1, 2),
            (18, 2, 3),
            (22, 3, 2),
            (31, 2, 1),
        ] {
            let rp = (n + p).div_ceil(4) * 4;
            let cols: Vec<f64> = (0..rp * (n + m))
                .map(|i| {
                    if i % rp < n + p {
                        0.3 * padsim_random::normal_at(s, i as u64) / (n as f64).sqrt()
                    } else {
                        0.0
                    }
                })
                .collect();
            let u: Vec<f64> = (0..500 * m)
                .map(|k| padsim_random::normal_at(s.child("u"), k as u64))
                .collect();
            let mut ya = vec![0.0; 500 * p];
            let mut yb = vec![0.0; 500 * p];
            let x0: Vec<f64> = (0..n).map(|i| i as f64 * 0.1 - 0.3).collect();
            // Plain mat-vec, one running sum per row in column order.
            let mut yr = vec![0.0; 500 * p];
            let mut xr = x0.clone();
            for (uk, yk) in u.chunks_exact(m).zip(yr.chunks_exact_mut(p)) {
                let z: Vec<f64> = xr.iter().chain(uk).copied().collect();
                let out: Vec<f64> = (0..n + p)
                    .map(|r| {
                        z.iter()
                            .enumerate()
                            .map(|(j, zj)| cols[j * rp + r] * zj)
                            .sum()
                    })
                    .collect();
                yk.copy_from_slice(&out[n..]);
                xr.copy_from_slice(&out[..n]);
            }
            let mut kb = make_kernel(rp, n, m, p, &cols, &cols, KernelChoice::Dynamic);
            kb.load(&x0);
            kb.run_io(&u, &mut yb).unwrap();
            let scale = yr.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let err = yb
                .iter()
                .zip(&yr)
                .fold(0.0f64, |a, (b, r)| a.max((b - r).abs()));
            assert!(
                err <= 1e-12 * scale,
                "n = {n}: {err:e} from the plain mat-vec (of {scale:e})"
            );
            for choice in [KernelChoice::Best, KernelChoice::Portable] {
                let mut ka = make_kernel(rp, n, m, p, &cols, &cols, choice);
                let mut kb = make_kernel(rp, n, m, p, &cols, &cols, KernelChoice::Dynamic);
                ka.load(&x0);
                kb.load(&x0);
                ka.run_io(&u, &mut ya).unwrap();
                kb.run_io(&u, &mut yb).unwrap();
                assert!(
                    ya.iter().zip(&yb).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "n = {n}, {choice:?}: run_io differs"
                );
                for k in 0..50 {
                    let a = ka.step(&u[k * m..(k + 1) * m]).to_vec();
                    let b = kb.step(&u[k * m..(k + 1) * m]).to_vec();
                    assert!(
                        a[..n + p]
                            .iter()
                            .zip(&b[..n + p])
                            .all(|(x, y)| x.to_bits() == y.to_bits()),
                        "n = {n}, {choice:?}: step {k} differs"
                    );
                }
            }
        }
    }

    #[test]
    fn non_finite_step_is_found_exactly() {
        // x⁺ = 2x (n = 1, no input effect): overflows to inf at a known step.
        let rp = 4;
        let mut cols = vec![0.0; rp * 2];
        cols[0] = 2.0; // Φ
        cols[1] = 1.0; // C
        let u = vec![0.0; 2000];
        let mut y = vec![0.0; 2000];
        for choice in [
            KernelChoice::Best,
            KernelChoice::Portable,
            KernelChoice::Dynamic,
        ] {
            let mut k = make_kernel(rp, 1, 1, 1, &cols, &cols, choice);
            k.load(&[1.0]);
            let e = k.run_io(&u, &mut y).unwrap_err();
            // 2^1024 = inf: the state after step k is 2^(k+1).
            assert_eq!(e, 1023, "{choice:?}");
        }
    }
}
