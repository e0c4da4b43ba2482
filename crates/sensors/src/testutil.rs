//! Test helpers: call a block's trait methods directly, and a small reference RK4 loop that
//! follows the simulator's contract (discrete update at `t_n`, RK4 of the continuous state, outputs
//! at `t_{n+1}`). Used by the unit tests so they do not depend on `padsim-dynamics`' simulator.

use padsim_dynamics::{Block, Ctx, Outputs};
use padsim_random::StreamSeed;

/// A block with its port layout, ready to be evaluated.
pub struct Harness<'a, B: Block> {
    pub block: &'a B,
    pub h_s: f64,
    pub seed: StreamSeed,
    slots: Vec<(usize, usize)>,
    out_offsets: Vec<usize>,
}

impl<'a, B: Block> Harness<'a, B> {
    pub fn new(block: &'a B, h_s: f64, seed: u64) -> Self {
        let mut slots = Vec::new();
        let mut off = 0;
        for p in block.input_ports() {
            slots.push((off, p.size));
            off += p.size;
        }
        let mut out_offsets = vec![0];
        for p in block.output_ports() {
            let last = *out_offsets.last().unwrap();
            out_offsets.push(last + p.size);
        }
        Harness {
            block,
            h_s,
            seed: StreamSeed::new(seed, "sensor"),
            slots,
            out_offsets,
        }
    }

    pub fn input_len(&self) -> usize {
        self.slots.iter().map(|s| s.1).sum()
    }

    pub fn output_len(&self) -> usize {
        *self.out_offsets.last().unwrap()
    }

    fn ctx<'c>(&'c self, t: f64, step: u64, xc: &'c [f64], xd: &'c [f64], u: &'c [f64]) -> Ctx<'c> {
        Ctx {
            t_s: t,
            step,
            h_s: self.h_s,
            seed: self.seed,
            xc,
            xd,
            stream: None,
            signals: u,
            input_slots: &self.slots,
        }
    }

    pub fn outputs_at(&self, t: f64, xc: &[f64], xd: &[f64], u: &[f64]) -> Vec<f64> {
        let mut data = vec![0.0; self.output_len()];
        let cx = self.ctx(t, 0, xc, xd, u);
        let mut y = Outputs {
            data: &mut data,
            offsets: &self.out_offsets,
        };
        self.block.outputs(&cx, &mut y);
        data
    }

    /// Outputs at t = 0 with the given continuous state, discrete state and inputs.
    pub fn outputs_with(&self, xc: &[f64], xd: &[f64], u: &[f64]) -> Vec<f64> {
        self.outputs_at(0.0, xc, xd, u)
    }

    pub fn derivatives_at(&self, t: f64, xc: &[f64], xd: &[f64], u: &[f64]) -> Vec<f64> {
        let mut dx = vec![0.0; xc.len()];
        let cx = self.ctx(t, 0, xc, xd, u);
        self.block.derivatives(&cx, &mut dx);
        dx
    }

    /// Run `n` steps with inputs `u(t)`, calling `observe(t_{n+1}, outputs)` after each step.
    pub fn run(
        &self,
        n: u64,
        mut input: impl FnMut(f64, &mut [f64]),
        mut observe: impl FnMut(f64, &[f64]),
    ) {
        let nc = self.block.continuous_states();
        let nd = self.block.discrete_states();
        let mut xc = vec![0.0; nc];
        let mut xd = vec![0.0; nd];
        self.block.initial_state(&mut xc, &mut xd, self.seed);
        let mut u = vec![0.0; self.input_len()];
        let h = self.h_s;
        let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
            vec![0.0; nc],
            vec![0.0; nc],
            vec![0.0; nc],
            vec![0.0; nc],
            vec![0.0; nc],
        );
        for step in 0..n {
            let t = step as f64 * h;
            input(t, &mut u);
            {
                let mut next = xd.clone();
                let cx = self.ctx(t, step, &xc, &xd, &u);
                self.block.update_discrete(&cx, &mut next);
                xd = next;
            }
            let mut eval = |tt: f64, x: &[f64], u: &mut Vec<f64>, out: &mut Vec<f64>| {
                input(tt, u);
                let cx = Ctx {
                    t_s: tt,
                    step,
                    h_s: h,
                    seed: self.seed,
                    xc: x,
                    xd: &xd,
                    stream: None,
                    signals: u,
                    input_slots: &self.slots,
                };
                self.block.derivatives(&cx, out);
            };
            eval(t, &xc, &mut u, &mut k1);
            for i in 0..nc {
                tmp[i] = xc[i] + 0.5 * h * k1[i];
            }
            eval(t + 0.5 * h, &tmp, &mut u, &mut k2);
            for i in 0..nc {
                tmp[i] = xc[i] + 0.5 * h * k2[i];
            }
            eval(t + 0.5 * h, &tmp, &mut u, &mut k3);
            for i in 0..nc {
                tmp[i] = xc[i] + h * k3[i];
            }
            eval(t + h, &tmp, &mut u, &mut k4);
            for i in 0..nc {
                xc[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            let t1 = t + h;
            input(t1, &mut u);
            let cx = Ctx {
                t_s: t1,
                step,
                h_s: h,
                seed: self.seed,
                xc: &xc,
                xd: &xd,
                stream: None,
                signals: &u,
                input_slots: &self.slots,
            };
            let mut data = vec![0.0; self.output_len()];
            let mut y = Outputs {
                data: &mut data,
                offsets: &self.out_offsets,
            };
            self.block.outputs(&cx, &mut y);
            observe(t1, &data);
        }
    }
}

/// Output port 0's first value after each of `n` RK4 steps with constant inputs `u`.
pub fn rk4_run<B: Block>(block: &B, u: &[f64], h_s: f64, n: u64, seed: u64) -> Vec<f64> {
    let hn = Harness::new(block, h_s, seed);
    let mut out = Vec::with_capacity(n as usize);
    hn.run(n, |_, buf| buf.copy_from_slice(u), |_, y| out.push(y[0]));
    out
}

/// Frequency response `y_out/u_in` of a linear model at `w` rad/s: `C (jωI − A)⁻¹ B + D`.
pub fn freq_resp(
    lm: &padsim_dynamics::LinearModel,
    input: usize,
    output: usize,
    w: f64,
) -> nalgebra::Complex<f64> {
    use nalgebra::{Complex, DMatrix, DVector};
    let n = lm.a.nrows();
    let m = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(0.0, if i == j { w } else { 0.0 }) - Complex::new(lm.a[(i, j)], 0.0)
    });
    let b = DVector::from_fn(n, |i, _| Complex::new(lm.b[(i, input)], 0.0));
    let x = m.lu().solve(&b).expect("singular jωI − A");
    let mut y = Complex::new(lm.d[(output, input)], 0.0);
    for i in 0..n {
        y += Complex::new(lm.c[(output, i)], 0.0) * x[i];
    }
    y
}
