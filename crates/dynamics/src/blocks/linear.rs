//! Linear blocks: state space, transfer function, gain, sum, integrator, first-order lag,
//! lead/lag, second order, filtered derivative. Every one returns its exact
//! [`LinearModel`], so the ZOH / matrix-RK4 fast path and the linear analysis use it directly.

use nalgebra::{Complex, DMatrix};

use crate::block::{Block, Ctx, LinearModel, Outputs, PortSpec};
use crate::error::{DynamicsError, check_finite, check_positive, invalid};

/// The dense LTI core shared by the linear blocks: `ẋ = A x + B u`, `y = C x + D u` with one
/// input port `u` (size m) and one output port `y` (size p). Never allocates when evaluated.
#[derive(Clone, Debug, PartialEq)]
struct Lti {
    m: LinearModel,
    x0: Vec<f64>,
    in_unit: String,
    out_unit: String,
    feedthrough: bool,
    /// Row-major copies `[A B]` (n × (n+m)) and `[C D]` (p × (n+m)) for the evaluation loops.
    ab: Vec<f64>,
    cd: Vec<f64>,
}

fn row_major_concat(left: &DMatrix<f64>, right: &DMatrix<f64>) -> Vec<f64> {
    let (r, n) = left.shape();
    let m = right.ncols();
    let mut v = Vec::with_capacity(r * (n + m));
    for i in 0..r {
        v.extend(left.row(i).iter());
        v.extend(right.row(i).iter());
    }
    v
}

impl Lti {
    fn new(block: &str, m: LinearModel) -> Result<Self, DynamicsError> {
        let n = m.a.nrows();
        if m.a.ncols() != n {
            return Err(invalid(
                block,
                "a",
                format!("must be square, got {}x{}", n, m.a.ncols()),
            ));
        }
        let (ni, nm) = m.b.shape();
        if ni != n {
            return Err(invalid(
                block,
                "b",
                format!("must have {n} rows (as A), got {ni}"),
            ));
        }
        let (np, nc) = m.c.shape();
        if nc != n {
            return Err(invalid(
                block,
                "c",
                format!("must have {n} columns (as A), got {nc}"),
            ));
        }
        if m.d.shape() != (np, nm) {
            return Err(invalid(
                block,
                "d",
                format!(
                    "must be {np}x{nm} (rows of C x columns of B), got {:?}",
                    m.d.shape()
                ),
            ));
        }
        for (name, mat) in [("a", &m.a), ("b", &m.b), ("c", &m.c), ("d", &m.d)] {
            if mat.iter().any(|v| !v.is_finite()) {
                return Err(invalid(block, name, "must have finite entries"));
            }
        }
        let feedthrough = m.d.iter().any(|&v| v != 0.0);
        let ab = row_major_concat(&m.a, &m.b);
        let cd = row_major_concat(&m.c, &m.d);
        Ok(Lti {
            x0: vec![0.0; n],
            m,
            in_unit: "1".into(),
            out_unit: "1".into(),
            feedthrough,
            ab,
            cd,
        })
    }
    fn inputs(&self) -> Vec<PortSpec> {
        if self.m.b.ncols() == 0 {
            Vec::new()
        } else {
            vec![PortSpec::new("u", self.m.b.ncols(), self.in_unit.clone())]
        }
    }
    fn outputs(&self) -> Vec<PortSpec> {
        if self.m.c.nrows() == 0 {
            Vec::new()
        } else {
            vec![PortSpec::new("y", self.m.c.nrows(), self.out_unit.clone())]
        }
    }
    /// `out_i = Σ_j rows[i][j] x_j + Σ_k rows[i][n+k] u_k` (u skipped when `use_u` is false).
    #[inline]
    fn eval_rows(rows: &[f64], x: &[f64], u: &[f64], use_u: bool, out: &mut [f64]) {
        let w = x.len() + u.len();
        if w == 0 {
            out.fill(0.0);
            return;
        }
        for (o, row) in out.iter_mut().zip(rows.chunks_exact(w)) {
            let (rx, ru) = row.split_at(x.len());
            let mut acc = 0.0;
            for (c, v) in rx.iter().zip(x) {
                acc += c * v;
            }
            if use_u {
                for (c, v) in ru.iter().zip(u) {
                    acc += c * v;
                }
            }
            *o = acc;
        }
    }
    #[inline]
    fn eval_y(&self, cx: &Ctx, y: &mut [f64]) {
        let u: &[f64] = if self.m.d.ncols() > 0 {
            cx.input(0)
        } else {
            &[]
        };
        Self::eval_rows(&self.cd, cx.xc, u, self.feedthrough, y);
    }
    #[inline]
    fn eval_dx(&self, cx: &Ctx, dx: &mut [f64]) {
        let u: &[f64] = if self.m.b.ncols() > 0 {
            cx.input(0)
        } else {
            &[]
        };
        Self::eval_rows(&self.ab, cx.xc, u, true, dx);
    }
}

macro_rules! lti_block_impl {
    ($t:ty) => {
        impl Block for $t {
            fn input_ports(&self) -> Vec<PortSpec> {
                self.lti.inputs()
            }
            fn output_ports(&self) -> Vec<PortSpec> {
                self.lti.outputs()
            }
            fn continuous_states(&self) -> usize {
                self.lti.m.a.nrows()
            }
            fn direct_feedthrough(&self, _input: usize, _output: usize) -> bool {
                self.lti.feedthrough
            }
            fn initial_state(
                &self,
                xc: &mut [f64],
                _xd: &mut [f64],
                _seed: padsim_random::StreamSeed,
            ) {
                xc.copy_from_slice(&self.lti.x0);
            }
            fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
                self.lti.eval_y(cx, y.data);
            }
            fn derivatives(&self, cx: &Ctx, dx: &mut [f64]) {
                self.lti.eval_dx(cx, dx);
            }
            fn linear_model(&self) -> Option<LinearModel> {
                Some(self.lti.m.clone())
            }
        }
        impl $t {
            /// Set the units of the input and output ports (documentation only; default `"1"`).
            pub fn with_units(mut self, input_unit: &str, output_unit: &str) -> Self {
                self.lti.in_unit = input_unit.to_string();
                self.lti.out_unit = output_unit.to_string();
                self
            }
            /// The block's linear model.
            pub fn model(&self) -> &LinearModel {
                &self.lti.m
            }
        }
    };
}

/// General linear state space `ẋ = A x + B u`, `y = C x + D u`.
///
/// - Inputs: `u` (size m = columns of B; absent if m = 0).
/// - Outputs: `y` (size p = rows of C; absent if p = 0).
/// - State: `x` (n = rows of A), initial value settable.
/// - Parameters: A (n×n), B (n×m), C (p×n), D (p×m), all finite.
/// - Direct feedthrough iff D ≠ 0.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    lti: Lti,
}

impl StateSpace {
    /// A state-space block.
    ///
    /// # Errors
    /// Inconsistent shapes or non-finite entries (naming the matrix).
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
    ) -> Result<Self, DynamicsError> {
        Ok(StateSpace {
            lti: Lti::new("StateSpace", LinearModel { a, b, c, d })?,
        })
    }
    /// From a [`LinearModel`].
    ///
    /// # Errors
    /// As [`StateSpace::new`].
    pub fn from_model(m: LinearModel) -> Result<Self, DynamicsError> {
        Ok(StateSpace {
            lti: Lti::new("StateSpace", m)?,
        })
    }
    /// Set the initial state.
    ///
    /// # Errors
    /// Wrong length or non-finite values.
    pub fn with_initial_state(mut self, x0: &[f64]) -> Result<Self, DynamicsError> {
        if x0.len() != self.lti.x0.len() {
            return Err(invalid(
                "StateSpace",
                "x0",
                format!("must have {} values, got {}", self.lti.x0.len(), x0.len()),
            ));
        }
        if x0.iter().any(|v| !v.is_finite()) {
            return Err(invalid("StateSpace", "x0", "must be finite"));
        }
        self.lti.x0.copy_from_slice(x0);
        Ok(self)
    }
}
lti_block_impl!(StateSpace);

/// Static gain `y = K u` (matrix, or scalar `k` applied to each element).
///
/// - Inputs: `u` (size = columns of K). Outputs: `y` (size = rows of K). No state.
/// - Direct feedthrough.
#[derive(Clone, Debug, PartialEq)]
pub struct Gain {
    lti: Lti,
}

impl Gain {
    /// Scalar gain on a scalar signal.
    ///
    /// # Errors
    /// Non-finite `k`.
    pub fn new(k: f64) -> Result<Self, DynamicsError> {
        Self::vector(k, 1)
    }
    /// Scalar gain `k` on each of `size` elements.
    ///
    /// # Errors
    /// Non-finite `k`, `size == 0`.
    pub fn vector(k: f64, size: usize) -> Result<Self, DynamicsError> {
        check_finite("Gain", "k", k)?;
        if size == 0 {
            return Err(invalid("Gain", "size", "must be >= 1"));
        }
        Self::matrix(DMatrix::from_diagonal_element(size, size, k))
    }
    /// Matrix gain `y = K u`.
    ///
    /// # Errors
    /// Empty or non-finite K.
    pub fn matrix(k: DMatrix<f64>) -> Result<Self, DynamicsError> {
        if k.nrows() == 0 || k.ncols() == 0 {
            return Err(invalid("Gain", "k", "must not be empty"));
        }
        let (p, m) = k.shape();
        let mut lti = Lti::new(
            "Gain",
            LinearModel {
                a: DMatrix::zeros(0, 0),
                b: DMatrix::zeros(0, m),
                c: DMatrix::zeros(p, 0),
                d: k,
            },
        )?;
        lti.feedthrough = true;
        Ok(Gain { lti })
    }
}
lti_block_impl!(Gain);

/// Summing junction `y = Σ_i s_i u_i` with weights `s_i` (normally ±1).
///
/// - Inputs: `u0`, `u1`, … (one per weight, each of size `size`). Outputs: `y` (size `size`).
/// - No state. Direct feedthrough.
#[derive(Clone, Debug, PartialEq)]
pub struct Sum {
    weights: Vec<f64>,
    size: usize,
    unit: String,
}

impl Sum {
    /// A scalar sum with the given weights (e.g. `&[1.0, -1.0]` for `u0 − u1`).
    ///
    /// # Errors
    /// No weights, or a non-finite weight.
    pub fn new(weights: &[f64]) -> Result<Self, DynamicsError> {
        Self::with_size(weights, 1)
    }
    /// A sum from a sign string, e.g. `"+-"` for `u0 − u1`.
    ///
    /// # Errors
    /// An empty string or a character other than `+`/`-`.
    pub fn signs(signs: &str) -> Result<Self, DynamicsError> {
        let w = signs
            .chars()
            .map(|c| match c {
                '+' => Ok(1.0),
                '-' => Ok(-1.0),
                other => Err(invalid(
                    "Sum",
                    "signs",
                    format!("must contain only '+' and '-', found {other:?}"),
                )),
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(&w)
    }
    /// A sum of vector signals of `size` elements.
    ///
    /// # Errors
    /// No weights, a non-finite weight or `size == 0`.
    pub fn with_size(weights: &[f64], size: usize) -> Result<Self, DynamicsError> {
        if weights.is_empty() {
            return Err(invalid("Sum", "weights", "must not be empty"));
        }
        for &w in weights {
            check_finite("Sum", "weights", w)?;
        }
        if size == 0 {
            return Err(invalid("Sum", "size", "must be >= 1"));
        }
        Ok(Sum {
            weights: weights.to_vec(),
            size,
            unit: "1".into(),
        })
    }
    /// Set the unit of the ports (documentation only).
    pub fn with_unit(mut self, unit: &str) -> Self {
        self.unit = unit.to_string();
        self
    }
}

impl Block for Sum {
    fn input_ports(&self) -> Vec<PortSpec> {
        (0..self.weights.len())
            .map(|i| PortSpec::new(format!("u{i}"), self.size, self.unit.clone()))
            .collect()
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::new("y", self.size, self.unit.clone())]
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        y.data.fill(0.0);
        for (i, &w) in self.weights.iter().enumerate() {
            for (yk, uk) in y.data.iter_mut().zip(cx.input(i)) {
                *yk += w * uk;
            }
        }
    }
    fn linear_model(&self) -> Option<LinearModel> {
        let m = self.weights.len() * self.size;
        let mut d = DMatrix::zeros(self.size, m);
        for (i, &w) in self.weights.iter().enumerate() {
            for k in 0..self.size {
                d[(k, i * self.size + k)] = w;
            }
        }
        Some(LinearModel {
            a: DMatrix::zeros(0, 0),
            b: DMatrix::zeros(0, m),
            c: DMatrix::zeros(self.size, 0),
            d,
        })
    }
}

/// Integrator `ẋ = u`, `y = x`.
///
/// - Inputs: `u` (size `size`). Outputs: `y` (size `size`). State: `x` (size `size`).
/// - No direct feedthrough.
#[derive(Clone, Debug, PartialEq)]
pub struct Integrator {
    lti: Lti,
}

impl Integrator {
    /// A scalar integrator starting at `x0`.
    ///
    /// # Errors
    /// Non-finite `x0`.
    pub fn new(x0: f64) -> Result<Self, DynamicsError> {
        Self::vector(&[x0])
    }
    /// A vector integrator starting at `x0` (its length is the size).
    ///
    /// # Errors
    /// Empty or non-finite `x0`.
    pub fn vector(x0: &[f64]) -> Result<Self, DynamicsError> {
        if x0.is_empty() {
            return Err(invalid("Integrator", "x0", "must not be empty"));
        }
        for &v in x0 {
            check_finite("Integrator", "x0", v)?;
        }
        let n = x0.len();
        let mut lti = Lti::new(
            "Integrator",
            LinearModel {
                a: DMatrix::zeros(n, n),
                b: DMatrix::identity(n, n),
                c: DMatrix::identity(n, n),
                d: DMatrix::zeros(n, n),
            },
        )?;
        lti.x0.copy_from_slice(x0);
        Ok(Integrator { lti })
    }
}
lti_block_impl!(Integrator);

/// First-order lag `τ ẏ = K u − y` — transfer function `K / (τ s + 1)`.
///
/// - Inputs: `u`. Outputs: `y`. State: `y` (initially `y0`, default 0).
/// - Parameters: `time_constant_s` τ > 0, `gain` K.
/// - No direct feedthrough. (The note's level vial and drift-test filter, e.g. eqs. 1, 9.)
#[derive(Clone, Debug, PartialEq)]
pub struct FirstOrderLag {
    lti: Lti,
}

impl FirstOrderLag {
    /// A lag of time constant `time_constant_s` and DC gain `gain`.
    ///
    /// # Errors
    /// τ not finite and > 0, non-finite gain.
    pub fn new(time_constant_s: f64, gain: f64) -> Result<Self, DynamicsError> {
        check_positive("FirstOrderLag", "time_constant_s", time_constant_s)?;
        check_finite("FirstOrderLag", "gain", gain)?;
        let t = time_constant_s;
        Ok(FirstOrderLag {
            lti: Lti::new(
                "FirstOrderLag",
                LinearModel {
                    a: DMatrix::from_element(1, 1, -1.0 / t),
                    b: DMatrix::from_element(1, 1, gain / t),
                    c: DMatrix::from_element(1, 1, 1.0),
                    d: DMatrix::zeros(1, 1),
                },
            )?,
        })
    }
    /// Set the initial output.
    ///
    /// # Errors
    /// Non-finite `y0`.
    pub fn with_initial(mut self, y0: f64) -> Result<Self, DynamicsError> {
        check_finite("FirstOrderLag", "y0", y0)?;
        self.lti.x0[0] = y0;
        Ok(self)
    }
}
lti_block_impl!(FirstOrderLag);

// ---------------------------------------------------------------------------------------------
// Transfer functions.

/// Monic polynomial (descending) with the given roots (conjugate-symmetric set; real parts kept).
fn poly_from_roots(roots: &[Complex<f64>]) -> Vec<f64> {
    let mut c = vec![Complex::new(1.0, 0.0)];
    for &r in roots {
        let mut next = vec![Complex::new(0.0, 0.0); c.len() + 1];
        for (i, &ci) in c.iter().enumerate() {
            next[i] += ci;
            next[i + 1] -= ci * r;
        }
        c = next;
    }
    c.iter().map(|z| z.re).collect()
}

/// Relative tolerance for cancelling a zero against a pole.
const CANCEL_TOL: f64 = 1e-7;

fn cancel_common(zeros: &mut Vec<Complex<f64>>, poles: &mut Vec<Complex<f64>>) -> usize {
    let mut cancelled = 0;
    let mut i = 0;
    while i < zeros.len() {
        let z = zeros[i];
        if let Some(j) = poles
            .iter()
            .position(|&p| (z - p).norm() <= CANCEL_TOL * p.norm().max(1.0))
        {
            zeros.remove(i);
            poles.remove(j);
            cancelled += 1;
        } else {
            i += 1;
        }
    }
    cancelled
}

fn check_conjugate_symmetric(what: &str, roots: &[Complex<f64>]) -> Result<(), DynamicsError> {
    for r in roots {
        if !(r.re.is_finite() && r.im.is_finite()) {
            return Err(invalid("TransferFunction", what, "must be finite"));
        }
        if r.im != 0.0 {
            let conj = r.conj();
            if !roots
                .iter()
                .any(|q| (q - conj).norm() <= 1e-9 * r.norm().max(1.0))
            {
                return Err(invalid(
                    "TransferFunction",
                    what,
                    format!("complex root {r} has no conjugate in the list"),
                ));
            }
        }
    }
    Ok(())
}

/// Transfer function `H(s) = N(s)/D(s)` realised as a minimal state space.
///
/// - Inputs: `u`. Outputs: `y`. State: `n = deg D` after cancellation (initially 0).
/// - Parameters: numerator and denominator in *descending* powers of s (`[1.0, 2.0]` is
///   `s + 2`), proper (`deg N ≤ deg D`); or zeros, poles and gain ([`TransferFunction::from_zpk`],
///   `H = k Π(s − z_i)/Π(s − p_i)`).
/// - Realisation: common roots of N and D (within 1e-7 relative) are cancelled, then the coprime
///   ratio is put in controllable canonical (phase-variable) form and scaled by the diagonal
///   similarity `x̃_k = x_k / ω^{k-1}` (ω = the geometric root-magnitude scale `max_k |a_k|^{1/k}`)
///   and a common factor equalising |B| and |C|, which keeps the matrix entries O(ω) instead of
///   O(ω^n). Direct feedthrough iff `deg N = deg D`.
#[derive(Clone, Debug, PartialEq)]
pub struct TransferFunction {
    lti: Lti,
    num: Vec<f64>,
    den: Vec<f64>,
}

impl TransferFunction {
    /// `H(s) = num(s)/den(s)`, coefficients in descending powers of s.
    ///
    /// # Errors
    /// Empty, all-zero or non-finite denominator; non-finite numerator; improper ratio.
    pub fn new(num: &[f64], den: &[f64]) -> Result<Self, DynamicsError> {
        for &v in num {
            check_finite("TransferFunction", "num", v)?;
        }
        for &v in den {
            check_finite("TransferFunction", "den", v)?;
        }
        let strip =
            |p: &[f64]| -> Vec<f64> { p.iter().copied().skip_while(|&v| v == 0.0).collect() };
        let den = strip(den);
        if den.is_empty() {
            return Err(invalid(
                "TransferFunction",
                "den",
                "must have a non-zero coefficient",
            ));
        }
        let num = strip(num);
        if num.len() > den.len() {
            return Err(invalid(
                "TransferFunction",
                "num",
                format!(
                    "degree {} exceeds the denominator's degree {} (improper)",
                    num.len() - 1,
                    den.len() - 1
                ),
            ));
        }
        if num.is_empty() {
            return Self::realise(vec![0.0], vec![1.0]);
        }
        let lead = num[0] / den[0];
        let mut zeros = crate::analysis::polynomial_roots(&num)?;
        let mut poles = crate::analysis::polynomial_roots(&den)?;
        if cancel_common(&mut zeros, &mut poles) > 0 {
            let n: Vec<f64> = poly_from_roots(&zeros)
                .into_iter()
                .map(|c| c * lead)
                .collect();
            Self::realise(n, poly_from_roots(&poles))
        } else {
            let d0 = den[0];
            Self::realise(
                num.iter().map(|c| c / d0).collect(),
                den.iter().map(|c| c / d0).collect(),
            )
        }
    }

    /// `H(s) = gain · Π(s − z_i) / Π(s − p_i)`; complex roots must come in conjugate pairs.
    ///
    /// # Errors
    /// Non-finite values, unpaired complex roots, more zeros than poles.
    pub fn from_zpk(
        zeros: &[Complex<f64>],
        poles: &[Complex<f64>],
        gain: f64,
    ) -> Result<Self, DynamicsError> {
        check_finite("TransferFunction", "gain", gain)?;
        check_conjugate_symmetric("zeros", zeros)?;
        check_conjugate_symmetric("poles", poles)?;
        if zeros.len() > poles.len() {
            return Err(invalid(
                "TransferFunction",
                "zeros",
                format!(
                    "{} zeros exceed {} poles (improper)",
                    zeros.len(),
                    poles.len()
                ),
            ));
        }
        if gain == 0.0 {
            return Self::realise(vec![0.0], vec![1.0]);
        }
        let (mut z, mut p) = (zeros.to_vec(), poles.to_vec());
        cancel_common(&mut z, &mut p);
        Self::realise(
            poly_from_roots(&z).into_iter().map(|c| c * gain).collect(),
            poly_from_roots(&p),
        )
    }

    /// Realise monic `den` (descending, len n+1) over `num` (len ≤ n+1).
    fn realise(num: Vec<f64>, den: Vec<f64>) -> Result<Self, DynamicsError> {
        let n = den.len() - 1;
        let mut b = vec![0.0; n + 1 - num.len()];
        b.extend_from_slice(&num);
        let d = b[0];
        // a[k] for k = 1..n: den = s^n + a1 s^{n-1} + … + an.
        let cprime: Vec<f64> = (1..=n).map(|k| b[k] - d * den[k]).collect();
        let mut omega: f64 = 0.0;
        for (k, dk) in den.iter().enumerate().skip(1) {
            omega = omega.max(dk.abs().powf(1.0 / k as f64));
        }
        if !(omega > 0.0 && omega.is_finite()) {
            omega = 1.0;
        }
        // Scaled phase-variable form.
        let mut a = DMatrix::zeros(n, n);
        let mut bm = DMatrix::zeros(n, 1);
        let mut c = DMatrix::zeros(1, n);
        for k in 0..n.saturating_sub(1) {
            a[(k, k + 1)] = omega;
        }
        if n > 0 {
            for j in 0..n {
                // x_n' = -Σ_j a_{n-j} x_{j+1} (0-based j), scaled.
                a[(n - 1, j)] = -den[n - j] * omega.powi(j as i32 - (n as i32 - 1));
                c[(0, j)] = cprime[n - 1 - j] * omega.powi(j as i32);
            }
            bm[(n - 1, 0)] = omega.powi(-(n as i32 - 1));
            let cn = c.norm();
            if cn > 0.0 {
                let s = (cn / bm.norm()).sqrt();
                bm *= s;
                c /= s;
            }
        }
        let dm = DMatrix::from_element(1, 1, d);
        let lti = Lti::new("TransferFunction", LinearModel { a, b: bm, c, d: dm })?;
        Ok(TransferFunction { lti, num: b, den })
    }

    /// Order of the realisation (degree of the denominator after cancellation).
    pub fn order(&self) -> usize {
        self.den.len() - 1
    }
    /// The (cancelled) numerator, descending powers, padded to the denominator's length,
    /// normalised so the denominator is monic.
    pub fn numerator(&self) -> &[f64] {
        &self.num
    }
    /// The (cancelled) monic denominator, descending powers.
    pub fn denominator(&self) -> &[f64] {
        &self.den
    }
}
lti_block_impl!(TransferFunction);

/// Lead/lag network `H(s) = K (τ_lead s + 1)/(τ_lag s + 1)`.
///
/// - Inputs: `u`. Outputs: `y`. State: one (the lag's).
/// - Parameters: `gain` K, `lead_time_s` τ_lead (finite; 0 gives a pure lag), `lag_time_s`
///   τ_lag > 0. Lead compensation when τ_lead > τ_lag (the Nortronics loop's lead network).
/// - Realisation: `ẋ = (u − x)/τ_lag`, `y = K (1 − τ_lead/τ_lag) x + K (τ_lead/τ_lag) u`.
#[derive(Clone, Debug, PartialEq)]
pub struct LeadLag {
    lti: Lti,
}

impl LeadLag {
    /// A lead/lag network.
    ///
    /// # Errors
    /// Non-finite gain or lead time; lag time not finite and > 0.
    pub fn new(gain: f64, lead_time_s: f64, lag_time_s: f64) -> Result<Self, DynamicsError> {
        check_finite("LeadLag", "gain", gain)?;
        check_finite("LeadLag", "lead_time_s", lead_time_s)?;
        check_positive("LeadLag", "lag_time_s", lag_time_s)?;
        let r = lead_time_s / lag_time_s;
        Ok(LeadLag {
            lti: Lti::new(
                "LeadLag",
                LinearModel {
                    a: DMatrix::from_element(1, 1, -1.0 / lag_time_s),
                    b: DMatrix::from_element(1, 1, 1.0 / lag_time_s),
                    c: DMatrix::from_element(1, 1, gain * (1.0 - r)),
                    d: DMatrix::from_element(1, 1, gain * r),
                },
            )?,
        })
    }
}
lti_block_impl!(LeadLag);

/// Second-order low-pass `H(s) = K ωn² / (s² + 2βωn s + ωn²)`.
///
/// - Inputs: `u`. Outputs: `y`. State: `[y, ẏ]` (initially zero).
/// - Parameters: `natural_freq_rad_s` ωn > 0, `damping_ratio` β ≥ 0, `gain` K.
/// - Equation: `ÿ + 2βωn ẏ + ωn² y = K ωn² u` (the form of the note's pendulum and loop
///   responses, e.g. eq. 3 with the network omitted, eq. 37).
#[derive(Clone, Debug, PartialEq)]
pub struct SecondOrder {
    lti: Lti,
}

impl SecondOrder {
    /// A second-order section.
    ///
    /// # Errors
    /// ωn not finite and > 0; β negative or non-finite; non-finite gain.
    pub fn new(
        natural_freq_rad_s: f64,
        damping_ratio: f64,
        gain: f64,
    ) -> Result<Self, DynamicsError> {
        check_positive("SecondOrder", "natural_freq_rad_s", natural_freq_rad_s)?;
        check_finite("SecondOrder", "damping_ratio", damping_ratio)?;
        if damping_ratio < 0.0 {
            return Err(invalid(
                "SecondOrder",
                "damping_ratio",
                format!("must be >= 0, got {damping_ratio}"),
            ));
        }
        check_finite("SecondOrder", "gain", gain)?;
        let w = natural_freq_rad_s;
        Ok(SecondOrder {
            lti: Lti::new(
                "SecondOrder",
                LinearModel {
                    a: DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * damping_ratio * w]),
                    b: DMatrix::from_row_slice(2, 1, &[0.0, gain * w * w]),
                    c: DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
                    d: DMatrix::zeros(1, 1),
                },
            )?,
        })
    }
}
lti_block_impl!(SecondOrder);

/// Derivative filtered by a pole, `H(s) = K s / (τ s + 1)`.
///
/// - Inputs: `u`. Outputs: `y` (≈ K du/dt below 1/(2πτ)). State: one.
/// - Parameters: `gain` K, `time_constant_s` τ > 0.
/// - Realisation: `ẋ = (u − x)/τ`, `y = (K/τ)(u − x)`. Direct feedthrough.
#[derive(Clone, Debug, PartialEq)]
pub struct FilteredDerivative {
    lti: Lti,
}

impl FilteredDerivative {
    /// A filtered differentiator.
    ///
    /// # Errors
    /// Non-finite gain; τ not finite and > 0.
    pub fn new(gain: f64, time_constant_s: f64) -> Result<Self, DynamicsError> {
        check_finite("FilteredDerivative", "gain", gain)?;
        check_positive("FilteredDerivative", "time_constant_s", time_constant_s)?;
        let t = time_constant_s;
        Ok(FilteredDerivative {
            lti: Lti::new(
                "FilteredDerivative",
                LinearModel {
                    a: DMatrix::from_element(1, 1, -1.0 / t),
                    b: DMatrix::from_element(1, 1, 1.0 / t),
                    c: DMatrix::from_element(1, 1, -gain / t),
                    d: DMatrix::from_element(1, 1, gain / t),
                },
            )?,
        })
    }
}
lti_block_impl!(FilteredDerivative);
