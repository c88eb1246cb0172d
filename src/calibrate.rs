//! Calibration (issue 4): a bounded Levenberg-Marquardt fit of model parameters to the component
//! amplitudes of measured records. Each residual is the relative deviation of a simulated line
//! from the measured one, for the lines that stand above the record's noise floor. Bounds are
//! kept by the map p = lo + (hi - lo)(1 + tanh θ)/2, and the fit runs in θ.

use indicatif::{ProgressBar, ProgressStyle};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra034::{storage::Owned, DMatrix, DVector, Dyn};
use rayon::prelude::*;
use serde::Serialize;
use std::cell::RefCell;
use std::io::IsTerminal;

use crate::compare::{analyze, compare_components, simulate_like, RecordAnalysis};
use crate::config::ConfigBuilder;
use crate::error::Error;
use crate::measured::MeasuredRecord;

/// A parameter to fit, with its bounds in the key's unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitParameter {
    pub key: String,
    pub lower: f64,
    pub upper: f64,
    pub initial: f64,
}

/// Default bounds of the parameters a user usually fits.
pub fn default_bounds(key: &str) -> Option<(f64, f64)> {
    match key {
        "rotor.unbalance_eccentricity_um" => Some((0.1, 2000.0)),
        "rotor.damping_ns_per_m" => Some((10.0, 1e4)),
        "bearing.radial_clearance_um" => Some((-20.0, 60.0)),
        "motor.airgap_flux_density_t" => Some((0.05, 1.5)),
        "bearing.contact_stiffness_n_per_m1_5" => Some((1e9, 1e11)),
        _ => None,
    }
}

/// One residual: a line of one record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResidualRow {
    pub record: String,
    pub component: String,
    pub axis: &'static str,
    pub measured_um: f64,
    pub before_um: f64,
    pub after_um: f64,
}

/// What a calibration found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Calibration {
    pub parameters: Vec<FitParameter>,
    pub values: Vec<f64>,
    pub std_errors: Vec<f64>,
    /// RMS of the relative residuals before and after.
    pub residual_before: f64,
    pub residual_after: f64,
    pub iterations: usize,
    pub simulations: usize,
    pub rows: Vec<ResidualRow>,
    pub termination: String,
}

struct Target<'a> {
    record: &'a MeasuredRecord,
    analysis: RecordAnalysis,
    /// (component, axis 0 = y / 1 = x, measured µm)
    lines: Vec<(&'static str, usize, f64)>,
}

struct Problem<'a> {
    base: &'a ConfigBuilder,
    parameters: &'a [FitParameter],
    targets: &'a [Target<'a>],
    theta: DVector<f64>,
    cache: RefCell<Vec<(Vec<f64>, Result<Vec<f64>, String>)>>,
    bar: ProgressBar,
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
        b = b.with_set(&format!("{}={v:?}", p.key))?;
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
                .map(|(name, axis, _)| {
                    let r = rows
                        .iter()
                        .find(|r| r.name == *name)
                        .expect("the same names");
                    let v = if *axis == 0 {
                        r.simulated_y_um
                    } else {
                        r.simulated_x_um
                    };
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
        let (base, parameters, targets, bar) =
            (self.base, self.parameters, self.targets, &self.bar);
        sets.par_iter()
            .map(|values| {
                let sims = simulate(base, parameters, targets, values);
                bar.inc(targets.len() as u64);
                let sims = sims?;
                Ok(targets
                    .iter()
                    .zip(&sims)
                    .flat_map(|(t, s)| t.lines.iter().zip(s).map(|((_, _, m), v)| (v - m) / m))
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

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|r| r * r).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Fit `parameters` to the records; every record's operating point comes from its metadata.
pub fn calibrate(
    base: &ConfigBuilder,
    records: &[MeasuredRecord],
    parameters: &[FitParameter],
    progress: bool,
) -> Result<Calibration, Error> {
    let config = base.clone().build()?;
    let mut targets = Vec::new();
    for record in records {
        let analysis = analyze(record, &config, None)?;
        let mut lines = Vec::new();
        for c in analysis
            .components
            .iter()
            .filter(|c| c.above_noise && c.merged_into.is_none())
        {
            lines.push((c.name, 0, c.y_um.expect("above noise has an amplitude")));
            if let Some(x) = c.x_um.filter(|x| *x > 3.0 * c.noise_floor_um) {
                lines.push((c.name, 1, x));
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
        return Err(Error::Physics(format!(
            "only {m} lines stand above the noise floor in these records: too few to fit {} parameters",
            parameters.len()
        )));
    }
    let bar = if progress && std::io::stderr().is_terminal() {
        let bar = ProgressBar::new_spinner();
        bar.set_style(
            ProgressStyle::with_template("{spinner} {pos} simulations, {elapsed} — calibrating")
                .expect("static template"),
        );
        bar
    } else {
        ProgressBar::hidden()
    };
    let theta0: Vec<f64> = parameters.iter().map(|p| theta_of(p, p.initial)).collect();
    let problem = Problem {
        base,
        parameters,
        targets: &targets,
        theta: DVector::from_vec(theta0.clone()),
        cache: RefCell::new(Vec::new()),
        bar,
        failure: RefCell::new(None),
    };
    let before = problem
        .residual_vector(&problem.theta)
        .map_err(Error::Physics)?;
    let (problem, report) = LevenbergMarquardt::new()
        .with_patience(30)
        .minimize(problem);
    problem.bar.finish_and_clear();
    if let Some(e) = problem.failure.borrow().clone() {
        if !report.termination.was_successful() {
            return Err(Error::Physics(format!(
                "calibration stopped: a simulation failed: {e}"
            )));
        }
    }
    let theta = problem.theta.clone();
    let after = problem.residual_vector(&theta).map_err(Error::Physics)?;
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
        for (name, axis, measured) in &t.lines {
            rows.push(ResidualRow {
                record: t.record.path.display().to_string(),
                component: name.to_string(),
                axis: if *axis == 0 { "y" } else { "x" },
                measured_um: *measured,
                before_um: measured * (1.0 + before[k]),
                after_um: measured * (1.0 + after[k]),
            });
            k += 1;
        }
    }
    let simulations = problem.bar.position() as usize;
    Ok(Calibration {
        parameters: parameters.to_vec(),
        values,
        std_errors,
        residual_before: rms(&before),
        residual_after: rms(&after),
        iterations: report.number_of_evaluations,
        simulations,
        rows,
        termination: format!("{:?}", report.termination),
    })
}

/// The base configuration with the fitted values, as TOML.
pub fn calibrated_config(base: &ConfigBuilder, calibration: &Calibration) -> Result<String, Error> {
    let config = with_values(base, &calibration.parameters, &calibration.values)?.build()?;
    Ok(config.to_toml_string())
}
