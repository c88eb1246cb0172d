//! The convergence check of docs/model.md §6: halving Newmark's step, or tightening the adaptive
//! method's tolerances tenfold, must change every reported scalar by less than
//! max(0.2 %, 1e-4 µm) for displacements and max(0.2 %, 1e-3 N) for forces. The same comparison,
//! with another bound, checks that the two integrators agree.

use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::summary::Summary;
use crate::config::{Config, SolverMethod};
use crate::error::{ConfigError, Error};

/// Relative bound of the convergence criterion.
pub const RELATIVE_BOUND: f64 = 2e-3;
/// Absolute floor for displacements, µm.
pub const FLOOR_UM: f64 = 1e-4;
/// Absolute floor for forces, N.
pub const FLOOR_N: f64 = 1e-3;

/// The unit of a reported scalar, which sets its absolute floor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ScalarUnit {
    /// A displacement, in µm.
    Micrometre,
    /// A force, in N.
    Newton,
}

impl ScalarUnit {
    /// The absolute floor of the criterion in this unit: [`FLOOR_UM`] µm or [`FLOOR_N`] N.
    pub fn floor(self) -> f64 {
        match self {
            ScalarUnit::Micrometre => FLOOR_UM,
            ScalarUnit::Newton => FLOOR_N,
        }
    }
}

/// One scalar of a run summary that users read: its summary name and value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportedScalar {
    /// Its dotted name in the summary, e.g. `response.y_pp_um`.
    pub name: String,
    /// Its value, in µm or N.
    pub value: f64,
    /// Micrometres or newtons.
    pub unit: ScalarUnit,
}

/// The reported scalars of docs/model.md §6: component amplitudes, x/y means, peak-to-peak, max |y|,
/// the force maxima and amplitudes, and the static position.
pub fn reported_scalars(s: &Summary) -> Vec<ReportedScalar> {
    let um = |name: String, value: f64| ReportedScalar {
        name,
        value,
        unit: ScalarUnit::Micrometre,
    };
    let newton = |name: &str, value: f64| ReportedScalar {
        name: name.into(),
        value,
        unit: ScalarUnit::Newton,
    };
    let r = &s.response;
    let f = &s.forces;
    let mut out = vec![
        um("static.x_um".into(), s.static_position.x_um),
        um("static.y_um".into(), s.static_position.y_um),
        um("response.x_mean_um".into(), r.x_mean_um),
        um("response.y_mean_um".into(), r.y_mean_um),
        um("response.x_pp_um".into(), r.x_pp_um),
        um("response.y_pp_um".into(), r.y_pp_um),
        um("response.x_max_abs_um".into(), r.x_max_abs_um),
        um("response.y_max_abs_um".into(), r.y_max_abs_um),
    ];
    for c in &s.components {
        if let (Some(x), Some(y)) = (c.x_um, c.y_um) {
            out.push(um(format!("components.{}.x_um", c.name), x));
            out.push(um(format!("components.{}.y_um", c.name), y));
        }
    }
    out.extend([
        newton("forces.bearing_y_max_n", f.bearing_y_max_n),
        newton("forces.ump_y_max_n", f.ump_y_max_n),
        newton("forces.bearing_y_amplitude_n", f.bearing_y_amplitude_n),
        newton("forces.ump_y_amplitude_n", f.ump_y_amplitude_n),
        newton("forces.bearing_x_max_n", f.bearing_x_max_n),
        newton("forces.ump_x_max_n", f.ump_x_max_n),
    ]);
    out
}

/// How much one scalar moved between two runs, against what the criterion allows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScalarChange {
    /// The scalar's dotted summary name.
    pub name: String,
    /// Micrometres or newtons.
    pub unit: ScalarUnit,
    /// Value in the run checked (NaN when absent there), in µm or N.
    pub value: f64,
    /// Value in the reference run, in µm or N.
    pub reference: f64,
    /// |value - reference|.
    pub change: f64,
    /// max(relative_bound · |reference|, the unit's floor).
    pub allowed: f64,
}

impl ScalarChange {
    /// change / allowed: below 1 passes.
    pub fn ratio(&self) -> f64 {
        self.change / self.allowed
    }

    /// The change relative to the reference, in percent.
    pub fn percent(&self) -> f64 {
        100.0 * self.change / self.reference.abs().max(f64::MIN_POSITIVE)
    }
}

/// Compare every reported scalar of `value` with `reference`. A scalar present in only one of
/// them (a component that merged in one run only) counts as an infinite change.
pub fn compare(value: &Summary, reference: &Summary, relative_bound: f64) -> Vec<ScalarChange> {
    let refs = reported_scalars(reference);
    let vals = reported_scalars(value);
    refs.iter()
        .map(|r| {
            let v = vals.iter().find(|v| v.name == r.name).map(|v| v.value);
            let change = v.map_or(f64::INFINITY, |v| (v - r.value).abs());
            ScalarChange {
                name: r.name.clone(),
                unit: r.unit,
                value: v.unwrap_or(f64::NAN),
                reference: r.value,
                change,
                allowed: (relative_bound * r.value.abs()).max(r.unit.floor()),
            }
        })
        .collect()
}

/// The configuration with the refined step: Newmark's substeps doubled (half the step), or the
/// adaptive method's rtol and atol tightened tenfold; the step cap grown with them.
pub fn refined(config: &Config) -> Result<Config, ConfigError> {
    finer(config, 10.0, 2)
}

/// `config` with DOP853's tolerances divided by `tolerance_factor` or Newmark's step by
/// `step_factor`. A value the finer run would need beyond its key's range is an error that says
/// so.
fn finer(config: &Config, tolerance_factor: f64, step_factor: u32) -> Result<Config, ConfigError> {
    let mut fine = config.clone();
    let growth = match config.solver.method {
        SolverMethod::Newmark => {
            fine.solver.substeps = fine.solver.substeps.saturating_mul(step_factor);
            u64::from(step_factor)
        }
        SolverMethod::Dop853 => {
            fine.solver.rtol /= tolerance_factor;
            fine.solver.atol_um /= tolerance_factor;
            3
        }
    };
    fine.solver.max_steps = fine
        .solver
        .max_steps
        .saturating_mul(growth)
        .min(1_000_000_000_000);
    fine.validate().map_err(|e| ConfigError::Inconsistent {
        keys: "solver.rtol, solver.atol_um, solver.substeps".into(),
        message: format!(
            "the convergence check's finer run (a {tolerance_factor}-fold tighter tolerance, or \
             {step_factor} times the substeps) leaves the allowed range: {e}; start from a coarser setting"
        ),
    })?;
    Ok(fine)
}

/// A point's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Every scalar within the bound.
    Converged,
    /// Some scalars moved beyond the bound, and a perturbation of the initial cage angle by
    /// ±1 or ±2 × [`PERTURBATION_DEG`] alone moves some scalar beyond the bound too: the response itself is
    /// that sensitive (a chaotic point, docs/model.md §7), so its small figures are meaningful only
    /// statistically and no step or tolerance can converge them.
    Sensitive,
    /// Some scalar moved beyond the bound, and not because of sensitivity.
    NotConverged,
}

/// The initial-cage-angle perturbation of the sensitivity test, degrees, as in docs/model.md §6.6: it
/// moves the balls by 3e-10 m on the 6205's pitch circle, far below any physical tolerance.
pub const PERTURBATION_DEG: f64 = 1e-6;

/// One point's check: its label, every scalar's change, the sensitivity run's changes where it
/// was needed, and the verdict.
#[derive(Debug, Clone, Serialize)]
pub struct PointCheck {
    /// The point's label, as the caller gave it.
    pub label: String,
    /// Every reported scalar's change between the two runs.
    pub changes: Vec<ScalarChange>,
    /// The largest change of a run perturbed by ±1 and ±2 × [`PERTURBATION_DEG`] against the same
    /// run unperturbed, both a hundredfold tighter (DOP853) or at a quarter of the step (Newmark)
    /// than the reference, per scalar (only for points that do not converge).
    pub sensitivity: Option<Vec<ScalarChange>>,
    /// Converged, sensitive or not converged.
    pub verdict: Verdict,
    /// Wall time of all the point's runs, in s.
    pub wall_s: f64,
}

impl PointCheck {
    /// The scalar with the largest change relative to its bound.
    pub fn worst(&self) -> Option<&ScalarChange> {
        worst_of(&self.changes)
    }

    /// The sensitivity run's scalar with the largest change relative to its bound.
    pub fn worst_sensitivity(&self) -> Option<&ScalarChange> {
        worst_of(self.sensitivity.as_deref()?)
    }
}

/// What to compare a point's run against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reference {
    /// The same method with the refined step or tolerance ([`refined`]).
    Refined,
    /// The other integrator at its own settings.
    OtherMethod,
}

/// Run `config` and its reference, and compare them. When some scalar fails, run the reference
/// again with the initial cage angle perturbed, to tell sensitivity from step-size error.
pub fn check_point(
    label: &str,
    config: &Config,
    reference: Reference,
    relative_bound: f64,
) -> Result<PointCheck, Error> {
    let other = match reference {
        Reference::Refined => refined(config)?,
        Reference::OtherMethod => {
            let mut c = config.clone();
            c.solver.method = match config.solver.method {
                SolverMethod::Newmark => SolverMethod::Dop853,
                SolverMethod::Dop853 => SolverMethod::Newmark,
            };
            c
        }
    };
    let a = crate::run(config)?;
    let b = crate::run(&other)?;
    let changes = compare(&a.summary, &b.summary, relative_bound);
    let mut wall_s = a.summary.solver.wall_s + b.summary.solver.wall_s;
    if changes.iter().all(|c| c.ratio() < 1.0) {
        return Ok(PointCheck {
            label: label.into(),
            changes,
            sensitivity: None,
            verdict: Verdict::Converged,
            wall_s,
        });
    }
    // Four draws, two on each side: a chaotic point's response to one perturbation can happen to
    // fall inside the bound.
    let mut sensitivity: Vec<ScalarChange> = Vec::new();
    // The perturbed runs and their reference are integrated far more finely than the check
    // (a hundredfold tighter tolerance, or a quarter of the step): perturbing at the checked
    // setting would change the step sequence and count integration error as sensitivity.
    let fine = finer(&other, 100.0, 4)?;
    let b = crate::run(&fine)?;
    wall_s += b.summary.solver.wall_s;
    for factor in [1.0, -1.0, 2.0, -2.0] {
        let mut perturbed = fine.clone();
        perturbed.bearing.initial_cage_angle_deg += factor * PERTURBATION_DEG;
        let p = crate::run(&perturbed)?;
        wall_s += p.summary.solver.wall_s;
        for c in compare(&p.summary, &b.summary, relative_bound) {
            match sensitivity.iter_mut().find(|s| s.name == c.name) {
                Some(s) if s.ratio() >= c.ratio() => {}
                Some(s) => *s = c,
                None => sensitivity.push(c),
            }
        }
    }
    let sensitive = sensitivity.iter().any(|s| s.ratio() >= 1.0);
    Ok(PointCheck {
        label: label.into(),
        changes,
        sensitivity: Some(sensitivity),
        verdict: if sensitive {
            Verdict::Sensitive
        } else {
            Verdict::NotConverged
        },
        wall_s,
    })
}

/// [`check_point`] over many labelled points on `threads` workers (0: one per core), in order.
pub fn check_grid(
    points: &[(String, Config)],
    reference: Reference,
    relative_bound: f64,
    threads: usize,
) -> Result<Vec<Result<PointCheck, String>>, Error> {
    if reference == Reference::OtherMethod && points.iter().any(|(_, c)| c.fe_shaft().is_some()) {
        return Err(crate::error::ConfigError::Inconsistent {
            keys: "rotor.model, solver.method".into(),
            message: "the other method is Newmark, which does not integrate the flexible rotor: \
                      check its convergence against a tighter tolerance (refined)"
                .into(),
        }
        .into());
    }
    let pool = crate::sweep::thread_pool(threads)?;
    Ok(pool.install(|| {
        points
            .par_iter()
            .map(|(label, config)| {
                check_point(label, config, reference, relative_bound)
                    .map_err(|e| format!("{label}: {e}"))
            })
            .collect()
    }))
}

fn worst_of(changes: &[ScalarChange]) -> Option<&ScalarChange> {
    changes
        .iter()
        .max_by(|a, b| a.ratio().total_cmp(&b.ratio()))
}

/// The worst change of each scalar over a grid, and the point where it happened.
pub fn worst_per_scalar(checks: &[PointCheck]) -> Vec<(ScalarChange, String)> {
    let mut worst: Vec<(ScalarChange, String)> = Vec::new();
    for check in checks {
        for c in &check.changes {
            match worst.iter_mut().find(|(w, _)| w.name == c.name) {
                Some(slot) if slot.0.ratio() >= c.ratio() => {}
                Some(slot) => *slot = (c.clone(), check.label.clone()),
                None => worst.push((c.clone(), check.label.clone())),
            }
        }
    }
    worst
}
