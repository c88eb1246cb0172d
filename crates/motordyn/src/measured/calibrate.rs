//! Calibration: a bounded Levenberg-Marquardt fit of model parameters to the component
//! amplitudes of measured records. Each residual is ln((A_sim + n)/(A_meas + n)) for a line that
//! stands above the record's noise floor n: symmetric in over- and under-prediction, so a line
//! the model overshoots tenfold does not swamp the others. Bounds are kept by the map
//! p = lo + (hi - lo)(1 + tanh θ)/2, and the fit runs in θ. The amplitudes of a bearing with
//! clearance depend on the parameters in a strongly nonlinear, multimodal way (a 1 µm change of
//! G_r can change the dynamics), so LM starts from the best point of a zooming quasi-random
//! (Halton) scan of the bounds, and only a record's strong lines enter the fit.

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra034::{storage::Owned, DMatrix, DVector, Dyn};
use rayon::prelude::*;
use serde::Serialize;
use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::analysis::Axis;
use crate::config::{Config, ConfigBuilder};
use crate::error::Error;
use crate::measured::compare::{analyze, compare_components, simulate_like, RecordAnalysis};
use crate::measured::MeasuredRecord;
use crate::progress::Progress;

/// A parameter to fit, with its bounds in the key's unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitParameter {
    /// The configuration key, as `group.key` (its unit is in its name).
    pub key: String,
    /// Lower bound, in the key's unit.
    pub lower: f64,
    /// Upper bound, in the key's unit.
    pub upper: f64,
    /// Starting value, in the key's unit, within the bounds.
    pub initial: f64,
}

impl FitParameter {
    /// The parameter `key` of `config`, started at its value there, within `bounds` (default:
    /// [`default_bounds`]). Refused: an operating key (each record gives its own), a key that is
    /// not a number or is a whole number, bounds that do not hold the start value or leave the
    /// key's range.
    pub fn of(config: &Config, key: &str, bounds: Option<(f64, f64)>) -> Result<Self, Error> {
        let refuse = |message: String| {
            Error::from(crate::error::ConfigError::NotFittable {
                key: key.to_string(),
                message,
            })
        };
        if key
            .split_once('.')
            .is_none_or(|(group, _)| group == "operating")
        {
            return Err(refuse(
                "not a fitted key: expected group.key, and the operating point comes from each \
                 record's sidecar"
                    .into(),
            ));
        }
        if key.starts_with("fe.") {
            return Err(refuse(
                "the [fe] shaft's keys cannot be fitted; fit the bearing, motor and rotor keys"
                    .into(),
            ));
        }
        if key == "rotor.mass_kg" && config.fe_shaft().is_some() {
            return Err(refuse(
                "the flexible rotor's mass is its shaft's and disks' ([fe]); rotor.mass_kg is not \
                 used with rotor.model = \"fe\""
                    .into(),
            ));
        }
        let initial =
            match config.get(key).ok().flatten() {
                Some(toml::Value::Float(v)) => v,
                Some(toml::Value::Integer(_)) => {
                    return Err(refuse("a whole-number key cannot be fitted".into()))
                }
                _ => return Err(refuse(
                    "not a numeric key of the configuration (an unset optional key needs a start \
                     value)"
                        .into(),
                )),
            };
        let (lower, upper) = bounds
            .or_else(|| default_bounds(key))
            .ok_or_else(|| refuse("has no default bounds: give its bounds".into()))?;
        if lower.partial_cmp(&upper) != Some(std::cmp::Ordering::Less) {
            return Err(refuse(format!(
                "the bounds ({lower}, {upper}) are empty: the lower must be below the upper"
            )));
        }
        if !(initial > lower && initial < upper) {
            return Err(refuse(format!(
                "the start value {initial} must lie inside the bounds ({lower}, {upper})"
            )));
        }
        // The fit may try any value within the bounds: they must lie within the key's range.
        for bound in [lower, upper] {
            crate::config::check_key_range(key, &format!("the bounds of {key}"), bound)?;
        }
        Ok(FitParameter {
            key: key.to_string(),
            lower,
            upper,
            initial,
        })
    }
}

/// Default bounds of the parameters a user usually fits.
pub fn default_bounds(key: &str) -> Option<(f64, f64)> {
    match key {
        "rotor.unbalance_eccentricity_um" => Some((0.1, 2000.0)),
        "rotor.damping_ns_per_m" => Some((10.0, 1e4)),
        "bearing.radial_clearance_um" => Some((-10.0, 40.0)),
        "motor.airgap_flux_density_t" => Some((0.05, 1.5)),
        "bearing.contact_stiffness_n_per_m1_5" => Some((1e9, 1e11)),
        _ => None,
    }
}

/// One residual: a line of one record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResidualRow {
    /// The record's path.
    pub record: String,
    /// The named line.
    pub component: String,
    /// The axis of the amplitude: the analysed column's, or x beside a vertical one.
    pub axis: Axis,
    /// Measured amplitude, in µm.
    pub measured_um: f64,
    /// Simulated amplitude at the initial values, in µm.
    pub before_um: f64,
    /// Simulated amplitude at the fitted values, in µm.
    pub after_um: f64,
}

/// What a calibration found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Calibration {
    /// The parameters as given.
    pub parameters: Vec<FitParameter>,
    /// Fitted values, in each key's unit.
    pub values: Vec<f64>,
    /// Standard errors of the fitted values from the final Jacobian, in each key's unit (NaN when
    /// there are no spare residuals or JᵀJ is singular).
    pub std_errors: Vec<f64>,
    /// RMS of the log-amplitude residuals at the initial values.
    pub residual_before: f64,
    /// RMS of the log-amplitude residuals at the fitted values.
    pub residual_after: f64,
    /// Residual evaluations the Levenberg-Marquardt solver reports.
    pub iterations: usize,
    /// Simulations run, over the scan and the fit.
    pub simulations: usize,
    /// Every fitted line, before and after.
    pub rows: Vec<ResidualRow>,
    /// Why the Levenberg-Marquardt solver stopped.
    pub termination: String,
    /// Wall time of the whole calibration, s.
    pub wall_s: f64,
}

/// Which measured amplitude of a line a residual fits.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Reading {
    /// The analysed column's, against the model's same axis.
    Analysed,
    /// The x column's beside a vertical analysed one, against the model's x.
    PairedX,
}

impl Reading {
    /// The reading's axis, for an analysed column on `analysed`.
    fn axis(self, analysed: Axis) -> Axis {
        match self {
            Reading::Analysed => analysed,
            Reading::PairedX => Axis::X,
        }
    }
}

struct Target<'a> {
    record: &'a MeasuredRecord,
    analysis: RecordAnalysis,
    /// (component, reading, measured µm, noise floor µm)
    lines: Vec<(String, Reading, f64, f64)>,
}

/// Residuals at one parameter set, or why a simulation failed.
type Residuals = Result<Vec<f64>, String>;

struct Problem<'a> {
    base: &'a ConfigBuilder,
    parameters: &'a [FitParameter],
    targets: &'a [Target<'a>],
    theta: DVector<f64>,
    cache: RefCell<Vec<(Vec<f64>, Residuals)>>,
    bar: &'a dyn Progress,
    /// Simulations run so far.
    simulations: AtomicU64,
    failure: RefCell<Option<String>>,
}

fn physical(p: &FitParameter, theta: f64) -> f64 {
    p.lower + (p.upper - p.lower) * 0.5 * (1.0 + theta.tanh())
}

fn theta_of(p: &FitParameter, value: f64) -> f64 {
    let u = (2.0 * (value - p.lower) / (p.upper - p.lower) - 1.0).clamp(-0.999_999, 0.999_999);
    u.atanh()
}

/// dp/dθ.
fn slope(p: &FitParameter, theta: f64) -> f64 {
    0.5 * (p.upper - p.lower) * (1.0 - theta.tanh().powi(2))
}

fn with_values(
    base: &ConfigBuilder,
    parameters: &[FitParameter],
    values: &[f64],
) -> Result<ConfigBuilder, Error> {
    let mut b = base.clone();
    for (p, v) in parameters.iter().zip(values) {
        b = b.with_value(&p.key, *v)?;
    }
    Ok(b)
}

/// Simulated amplitudes (µm) of every target line at these physical values.
fn simulate(
    base: &ConfigBuilder,
    parameters: &[FitParameter],
    targets: &[Target],
    values: &[f64],
) -> Result<Vec<Vec<f64>>, String> {
    let builder = with_values(base, parameters, values).map_err(|e| e.to_string())?;
    targets
        .par_iter()
        .map(|t| {
            let sim = simulate_like(&builder, t.record, &t.analysis).map_err(|e| e.to_string())?;
            let rows = compare_components(&t.analysis, &sim);
            Ok(t.lines
                .iter()
                .map(|(name, reading, _, _)| {
                    let v = rows
                        .iter()
                        .find(|r| r.name == *name)
                        .and_then(|r| match reading {
                            Reading::Analysed => r.simulated_um,
                            Reading::PairedX => r.simulated_x_um,
                        });
                    v.unwrap_or(0.0)
                })
                .collect())
        })
        .collect()
}

impl Problem<'_> {
    fn values(&self, theta: &DVector<f64>) -> Vec<f64> {
        self.parameters
            .iter()
            .zip(theta.iter())
            .map(|(p, t)| physical(p, *t))
            .collect()
    }

    /// Relative residuals at θ, cached (LM asks for residuals and Jacobian at one point).
    fn residual_vector(&self, theta: &DVector<f64>) -> Result<Vec<f64>, String> {
        let key: Vec<f64> = theta.iter().copied().collect();
        if let Some((_, r)) = self.cache.borrow().iter().find(|(k, _)| *k == key) {
            return r.clone();
        }
        let r = self
            .evaluate_many(&[self.values(theta)])
            .pop()
            .expect("one evaluation");
        self.cache.borrow_mut().push((key, r.clone()));
        r
    }

    fn evaluate_many(&self, sets: &[Vec<f64>]) -> Vec<Result<Vec<f64>, String>> {
        let (base, parameters, targets, bar) = (self.base, self.parameters, self.targets, self.bar);
        let simulations = &self.simulations;
        sets.par_iter()
            .map(|values| {
                let sims = simulate(base, parameters, targets, values);
                bar.advance(targets.len() as u64);
                simulations.fetch_add(targets.len() as u64, Ordering::Relaxed);
                let sims = sims?;
                Ok(targets
                    .iter()
                    .zip(&sims)
                    .flat_map(|(t, s)| {
                        t.lines
                            .iter()
                            .zip(s)
                            .map(|((_, _, m, n), v)| ((v + n) / (m + n)).ln())
                    })
                    .collect())
            })
            .collect()
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.theta.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        match self.residual_vector(&self.theta) {
            Ok(r) => Some(DVector::from_vec(r)),
            Err(e) => {
                self.failure.borrow_mut().get_or_insert(e);
                None
            }
        }
    }

    /// Forward differences in θ, every perturbed set simulated in parallel.
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let r0 = self.residual_vector(&self.theta).ok()?;
        let h = 1e-3;
        let sets: Vec<Vec<f64>> = (0..self.theta.len())
            .map(|j| {
                let mut t = self.theta.clone();
                t[j] += h;
                self.values(&t)
            })
            .collect();
        let columns = self.evaluate_many(&sets);
        let mut jac = DMatrix::zeros(r0.len(), self.theta.len());
        for (j, col) in columns.into_iter().enumerate() {
            match col {
                Ok(r) => {
                    for i in 0..r0.len() {
                        jac[(i, j)] = (r[i] - r0[i]) / h;
                    }
                }
                Err(e) => {
                    self.failure.borrow_mut().get_or_insert(e);
                    return None;
                }
            }
        }
        Some(jac)
    }
}

/// Rounds of the scan before Levenberg-Marquardt.
const SCAN_ROUNDS: usize = 3;
/// Lines weaker than this fraction of a record's strongest are left out of the fit.
const STRONG_LINE: f64 = 0.05;

const PRIMES: [usize; 8] = [2, 3, 5, 7, 11, 13, 17, 19];

/// The i-th element of the van der Corput sequence in `base` (Halton's construction).
fn halton(mut i: usize, base: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while i > 0 {
        f /= base as f64;
        r += f * (i % base) as f64;
        i /= base;
    }
    r
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|r| r * r).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Fit `parameters` to the records; every record's operating point comes from its metadata.
pub fn calibrate(
    base: &ConfigBuilder,
    records: &[MeasuredRecord],
    parameters: &[FitParameter],
    progress: &dyn Progress,
) -> Result<Calibration, Error> {
    let started = std::time::Instant::now();
    let config = base.clone().build()?;
    let mut targets = Vec::new();
    for record in records {
        let analysis = analyze(record, &config, None)?;
        // Weak lines of a bearing with clearance are the sensitive, nearly chaotic ones: fit to the
        // lines of at least STRONG_LINE times the record's strongest.
        let axis = analysis.axis;
        let strongest = analysis
            .components()
            .iter()
            .filter_map(|c| c.amplitude_um(axis))
            .fold(0.0, f64::max);
        let mut lines = Vec::new();
        for (c, floor) in analysis.components_with_floors() {
            // Above the noise, so it has an amplitude.
            let Some(measured) = c
                .amplitude_um(axis)
                .filter(|a| floor.above_noise && *a >= STRONG_LINE * strongest)
            else {
                continue;
            };
            if c.merged_into.is_some() {
                continue;
            }
            let n = floor.noise_floor_um;
            lines.push((c.name.clone(), Reading::Analysed, measured, n));
            let paired_x = if axis == Axis::Y { c.x_um } else { None };
            if let Some(x) = paired_x.filter(|x| *x > 3.0 * n && *x >= STRONG_LINE * strongest) {
                lines.push((c.name.clone(), Reading::PairedX, x, n));
            }
        }
        targets.push(Target {
            record,
            analysis,
            lines,
        });
    }
    let m: usize = targets.iter().map(|t| t.lines.len()).sum();
    if m < parameters.len() {
        return Err(Error::TooFewLines {
            lines: m,
            parameters: parameters.len(),
        });
    }
    let bar = progress;
    bar.start(None, 0);
    let theta0: Vec<f64> = parameters.iter().map(|p| theta_of(p, p.initial)).collect();
    let mut problem = Problem {
        base,
        parameters,
        targets: &targets,
        theta: DVector::from_vec(theta0.clone()),
        cache: RefCell::new(Vec::new()),
        bar,
        simulations: AtomicU64::new(0),
        failure: RefCell::new(None),
    };
    let before = problem
        .residual_vector(&problem.theta)
        .map_err(|message| Error::Calibration { message })?;
    // The scan: rounds of 8n + 8 Halton points (log-uniform where the bounds span decades), each
    // round in a box a quarter the size of the last around the best point so far.
    let mut best_values: Vec<f64> = parameters.iter().map(|p| p.initial).collect();
    let mut best_ssr = before.iter().map(|r| r * r).sum::<f64>();
    let mut boxes: Vec<(f64, f64)> = parameters.iter().map(|p| (p.lower, p.upper)).collect();
    for round in 0..SCAN_ROUNDS {
        let starts: Vec<Vec<f64>> = (1..=8 * parameters.len() + 8)
            .map(|i| {
                boxes
                    .iter()
                    .enumerate()
                    .map(|(d, &(lo, hi))| {
                        let u = halton(i + round * 97, PRIMES[d % PRIMES.len()]);
                        if lo > 0.0 && hi / lo > 100.0 {
                            lo * (hi / lo).powf(u)
                        } else {
                            lo + u * (hi - lo)
                        }
                    })
                    .collect()
            })
            .collect();
        for (values, score) in starts.iter().zip(problem.evaluate_many(&starts)) {
            if let Ok(r) = score {
                let ssr = r.iter().map(|r| r * r).sum::<f64>();
                if ssr < best_ssr {
                    (best_ssr, best_values) = (ssr, values.clone());
                }
            }
        }
        for ((lo_hi, p), v) in boxes.iter_mut().zip(parameters).zip(&best_values) {
            let (lo, hi) = *lo_hi;
            *lo_hi = if lo > 0.0 && hi / lo > 100.0 {
                let r = (hi / lo).powf(0.125);
                ((v / r).max(p.lower), (v * r).min(p.upper))
            } else {
                let half = (hi - lo) / 8.0;
                ((v - half).max(p.lower), (v + half).min(p.upper))
            };
        }
    }
    problem.theta = DVector::from_vec(
        parameters
            .iter()
            .zip(&best_values)
            .map(|(p, v)| theta_of(p, *v))
            .collect(),
    );
    let (problem, report) = LevenbergMarquardt::new()
        .with_patience(30)
        .with_xtol(1e-10)
        .with_ftol(1e-10)
        .minimize(problem);
    problem.bar.finish();
    if let Some(e) = problem.failure.borrow().clone() {
        if !report.termination.was_successful() {
            return Err(Error::Calibration {
                message: format!("stopped: a simulation failed: {e}"),
            });
        }
    }
    let theta = problem.theta.clone();
    let after = problem
        .residual_vector(&theta)
        .map_err(|message| Error::Calibration { message })?;
    let values = problem.values(&theta);
    // Standard errors from the Jacobian in physical units: cov = s² (JᵀJ)⁻¹, s² = SSR/(m - n).
    let std_errors = match problem.jacobian() {
        Some(j) if m > parameters.len() => {
            let mut jp = j.clone();
            for (c, p) in parameters.iter().enumerate() {
                let s = slope(p, theta[c]);
                for r in 0..jp.nrows() {
                    jp[(r, c)] /= s;
                }
            }
            let s2 = after.iter().map(|r| r * r).sum::<f64>() / (m - parameters.len()) as f64;
            match (jp.transpose() * &jp).try_inverse() {
                Some(inv) => (0..parameters.len())
                    .map(|i| (s2 * inv[(i, i)]).max(0.0).sqrt())
                    .collect(),
                None => vec![f64::NAN; parameters.len()],
            }
        }
        _ => vec![f64::NAN; parameters.len()],
    };
    let mut rows = Vec::new();
    let mut k = 0;
    for t in &targets {
        for (name, reading, measured, floor) in &t.lines {
            let simulated = |r: f64| (measured + floor) * r.exp() - floor;
            rows.push(ResidualRow {
                record: t.record.path.display().to_string(),
                component: name.clone(),
                axis: reading.axis(t.analysis.axis),
                measured_um: *measured,
                before_um: simulated(before[k]),
                after_um: simulated(after[k]),
            });
            k += 1;
        }
    }
    let simulations = problem.simulations.load(Ordering::Relaxed) as usize;
    Ok(Calibration {
        parameters: parameters.to_vec(),
        values,
        std_errors,
        residual_before: rms(&before),
        residual_after: rms(&after),
        iterations: report.number_of_evaluations,
        simulations,
        rows,
        termination: termination_phrase(&report.termination),
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Why the Levenberg-Marquardt solver stopped, as a phrase: "converged (xtol)", "stopped: …".
fn termination_phrase(reason: &levenberg_marquardt::TerminationReason) -> String {
    use levenberg_marquardt::TerminationReason as R;
    match reason {
        R::Converged { ftol, xtol } => {
            let tests: Vec<&str> = [(*ftol, "ftol"), (*xtol, "xtol")]
                .into_iter()
                .filter_map(|(met, name)| met.then_some(name))
                .collect();
            match tests[..] {
                [] => "converged".into(),
                _ => format!("converged ({})", tests.join(" and ")),
            }
        }
        R::ResidualsZero => "converged (the residuals are zero)".into(),
        R::Orthogonal => {
            "converged (gtol: the residuals are orthogonal to the Jacobian's columns)".into()
        }
        R::User(what) => format!("stopped: the {what} could not be computed (a simulation failed)"),
        R::Numerical(what) => format!("stopped: a non-finite number in the {what}"),
        R::NoImprovementPossible(what) => {
            format!("stopped: the {what} tolerance is tighter than machine precision can meet")
        }
        R::LostPatience => "stopped: the evaluation budget ran out before convergence".into(),
        R::NoParameters => "stopped: no parameters to fit".into(),
        R::NoResiduals => "stopped: no lines to fit".into(),
        R::WrongDimensions(what) => format!("stopped: the {what} has the wrong dimensions"),
    }
}

/// The base configuration with the fitted values, as TOML.
pub(crate) fn calibrated_config(
    base: &ConfigBuilder,
    calibration: &Calibration,
) -> Result<String, Error> {
    let config = with_values(base, &calibration.parameters, &calibration.values)?.build()?;
    Ok(config.to_toml_string())
}
