//! The source study's 21 statements, each checked against this run of the study
//! (docs/study.md). A statement is split into checks, each a number compared with a stated
//! criterion and scored by the share of its points where it holds. The verdict is `holds` when
//! every check holds everywhere, `does_not_hold` when every check holds at less than half its
//! points, and `partly` otherwise; it is `cannot_be_checked` when a point of the study failed or
//! a check's amplitudes lie below the noise floor of 1e-3 µm. The criteria:
//!
//! - a *main line* is a resolved line (named or identified, with 2fr and 2fs merged into B) of at
//!   least 10 % of the point's largest line in y;
//! - a curve *rises* (*falls*) when every step of it does and the whole changes by more than 1 %;
//! - a curve is *nonlinear* when its largest distance from the chord through its ends exceeds
//!   10 % of its range;
//! - *slightly* or *slowly* means a change of less than 10 % over 30-50 °C;
//! - a quantity's *sensitivity* is (max − min)/mean over the sweep;
//! - coupling *is not superposition* for a line when the interaction signal's line exceeds 5 % of
//!   the coupled line;
//! - orbit shapes are those of [`super::orbit`].

use serde::Serialize;
use std::fmt::Write;

use super::interaction::Interaction;
use super::orbit::{measure, OrbitMeasures, OrbitShape};
use super::{
    all_lines_y, speeds, temperatures_c, Quantity, StudyData, SweepPart, MECHANISM_SPEED_RPM,
    TEMPERATURE_SPEEDS_RPM,
};
use crate::config::{Case, Config};
use crate::sweep::Column;
use crate::sweep::{PointRecord, SweepOutcome};

/// A statement's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Verdict {
    /// Every check passes.
    Holds,
    /// Some check fails, but one holds at least at [`PARTLY_SHARE`] of its points.
    Partly,
    /// Every check holds at fewer than [`PARTLY_SHARE`] of its points.
    DoesNotHold,
    /// The statement cannot be judged here: it needs the source study's measured records, some
    /// of the study's points failed, or its amplitudes lie below the noise floor.
    CannotBeChecked,
}

impl Verdict {
    /// The verdict as the report writes it.
    pub(crate) fn text(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Partly => "partly",
            Verdict::DoesNotHold => "does not hold",
            Verdict::CannotBeChecked => "cannot be checked",
        }
    }
}

/// One part of a statement, checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct Check {
    /// What is checked, in words.
    pub criterion: String,
    /// How far it holds: 1 when it does, 0 when it does not, or the share of the speeds,
    /// temperatures or points where it does.
    pub score: f64,
    /// Whether it holds everywhere (score 1).
    pub passed: bool,
    /// Its amplitudes lie below [`NOISE_FLOOR_UM`]: the check says nothing about the physics.
    pub below_noise: bool,
    /// The numbers behind it.
    pub numbers: String,
}

impl Check {
    fn noise(mut self, below: bool) -> Self {
        self.below_noise |= below;
        self
    }
}

/// The verdict of a statement from its checks, with `failed` of the study's points failed (the
/// rule of the module documentation).
pub(crate) fn verdict(checks: &[Check], failed: usize) -> Verdict {
    if failed > 0 || checks.iter().any(|c| c.below_noise) {
        Verdict::CannotBeChecked
    } else if checks.iter().all(|c| c.passed) {
        Verdict::Holds
    } else if checks.iter().all(|c| c.score < PARTLY_SHARE) {
        Verdict::DoesNotHold
    } else {
        Verdict::Partly
    }
}

/// The checks of a statement whose amplitudes all lie below the noise floor when `below`.
fn all_noise(checks: Vec<Check>, below: bool) -> Vec<Check> {
    checks.into_iter().map(|c| c.noise(below)).collect()
}

/// A check's result: a yes or no, or (where it holds, out of how many).
pub(crate) struct Score(f64);

impl From<bool> for Score {
    fn from(b: bool) -> Self {
        Score(if b { 1.0 } else { 0.0 })
    }
}

impl From<(usize, usize)> for Score {
    fn from((k, n): (usize, usize)) -> Self {
        Score(if n == 0 { 0.0 } else { k as f64 / n as f64 })
    }
}

/// (items that pass, items).
fn share<T>(items: &[T], passes: impl Fn(&T) -> bool) -> (usize, usize) {
    (items.iter().filter(|i| passes(i)).count(), items.len())
}

/// A statement of the source study with its verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct Finding {
    /// The statement's number, from 1.
    pub number: usize,
    /// The statement as the source study makes it.
    pub statement: &'static str,
    /// Whether it holds in this model.
    pub verdict: Verdict,
    /// The checks behind the verdict.
    pub checks: Vec<Check>,
    /// The physics behind the result in this model, and why where it does not hold.
    pub explanation: String,
    /// Figures (figures/NAME.svg and .png) that show it.
    pub figures: Vec<&'static str>,
    /// Tables (tables/NAME.csv) that show it.
    pub tables: Vec<&'static str>,
}

/// The statements, in the source study's order.
pub(crate) const STATEMENTS: [&str; 21] = [
    "Within 0-5 f_s the coupled spectrum holds five main lines, and fr is the largest. fr and B dominate the other three.",
    "fr rises with speed, with marked nonlinearity. B is less sensitive to speed than fr.",
    "The UMP-only orbit is a circle that grows with speed.",
    "The NBB-only orbit turns from a crescent (semi-ellipse) into a ring, and its max Y rises sharply, between 1200 and 1800 rpm.",
    "The coupled orbit is a ring, and its shape changes at 2695 rpm, where gravity stands out.",
    "Coupled max Y is higher than in either single case, varies nonlinearly with speed, and is not their sum.",
    "The UMP-only pull grows with speed.",
    "From 2000 to 2700 rpm the coupled maximum bearing force and UMP both fall.",
    "In the waterfall, UMP-only shows mainly fr, rising nonlinearly. NBB-only shows many lines.",
    "The UMP suppresses the varying-compliance lines.",
    "Adding the UMP raises B at 500-1300 rpm, and coupled B exceeds NBB-only B.",
    "Coupling is not superposition, for fr and for B.",
    "At 1196 rpm, fr falls nonlinearly from 30 to 50 °C. The study gives the core as the cause: a smaller air gap, so a stronger pull that opposes the unbalance at this speed.",
    "Orbit shapes barely change from 30 to 50 °C.",
    "Over 30-50 °C, coupled max Y is always the highest, UMP-only max Y rises slightly, and NBB-only behaves differently.",
    "Coupled max Y exceeds UMP-only + NBB-only at every temperature.",
    "With temperature, UMP-only fr grows slowly and NBB-only fr falls slightly.",
    "Coupled B is higher than the others and falls with temperature, and NBB-only B weakens.",
    "Temperature matters far more under coupling than in either single case.",
    "At 1795 and 2394 rpm fr also falls nonlinearly with temperature, and B changes differently at each speed.",
    "The model agrees with measurement within 6 % versus speed and 3 % versus temperature.",
];

/// Main lines are at least this fraction of the point's largest line.
pub(crate) const MAIN_LINE_FRACTION: f64 = 0.1;
/// A curve is nonlinear beyond this distance from its chord, as a fraction of its range.
pub(crate) const NONLINEAR_FRACTION: f64 = 0.1;
/// "Slightly": a relative change below this over 30-50 °C.
pub(crate) const SLIGHT_FRACTION: f64 = 0.1;
/// The interaction's line, as a fraction of the coupled line, beyond which coupling is not
/// superposition.
pub(crate) const INTERACTION_FRACTION: f64 = 0.05;

fn criterion(
    criterion: impl Into<String>,
    score: impl Into<Score>,
    numbers: impl Into<String>,
) -> Check {
    let score = score.into().0;
    Check {
        criterion: criterion.into(),
        score,
        passed: score == 1.0,
        below_noise: false,
        numbers: numbers.into(),
    }
}

/// Amplitudes below this are numerical noise (ten times the convergence floor of docs/model.md
/// §6), so a check on them is not made.
pub(crate) const NOISE_FLOOR_UM: f64 = 1e-3;

/// The curve's values all lie below the noise floor.
fn noisy(points: &[(f64, f64)]) -> bool {
    points.iter().all(|p| p.1.abs() < NOISE_FLOOR_UM)
}

/// A check counts as partly met from this share of its points.
pub(crate) const PARTLY_SHARE: f64 = 0.5;

/// Every step of the curve rises (`up`) or falls, and the whole by more than
/// [`MONOTONE_FRACTION`] of its first value.
pub(crate) fn monotone(points: &[(f64, f64)], up: bool) -> bool {
    points.len() >= 2
        && points
            .windows(2)
            .all(|w| if up { w[1].1 > w[0].1 } else { w[1].1 < w[0].1 })
        && relative_change(points).abs() > MONOTONE_FRACTION
}

/// A curve that rises or falls changes by more than this over the sweep.
pub(crate) const MONOTONE_FRACTION: f64 = 0.01;

/// Largest distance of the curve from the chord through its ends, over its range (0 for fewer
/// than three points or a flat curve).
pub(crate) fn chord_deviation(points: &[(f64, f64)]) -> f64 {
    let (Some(&(x0, y0)), Some(&(x1, y1))) = (points.first(), points.last()) else {
        return 0.0;
    };
    let (lo, hi) = crate::plot::min_max(points.iter().map(|p| p.1));
    let range = hi - lo;
    if points.len() < 3 || range <= 0.0 || x1 == x0 {
        return 0.0;
    }
    points
        .iter()
        .map(|&(x, y)| (y - (y0 + (y1 - y0) * (x - x0) / (x1 - x0))).abs())
        .fold(0.0, f64::max)
        / range
}

/// (max − min)/mean.
pub(crate) fn sensitivity(points: &[(f64, f64)]) -> f64 {
    let (lo, hi) = crate::plot::min_max(points.iter().map(|p| p.1));
    let mean = points.iter().map(|p| p.1).sum::<f64>() / points.len().max(1) as f64;
    (hi - lo) / mean
}

/// (last − first)/first.
pub(crate) fn relative_change(points: &[(f64, f64)]) -> f64 {
    match (points.first(), points.last()) {
        (Some(a), Some(b)) => (b.1 - a.1) / a.1,
        _ => f64::NAN,
    }
}

fn list(points: &[(f64, f64)], unit: &str) -> String {
    points
        .iter()
        .map(|(x, y)| format!("{x}: {}", g(*y)))
        .collect::<Vec<_>>()
        .join(", ")
        + if unit.is_empty() { "" } else { " " }
        + unit
}

/// Four significant digits.
fn g(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

/// ✓ or ✗, or – where the statement is not checked.
pub(crate) fn mark(verdict: Verdict, c: &Check) -> &'static str {
    match (verdict, c.passed) {
        (Verdict::CannotBeChecked, _) => "–",
        (_, true) => "✓",
        (_, false) => "✗",
    }
}

fn pct(v: f64) -> String {
    format!("{:+.2} %", 100.0 * v + 0.0)
}

/// The lines of a point with 2fr and 2fs merged into B, largest first.
fn lines_with_band(r: &PointRecord) -> Vec<(String, f64)> {
    let mut lines: Vec<(String, f64)> = all_lines_y(r)
        .into_iter()
        .filter(|(n, _)| n != "2fr" && n != "2fs")
        .collect();
    if let Some(b) = super::band_y(r) {
        lines.push(("B".into(), b));
    }
    lines.sort_by(|a, b| b.1.total_cmp(&a.1));
    lines
}

fn main_lines(r: &PointRecord) -> Vec<(String, f64)> {
    let lines = lines_with_band(r);
    let largest = lines.first().map_or(0.0, |l| l.1);
    lines
        .into_iter()
        .filter(|l| l.1 >= MAIN_LINE_FRACTION * largest && l.1 > 0.0)
        .collect()
}

fn orbit_of(r: Option<&PointRecord>) -> Option<OrbitMeasures> {
    let plot = r?.plot.as_ref()?;
    measure(&plot.orbit_x_um, &plot.orbit_y_um)
}

fn shape_name(s: OrbitShape) -> &'static str {
    match s {
        OrbitShape::Circle => "circle",
        OrbitShape::Ring => "ring",
        OrbitShape::Crescent => "crescent",
        OrbitShape::Filled => "filled",
    }
}

fn is_ring(s: OrbitShape) -> bool {
    matches!(s, OrbitShape::Ring | OrbitShape::Circle)
}

/// Quantities the checks read.
fn fr() -> Quantity {
    Quantity::LineY("fr".into())
}
const YMAX: Quantity = Quantity::Column(Column::YMaxAbsUm);

fn count(passed: usize, of: usize) -> String {
    format!("{passed} of {of}")
}

/// Check every statement against the study's points and interaction signals.
pub(crate) fn check(
    data: &StudyData,
    interactions: &[Interaction],
    config: &Config,
) -> Vec<Finding> {
    let mut out = Vec::new();
    let failed = data.records.iter().filter(|r| r.error.is_some()).count();
    let mut push = |checks: Vec<Check>,
                    explanation: String,
                    figures: Vec<&'static str>,
                    tables: Vec<&'static str>| {
        let verdict = verdict(&checks, failed);
        let explanation = if failed > 0 {
            format!(
                "{failed} of the study's {} points failed (their errors are in sweep.csv), so the \
                 statements are not checked: the checks shown use what ran, for information only.",
                data.records.len()
            )
        } else if checks.iter().any(|c| c.below_noise) {
            format!(
                "The amplitudes this statement turns on lie below the noise floor of {NOISE_FLOOR_UM} \
                 µm, so the checks say nothing about the physics. {explanation}"
            )
        } else {
            explanation
        };
        out.push(Finding {
            number: out.len() + 1,
            statement: STATEMENTS[out.len()],
            verdict,
            checks,
            explanation,
            figures,
            tables,
        });
    };
    let at = |part, case, n, t| data.get(part, case, n, t);
    let speed = |case, q: &Quantity| data.over_speed(SweepPart::Speed, case, q);
    let n_speeds = speeds().len();
    let physics = Physics::of(data, config);

    // 1. Five main lines, fr the largest, fr and B the two largest.
    let b_speed = speed(Case::Coupled, &Quantity::BandY);
    let coupled: Vec<&PointRecord> = speeds()
        .into_iter()
        .filter_map(|n| at(SweepPart::Speed, Case::Coupled, n, None))
        .collect();
    let per_speed: Vec<(f64, Vec<(String, f64)>)> = coupled
        .iter()
        .map(|r| (r.point.speed_rpm.unwrap_or(f64::NAN), main_lines(r)))
        .collect();
    let describe = per_speed
        .iter()
        .map(|(n, m)| {
            format!(
                "{n} rpm: {} main lines ({})",
                m.len(),
                m.iter()
                    .map(|(name, a)| format!("{name} {}", g(*a)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    let fr_largest = per_speed
        .iter()
        .filter(|(_, m)| m.first().is_some_and(|l| l.0 == "fr"))
        .count();
    let fr_b_top = per_speed
        .iter()
        .filter(|(_, m)| {
            m.len() >= 2 && m[..2].iter().any(|l| l.0 == "fr") && m[..2].iter().any(|l| l.0 == "B")
        })
        .count();
    let five = per_speed.iter().filter(|(_, m)| m.len() == 5).count();
    push(
        vec![
            criterion(
                "fr is the largest line at every speed",
                (fr_largest, n_speeds),
                format!("{} speeds", count(fr_largest, n_speeds)),
            ),
            criterion(
                "fr and B are the two largest lines at every speed",
                (fr_b_top, n_speeds),
                format!("{} speeds", count(fr_b_top, n_speeds)),
            )
            .noise(noisy(&b_speed)),
            criterion(
                "five main lines (≥ 10 % of the largest, µm) at half the speeds or more",
                2 * five >= n_speeds,
                format!("{} speeds have five; {describe}", count(five, n_speeds)),
            )
            .noise(per_speed.iter().all(|(_, m)| m.first().is_none_or(|l| l.1 < NOISE_FLOOR_UM))),
        ],
        format!(
            "With e_u = {} µm the unbalance force m e_u ω_r² is {} N at 1196 rpm against m g = {} N. \
             {} B is mostly the pull's 2 f_s pulsation (a 2-pole machine's pull pulsates at \
             twice the supply frequency, docs/model.md §4) with 2fr from the bearing's \
             nonlinearity. Lines a·fr ± 2b·f_s come from the pulsating pull acting on the whirling \
             rotor, and lines with fvc from the varying compliance; the main lines at each speed \
             are listed above.",
            g(physics.unbalance_um),
            g(physics.unbalance_force_1196_n),
            g(physics.weight_n),
            {
                let others: Vec<String> = per_speed
                    .iter()
                    .filter(|(_, m)| m.first().is_none_or(|l| l.0 != "fr"))
                    .map(|(n, m)| {
                        format!("{n} rpm ({} leads)", m.first().map_or("none", |l| l.0.as_str()))
                    })
                    .collect();
                if others.is_empty() {
                    "fr is the largest line at every speed.".to_string()
                } else {
                    format!("The largest line is not fr at {}.", others.join(", "))
                }
            }
        ),
        vec!["fig1_time_spectrum_1196rpm", "fig6b_campbell_coupled"],
        vec!["lines_vs_speed"],
    );

    // 2. fr rises nonlinearly; B less sensitive.
    let fr_c = speed(Case::Coupled, &fr());
    let b_c = speed(Case::Coupled, &Quantity::BandY);
    let (s_fr, s_b) = (sensitivity(&fr_c), sensitivity(&b_c));
    push(
        all_noise(vec![
            criterion(
                "coupled fr rises at every step of speed",
                monotone(&fr_c, true),
                list(&fr_c, "µm"),
            ),
            criterion(
                "with marked nonlinearity (chord deviation > 10 % of the range)",
                chord_deviation(&fr_c) > NONLINEAR_FRACTION,
                format!("chord deviation {}", pct(chord_deviation(&fr_c))),
            ),
            criterion(
                "B's sensitivity to speed, (max − min)/mean, is below fr's",
                s_b < s_fr,
                format!("B {}, fr {}; B: {}", g(s_b), g(s_fr), list(&b_c, "µm")),
            ),
        ], noisy(&fr_c) || noisy(&b_c)),
        format!(
            "The rotor runs below its bearing modes (f_n ≈ {} Hz in y at 1196 rpm, fr = {} Hz), \
             where the unbalance response grows like ω_r²/(ω_n² − ω_r²), and the Hertz stiffness \
             grows with the load, so fr does not follow ω_r² alone. B's 2 f_s part is forced by the \
             pull, whose amplitude follows the eccentricity rather than the speed.",
            g(physics.mode_hz),
            g(physics.rotor_hz_1196)
        ),
        vec!["fig2_lines_vs_speed"],
        vec!["lines_vs_speed"],
    );

    // 3. UMP-only orbit a growing circle.
    let shapes = |part: SweepPart, case: Case| -> Vec<(f64, OrbitMeasures)> {
        speeds()
            .into_iter()
            .filter_map(|n| Some((n, orbit_of(at(part, case, n, None))?)))
            .collect()
    };
    let describe_shapes = |s: &[(f64, OrbitMeasures)]| {
        s.iter()
            .map(|(n, m)| {
                format!(
                    "{n}: {} (axis ratio {:.2}, coverage {:.2}, hole {:.2}, rms radius {} µm)",
                    shape_name(m.shape),
                    m.axis_ratio,
                    m.coverage,
                    m.hole,
                    g(m.rms_radius_um)
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    let ump = shapes(SweepPart::Speed, Case::UmpOnly);
    let circles = ump
        .iter()
        .filter(|(_, m)| m.shape == OrbitShape::Circle)
        .count();
    let radii: Vec<(f64, f64)> = ump.iter().map(|(n, m)| (*n, m.rms_radius_um)).collect();
    push(
        vec![
            criterion(
                "the ump-only orbit is a circle at every speed",
                (circles, n_speeds),
                format!(
                    "{} speeds; {}",
                    count(circles, n_speeds),
                    describe_shapes(&ump)
                ),
            ),
            criterion(
                "its rms radius grows at every step of speed",
                monotone(&radii, true),
                list(&radii, "µm"),
            )
            .noise(noisy(&radii)),
        ],
        "The ump-only case has linear, isotropic bearing springs, so a rotating force drives a \
         circular whirl: the unbalance m e_u ω_r² at fr, and the pull's 2 f_s term, which rotates \
         about the static offset. Where both act, their sum traces a near-circle whose radius \
         follows the larger."
            .into(),
        vec!["fig3_orbits_vs_speed"],
        vec!["orbit_shapes"],
    );

    // 4. NBB-only: crescent to ring, max Y rising sharply between 1200 and 1800 rpm.
    let nbb = shapes(SweepPart::Speed, Case::NbbOnly);
    let shape_at =
        |s: &[(f64, OrbitMeasures)], n: f64| s.iter().find(|(m, _)| *m == n).map(|(_, m)| m.shape);
    let turns = shape_at(&nbb, 1196.0) == Some(OrbitShape::Crescent)
        && shape_at(&nbb, 1795.0).is_some_and(is_ring);
    let ymax_nbb = speed(Case::NbbOnly, &YMAX);
    let window_rise = {
        let at_speed = |n: f64| ymax_nbb.iter().find(|p| p.0 == n).map(|p| p.1);
        match (at_speed(1196.0), at_speed(1795.0)) {
            (Some(a), Some(b)) => b / a - 1.0,
            _ => f64::NAN,
        }
    };
    let steepest = ymax_nbb
        .windows(2)
        .max_by(|a, b| (a[1].1 - a[0].1).total_cmp(&(b[1].1 - b[0].1)))
        .map(|w| (w[0].0, w[1].0));
    push(
        vec![
            criterion(
                "the nbb-only orbit is a crescent at 1196 rpm and a ring at 1795 rpm",
                turns,
                describe_shapes(&nbb),
            ),
            criterion(
                "its max |y| rises most steeply within 1196-1795 rpm, and by more than 10 % over \
                 that range",
                steepest.is_some_and(|(a, b)| a >= 1196.0 && b <= 1795.0)
                    && window_rise > NONLINEAR_FRACTION,
                format!(
                    "steepest step {}; 1196 → 1795 rpm {}; max |y|: {}",
                    steepest.map_or("none".into(), |(a, b)| format!("{a} → {b} rpm")),
                    pct(window_rise),
                    list(&ymax_nbb, "µm")
                ),
            ),
        ],
        format!(
            "A journal that its weight holds in the bottom of a clearance rocks along an arc: a \
             crescent. A rotating force larger than the weight carries it round the clearance: a \
             ring. Here m e_u ω_r² = m g {} for e_u = {} µm.{}",
            physics.lift_off(),
            g(physics.unbalance_um),
            physics.preload_note()
        ),
        vec!["fig3_orbits_vs_speed", "fig4_ymax_vs_speed"],
        vec!["orbit_shapes"],
    );

    // 5. Coupled orbit a ring; its shape changes most at 2695 rpm; gravity stands out there.
    let cpl = shapes(SweepPart::Speed, Case::Coupled);
    let rings = cpl.iter().filter(|(_, m)| is_ring(m.shape)).count();
    let changes: Vec<(f64, f64)> = cpl
        .windows(2)
        .map(|w| (w[1].0, (w[1].1.axis_ratio - w[0].1.axis_ratio).abs()))
        .collect();
    let biggest_change = changes
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|c| c.0);
    let sag: Vec<(f64, f64)> = speeds()
        .into_iter()
        .filter_map(|n| {
            let r = at(SweepPart::Speed, Case::Coupled, n, None)?;
            Some((
                n,
                -r.value(Column::YMeanUm)? / orbit_of(Some(r))?.rms_radius_um,
            ))
        })
        .collect();
    let most_sag = sag.iter().max_by(|a, b| a.1.total_cmp(&b.1)).map(|c| c.0);
    push(
        vec![
            criterion(
                "the coupled orbit is a ring at every speed",
                (rings, n_speeds),
                format!("{} speeds; {}", count(rings, n_speeds), describe_shapes(&cpl)),
            ),
            criterion(
                "its shape (axis ratio) changes most at the step to 2695 rpm",
                biggest_change == Some(2695.0),
                format!("change of axis ratio into each speed: {}", list(&changes, "")),
            ),
            criterion(
                "gravity stands out most at 2695 rpm (largest downward mean over the orbit's rms radius)",
                most_sag == Some(2695.0),
                format!("−y_mean / rms radius: {}", list(&sag, "")),
            ),
        ],
        format!(
            "A journal that its weight holds in the bottom of a clearance rocks along an arc (a \
             crescent, or a filled band when the motion is irregular); a rotating force larger than \
             the weight carries it round: a ring. Here m e_u ω_r² = m g {}.{} The weight shifts \
             the orbit down by the sag m g/k, a shift that shrinks relative to an orbit growing \
             with speed.",
            physics.lift_off(),
            physics.preload_note()
        ),
        vec!["fig3_orbits_vs_speed"],
        vec!["orbit_shapes"],
    );

    // 6. Coupled max Y above both single cases, nonlinear, not their sum.
    let (yc, yu, yn) = (
        speed(Case::Coupled, &YMAX),
        speed(Case::UmpOnly, &YMAX),
        speed(Case::NbbOnly, &YMAX),
    );
    let above = yc
        .iter()
        .zip(&yu)
        .zip(&yn)
        .filter(|((c, u), n)| c.1 > u.1.max(n.1))
        .count();
    let not_sum: Vec<(f64, f64)> = yc
        .iter()
        .zip(&yu)
        .zip(&yn)
        .map(|((c, u), n)| (c.0, (c.1 - (u.1 + n.1)) / (u.1 + n.1)))
        .collect();
    let differs = not_sum.iter().filter(|d| d.1.abs() > 0.05).count();
    push(
        vec![
            criterion(
                "coupled max |y| exceeds both single cases at every speed",
                (above, n_speeds),
                format!(
                    "{} speeds; coupled {}; ump-only {}; nbb-only {}",
                    count(above, n_speeds),
                    list(&yc, "µm"),
                    list(&yu, "µm"),
                    list(&yn, "µm")
                ),
            ),
            criterion(
                "it varies nonlinearly with speed (chord deviation > 10 %)",
                chord_deviation(&yc) > NONLINEAR_FRACTION,
                format!("chord deviation {}", pct(chord_deviation(&yc))),
            ),
            criterion(
                "it differs from ump-only + nbb-only by more than 5 % at every speed",
                (differs, n_speeds),
                format!(
                    "{} speeds; (coupled − sum)/sum: {}",
                    count(differs, n_speeds),
                    not_sum
                        .iter()
                        .map(|(n, d)| format!("{n}: {}", pct(*d)))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ),
        ],
        "Each single case already holds the unbalance response, so their sum counts it twice; \
         the interaction table separates what coupling adds. The pull's negative stiffness softens \
         the Hertz bearing, whose stiffness itself grows with the load, so the two do not add."
            .into(),
        vec!["fig4_ymax_vs_speed"],
        vec!["source_comparison", "interaction"],
    );

    // 7. UMP-only pull grows with speed.
    let pull = speed(Case::UmpOnly, &Quantity::Column(Column::UmpYMaxN));
    push(
        vec![criterion(
            "the ump-only max pull in y rises at every step of speed",
            monotone(&pull, true),
            list(&pull, "N"),
        )],
        "The pull grows with the eccentricity (docs/model.md §4: F ≈ k_u e for small e), and the \
         eccentricity grows with the unbalance response."
            .into(),
        vec!["fig5_forces_vs_speed"],
        vec![],
    );

    // 8. From 2000 to 2700 rpm coupled max bearing force and UMP fall.
    let top = |column: Column| -> Vec<(f64, f64)> {
        speed(Case::Coupled, &Quantity::Column(column))
            .into_iter()
            .filter(|(n, _)| *n >= 2000.0)
            .collect()
    };
    let (fb, fu) = (top(Column::BearingYMaxN), top(Column::UmpYMaxN));
    push(
        vec![
            criterion(
                "coupled max bearing force in y falls at every step from 2096 to 2695 rpm",
                monotone(&fb, false),
                list(&fb, "N"),
            ),
            criterion(
                "coupled max pull in y falls at every step from 2096 to 2695 rpm",
                monotone(&fu, false),
                list(&fu, "N"),
            ),
        ],
        format!(
            "Both forces follow the orbit's radius. A fall with speed needs the response to drop, \
             as it does past a resonance; the rotor runs far below its lowest vertical mode \
             (f_n ≈ {} Hz at 1196 rpm{}).",
            g(physics.mode_hz),
            if config.fe_shaft().is_some() {
                ", its flexible shaft's, by `motordyn modes`"
            } else {
                "; a flexible rotor's bending mode, which could lie lower, is not in the Jeffcott \
                 model (rotor.model = \"fe\" has it)"
            }
        ),
        vec!["fig5_forces_vs_speed"],
        vec![],
    );

    // 9. Waterfall: UMP-only mainly fr, rising nonlinearly; NBB-only many lines.
    let main_counts = |case: Case| -> Vec<(f64, usize, bool)> {
        speeds()
            .into_iter()
            .filter_map(|n| {
                let m = main_lines(at(SweepPart::Speed, case, n, None)?);
                Some((n, m.len(), m.first().is_some_and(|l| l.0 == "fr")))
            })
            .collect()
    };
    let (mu, mn) = (main_counts(Case::UmpOnly), main_counts(Case::NbbOnly));
    let only_fr = mu.iter().filter(|(_, k, top)| *top && *k <= 2).count();
    let many = mn.iter().filter(|(_, k, _)| *k >= 4).count();
    let fr_u = speed(Case::UmpOnly, &fr());
    let counts = |m: &[(f64, usize, bool)]| {
        m.iter()
            .map(|(n, k, _)| format!("{n}: {k}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    push(
        vec![
            criterion(
                "ump-only: fr is the largest line, with at most one other main line, at every speed",
                (only_fr, n_speeds),
                format!("{} speeds; main lines {}", count(only_fr, n_speeds), counts(&mu)),
            ),
            criterion(
                "ump-only fr rises at every step, nonlinearly",
                monotone(&fr_u, true) && chord_deviation(&fr_u) > NONLINEAR_FRACTION,
                format!("chord deviation {}; {}", pct(chord_deviation(&fr_u)), list(&fr_u, "µm")),
            )
            .noise(noisy(&fr_u)),
            criterion(
                "nbb-only shows four or more main lines at half the speeds or more",
                2 * many >= n_speeds,
                format!("{} speeds; main lines {}", count(many, n_speeds), counts(&mn)),
            ),
        ],
        "Linear springs respond only at the forcing frequencies (fr, and 2 f_s with its \
         sidebands); the Hertz contacts' clearance and varying compliance make harmonics and \
         combinations of fr and fvc."
            .into(),
        vec![
            "fig6a_waterfall_ump-only",
            "fig6a_waterfall_nbb-only",
            "fig6b_campbell_nbb-only",
        ],
        vec!["lines_vs_speed"],
    );

    // 10. The UMP suppresses the varying-compliance lines.
    let vc = |r: &PointRecord| -> f64 {
        ["fvc", "fvc-fr", "fvc+fr", "2fvc"]
            .iter()
            .map(|n| super::line_y(r, n).unwrap_or(0.0).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let vc_pairs: Vec<(f64, f64, f64)> = speeds()
        .into_iter()
        .filter_map(|n| {
            Some((
                n,
                vc(at(SweepPart::Speed, Case::Coupled, n, None)?),
                vc(at(SweepPart::Speed, Case::NbbOnly, n, None)?),
            ))
        })
        .collect();
    let suppressed = vc_pairs.iter().filter(|(_, c, b)| c < b).count();
    push(
        vec![criterion(
            "the varying-compliance lines (fvc, fvc±fr, 2fvc in quadrature) are lower coupled than nbb-only at every speed",
            (suppressed, n_speeds),
            format!(
                "{} speeds; coupled / nbb-only: {}",
                count(suppressed, n_speeds),
                vc_pairs
                    .iter()
                    .map(|(n, c, b)| format!("{n}: {} / {} µm", g(*c), g(*b)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
        .noise(vc_pairs.iter().all(|(_, _, b)| *b < NOISE_FLOOR_UM))],
        {
            let higher: Vec<String> = vc_pairs
                .iter()
                .filter(|(_, c, b)| c >= b)
                .map(|(n, _, _)| format!("{n} rpm"))
                .collect();
            format!(
                "The pull adds a static load that spreads the bearing load over more balls, and a \
                 load shared by more balls varies less as they pass, which weakens the ball-pass \
                 excitation; the pull's 2 f_s pulsation can also beat with the ball passage and \
                 feed the same lines.{}",
                if higher.is_empty() {
                    String::new()
                } else {
                    format!(" The coupled lines are the higher at {}.", higher.join(", "))
                }
            )
        },
        vec!["fig2_lines_vs_speed"],
        vec!["lines_vs_speed"],
    );

    // 11. UMP raises B at 500-1300 rpm; coupled B exceeds NBB-only B.
    let b_pairs: Vec<(f64, f64, f64)> = speeds()
        .into_iter()
        .filter_map(|n| {
            Some((
                n,
                super::band_y(at(SweepPart::Speed, Case::Coupled, n, None)?)?,
                super::band_y(at(SweepPart::Speed, Case::NbbOnly, n, None)?)?,
            ))
        })
        .collect();
    let low: Vec<_> = b_pairs.iter().filter(|(n, _, _)| *n <= 1300.0).collect();
    let describe_b = low
        .iter()
        .map(|(n, c, b)| format!("{n}: {} / {} µm", g(*c), g(*b)))
        .collect::<Vec<_>>()
        .join(", ");
    push(
        all_noise(vec![
            criterion(
                "coupled B exceeds nbb-only B at every speed of 500-1300 rpm",
                share(&low, |(_, c, b)| c > b),
                format!("coupled / nbb-only: {describe_b}"),
            ),
            criterion(
                "coupled B exceeds nbb-only B at every speed",
                share(&b_pairs, |(_, c, b)| c > b),
                count(
                    b_pairs.iter().filter(|(_, c, b)| c > b).count(),
                    b_pairs.len(),
                ) + " speeds",
            ),
        ], b_pairs.iter().all(|(_, c, _)| *c < NOISE_FLOOR_UM)),
        "B's 2 f_s part is the pull's pulsation, which the nbb-only case does not have: adding the \
         pull adds it."
            .into(),
        vec!["fig2_lines_vs_speed"],
        vec!["lines_vs_speed"],
    );

    // 12. Coupling is not superposition for fr and B.
    let at_speed: Vec<&Interaction> = interactions
        .iter()
        .filter(|i| i.part == SweepPart::Speed)
        .collect();
    let ratio = |i: &Interaction, band: bool| -> Option<f64> {
        let r = at(SweepPart::Speed, Case::Coupled, i.speed_rpm, None)?;
        Some(if band {
            i.band_y_um / super::band_y(r)?
        } else {
            i.fr_y_um / super::line_y(r, "fr")?
        })
    };
    let describe_ratio = |band: bool| {
        at_speed
            .iter()
            .filter_map(|i| Some(format!("{}: {}", i.speed_rpm, pct(ratio(i, band)?))))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let beyond = |band: bool| {
        at_speed
            .iter()
            .filter(|i| ratio(i, band).is_some_and(|r| r > INTERACTION_FRACTION))
            .count()
    };
    push(
        all_noise(
            vec![
                criterion(
                    "the interaction's fr exceeds 5 % of coupled fr at every speed",
                    (beyond(false), at_speed.len()),
                    format!("interaction fr / coupled fr: {}", describe_ratio(false)),
                ),
                criterion(
                    "the interaction's B exceeds 5 % of coupled B at every speed",
                    (beyond(true), at_speed.len()),
                    format!("interaction B / coupled B: {}", describe_ratio(true)),
                ),
            ],
            noisy(&fr_c) || noisy(&b_c),
        ),
        "The interaction signal is coupled − (ump-only + nbb-only − linear), on the time \
         histories: zero if the pull and the Hertz bearing added linearly. What remains is the \
         pull acting through the load-dependent Hertz stiffness, and the bearing's response to the \
         pull's offset."
            .into(),
        vec!["fig9_interaction"],
        vec!["interaction"],
    );

    // 13. At 1196 rpm fr falls nonlinearly over 30-50 °C; the core is the cause.
    let temp = |part, case, n, q: &Quantity| data.over_temperature(part, case, n, q);
    let fr_1196 = temp(
        SweepPart::Temperature,
        Case::Coupled,
        MECHANISM_SPEED_RPM,
        &fr(),
    );
    let fr_core = temp(
        SweepPart::CoreHeated,
        Case::Coupled,
        MECHANISM_SPEED_RPM,
        &fr(),
    );
    let fr_bearing = temp(
        SweepPart::BearingHeated,
        Case::Coupled,
        MECHANISM_SPEED_RPM,
        &fr(),
    );
    let (dc, db) = (relative_change(&fr_core), relative_change(&fr_bearing));
    push(
        all_noise(vec![
            criterion(
                "coupled fr at 1196 rpm falls at every step from 30 to 50 °C",
                monotone(&fr_1196, false),
                format!(
                    "change {}; {}",
                    pct(relative_change(&fr_1196)),
                    list(&fr_1196, "µm")
                ),
            ),
            criterion(
                "nonlinearly (chord deviation > 10 %)",
                chord_deviation(&fr_1196) > NONLINEAR_FRACTION,
                format!("chord deviation {}", pct(chord_deviation(&fr_1196))),
            ),
            criterion(
                "the core alone moves fr more than the bearing alone",
                dc.abs() > db.abs(),
                format!("core alone {}, bearing alone {}", pct(dc), pct(db)),
            ),
        ], noisy(&fr_1196)),
        format!(
            "Heating the core grows the rotor and shrinks the air gap (by {} µm over 30-50 °C), \
             which strengthens the pull's negative stiffness. Below the bearing modes (f_n ≈ {} Hz \
             at 1196 rpm) a negative stiffness amplifies the unbalance response, so a stronger pull \
             raises fr rather than opposing it. Heating the bearing grows the balls and takes the \
             clearance per side from {} to {} µm, which stiffens the bearing and lowers fr.",
            g(physics.air_gap_change_um),
            g(physics.mode_hz),
            g(physics.clearance_30_um),
            g(physics.clearance_50_um)
        ),
        vec!["fig11_heating_mechanism", "fig7_lines_vs_temperature"],
        vec!["heating_mechanism", "lines_vs_temperature"],
    );

    // 14. Orbit shapes barely change over 30-50 °C.
    let mut steady = Vec::new();
    for case in super::CASES {
        for n in TEMPERATURE_SPEEDS_RPM {
            let (a, b) = (
                orbit_of(at(SweepPart::Temperature, case, n, Some(30.0))),
                orbit_of(at(SweepPart::Temperature, case, n, Some(50.0))),
            );
            if let (Some(a), Some(b)) = (a, b) {
                let change = b.rms_radius_um / a.rms_radius_um - 1.0;
                steady.push((
                    format!(
                        "{case} {n} rpm: {} → {}, radius {}",
                        shape_name(a.shape),
                        shape_name(b.shape),
                        pct(change)
                    ),
                    a.shape == b.shape
                        && change.abs() < SLIGHT_FRACTION
                        && (a.axis_ratio - b.axis_ratio).abs() < 0.05,
                ));
            }
        }
    }
    let kept = steady.iter().filter(|s| s.1).count();
    push(
        vec![criterion(
            "each orbit keeps its shape class, its axis ratio within 0.05 and its rms radius within 10 % from 30 to 50 °C",
            (kept, steady.len()),
            format!(
                "{} case-speed pairs; {}",
                count(kept, steady.len()),
                steady
                    .iter()
                    .map(|s| s.0.clone())
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
        )],
        format!(
            "From 30 to 50 °C the balls grow and the clearance per side goes from {} to {} µm; \
             the Hertz stiffness follows it, and so do the ump-only case's linear springs, which \
             are the bearing's equivalent stiffness at the current clearance (docs/model.md §5: \
             k_b {} over 30-50 °C). A point near the lift-off speed can also change class.",
            g(physics.clearance_30_um),
            g(physics.clearance_50_um),
            pct(physics.linear_stiffness_change)
        ),
        vec!["fig8a_orbits_vs_temperature"],
        vec!["orbit_shapes"],
    );

    // 15. Coupled max Y highest; UMP-only rises slightly; NBB-only differently.
    let mut highest = (0, 0);
    let mut ump_slight = Vec::new();
    let mut nbb_other = Vec::new();
    for n in TEMPERATURE_SPEEDS_RPM {
        let [c, u, b] = source_cases(data, n, &YMAX);
        add(&mut highest, coupled_highest(&c, &u, &b));
        let (du, dn) = (relative_change(&u), relative_change(&b));
        ump_slight.push((n, du, monotone(&u, true) && du < SLIGHT_FRACTION));
        nbb_other.push((
            n,
            dn,
            dn.signum() != du.signum() || !(monotone(&b, true) || monotone(&b, false)),
        ));
    }
    let changes = |v: &[(f64, f64, bool)]| {
        v.iter()
            .map(|(n, d, _)| format!("{n} rpm: {}", pct(*d)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    push(
        vec![
            criterion(
                "coupled max |y| is the highest of the three cases at every temperature and speed",
                highest,
                format!("{} points", count(highest.0, highest.1)),
            ),
            criterion(
                "ump-only max |y| rises at every step, by less than 10 % over 30-50 °C, at each speed",
                share(&ump_slight, |s| s.2),
                changes(&ump_slight),
            ),
            criterion(
                "nbb-only max |y| changes the other way, or not monotonically, at each speed",
                share(&nbb_other, |s| s.2),
                changes(&nbb_other),
            ),
        ],
        format!(
            "In the ump-only case temperature acts twice: the air gap closes, so the pull's \
             negative stiffness k_u changes by {}, and its linear springs, the bearing's equivalent \
             stiffness at the current clearance (docs/model.md §5), change by {}. In the nbb-only \
             case the clearance alone acts, on the Hertz contacts.",
            pct(physics.ump_stiffness_change),
            pct(physics.linear_stiffness_change)
        ),
        vec!["fig8b_ymax_vs_temperature"],
        vec!["ymax_vs_temperature"],
    );

    // 16. Coupled max Y exceeds the sum at every temperature.
    let mut sums = (0, 0, Vec::new());
    for n in TEMPERATURE_SPEEDS_RPM {
        for t in temperatures_c() {
            let y = |c| at(SweepPart::Temperature, c, n, Some(t)).and_then(|r| YMAX.of(r));
            if let (Some(c), Some(u), Some(b)) =
                (y(Case::Coupled), y(Case::UmpOnly), y(Case::NbbOnly))
            {
                sums.1 += 1;
                if c > u + b {
                    sums.0 += 1;
                }
                if t == 30.0 || t == 50.0 {
                    sums.2
                        .push(format!("{n} rpm {t} °C: {} vs {} µm", g(c), g(u + b)));
                }
            }
        }
    }
    push(
        vec![criterion(
            "coupled max |y| exceeds ump-only + nbb-only max |y| at every temperature and speed",
            (sums.0, sums.1),
            format!("{} points; {}", count(sums.0, sums.1), sums.2.join(", ")),
        )],
        "Both single cases carry the whole unbalance whirl, so their sum counts it twice: the \
         coupled maximum exceeds it only where coupling adds more than one unbalance response. \
         The interaction table gives what coupling adds on its own."
            .into(),
        vec!["fig8b_ymax_vs_temperature"],
        vec!["source_comparison"],
    );

    // 17. UMP-only fr grows slowly, NBB-only fr falls slightly.
    let trend = |case: Case, up: bool| -> Vec<(f64, f64, bool)> {
        TEMPERATURE_SPEEDS_RPM
            .iter()
            .map(|&n| {
                let curve = temp(SweepPart::Temperature, case, n, &fr());
                let d = relative_change(&curve);
                (n, d, monotone(&curve, up) && d.abs() < SLIGHT_FRACTION)
            })
            .collect()
    };
    let (tu, tn) = (trend(Case::UmpOnly, true), trend(Case::NbbOnly, false));
    push(
        all_noise(
            vec![
            criterion(
                "ump-only fr rises at every step, by less than 10 % over 30-50 °C, at each speed",
                share(&tu, |s| s.2),
                changes(&tu),
            ),
            criterion(
                "nbb-only fr falls at every step, by less than 10 % over 30-50 °C, at each speed",
                share(&tn, |s| s.2),
                changes(&tn),
            ),
        ],
            TEMPERATURE_SPEEDS_RPM.iter().any(|&n| {
                noisy(&temp(SweepPart::Temperature, Case::UmpOnly, n, &fr()))
                    || noisy(&temp(SweepPart::Temperature, Case::NbbOnly, n, &fr()))
            }),
        ),
        format!(
            "A smaller air gap strengthens the pull's negative stiffness k_u ({} over 30-50 °C), \
             which raises fr. The ump-only case's linear springs are the bearing's equivalent \
             stiffness at the current clearance (docs/model.md §5) and change by {} over the same \
             range, which lowers fr as they stiffen. The nbb-only case's Hertz bearing follows the \
             clearance directly. With bearing.linear_stiffness_n_per_m set, the ump-only springs \
             keep one stiffness and the pull alone acts on ump-only fr.",
            pct(physics.ump_stiffness_change),
            pct(physics.linear_stiffness_change)
        ),
        vec!["fig7_lines_vs_temperature"],
        vec!["lines_vs_temperature"],
    );

    // 18. Coupled B highest and falling; NBB-only B weakens.
    let band = Quantity::BandY;
    let mut b_high = (0, 0);
    let (mut c_falls, mut n_falls) = (Vec::new(), Vec::new());
    for n in TEMPERATURE_SPEEDS_RPM {
        let [c, u, b] = source_cases(data, n, &band);
        add(&mut b_high, coupled_highest(&c, &u, &b));
        let (dc, dn) = (relative_change(&c), relative_change(&b));
        c_falls.push((n, dc, monotone(&c, false)));
        n_falls.push((n, dn, dn < 0.0));
    }
    push(
        all_noise(
            vec![
                criterion(
                    "coupled B is the highest of the three cases at every temperature and speed",
                    b_high,
                    format!("{} points", count(b_high.0, b_high.1)),
                ),
                criterion(
                    "coupled B falls at every step from 30 to 50 °C at each speed",
                    share(&c_falls, |s| s.2),
                    TEMPERATURE_SPEEDS_RPM
                        .iter()
                        .map(|&n| {
                            format!(
                                "{n} rpm: {}",
                                list(&temp(SweepPart::Temperature, Case::Coupled, n, &band), "µm")
                            )
                        })
                        .collect::<Vec<_>>()
                        .join("; "),
                ),
                criterion(
                    "nbb-only B is lower at 50 °C than at 30 °C at each speed",
                    share(&n_falls, |s| s.2),
                    changes(&n_falls),
                ),
            ],
            TEMPERATURE_SPEEDS_RPM
                .iter()
                .any(|&n| noisy(&temp(SweepPart::Temperature, Case::NbbOnly, n, &band))),
        ),
        "B holds the pull's 2 f_s pulsation, which a smaller air gap strengthens, and the \
         bearing's 2fr, which a closing clearance weakens; which one wins sets B's trend."
            .into(),
        vec!["fig7_lines_vs_temperature"],
        vec!["lines_vs_temperature"],
    );

    // 19. Temperature matters far more under coupling.
    let spans: Vec<(f64, f64, f64)> = TEMPERATURE_SPEEDS_RPM
        .iter()
        .map(|&n| {
            let s = |case| sensitivity(&temp(SweepPart::Temperature, case, n, &fr()));
            (n, s(Case::Coupled), s(Case::UmpOnly).max(s(Case::NbbOnly)))
        })
        .collect();
    let far_more = share(&spans, |(_, c, s)| *c >= 2.0 * s);
    push(
        vec![criterion(
            "coupled fr's sensitivity to temperature is at least twice the larger single case's at each speed",
            far_more,
            spans
                .iter()
                .map(|(n, c, s)| format!("{n} rpm: coupled {}, single {}", g(*c), g(*s)))
                .collect::<Vec<_>>()
                .join(", "),
        )
        .noise(TEMPERATURE_SPEEDS_RPM.iter().any(|&n| {
            noisy(&temp(SweepPart::Temperature, Case::Coupled, n, &fr()))
        }))],
        if far_more.0 == far_more.1 {
            "Under coupling both mechanisms act at once, and each changes the other's operating \
             point: the clearance sets where the journal sits in the air gap, and the pull sets the \
             bearing's load."
                .into()
        } else {
            format!(
                "In this model the clearance acts on every case with the Hertz bearing, coupled or \
                 not, and at {MECHANISM_SPEED_RPM} rpm the core alone moves coupled fr by {}, the \
                 bearing alone by {}: the pull's growth with the shrinking air gap is the smaller \
                 effect wherever the core's share is the smaller one.",
                pct(dc),
                pct(db)
            )
        },
        vec!["fig7_lines_vs_temperature"],
        vec!["lines_vs_temperature"],
    );

    // 20. At 1795 and 2394 rpm fr falls nonlinearly; B differently at each speed.
    let upper: Vec<(f64, Vec<(f64, f64)>)> = [1795.0, 2394.0]
        .iter()
        .map(|&n| (n, temp(SweepPart::Temperature, Case::Coupled, n, &fr())))
        .collect();
    let b_changes: Vec<(f64, f64)> = TEMPERATURE_SPEEDS_RPM
        .iter()
        .map(|&n| {
            (
                n,
                relative_change(&temp(SweepPart::Temperature, Case::Coupled, n, &band)),
            )
        })
        .collect();
    let (lo, hi) = crate::plot::min_max(b_changes.iter().map(|c| c.1));
    push(
        all_noise(vec![
            criterion(
                "coupled fr falls at every step from 30 to 50 °C at 1795 and 2394 rpm",
                share(&upper, |(_, c)| monotone(c, false)),
                upper
                    .iter()
                    .map(|(n, c)| format!("{n} rpm: {}", pct(relative_change(c))))
                    .collect::<Vec<_>>()
                    .join(", "),
            ),
            criterion(
                "nonlinearly at both (chord deviation > 10 %)",
                share(&upper, |(_, c)| chord_deviation(c) > NONLINEAR_FRACTION),
                upper
                    .iter()
                    .map(|(n, c)| format!("{n} rpm: {}", pct(chord_deviation(c))))
                    .collect::<Vec<_>>()
                    .join(", "),
            ),
            criterion(
                "coupled B's change over 30-50 °C differs in sign, or by more than 10 points, between the speeds",
                lo.signum() != hi.signum() || hi - lo > 0.1,
                b_changes
                    .iter()
                    .map(|(n, d)| format!("{n} rpm: {}", pct(*d)))
                    .collect::<Vec<_>>()
                    .join(", "),
            ),
        ], upper.iter().any(|(_, c)| noisy(c))),
        format!(
            "The clearance changes linearly with the balls' expansion; how fr follows it depends on \
             where the journal runs in its clearance (lift-off {}). B mixes the bearing's 2fr and \
             the pull's 2 f_s, whose trends with temperature differ, so its change depends on their \
             shares at each speed.",
            physics.lift_off()
        ),
        vec!["fig7_lines_vs_temperature"],
        vec!["lines_vs_temperature"],
    );

    // 21. Agreement with measurement: needs the source study's records.
    out.push(Finding {
        number: 21,
        statement: STATEMENTS[20],
        verdict: Verdict::CannotBeChecked,
        checks: Vec::new(),
        explanation: "This needs the source study's measured records, which are not public. With \
                      a record of the rig and a sidecar giving its operating point, `motordyn \
                      compare rig/1196rpm.csv --out cmp/` simulates the same operating point, \
                      length and sample rate, and writes each line's deviation_pct in \
                      compare.json: the statement holds where fr and B are within 6 % across the \
                      speed records and within 3 % across the temperature records."
            .into(),
        figures: Vec::new(),
        tables: Vec::new(),
    });
    out
}

/// The coupled, ump-only and nbb-only curves of `q` over the temperature part at one speed.
fn source_cases(data: &StudyData, speed_rpm: f64, q: &Quantity) -> [Vec<(f64, f64)>; 3] {
    [Case::Coupled, Case::UmpOnly, Case::NbbOnly]
        .map(|case| data.over_temperature(SweepPart::Temperature, case, speed_rpm, q))
}

/// (points where the coupled curve lies above both single cases, points compared).
fn coupled_highest(c: &[(f64, f64)], u: &[(f64, f64)], b: &[(f64, f64)]) -> (usize, usize) {
    let above = c
        .iter()
        .zip(u)
        .zip(b)
        .filter(|((c, u), b)| c.1 > u.1.max(b.1))
        .count();
    (above, c.len().min(u.len()).min(b.len()))
}

fn add(total: &mut (usize, usize), part: (usize, usize)) {
    total.0 += part.0;
    total.1 += part.1;
}

/// The numbers the explanations quote.
struct Physics {
    unbalance_um: f64,
    unbalance_force_1196_n: f64,
    weight_n: f64,
    lift_off_rpm: f64,
    mode_hz: f64,
    rotor_hz_1196: f64,
    air_gap_change_um: f64,
    clearance_30_um: f64,
    /// At the speed part's prescribed temperature, 1196 rpm.
    clearance_per_side_um: f64,
    clearance_50_um: f64,
    /// Relative change over 30-50 °C at 1196 rpm (ump-only points).
    linear_stiffness_change: f64,
    ump_stiffness_change: f64,
}

impl Physics {
    /// A sentence for a preloaded bearing (no clearance), else nothing.
    fn preload_note(&self) -> String {
        if self.clearance_30_um <= 0.0 || self.clearance_per_side_um <= 0.0 {
            format!(
                " With preload (clearance per side {} µm) every ball stays in contact and the \
                 bearing acts as a stiff spring, so neither a crescent nor lift-off arises.",
                g(self.clearance_per_side_um)
            )
        } else {
            String::new()
        }
    }

    /// Where m e_u ω_r² = m g, in words.
    fn lift_off(&self) -> String {
        if self.lift_off_rpm.is_finite() {
            format!("at {} rpm", g(self.lift_off_rpm))
        } else {
            "at no speed (the rotor has no unbalance)".into()
        }
    }

    fn of(data: &StudyData, config: &Config) -> Self {
        let r = &config.rotor;
        let flexible = config
            .fe_shaft()
            .map(|fe| crate::model::flexible::FlexibleRotor::from_config(&fe, r));
        let m = flexible.as_ref().map_or(r.mass_kg, |f| f.shaft.total_mass);
        let e = r.unbalance_eccentricity_um * 1e-6;
        let coupled = data.get(SweepPart::Speed, Case::Coupled, MECHANISM_SPEED_RPM, None);
        let v = |c: Column| coupled.and_then(|r| r.value(c)).unwrap_or(f64::NAN);
        let omega = MECHANISM_SPEED_RPM * std::f64::consts::TAU / 60.0;
        let net_stiffness = v(Column::StiffnessYNPerM) - v(Column::UmpStiffnessNPerM);
        let at = |part, t, c: Column| {
            data.get(part, Case::Coupled, MECHANISM_SPEED_RPM, Some(t))
                .and_then(|r| r.value(c))
                .unwrap_or(f64::NAN)
        };
        let ump_change = |c: Column| {
            let v = |t| {
                data.get(
                    SweepPart::Temperature,
                    Case::UmpOnly,
                    MECHANISM_SPEED_RPM,
                    Some(t),
                )
                .and_then(|r| r.value(c))
                .unwrap_or(f64::NAN)
            };
            v(50.0) / v(30.0) - 1.0
        };
        Physics {
            unbalance_um: r.unbalance_eccentricity_um,
            unbalance_force_1196_n: m * e * omega * omega,
            weight_n: m * r.gravity_m_s2,
            lift_off_rpm: (r.gravity_m_s2 / e).sqrt() * 60.0 / std::f64::consts::TAU,
            mode_hz: match flexible {
                None => (net_stiffness / m).sqrt() / std::f64::consts::TAU,
                Some(_) => flexible_vertical_mode_hz(config).unwrap_or(f64::NAN),
            },
            rotor_hz_1196: v(Column::RotorHz),
            air_gap_change_um: 1e3
                * (at(SweepPart::CoreHeated, 30.0, Column::AirGapMm)
                    - at(SweepPart::CoreHeated, 50.0, Column::AirGapMm)),
            clearance_30_um: at(SweepPart::BearingHeated, 30.0, Column::ClearancePerSideUm),
            clearance_per_side_um: v(Column::ClearancePerSideUm),
            clearance_50_um: at(SweepPart::BearingHeated, 50.0, Column::ClearancePerSideUm),
            linear_stiffness_change: ump_change(Column::LinearStiffnessNPerM),
            ump_stiffness_change: ump_change(Column::UmpStiffnessNPerM),
        }
    }
}

/// findings.md: every statement with its verdict, checks, explanation and figures; the page
/// docs/study.md is this file (scripts/study-doc.sh).
pub(crate) fn markdown(findings: &[Finding], sweep: &SweepOutcome, config: &Config) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "# The study, checked by motordyn\n\n\
         The model comes from a magnetic-solid-thermal study of a 2-pole induction motor on 6205 \
         bearings (docs/model.md). `motordyn study` runs its two parts for the `linear`, \
         `ump-only`, `nbb-only` and `coupled` cases, heats the core and the bearing alone at \
         {MECHANISM_SPEED_RPM} rpm, runs a computed-thermal speed sweep, and checks each of the \
         source study's statements. This page is generated from that output (`findings.json`) \
         by `scripts/study-doc.sh`; every number on it comes from the run.\n\n\
         - Motor: {}, {} rotor, e_u = {} µm, rotor mass {} kg, G_r = {} µm, integrator {}.\n\
         - Run: {}.\n\
         - Amplitudes are of y (vertical), µm, from the joint fit of docs/model.md §7. B is \
         the ≈ 2 f_r band, 2fr and 2fs in quadrature.\n\
         - Criteria (main line, rises, nonlinear, slightly, sensitivity, not superposition, \
         orbit shapes) are listed in the `study::findings` module documentation and below.\n",
        if *config == Config::default() {
            "the embedded default of docs/model.md §8"
        } else {
            "the embedded default of docs/model.md §8 with the run's changes (see index.html)"
        },
        match config.fe_shaft() {
            None => "the rigid (Jeffcott)".to_string(),
            Some(fe) => format!("the flexible (finite-element, {} nodes)", fe.nodes()),
        },
        g(config.rotor.unbalance_eccentricity_um),
        // The flexible rotor's mass is its shaft's and disks' (docs/model.md §10.2).
        g(config.fe_shaft().map_or(config.rotor.mass_kg, |fe| {
            crate::model::flexible::FlexibleRotor::from_config(&fe, &config.rotor)
                .shaft
                .total_mass
        })),
        g(config.bearing.radial_clearance_um),
        config.solver.method,
        super::solver_totals(sweep, false),
    );
    h.push_str("| # | statement | verdict |\n|---|---|---|\n");
    for f in findings {
        let _ = writeln!(
            h,
            "| {} | {} | **{}** |",
            f.number,
            f.statement,
            f.verdict.text()
        );
    }
    h.push_str(
        "\nVerdicts: *holds* when every check holds at every point it covers, *does not hold* \
         when every check holds at less than half of them, *partly* otherwise, and *cannot be \
         checked* when a point failed or the amplitudes lie below the noise floor of 1e-3 µm. \
         Criteria: a *main line* is a resolved line of at least 10 % of its point's largest line \
         (2fr and 2fs merged into B); a curve *rises* or *falls* when every step does and the \
         whole changes by more than 1 %; it is *nonlinear* when \
         it leaves the chord through its ends by more than 10 % of its range; *slightly* is a \
         change below 10 % over 30-50 °C; *sensitivity* is (max − min)/mean; coupling *is not \
         superposition* for a line when the interaction signal coupled − (ump-only + nbb-only − \
         linear) holds more than 5 % of the coupled line; an orbit is a *crescent* when it covers \
         less than 90 % of the directions round its centre, or passes through its centre with an \
         axis ratio below 0.4 (a band along an arc), *filled* when it passes within 25 % of its rms \
         radius of the centre, a *circle* when it is hollow with axis ratio ≥ 0.9 and a \
         radius that varies by less than 10 %, and a *ring* otherwise.\n",
    );
    for f in findings {
        let _ = writeln!(
            h,
            "\n## {}. {}\n\n**Verdict: {}.**\n",
            f.number,
            f.statement,
            f.verdict.text()
        );
        for c in &f.checks {
            let _ = writeln!(h, "- {} {}: {}", mark(f.verdict, c), c.criterion, c.numbers);
        }
        if !f.checks.is_empty() {
            h.push('\n');
        }
        let _ = writeln!(h, "{}", f.explanation);
        if !f.tables.is_empty() {
            let _ = writeln!(
                h,
                "\nTables: {}.",
                f.tables
                    .iter()
                    .map(|t| format!("`tables/{t}.csv`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        for fig in &f.figures {
            let _ = writeln!(h, "\n![{fig}](figures/{fig}.png)");
        }
    }
    h
}

/// The flexible rotor's lowest mode that moves its record node mostly in y, at 1196 rpm in the
/// coupled case (docs/model.md §10.5).
fn flexible_vertical_mode_hz(config: &Config) -> Option<f64> {
    let mut c = config.clone();
    c.set_operating(crate::config::OperatingSpec::Speed {
        speed_rpm: MECHANISM_SPEED_RPM,
        slip: None,
    })
    .ok()?;
    c.set_case(Case::Coupled);
    let model = crate::run::Model::prepare(&c).ok()?;
    let report = crate::modal::modes(&model, 12).ok()?;
    let node = model.flexible.as_ref()?.rotor.output_node;
    report
        .modes
        .iter()
        .find(|m| m.shape.get(node).is_some_and(|[x, y]| y.norm() >= x.norm()))
        .map(|m| m.frequency_hz)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdicts_of_hand_made_checks() {
        let c = |k: usize, n: usize| criterion("c", (k, n), "1");
        // Every check everywhere.
        assert_eq!(
            verdict(&[c(8, 8), criterion("b", true, "1")], 0),
            Verdict::Holds
        );
        // One check at half its points: partly, even alone.
        assert_eq!(verdict(&[c(4, 8)], 0), Verdict::Partly);
        assert_eq!(verdict(&[c(8, 8), c(0, 8)], 0), Verdict::Partly);
        // Every check at less than half its points.
        assert_eq!(verdict(&[c(3, 8), c(0, 3)], 0), Verdict::DoesNotHold);
        // A failed point, or amplitudes in the noise, whatever the checks say.
        assert_eq!(verdict(&[c(8, 8)], 1), Verdict::CannotBeChecked);
        assert_eq!(verdict(&[c(8, 8).noise(true)], 0), Verdict::CannotBeChecked);
        // No points to check counts as not holding, never as holding.
        assert_eq!(verdict(&[c(0, 0)], 0), Verdict::DoesNotHold);
    }

    #[test]
    fn curve_measures_of_known_curves() {
        let line: Vec<(f64, f64)> = (0..5).map(|i| (i as f64, 2.0 * i as f64)).collect();
        assert!(chord_deviation(&line) < 1e-12);
        assert!(monotone(&line, true) && !monotone(&line, false));
        // y = x² on [0, 4]: the chord y = 4x is farthest at x = 2, by 4, over a range of 16.
        let square: Vec<(f64, f64)> = (0..5).map(|i| (i as f64, (i * i) as f64)).collect();
        assert!((chord_deviation(&square) - 0.25).abs() < 1e-12);
        assert!((relative_change(&square[1..]) - 15.0).abs() < 1e-12);
        // Sensitivity of 1, 2, 3: (3 − 1)/2.
        assert!((sensitivity(&line[1..4]) - (6.0 - 2.0) / 4.0).abs() < 1e-12);
        assert_eq!(g(0.0123456), "0.01235");
        assert_eq!(g(123.456), "123.5");
    }
}
