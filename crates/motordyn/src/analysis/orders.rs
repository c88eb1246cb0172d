//! Order tracking of a non-stationary record (docs/model.md §11.3): the signals resampled at
//! uniform increments of the shaft angle (computed order tracking: Fyfe & Munck, Mech. Syst.
//! Signal Process. 11, 1997), then in blocks of whole revolutions a least-squares fit of the
//! tracked orders, their harmonics and sidebands, giving each order's amplitude and phase against
//! speed; the blocks' order spectra are averaged. It runs as the record streams, holding one block.
//! The shaft angle is the integrated one of a simulation, or one from a tacho's pulses.

use nalgebra::{DMatrix, DVector};
use realfft::RealFftPlanner;
use serde::Serialize;
use std::f64::consts::TAU;
use std::sync::Arc;

/// The fewest samples a revolution that order tracking takes: the ball pass order (3.6 for a
/// 6205) and its upper sideband below the record's Nyquist order with room for the cubic
/// resampling, whose error at 10 samples a period is 0.3 % of the amplitude.
pub const MIN_SAMPLES_PER_REVOLUTION: f64 = 10.0;

/// Two orders are fitted together when they lie this many blocks' resolutions 1/R apart: the
/// Rayleigh limit, at which their regressors over R whole revolutions are still well apart.
const RESOLVED: f64 = 1.0;

/// One order to report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackedOrder {
    /// Its name in `orders.csv`: `1x`, `2x`, `fvc`.
    pub name: String,
    /// Multiple of the shaft speed.
    pub order: f64,
}

/// How the record is resampled and cut into blocks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderSettings {
    /// Resampled points per revolution (a power of two).
    pub samples_per_revolution: usize,
    /// Whole revolutions per tracking block: the order resolution is 1/this.
    pub revolutions_per_block: usize,
    /// The orders reported, in this order.
    pub orders: Vec<TrackedOrder>,
    /// Orders fitted beside them so that they do not leak in (harmonics, sidebands); any within
    /// one block's resolution 1/R of one already fitted is left out.
    pub nuisance_orders: Vec<f64>,
}

impl OrderSettings {
    /// 1×, 2× and the ball pass order `fvc_order` = f_vc/f_r, with 3×-5×, f_vc ± f_r, and the
    /// pull's 2 f_s at `pull_order` = 2 f_s/f_r with its f_r sidebands fitted beside them where
    /// `revolutions` per block resolve them; 32 points per revolution.
    ///
    /// For p = 1 the pull's order 2/(1 - s) lies within 1/R of 2× for R < 1/(2s/(1 - s))
    /// revolutions (150 at s = 0.0033): a shorter block's 2× holds both lines.
    pub fn standard(fvc_order: f64, pull_order: f64, revolutions: usize) -> Self {
        OrderSettings {
            samples_per_revolution: 32,
            revolutions_per_block: revolutions,
            orders: vec![
                TrackedOrder {
                    name: "1x".into(),
                    order: 1.0,
                },
                TrackedOrder {
                    name: "2x".into(),
                    order: 2.0,
                },
                TrackedOrder {
                    name: "fvc".into(),
                    order: fvc_order,
                },
            ],
            nuisance_orders: vec![
                3.0,
                4.0,
                5.0,
                fvc_order - 1.0,
                fvc_order + 1.0,
                pull_order,
                pull_order - 1.0,
                pull_order + 1.0,
            ],
        }
    }

    /// The fewest whole revolutions per block, from 8 to 4096, that resolve the pull's order
    /// `pull_order` from 2× (one block's resolution apart): the shortest block, which smears
    /// the least over a changing speed, whose 2× and 1× are free of the pull's lines.
    pub fn resolving_revolutions(pull_order: f64) -> usize {
        // At zero slip the pull's line is 2× itself: nothing to resolve.
        if (pull_order - 2.0).abs() < 1e-9 {
            return 8;
        }
        let needed = RESOLVED / (pull_order - 2.0).abs();
        (needed.min(4096.0).floor() as usize + 1).clamp(8, 4096)
    }

    /// The orders of the fit: the reported ones, then each nuisance order that is positive,
    /// below the resampled Nyquist order and resolved from those before it.
    fn fitted(&self) -> Vec<f64> {
        let mut orders: Vec<f64> = self.orders.iter().map(|o| o.order).collect();
        let resolution = RESOLVED / self.revolutions_per_block as f64;
        let nyquist = self.samples_per_revolution as f64 / 2.0;
        for &o in &self.nuisance_orders {
            if o > resolution
                && o < nyquist - resolution
                && orders.iter().all(|f| (f - o).abs() >= resolution)
            {
                orders.push(o);
            }
        }
        orders
    }
}

/// One order in one block: x = A cos(o θ_r + φ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrderValue {
    /// A, in the signal's unit.
    pub amplitude: f64,
    /// φ, degrees in (-180, 180].
    pub phase_deg: f64,
}

/// One tracking block.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderRow {
    /// When the shaft passes the block's middle angle, s.
    pub t_s: f64,
    /// The speed at `t_s`, rpm.
    pub speed_rpm: f64,
    /// The supply frequency at `t_s`, Hz.
    pub supply_hz: f64,
    /// Per tracked order: x, then y.
    pub values: Vec<[OrderValue; 2]>,
}

impl OrderRow {
    /// The row of `orders.csv`: `t_s, speed_rpm, supply_hz`, then for each order x's amplitude
    /// (µm) and phase (degrees), then y's; NaN for an axis the record lacks.
    pub fn csv_row(&self) -> Vec<f64> {
        let mut row = vec![self.t_s, self.speed_rpm, self.supply_hz];
        for v in &self.values {
            for a in v {
                row.extend([a.amplitude * 1e6, a.phase_deg]);
            }
        }
        row
    }
}

impl OrderTracking {
    /// The names of the tracked orders: `1x`, `2x`, `fvc`.
    pub fn names(&self) -> Vec<String> {
        self.settings
            .orders
            .iter()
            .map(|o| o.name.clone())
            .collect()
    }
}

/// One raw sample.
#[derive(Debug, Clone, Copy)]
struct Raw {
    t: f64,
    angle: f64,
    supply_hz: f64,
    x: f64,
    y: f64,
}

/// The streaming tracker: push samples in time order, then [`OrderTracker::finish`].
pub struct OrderTracker {
    settings: OrderSettings,
    /// The regressors 1, cos oθ, sin oθ on the block's local grid θ = 2π i/S, and the inverse
    /// of their Gram matrix: a block's own start angle only turns each (cos, sin) pair within
    /// its span, so one inverse serves every block and the phases are turned back after.
    basis: Vec<Vec<f64>>,
    gram_inverse: DMatrix<f64>,
    raw: Vec<Raw>,
    /// The index of the next resampled angle, j: θ_j = 2π j / S.
    next: i64,
    /// The block's resampled values: (t, supply, x, y).
    block: Vec<(f64, f64, f64, f64)>,
    rows: Vec<OrderRow>,
    spectrum: [Vec<f64>; 2],
    fft: Arc<dyn realfft::RealToComplex<f64>>,
}

impl std::fmt::Debug for OrderTracker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OrderTracker")
            .field("settings", &self.settings)
            .field("rows", &self.rows.len())
            .finish()
    }
}

/// What the tracker found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderTracking {
    /// The settings it ran with.
    pub settings: OrderSettings,
    /// One row per block.
    pub rows: Vec<OrderRow>,
    /// Orders of the averaged spectrum, from 0 in steps of 1/R.
    pub spectrum_orders: Vec<f64>,
    /// The blocks' mean amplitude spectrum in the order domain, x then y.
    pub spectrum: [Vec<f64>; 2],
}

impl OrderTracker {
    /// A tracker with `settings`.
    pub fn new(settings: OrderSettings) -> Self {
        let s = settings.samples_per_revolution;
        let n = s * settings.revolutions_per_block;
        let fitted = settings.fitted();
        // Regressors on the block's grid θ_i = 2π i/S, i = 0 … n-1: 1, cos oθ, sin oθ.
        let mut basis = vec![vec![1.0; n]];
        for &o in &fitted {
            let (c, sn): (Vec<f64>, Vec<f64>) = (0..n)
                .map(|i| (o * TAU * i as f64 / s as f64).sin_cos())
                .map(|(a, b)| (b, a))
                .unzip();
            basis.push(c);
            basis.push(sn);
        }
        let m = basis.len();
        let gram = DMatrix::from_fn(m, m, |i, j| {
            basis[i].iter().zip(&basis[j]).map(|(a, b)| a * b).sum()
        });
        let gram_inverse = gram
            .try_inverse()
            .expect("the fitted orders are resolved from one another");
        let mut planner = RealFftPlanner::<f64>::new();
        OrderTracker {
            settings,
            basis,
            gram_inverse,
            raw: Vec::new(),
            next: i64::MIN,
            block: Vec::with_capacity(n),
            rows: Vec::new(),
            spectrum: [vec![0.0; n / 2 + 1], vec![0.0; n / 2 + 1]],
            fft: planner.plan_fft_forward(n),
        }
    }

    /// One sample: time (s), shaft angle (rad, increasing), supply frequency (Hz) and the two
    /// signals.
    pub fn push(&mut self, t: f64, angle: f64, supply_hz: f64, x: f64, y: f64) {
        self.raw.push(Raw {
            t,
            angle,
            supply_hz,
            x,
            y,
        });
        let s = self.settings.samples_per_revolution as f64;
        let per_block = self.block.capacity() as i64;
        if self.next == i64::MIN {
            if self.raw.len() < 2 {
                return;
            }
            // The first whole block whose first angle is at or past the first sample.
            let first = (self.raw[0].angle * s / TAU).ceil() as i64;
            self.next = first.div_euclid(per_block) * per_block;
            if self.next < first {
                self.next += per_block;
            }
        }
        // Resample every θ_j with θ_i ≤ θ_j < θ_{i+1} on the four samples around it,
        // raw[i-1..=i+2] (raw[0..=3] at the record's start).
        loop {
            let target = TAU * self.next as f64 / s;
            let len = self.raw.len();
            if len < 4 || target >= self.raw[len - 2].angle {
                break;
            }
            let i = self.raw.partition_point(|r| r.angle <= target);
            if i == 0 {
                // Before the record's first sample.
                self.next += 1;
                continue;
            }
            let i = i - 1;
            let (a, b) = (self.raw[i], self.raw[i + 1]);
            let u = (target - a.angle) / (b.angle - a.angle);
            // Cubic Lagrange weights on the nodes k0 … k0 + 3 at the position p from k0.
            let k0 = i.saturating_sub(1);
            let p = (i - k0) as f64 + u;
            let w = [
                -(p - 1.0) * (p - 2.0) * (p - 3.0) / 6.0,
                p * (p - 2.0) * (p - 3.0) / 2.0,
                -p * (p - 1.0) * (p - 3.0) / 2.0,
                p * (p - 1.0) * (p - 2.0) / 6.0,
            ];
            let nodes = &self.raw[k0..k0 + 4];
            let at = |f: fn(&Raw) -> f64| nodes.iter().zip(&w).map(|(r, w)| w * f(r)).sum::<f64>();
            self.block.push((
                a.t + u * (b.t - a.t),
                a.supply_hz + u * (b.supply_hz - a.supply_hz),
                at(|r| r.x),
                at(|r| r.y),
            ));
            self.next += 1;
            if self.block.len() as i64 == per_block {
                self.close_block();
            }
            // Keep only the samples a later angle can need.
            if i > 64 {
                self.raw.drain(..i - 2);
            }
        }
    }

    /// Fit the full block and start the next.
    fn close_block(&mut self) {
        let n = self.block.len();
        let m = self.basis.len();
        let mut values = Vec::with_capacity(self.settings.orders.len());
        let mut fits = [DVector::zeros(m), DVector::zeros(m)];
        for (axis, fit) in fits.iter_mut().enumerate() {
            let signal = |i: usize| {
                if axis == 0 {
                    self.block[i].2
                } else {
                    self.block[i].3
                }
            };
            let rhs =
                DVector::from_fn(m, |k, _| (0..n).map(|i| self.basis[k][i] * signal(i)).sum());
            *fit = &self.gram_inverse * rhs;
            // The block's order spectrum (rectangular window over whole revolutions).
            let mut input: Vec<f64> = (0..n).map(signal).collect();
            let mean = input.iter().sum::<f64>() / n as f64;
            input.iter_mut().for_each(|v| *v -= mean);
            let mut output = self.fft.make_output_vec();
            self.fft
                .process(&mut input, &mut output)
                .expect("buffers come from the plan");
            for (k, c) in output.iter().enumerate() {
                let one_sided = if k == 0 || k == n / 2 { 1.0 } else { 2.0 };
                self.spectrum[axis][k] += c.norm() * one_sided / n as f64;
            }
        }
        // The block's first angle θ_0: x = A cos(o (θ - θ_0) + φ_0) = A cos(o θ + φ_0 - o θ_0).
        let start =
            TAU * (self.next - n as i64) as f64 / self.settings.samples_per_revolution as f64;
        for (k, tracked) in self.settings.orders.iter().enumerate() {
            values.push(std::array::from_fn(|axis| {
                let (a, b) = (fits[axis][1 + 2 * k], fits[axis][2 + 2 * k]);
                let phase = (-b).atan2(a) - tracked.order * start;
                OrderValue {
                    amplitude: a.hypot(b),
                    phase_deg: phase.sin().atan2(phase.cos()).to_degrees(),
                }
            }));
        }
        let middle = self.block[n / 2];
        // The speed at the middle angle, from the resampled points either side.
        let (before, after) = (self.block[n / 2 - 1], self.block[n / 2 + 1]);
        let per_revolution = self.settings.samples_per_revolution as f64;
        self.rows.push(OrderRow {
            t_s: middle.0,
            speed_rpm: 60.0 * 2.0 / per_revolution / (after.0 - before.0),
            supply_hz: middle.1,
            values,
        });
        self.block.clear();
    }

    /// The rows so far.
    pub fn rows(&self) -> &[OrderRow] {
        &self.rows
    }

    /// The rows and the averaged order spectrum; an incomplete last block is left out.
    pub fn finish(self) -> OrderTracking {
        let blocks = self.rows.len().max(1) as f64;
        let r = self.settings.revolutions_per_block as f64;
        let spectrum_orders = (0..self.spectrum[0].len()).map(|k| k as f64 / r).collect();
        let [x, y] = self.spectrum;
        OrderTracking {
            settings: self.settings,
            rows: self.rows,
            spectrum_orders,
            spectrum: [
                x.into_iter().map(|v| v / blocks).collect(),
                y.into_iter().map(|v| v / blocks).collect(),
            ],
        }
    }
}

/// The shaft angle at each sample time from a once-per-revolution tacho signal: the rising
/// crossings of the level midway between its extremes, located by linear interpolation between
/// samples, are whole turns 2π k; between them the angle is the quadratic through three
/// successive crossings (exact at a constant acceleration), and before the first and after the
/// last it continues that of the nearest ones. `None` with fewer than three crossings, or when
/// one interval between crossings differs from the one before by more than a factor 1/0.6 (an
/// extra or a missed pulse, or noise). A sharp pulse is located only to within a sample: a
/// key-phasor of a few samples' rise is better.
pub fn angle_from_tacho(t: &[f64], tacho: &[f64]) -> Option<Vec<f64>> {
    let (lo, hi) = tacho
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    // Also None for a NaN or a flat signal.
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let level = 0.5 * (lo + hi);
    let pulses: Vec<f64> = (1..tacho.len())
        .filter(|&i| tacho[i - 1] < level && tacho[i] >= level)
        .map(|i| {
            let u = (level - tacho[i - 1]) / (tacho[i] - tacho[i - 1]);
            t[i - 1] + u * (t[i] - t[i - 1])
        })
        .collect();
    if pulses.len() < 3 {
        return None;
    }
    // A glitch (an extra pulse) or a missed pulse makes one interval half or twice its
    // neighbours'; so does a tacho of noise.
    let glitch = pulses.windows(3).position(|w| {
        let ratio = (w[2] - w[1]) / (w[1] - w[0]);
        !(0.6..=1.0 / 0.6).contains(&ratio)
    });
    if glitch.is_some() {
        return None;
    }
    let last = pulses.len() - 1;
    Some(
        t.iter()
            .map(|&ti| {
                // The interval [p_k, p_k+1] holding ti, and the three crossings around it.
                let k = pulses.partition_point(|&p| p <= ti).clamp(1, last) - 1;
                let j = k.saturating_sub(1).min(last - 2);
                let (a, b, c) = (pulses[j], pulses[j + 1], pulses[j + 2]);
                // Lagrange through (a, j), (b, j + 1), (c, j + 2) turns.
                let turns = j as f64 * (ti - b) * (ti - c) / ((a - b) * (a - c))
                    + (j + 1) as f64 * (ti - a) * (ti - c) / ((b - a) * (b - c))
                    + (j + 2) as f64 * (ti - a) * (ti - b) / ((c - a) * (c - b));
                TAU * turns
            })
            .collect(),
    )
}
