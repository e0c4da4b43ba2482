//! Linear analysis of diagrams: linearisation, poles, stability, frequency response, the rms
//! response to a noise input, and the integrator step check.
//!
//! [`linearize`] maps the diagram's exported inputs (stacked in definition order) to its
//! exported outputs (likewise); use [`Diagram::input_offset`] / [`Diagram::output_offset`] to
//! find a named signal's scalar index in the model. Blocks with a [`LinearModel`] enter exactly;
//! every other block is linearised numerically about the operating point (central differences,
//! step `ε^{1/3}·max(1, |v|)`), then all are collapsed into one state space by eliminating the
//! internal connections (`z = C x + D (P_z z + P_w w)` solved for the block outputs `z`).
//! For blocks with kinks (dead zone, saturation, friction) the slope at a kink is the average of
//! the two sides.

use nalgebra::{Complex, DMatrix, DVector};
use std::collections::HashMap;

use crate::block::{Ctx, LinearModel, Outputs};
use crate::diagram::{Diagram, DiagramInner};
use crate::error::DynamicsError;
use crate::sim::{Integrator, SimConfig, SimOptions, Simulator, eval_outputs};

/// The linear blocks of a diagram collapsed into one state space.
#[derive(Debug, Clone)]
pub(crate) struct Collapsed {
    /// `ẋ = A x + B w` over the blocks' states (flat order).
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    /// All linear block outputs `z = Cz x + Dz w`.
    pub cz: DMatrix<f64>,
    pub dz: DMatrix<f64>,
    /// Signal offset of each `w` element (outputs of non-collapsed blocks, exported inputs).
    pub w_sig: Vec<usize>,
    /// Signal offset of each `z` row.
    pub z_sig: Vec<usize>,
}

/// Collapse the blocks that have `Some` model into one state space. The state is the
/// concatenation of those blocks' continuous states, in block order; every block with
/// continuous state must have a model.
pub(crate) fn collapse(
    inner: &DiagramInner,
    models: &[Option<LinearModel>],
) -> Result<Collapsed, DynamicsError> {
    let lin: Vec<usize> = (0..inner.blocks.len())
        .filter(|&b| models[b].is_some())
        .collect();
    let n: usize = lin.iter().map(|&b| inner.blocks[b].nxc).sum();
    let mut z_sig = Vec::new();
    let mut zpos: HashMap<usize, usize> = HashMap::new();
    for &b in &lin {
        let info = &inner.blocks[b];
        for e in 0..info.y_len {
            zpos.insert(info.y_off + e, z_sig.len());
            z_sig.push(info.y_off + e);
        }
    }
    let nz = z_sig.len();
    // Inputs of the collapsed blocks: each scalar from z or from w.
    let mut w_sig: Vec<usize> = Vec::new();
    let mut wpos: HashMap<usize, usize> = HashMap::new();
    enum Src {
        Z(usize),
        W(usize),
    }
    let mut u_src: Vec<Src> = Vec::new();
    for &b in &lin {
        for &(off, len) in &inner.blocks[b].input_slots {
            for s in off..off + len {
                if let Some(&zi) = zpos.get(&s) {
                    u_src.push(Src::Z(zi));
                } else {
                    let wi = *wpos.entry(s).or_insert_with(|| {
                        w_sig.push(s);
                        w_sig.len() - 1
                    });
                    u_src.push(Src::W(wi));
                }
            }
        }
    }
    let nu = u_src.len();
    let nw = w_sig.len();
    let mut ab = DMatrix::<f64>::zeros(n, n);
    let mut bb = DMatrix::<f64>::zeros(n, nu);
    let mut cb = DMatrix::<f64>::zeros(nz, n);
    let mut db = DMatrix::<f64>::zeros(nz, nu);
    let (mut xo, mut uo, mut zo) = (0, 0, 0);
    for &b in &lin {
        let m = models[b].as_ref().unwrap_or_else(|| unreachable!());
        let (k, mu, p) = (m.a.nrows(), m.b.ncols(), m.c.nrows());
        ab.view_mut((xo, xo), (k, k)).copy_from(&m.a);
        bb.view_mut((xo, uo), (k, mu)).copy_from(&m.b);
        cb.view_mut((zo, xo), (p, k)).copy_from(&m.c);
        db.view_mut((zo, uo), (p, mu)).copy_from(&m.d);
        xo += k;
        uo += mu;
        zo += p;
    }
    let mut pz = DMatrix::<f64>::zeros(nu, nz);
    let mut pw = DMatrix::<f64>::zeros(nu, nw);
    for (i, s) in u_src.iter().enumerate() {
        match *s {
            Src::Z(z) => pz[(i, z)] = 1.0,
            Src::W(w) => pw[(i, w)] = 1.0,
        }
    }
    let lhs = DMatrix::<f64>::identity(nz, nz) - &db * &pz;
    let lu = lhs.lu();
    let cz = lu.solve(&cb);
    let dz = lu.solve(&(&db * &pw));
    let (Some(cz), Some(dz)) = (cz, dz) else {
        return Err(DynamicsError::Numerical {
            what: "collapsing the linear blocks".into(),
            reason: "the internal connection equations are singular (an algebraic loop with unit loop gain)".into(),
        });
    };
    let a = &ab + &bb * &pz * &cz;
    let b = &bb * (&pz * &dz + &pw);
    Ok(Collapsed {
        a,
        b,
        cz,
        dz,
        w_sig,
        z_sig,
    })
}

/// The point a diagram is linearised about.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OperatingPoint {
    /// Time (s) (matters only for time-dependent blocks).
    pub t_s: f64,
    /// The flat continuous state; `None` for the blocks' initial states.
    pub state: Option<Vec<f64>>,
    /// Exported input values; unlisted inputs are zero.
    pub inputs: Vec<(String, Vec<f64>)>,
}

/// Linearise `diagram` about `op`: `ẋ = A x + B u`, `y = C x + D u` from the stacked exported
/// inputs to the stacked exported outputs (see the module doc). Stream sources without an
/// attached stream contribute zero; noise sources are held at their initial sample.
///
/// # Errors
/// Unknown input names or wrong lengths in `op`; singular internal connections.
pub fn linearize(diagram: &Diagram, op: &OperatingPoint) -> Result<LinearModel, DynamicsError> {
    let opts = SimOptions {
        step_s: 1.0,
        method: Integrator::Euler,
        seed: 0,
        t0_s: op.t_s,
    };
    let mut sim = Simulator::with_config(
        diagram,
        opts,
        SimConfig {
            check_step: false,
            linear_fast_path: false,
        },
    )?;
    if let Some(x) = &op.state {
        sim.set_state(x)?;
    }
    for (name, v) in &op.inputs {
        sim.set_input(name, v)?;
    }
    linearize_simulator(&sim)
}

/// Linearise the simulator's diagram about its current time, state, discrete state and inputs.
///
/// # Errors
/// Singular internal connections.
pub fn linearize_simulator(sim: &Simulator) -> Result<LinearModel, DynamicsError> {
    let inner = &sim.d.inner;
    let t = sim.time_s();
    let mut signals = sim.signals.clone();
    let mut scratch = vec![0.0; inner.max_y_len];
    eval_outputs(
        inner,
        &inner.order,
        t,
        sim.n,
        sim.opts.step_s,
        sim.opts.t0_s,
        &sim.seeds,
        &sim.streams,
        &sim.xc,
        &sim.xd,
        &mut signals,
        &mut scratch,
    );
    let models: Vec<Option<LinearModel>> = inner
        .blocks
        .iter()
        .enumerate()
        .map(|(bi, b)| match &b.linear {
            Some(m) => Some(m.clone()),
            None => Some(numeric_model(sim, bi, t, &signals)),
        })
        .collect();
    let col = collapse(inner, &models)?;
    let n = col.a.nrows();
    let m: usize = inner.inputs.iter().map(|e| e.len).sum();
    let p: usize = inner.outputs.iter().map(|e| e.len).sum();
    let mut b = DMatrix::zeros(n, m);
    let mut d = DMatrix::zeros(p, m);
    let mut c = DMatrix::zeros(p, n);
    let mut col_of: HashMap<usize, usize> = HashMap::new();
    let mut k = 0;
    for e in &inner.inputs {
        for s in e.off..e.off + e.len {
            col_of.insert(s, k);
            k += 1;
        }
    }
    let mut row = 0;
    let zpos: HashMap<usize, usize> = col.z_sig.iter().enumerate().map(|(i, &s)| (s, i)).collect();
    for e in &inner.outputs {
        for s in e.off..e.off + e.len {
            let zr = zpos[&s];
            c.row_mut(row).copy_from(&col.cz.row(zr));
            for (wi, ws) in col.w_sig.iter().enumerate() {
                if let Some(&ci) = col_of.get(ws) {
                    d[(row, ci)] += col.dz[(zr, wi)];
                }
            }
            row += 1;
        }
    }
    for (wi, ws) in col.w_sig.iter().enumerate() {
        if let Some(&ci) = col_of.get(ws) {
            let mut cv = b.column_mut(ci);
            cv += col.b.column(wi);
        }
    }
    Ok(LinearModel { a: col.a, b, c, d })
}

/// Central-difference linear model of block `bi` at the operating point.
fn numeric_model(sim: &Simulator, bi: usize, t: f64, signals: &[f64]) -> LinearModel {
    let inner = &sim.d.inner;
    let b = &inner.blocks[bi];
    let nx = b.nxc;
    let mut u0: Vec<f64> = Vec::new();
    let mut slots: Vec<(usize, usize)> = Vec::new();
    for &(off, len) in &b.input_slots {
        slots.push((u0.len(), len));
        u0.extend_from_slice(&signals[off..off + len]);
    }
    let nu = u0.len();
    let ny = b.y_len;
    let x0: Vec<f64> = sim.xc[b.xc_off..b.xc_off + nx].to_vec();
    let xd = &sim.xd[b.xd_off..b.xd_off + b.nxd];
    let stream = sim.streams[bi].as_ref().map(|s| s.window(sim.opts.t0_s));
    let eval = |x: &[f64], u: &[f64], dx: &mut [f64], y: &mut [f64]| {
        let cx = Ctx {
            t_s: t,
            step: sim.n,
            h_s: sim.opts.step_s,
            seed: sim.seeds[bi],
            xc: x,
            xd,
            stream,
            signals: u,
            input_slots: &slots,
        };
        let mut out = Outputs {
            data: y,
            offsets: &b.y_port_offsets,
        };
        b.block.outputs(&cx, &mut out);
        if nx > 0 {
            b.block.derivatives(&cx, dx);
        }
    };
    let mut a = DMatrix::zeros(nx, nx);
    let mut bm = DMatrix::zeros(nx, nu);
    let mut c = DMatrix::zeros(ny, nx);
    let mut d = DMatrix::zeros(ny, nu);
    let (mut dxp, mut dxm) = (vec![0.0; nx], vec![0.0; nx]);
    let (mut yp, mut ym) = (vec![0.0; ny], vec![0.0; ny]);
    let eps3 = f64::EPSILON.cbrt();
    for j in 0..nx {
        let dj = eps3 * x0[j].abs().max(1.0);
        let (mut xp, mut xm) = (x0.clone(), x0.clone());
        xp[j] += dj;
        xm[j] -= dj;
        eval(&xp, &u0, &mut dxp, &mut yp);
        eval(&xm, &u0, &mut dxm, &mut ym);
        let den = xp[j] - xm[j];
        for i in 0..nx {
            a[(i, j)] = (dxp[i] - dxm[i]) / den;
        }
        for i in 0..ny {
            c[(i, j)] = (yp[i] - ym[i]) / den;
        }
    }
    for j in 0..nu {
        let dj = eps3 * u0[j].abs().max(1.0);
        let (mut up, mut um) = (u0.clone(), u0.clone());
        up[j] += dj;
        um[j] -= dj;
        eval(&x0, &up, &mut dxp, &mut yp);
        eval(&x0, &um, &mut dxm, &mut ym);
        let den = up[j] - um[j];
        for i in 0..nx {
            bm[(i, j)] = (dxp[i] - dxm[i]) / den;
        }
        for i in 0..ny {
            d[(i, j)] = (yp[i] - ym[i]) / den;
        }
    }
    LinearModel { a, b: bm, c, d }
}

/// Eigenvalues of the model's state matrix (the poles, in 1/s).
///
/// # Errors
/// The Schur iteration did not converge, or the matrix is not finite.
pub fn poles(model: &LinearModel) -> Result<Vec<Complex<f64>>, DynamicsError> {
    eigenvalues(&model.a)
}

pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, DynamicsError> {
    if a.nrows() == 0 {
        return Ok(Vec::new());
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(DynamicsError::Numerical {
            what: "poles".into(),
            reason: "the state matrix has non-finite entries".into(),
        });
    }
    let schur =
        nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, 100_000).ok_or_else(|| {
            DynamicsError::Numerical {
                what: "poles".into(),
                reason: "the Schur iteration did not converge".into(),
            }
        })?;
    Ok(schur.complex_eigenvalues().iter().copied().collect())
}

/// Roots of the polynomial `p` (coefficients in descending powers, `p[0] ≠ 0`), as the
/// eigenvalues of its companion matrix. A characteristic polynomial's roots are the poles of
/// any realisation of it, so this is the independent reference for [`poles`] of a diagram whose
/// loop has a closed-form characteristic polynomial.
///
/// # Errors
/// An empty `p`, `p[0] = 0` or non-finite coefficients; the Schur iteration did not converge.
pub fn polynomial_roots(p: &[f64]) -> Result<Vec<Complex<f64>>, DynamicsError> {
    if p.is_empty() || p[0] == 0.0 || p.iter().any(|c| !c.is_finite()) {
        return Err(DynamicsError::Numerical {
            what: "polynomial roots".into(),
            reason: format!(
                "the coefficients must be finite with a non-zero leading one, got {p:?}"
            ),
        });
    }
    let n = p.len() - 1;
    if n == 0 {
        return Ok(Vec::new());
    }
    let mut comp = DMatrix::zeros(n, n);
    for j in 0..n {
        comp[(0, j)] = -p[j + 1] / p[0];
    }
    for i in 1..n {
        comp[(i, i - 1)] = 1.0;
    }
    eigenvalues(&comp)
}

/// Whether every pole has a negative real part (asymptotic stability).
///
/// # Errors
/// As [`poles`].
pub fn is_stable(model: &LinearModel) -> Result<bool, DynamicsError> {
    Ok(poles(model)?.iter().all(|p| p.re < 0.0))
}

fn check_io(model: &LinearModel, input: usize, output: usize) -> Result<(), DynamicsError> {
    if input >= model.b.ncols() {
        return Err(DynamicsError::InvalidOption {
            option: "input",
            reason: format!(
                "index {input} out of range: the model has {} inputs",
                model.b.ncols()
            ),
        });
    }
    if output >= model.c.nrows() {
        return Err(DynamicsError::InvalidOption {
            option: "output",
            reason: format!(
                "index {output} out of range: the model has {} outputs",
                model.c.nrows()
            ),
        });
    }
    Ok(())
}

/// `H(j2πf)` from scalar input `input` to scalar output `output`:
/// `C (jωI − A)⁻¹ B + D`, solved by complex LU.
///
/// # Errors
/// Index out of range, negative or non-finite `f_hz`, or `jω` a pole (singular).
pub fn frequency_response(
    model: &LinearModel,
    input: usize,
    output: usize,
    f_hz: f64,
) -> Result<Complex<f64>, DynamicsError> {
    check_io(model, input, output)?;
    if !(f_hz.is_finite() && f_hz >= 0.0) {
        return Err(DynamicsError::InvalidOption {
            option: "f_hz",
            reason: format!("must be finite and >= 0, got {f_hz}"),
        });
    }
    let n = model.a.nrows();
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let d = Complex::new(model.d[(output, input)], 0.0);
    if n == 0 {
        return Ok(d);
    }
    let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
        let re = -model.a[(i, j)];
        if i == j {
            Complex::new(re, w)
        } else {
            Complex::new(re, 0.0)
        }
    });
    let rhs = DVector::<Complex<f64>>::from_fn(n, |i, _| Complex::new(model.b[(i, input)], 0.0));
    let x = m.lu().solve(&rhs).ok_or_else(|| DynamicsError::Numerical {
        what: format!("frequency response at {f_hz} Hz"),
        reason: "jω is a pole of the model (singular jωI − A)".into(),
    })?;
    let mut h = d;
    for i in 0..n {
        h += x[i] * model.c[(output, i)];
    }
    Ok(h)
}

/// `sqrt(∫_{f1}^{f2} |H(j2πf)|² S(f) df)`: the rms of scalar output `output` when scalar input
/// `input` carries a stationary noise of one-sided PSD `psd(f)`. Integrated in `log f` by
/// adaptive Simpson (relative tolerance 1e-10), on panels split at the poles' natural
/// frequencies so that sharp resonances are resolved.
///
/// # Errors
/// Bad indices, `f1_hz`/`f2_hz` not `0 < f1 < f2 < ∞`, a non-finite integrand.
pub fn rms_through(
    model: &LinearModel,
    input: usize,
    output: usize,
    psd: &dyn Fn(f64) -> f64,
    f1_hz: f64,
    f2_hz: f64,
) -> Result<f64, DynamicsError> {
    Ok(mean_square_through(model, input, output, psd, f1_hz, f2_hz)?.sqrt())
}

/// The mean square `∫_{f1}^{f2} |H(j2πf)|² S(f) df` (see [`rms_through`]).
///
/// # Errors
/// As [`rms_through`].
pub fn mean_square_through(
    model: &LinearModel,
    input: usize,
    output: usize,
    psd: &dyn Fn(f64) -> f64,
    f1_hz: f64,
    f2_hz: f64,
) -> Result<f64, DynamicsError> {
    check_io(model, input, output)?;
    if !(f1_hz > 0.0 && f2_hz > f1_hz && f2_hz.is_finite()) {
        return Err(DynamicsError::InvalidOption {
            option: "f1_hz, f2_hz",
            reason: format!("need 0 < f1_hz < f2_hz < inf, got {f1_hz}, {f2_hz}"),
        });
    }
    let fr = |f: f64| -> Result<f64, DynamicsError> {
        let h = frequency_response(model, input, output, f)?;
        Ok(h.norm_sqr() * psd(f))
    };
    integrate_log(
        &fr,
        f1_hz,
        f2_hz,
        &resonance_breaks(model)?,
        "mean_square_through",
    )
}

/// Natural frequencies (Hz) of the model's poles, where the integrand can peak.
fn resonance_breaks(model: &LinearModel) -> Result<Vec<f64>, DynamicsError> {
    let mut v: Vec<f64> = poles(model)?
        .iter()
        .map(|p| p.norm() / (2.0 * std::f64::consts::PI))
        .filter(|f| *f > 0.0)
        .collect();
    v.sort_by(|a, b| a.total_cmp(b));
    Ok(v)
}

/// `∫ g(f) df` over `[f1, f2]` in `u = ln f` (integrand `g(e^u)·e^u`), adaptive Simpson on
/// panels: ~8 per decade plus extra breakpoints (and a fine cluster around each).
pub(crate) fn integrate_log(
    g: &dyn Fn(f64) -> Result<f64, DynamicsError>,
    f1: f64,
    f2: f64,
    breaks: &[f64],
    what: &str,
) -> Result<f64, DynamicsError> {
    let (u1, u2) = (f1.ln(), f2.ln());
    let mut knots: Vec<f64> = Vec::new();
    let panels = (((u2 - u1) / std::f64::consts::LN_10) * 8.0)
        .ceil()
        .max(1.0) as usize;
    for i in 0..=panels {
        knots.push(u1 + (u2 - u1) * i as f64 / panels as f64);
    }
    for &b in breaks {
        for k in [-0.05, -0.01, -0.002, 0.0, 0.002, 0.01, 0.05] {
            let u = b.ln() + k;
            if u > u1 && u < u2 {
                knots.push(u);
            }
        }
    }
    knots.sort_by(|a, b| a.total_cmp(b));
    knots.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let f = |u: f64| -> Result<f64, DynamicsError> {
        let x = u.exp();
        let v = g(x)? * x;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(DynamicsError::Numerical {
                what: what.into(),
                reason: format!("non-finite integrand at {x} Hz"),
            })
        }
    };
    // First pass: a coarse estimate to set the absolute tolerance.
    let mut coarse = 0.0;
    for w in knots.windows(2) {
        let (a, b) = (w[0], w[1]);
        coarse += (b - a) / 6.0 * (f(a)? + 4.0 * f(0.5 * (a + b))? + f(b)?);
    }
    let tol = 1e-10 * coarse.abs().max(f64::MIN_POSITIVE);
    let mut total = 0.0;
    let npan = (knots.len() - 1) as f64;
    for w in knots.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (fa, fm, fb) = (f(a)?, f(0.5 * (a + b))?, f(b)?);
        let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
        total += simpson(&f, a, b, fa, fm, fb, whole, tol / npan, 40)?;
    }
    Ok(total)
}

#[allow(clippy::too_many_arguments)]
fn simpson(
    f: &dyn Fn(f64) -> Result<f64, DynamicsError>,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    tol: f64,
    depth: u32,
) -> Result<f64, DynamicsError> {
    let m = 0.5 * (a + b);
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (f(lm)?, f(rm)?);
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let delta = left + right - whole;
    if depth == 0 || delta.abs() <= 15.0 * tol {
        return Ok(left + right + delta / 15.0);
    }
    Ok(simpson(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1)?
        + simpson(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1)?)
}

/// The exact variance of scalar output `output` when scalar input `input` is white noise of
/// one-sided PSD `psd_level` (unit²/Hz) over all frequencies: `C P Cᵀ` with `A P + P Aᵀ +
/// B (S₀/2) Bᵀ = 0` (a one-sided level `S₀` is a two-sided intensity `S₀/2`). Solved through the
/// Kronecker form (n ≤ 60). The independent check of [`mean_square_through`].
///
/// # Errors
/// Bad indices; an unstable model; a non-zero feedthrough `D` (infinite variance); n > 60.
pub fn white_noise_variance(
    model: &LinearModel,
    input: usize,
    output: usize,
    psd_level: f64,
) -> Result<f64, DynamicsError> {
    check_io(model, input, output)?;
    if model.d[(output, input)] != 0.0 {
        return Err(DynamicsError::Numerical {
            what: "white_noise_variance".into(),
            reason: "the model feeds the input directly through (D ≠ 0): white noise gives infinite variance".into(),
        });
    }
    let n = model.a.nrows();
    if n > 60 {
        return Err(DynamicsError::Numerical {
            what: "white_noise_variance".into(),
            reason: format!("n = {n} > 60 states"),
        });
    }
    if !is_stable(model)? {
        return Err(DynamicsError::Numerical {
            what: "white_noise_variance".into(),
            reason: "the model is not stable".into(),
        });
    }
    let a = &model.a;
    let bcol = model.b.column(input);
    let q = bcol * bcol.transpose() * (0.5 * psd_level);
    // (I ⊗ A + A ⊗ I) vec(P) = -vec(Q), column-major vec.
    let nn = n * n;
    let mut k = DMatrix::<f64>::zeros(nn, nn);
    for j in 0..n {
        for i in 0..n {
            let row = j * n + i;
            for l in 0..n {
                k[(row, j * n + l)] += a[(i, l)];
                k[(row, l * n + i)] += a[(j, l)];
            }
        }
    }
    let rhs = DVector::from_fn(nn, |r, _| -q[(r % n, r / n)]);
    let p = k.lu().solve(&rhs).ok_or_else(|| DynamicsError::Numerical {
        what: "white_noise_variance".into(),
        reason: "singular Lyapunov equation".into(),
    })?;
    let c = model.c.row(output);
    let mut v = 0.0;
    for j in 0..n {
        for i in 0..n {
            v += c[i] * p[j * n + i] * c[j];
        }
    }
    Ok(v)
}

/// `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`, the RK4 stability function.
pub fn rk4_stability_function(z: Complex<f64>) -> Complex<f64> {
    Complex::new(1.0, 0.0)
        + z * (Complex::new(1.0, 0.0)
            + z * (Complex::new(0.5, 0.0) + z * (Complex::new(1.0 / 6.0, 0.0) + z / 24.0)))
}

/// The radius `r` of RK4's stability region boundary along direction `θ` (`|R(r e^{iθ})| = 1`,
/// first crossing from the origin), for `θ` in the left half plane (`cos θ ≤ 0`): 2.785 on the
/// negative real axis, 2√2 on the imaginary axis. Scan then bisection to 1e-12.
pub fn rk4_stability_radius(theta: f64) -> f64 {
    let dir = Complex::new(theta.cos(), theta.sin());
    let outside = |r: f64| rk4_stability_function(dir * r).norm() > 1.0;
    let mut lo = 0.0;
    let mut hi = f64::NAN;
    let mut r = 1e-3;
    while r <= 4.0 {
        if outside(r) {
            hi = r;
            break;
        }
        lo = r;
        r += 1e-3;
    }
    if hi.is_nan() {
        return 4.0;
    }
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if outside(m) {
            hi = m;
        } else {
            lo = m;
        }
    }
    lo
}

/// Largest stable step of `method` for mode `λ`; `None` if the mode imposes no limit (zero,
/// real non-negative, or any mode under ZOH); `Some(0.0)` if no step is stable (forward Euler
/// on an undamped oscillation, where `|1 + hλ| > 1` for every `h > 0`).
pub fn max_stable_step(method: Integrator, lambda: Complex<f64>) -> Option<f64> {
    let mag = lambda.norm();
    if mag == 0.0 || !mag.is_finite() {
        return None;
    }
    // Modes with |Re λ| below this fraction of |λ| are treated as undamped (marginal).
    let marginal = lambda.re >= -1e-9 * mag;
    match method {
        Integrator::Zoh => None,
        Integrator::Euler => {
            if marginal {
                // |1 + hλ|² = 1 + 2h·Re λ + h²|λ|² > 1 for Re λ ≥ 0 and λ ≠ 0: an oscillation
                // grows at every step size, a real mode is the system's own (in)stability.
                (lambda.im != 0.0).then_some(0.0)
            } else {
                Some(-2.0 * lambda.re / (mag * mag))
            }
        }
        Integrator::Rk4 => {
            if marginal {
                if lambda.im.abs() > 0.0 {
                    Some(2.0 * std::f64::consts::SQRT_2 / mag)
                } else {
                    None
                }
            } else {
                Some(rk4_stability_radius(lambda.im.abs().atan2(lambda.re)) / mag)
            }
        }
    }
}

/// Refuse a step outside the method's stability region for the diagram linearised at the
/// simulator's initial state.
pub(crate) fn check_step(sim: &mut Simulator) -> Result<(), DynamicsError> {
    let method = sim.opts.method;
    if method == Integrator::Zoh || sim.d.inner.nxc == 0 {
        return Ok(());
    }
    let model = linearize_simulator(sim)?;
    let h = sim.opts.step_s;
    let mut worst: Option<(f64, Complex<f64>)> = None;
    for l in eigenvalues(&model.a)? {
        if let Some(hm) = max_stable_step(method, l)
            && worst.is_none_or(|(w, _)| hm < w)
        {
            worst = Some((hm, l));
        }
    }
    if let Some((hm, l)) = worst
        && h > hm
    {
        return Err(DynamicsError::StepTooLarge {
            step_s: h,
            max_step_s: hm,
            eigenvalue: format!("{:.6e}{:+.6e}i", l.re, l.im),
            method: method.name(),
        });
    }
    Ok(())
}

impl Diagram {
    /// Scalar index of the first element of exported input `name` in the stacked input vector
    /// of [`linearize`]'s model.
    pub fn input_offset(&self, name: &str) -> Option<usize> {
        let mut k = 0;
        for e in &self.inner.inputs {
            if e.name == name {
                return Some(k);
            }
            k += e.len;
        }
        None
    }
    /// Scalar index of the first element of exported output `name` in the stacked output vector
    /// of [`linearize`]'s model.
    pub fn output_offset(&self, name: &str) -> Option<usize> {
        let mut k = 0;
        for e in &self.inner.outputs {
            if e.name == name {
                return Some(k);
            }
            k += e.len;
        }
        None
    }
}
