//! Deep-groove ball bearing (docs/model.md §3): geometry and kinematics, the discrete-ball nonlinear
//! bearing force (NBB) with its analytic tangent stiffness, the cage-averaged law and the
//! equivalent linear springs of §5, and the static calculator of §9.

use gauss_quad::GaussLegendre;
use roots::{find_root_brent, SimpleConvergency};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::num::NonZeroUsize;
use std::sync::OnceLock;

use crate::config::BearingConfig;
use crate::error::{ConfigError, Error, SolverError};
use crate::model::hertz::{combined_stiffness, Race, RaceContact};

/// Bearing geometry at the reference temperature, with its Hertz contacts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BearingGeometry {
    /// Bearings n_brg carrying the rotor.
    pub count: u32,
    /// Balls per bearing N.
    pub balls: u32,
    /// D_b0, m.
    pub ball_diameter: f64,
    /// d_m, m.
    pub pitch_diameter: f64,
    /// α, rad.
    pub contact_angle: f64,
    /// The ball's contact with the inner race (§3.3).
    pub inner: RaceContact,
    /// The ball's contact with the outer race (§3.3).
    pub outer: RaceContact,
    /// K_n from geometry, N/m^1.5.
    pub hertz_constant: f64,
    /// K_n used by the model: the override if given, else [`Self::hertz_constant`].
    pub contact_stiffness: f64,
}

impl BearingGeometry {
    /// Geometry and Hertz constant from the `[bearing]` group (§3.1, §3.3); refuses a degenerate K_n.
    pub fn from_config(b: &BearingConfig) -> Result<Self, Error> {
        let ball_diameter = b.ball_diameter_mm * 1e-3;
        let pitch_diameter = b.pitch_diameter_mm * 1e-3;
        let contact_angle = b.contact_angle_deg.to_radians();
        // Kinematics and K_n use D_b0 (§2.4): thermal growth enters the clearance only.
        let gamma = ball_diameter * contact_angle.cos() / pitch_diameter;
        let e = b.youngs_modulus_gpa * 1e9;
        let inner = RaceContact::new(
            Race::Inner,
            ball_diameter,
            gamma,
            b.inner_conformity,
            e,
            b.poisson_ratio,
        )?;
        let outer = RaceContact::new(
            Race::Outer,
            ball_diameter,
            gamma,
            b.outer_conformity,
            e,
            b.poisson_ratio,
        )?;
        let hertz_constant = combined_stiffness(&inner, &outer);
        // A degenerate geometry (a ball of 1e-300 mm, say) passes every key's range but gives no
        // usable contact law; refuse it here rather than as a NaN deep in a solve.
        if !(hertz_constant.is_finite() && hertz_constant > 0.0 && hertz_constant < 1e15) {
            return Err(ConfigError::Invalid {
                key: "bearing.ball_diameter_mm".into(),
                value: crate::error::number(b.ball_diameter_mm),
                message: format!(
                    "this geometry gives a Hertz constant K_n = {hertz_constant:e} N/m^1.5, outside \
                     (0, 1e15): check the ball diameter, the conformities and the elastic constants"
                ),
            }
            .into());
        }
        Ok(BearingGeometry {
            count: b.count,
            balls: b.balls,
            ball_diameter,
            pitch_diameter,
            contact_angle,
            inner,
            outer,
            hertz_constant,
            contact_stiffness: b.contact_stiffness_n_per_m1_5.unwrap_or(hertz_constant),
        })
    }

    /// f_c / f_r = ½ (1 - D_b0 cos α / d_m).
    pub fn cage_ratio(&self) -> f64 {
        0.5 * (1.0 - self.ball_diameter * self.contact_angle.cos() / self.pitch_diameter)
    }

    /// f_vc / f_r = N f_c / f_r (varying-compliance, ball-pass frequency).
    pub fn ball_pass_ratio(&self) -> f64 {
        self.balls as f64 * self.cage_ratio()
    }

    /// The bearing's fault frequencies per unit rotor frequency, inner ring rotating and outer
    /// ring fixed (Harris & Kotzalas, *Rolling Bearing Analysis*, 5th ed., vol. 1 ch. 10;
    /// docs/model.md §3.1). With r = D_b0 cos α / d_m: FTF = ½(1 - r), BPFO = N/2 (1 - r),
    /// BPFI = N/2 (1 + r), BSF = d_m/(2 D_b0) (1 - r²).
    pub fn fault_ratios(&self) -> FaultRatios {
        let r = self.ball_diameter * self.contact_angle.cos() / self.pitch_diameter;
        let n = self.balls as f64;
        FaultRatios {
            ftf: 0.5 * (1.0 - r),
            bpfo: 0.5 * n * (1.0 - r),
            bpfi: 0.5 * n * (1.0 + r),
            bsf: self.pitch_diameter / (2.0 * self.ball_diameter) * (1.0 - r * r),
        }
    }

    /// ω_R / ω_r = (d_m / 2D_b0)(1 - (D_b0/d_m)²), the ball's spin about its own axis (§2.3).
    pub(crate) fn ball_spin_ratio(&self) -> f64 {
        let r = self.ball_diameter / self.pitch_diameter;
        (1.0 - r * r) / (2.0 * r)
    }
}

/// Fault frequencies divided by the rotor frequency f_r ([`BearingGeometry::fault_ratios`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FaultRatios {
    /// Fundamental train (cage) frequency FTF / f_r, the same as f_c / f_r.
    pub ftf: f64,
    /// Ball-pass frequency of the outer race BPFO / f_r, the same as f_vc / f_r.
    pub bpfo: f64,
    /// Ball-pass frequency of the inner race BPFI / f_r.
    pub bpfi: f64,
    /// Ball spin frequency BSF / f_r (a ball defect strikes both races: 2 BSF).
    pub bsf: f64,
}

/// The fault frequencies of a localized bearing defect at the operating point (docs/model.md
/// §3.1), in Hz.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct FaultFrequencies {
    /// Ball-pass frequency of the outer race.
    pub bpfo_hz: f64,
    /// Ball-pass frequency of the inner race.
    pub bpfi_hz: f64,
    /// Ball spin frequency.
    pub bsf_hz: f64,
    /// Fundamental train (cage) frequency.
    pub ftf_hz: f64,
}

impl FaultFrequencies {
    /// The frequencies of `ratios` (per unit rotor frequency) at `rotor_hz`.
    pub fn of(ratios: &FaultRatios, rotor_hz: f64) -> Self {
        FaultFrequencies {
            bpfo_hz: ratios.bpfo * rotor_hz,
            bpfi_hz: ratios.bpfi * rotor_hz,
            bsf_hz: ratios.bsf * rotor_hz,
            ftf_hz: ratios.ftf * rotor_hz,
        }
    }
}

/// The 64-point Gauss-Legendre rule, computed once: the sag solve evaluates the averaged law ~100
/// times. (An immutable table, not state.)
fn gauss_legendre_64() -> &'static GaussLegendre {
    static RULE: OnceLock<GaussLegendre> = OnceLock::new();
    RULE.get_or_init(|| GaussLegendre::new(NonZeroUsize::new(64).expect("64 > 0")))
}

/// The discrete-ball bearing law of all `count` bearings together.
#[derive(Debug, Clone, PartialEq)]
pub struct NbbBearing {
    /// n_brg.
    pub count: f64,
    /// K_n, N/m^1.5.
    pub contact_stiffness: f64,
    /// γ0, per-side clearance at the current temperature, m (negative = preload).
    pub clearance: f64,
    /// ω_c, rad/s.
    pub cage_angular_speed: f64,
    /// (cos, sin) of each ball's angle at t = 0: 2π(j-1)/N + θ0.
    ball_directions: Vec<[f64; 2]>,
    /// θ0, rad.
    initial_cage_angle: f64,
    /// A localized defect in one of the bearings (§3.6).
    pub defect: Option<Defect>,
}

/// A localized defect in one of the `count` bearings (docs/model.md §3.6): while a ball crosses
/// it, that ball of that bearing has extra clearance, the drop its curvature allows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Defect {
    /// Where it sits.
    pub site: DefectSite,
    /// Half its width along the rolling direction, m.
    pub half_width: f64,
    /// Its depth, m.
    pub depth: f64,
    /// The ball's radius D_b0/2, m.
    pub ball_radius: f64,
    /// Rolling radius of the race a race defect is on, or of the race a ball defect strikes
    /// (inner and outer, m): (d_m ∓ D_b0 cos α)/2.
    pub race_radii: [f64; 2],
    /// The defect's angle at t = 0, rad: in the cage frame for a race defect (relative to
    /// ball 1's θ0), the spin angle of ball 1's defect for a ball defect.
    pub angle0: f64,
    /// The angle's rate, rad/s: ω_c - ω_ring for a race (ring: 0 outer, ω_r inner), the ball's
    /// spin relative to the cage for a ball.
    pub angular_speed: f64,
}

/// The site of a [`Defect`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum DefectSite {
    /// The outer race, fixed in space.
    Outer,
    /// The inner race, turning with the shaft.
    Inner,
    /// Ball 1, turning with its spin: it strikes the outer race, then the inner.
    Ball,
}

/// A ball crossing the defect: which ball (from 0) and its extra clearance, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallDrop {
    /// The ball, from 0.
    pub ball: usize,
    /// Its extra clearance, m.
    pub drop: f64,
}

/// (a + π) mod 2π - π: the angle in [-π, π).
fn wrapped(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

impl Defect {
    /// The defect a `[fault]` group describes, for this geometry and these speeds (rad/s);
    /// `None` for a healthy bearing.
    pub fn new(
        fault: &crate::config::FaultConfig,
        geometry: &BearingGeometry,
        rotor_angular_speed: f64,
        cage_angular_speed: f64,
        initial_cage_angle: f64,
    ) -> Option<Defect> {
        use crate::config::FaultKind;
        let position = fault.position_deg.to_radians();
        let ratios = geometry.fault_ratios();
        let (site, angle0, angular_speed) = match fault.kind {
            FaultKind::None => return None,
            // A ball at cage-frame angle a_j sits on the defect when a_j = φ - (ω_c - ω_ring) t.
            FaultKind::OuterRace => (
                DefectSite::Outer,
                position - initial_cage_angle,
                -cage_angular_speed,
            ),
            FaultKind::InnerRace => (
                DefectSite::Inner,
                position - initial_cage_angle,
                rotor_angular_speed - cage_angular_speed,
            ),
            // BSF / f_r is the spin relative to the cage per unit rotor speed.
            FaultKind::Ball => (DefectSite::Ball, position, ratios.bsf * rotor_angular_speed),
        };
        let r = 0.5 * geometry.ball_diameter * geometry.contact_angle.cos();
        Some(Defect {
            site,
            half_width: 0.5 * fault.width_mm * 1e-3,
            depth: fault.depth_um * 1e-6,
            ball_radius: 0.5 * geometry.ball_diameter,
            race_radii: [
                0.5 * geometry.pitch_diameter - r,
                0.5 * geometry.pitch_diameter + r,
            ],
            angle0,
            angular_speed,
        })
    }

    /// How far a ball resting on one edge drops at distance `s` past it (m), with the race of
    /// rolling radius `race_radius`: the ball's sag r - √(r² - s²), plus the convex inner race's
    /// own sag, minus the concave outer race's.
    fn sag(&self, s: f64, race: usize) -> f64 {
        let sag = |radius: f64| radius - (radius * radius - s * s).max(0.0).sqrt();
        let race_sag = sag(self.race_radii[race]);
        sag(self.ball_radius) + if race == 0 { race_sag } else { -race_sag }
    }

    /// The geometric limit of the drop (§3.6): at the defect's middle, the ball resting on both
    /// edges, m. The drop is the smaller of this and the depth.
    pub fn geometric_limit(&self) -> f64 {
        let race = usize::from(self.site == DefectSite::Outer);
        self.sag(self.half_width, race)
    }

    /// The longest step from `t` that neither steps over the next ball's entry onto the defect
    /// nor crosses more than a quarter of its width, s: the explicit integrator's stages must
    /// land on the defect, and enough of them to resolve the drop (§6, §3.6).
    pub fn step_limit(&self, t: f64, balls: usize) -> f64 {
        let speed = self.angular_speed.abs();
        let (spacing, radius) = match self.site {
            DefectSite::Outer | DefectSite::Inner => (
                2.0 * PI / balls as f64,
                self.race_radii[usize::from(self.site == DefectSite::Outer)],
            ),
            // The defect strikes the outer race at spin angle 0 and the inner one at π.
            DefectSite::Ball => (PI, self.ball_radius),
        };
        if speed == 0.0 {
            return f64::INFINITY;
        }
        let half = self.half_width / radius;
        let quarter = 0.5 * half / speed;
        let angle = self.angle0 + self.angular_speed * t;
        let offset = angle - (angle / spacing).round() * spacing;
        if offset.abs() < half {
            return quarter;
        }
        let to_entry = if self.angular_speed > 0.0 {
            (-half - offset).rem_euclid(spacing)
        } else {
            (offset - half).rem_euclid(spacing)
        };
        (to_entry / speed).max(quarter)
    }

    /// The ball on the defect at time `t`, and its drop min(depth, sag(w/2 - |u|)) at the arc
    /// distance u from the defect's middle: zero at the edges, with zero slope there. `balls`
    /// is N.
    pub fn ball_drop(&self, t: f64, balls: usize) -> Option<BallDrop> {
        let angle = self.angle0 + self.angular_speed * t;
        let (ball, offset, radius, race) = match self.site {
            DefectSite::Outer | DefectSite::Inner => {
                // Ball j sits at 2π j / N in the cage frame; the nearest to the defect:
                let spacing = 2.0 * PI / balls as f64;
                let j = (angle / spacing).round();
                let ball = (j as i64).rem_euclid(balls as i64) as usize;
                let race = usize::from(self.site == DefectSite::Outer);
                (ball, angle - j * spacing, self.race_radii[race], race)
            }
            DefectSite::Ball => {
                // Facing the outer race at spin angle 0, the inner race at π.
                let a = wrapped(angle);
                if a.abs() <= 0.5 * PI {
                    (0, a, self.ball_radius, 1)
                } else {
                    (0, wrapped(angle - PI), self.ball_radius, 0)
                }
            }
        };
        let past_edge = self.half_width - (offset * radius).abs();
        (past_edge > 0.0).then(|| BallDrop {
            ball,
            drop: self.depth.min(self.sag(past_edge, race)),
        })
    }
}

pub use crate::solve::ForceAndStiffness;

impl NbbBearing {
    /// The law of `count` bearings of `balls` balls: `contact_stiffness` K_n in N/m^1.5, `clearance`
    /// γ0 per side in m, `cage_angular_speed` ω_c in rad/s, `initial_cage_angle` θ0 in rad (§3.1).
    pub fn new(
        count: u32,
        balls: u32,
        contact_stiffness: f64,
        clearance: f64,
        cage_angular_speed: f64,
        initial_cage_angle: f64,
    ) -> Self {
        let ball_directions = (0..balls)
            .map(|j| {
                let a = 2.0 * PI * j as f64 / balls as f64 + initial_cage_angle;
                [a.cos(), a.sin()]
            })
            .collect();
        NbbBearing {
            count: count as f64,
            contact_stiffness,
            clearance,
            cage_angular_speed,
            ball_directions,
            initial_cage_angle,
            defect: None,
        }
    }

    /// θ0, rad.
    pub fn initial_cage_angle(&self) -> f64 {
        self.initial_cage_angle
    }

    /// The ball on the defect at time `t` and its extra clearance; `None` when healthy or no
    /// ball is on it.
    #[inline]
    pub fn ball_drop(&self, t: f64) -> Option<BallDrop> {
        self.defect.as_ref()?.ball_drop(t, self.balls())
    }

    /// Balls per bearing N.
    pub fn balls(&self) -> usize {
        self.ball_directions.len()
    }

    /// (cos ω_c t, sin ω_c t): the cage rotation at time t, shared by all balls.
    pub fn cage_direction(&self, t: f64) -> [f64; 2] {
        let (s, c) = (self.cage_angular_speed * t).sin_cos();
        [c, s]
    }

    /// Unit vector of each ball at the given cage rotation.
    fn ball_unit_vectors(&self, cage: [f64; 2]) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.ball_directions.iter().map(move |d| {
            [
                cage[0] * d[0] - cage[1] * d[1],
                cage[1] * d[0] + cage[0] * d[1],
            ]
        })
    }

    /// F_b = n_brg Σ K_n δ_j^(3/2) (cos θ_j, sin θ_j) and ∂F_b/∂q = n_brg (3/2) K_n Σ δ_j^(1/2) n nᵀ,
    /// δ_j = x cos θ_j + y sin θ_j - γ0 (§3).
    #[inline]
    pub fn force_and_stiffness(&self, q: [f64; 2], cage: [f64; 2]) -> ForceAndStiffness {
        self.evaluate::<true>(q, cage, None, self.clearance)
    }

    /// F_b alone, without the tangent stiffness.
    #[inline]
    pub fn force(&self, q: [f64; 2], cage: [f64; 2]) -> [f64; 2] {
        self.evaluate::<false>(q, cage, None, self.clearance).0
    }

    /// F_b and ∂F_b/∂q with one ball of the faulty bearing on its defect (§3.6): that ball's
    /// approach is δ_j - drop in that bearing, δ_j in the others.
    #[inline]
    pub fn force_and_stiffness_with(
        &self,
        q: [f64; 2],
        cage: [f64; 2],
        drop: Option<BallDrop>,
    ) -> ForceAndStiffness {
        self.evaluate::<true>(q, cage, drop, self.clearance)
    }

    /// F_b alone with a ball on the defect.
    #[inline]
    pub fn force_with(&self, q: [f64; 2], cage: [f64; 2], drop: Option<BallDrop>) -> [f64; 2] {
        self.evaluate::<false>(q, cage, drop, self.clearance).0
    }

    /// F_b and ∂F_b/∂q at the clearance `clearance` (m) instead of the bearing's own: a
    /// warm-up's clearance of the moment (§11.2).
    #[inline]
    pub(crate) fn force_and_stiffness_at(
        &self,
        q: [f64; 2],
        cage: [f64; 2],
        clearance: f64,
    ) -> ForceAndStiffness {
        self.evaluate::<true>(q, cage, None, clearance)
    }

    /// F_b alone at the clearance `clearance` (m).
    #[inline]
    pub(crate) fn force_at(&self, q: [f64; 2], cage: [f64; 2], clearance: f64) -> [f64; 2] {
        self.evaluate::<false>(q, cage, None, clearance).0
    }

    /// Summed in the cage's frame: the shaft position is turned into it once, each ball's
    /// direction there is fixed, and the sums are turned back, which saves a rotation per ball.
    #[inline(always)]
    fn evaluate<const STIFFNESS: bool>(
        &self,
        q: [f64; 2],
        cage: [f64; 2],
        drop: Option<BallDrop>,
        clearance: f64,
    ) -> ForceAndStiffness {
        let [c0, s0] = cage;
        let (qx, qy) = (c0 * q[0] + s0 * q[1], c0 * q[1] - s0 * q[0]);
        let (mut fx, mut fy) = (0.0, 0.0);
        let (mut kxx, mut kxy, mut kyy) = (0.0, 0.0, 0.0);
        for &[c, s] in &self.ball_directions {
            let delta = qx * c + qy * s - clearance;
            if delta > 0.0 {
                let root = delta.sqrt();
                let load = delta * root;
                fx += load * c;
                fy += load * s;
                if STIFFNESS {
                    kxx += root * c * c;
                    kxy += root * c * s;
                    kyy += root * s * s;
                }
            }
        }
        // One of the `count` bearings sees that ball with the extra clearance: its share,
        // 1/count of the sums, changes from δ^(3/2) to (δ - drop)^(3/2).
        if let Some(BallDrop { ball, drop }) = drop {
            let [c, s] = self.ball_directions[ball];
            let delta = qx * c + qy * s - clearance;
            let (healthy, faulty) = (delta.max(0.0), (delta - drop).max(0.0));
            let (r0, r1) = (healthy.sqrt(), faulty.sqrt());
            let share = 1.0 / self.count;
            let load = share * (faulty * r1 - healthy * r0);
            fx += load * c;
            fy += load * s;
            if STIFFNESS {
                let root = share * (r1 - r0);
                kxx += root * c * c;
                kxy += root * c * s;
                kyy += root * s * s;
            }
        }
        let f = self.count * self.contact_stiffness;
        let force = [f * (c0 * fx - s0 * fy), f * (s0 * fx + c0 * fy)];
        if !STIFFNESS {
            return (force, [[0.0; 2]; 2]);
        }
        // K = R K' Rᵀ.
        let k = 1.5 * f;
        let (cc, ss, cs) = (c0 * c0, s0 * s0, c0 * s0);
        let xx = cc * kxx - 2.0 * cs * kxy + ss * kyy;
        let xy = cs * (kxx - kyy) + (cc - ss) * kxy;
        let yy = ss * kxx + 2.0 * cs * kxy + cc * kyy;
        (force, [[k * xx, k * xy], [k * xy, k * yy]])
    }

    /// The earliest time τ in (0, h) at which a ball is predicted to enter or leave contact, and
    /// the rate of its approach then, m/s: from the shaft's position, velocity and acceleration
    /// at the step's start, each ball's approach δ_j(τ) ≈ δ_j + δ̇_j τ + δ̈_j τ²/2 in the cage
    /// frame, whose rotation adds the Coriolis and centripetal terms. A ball that enters and
    /// leaves contact within the step counts at its entry.
    pub(crate) fn next_contact_change(
        &self,
        q: [f64; 2],
        v: [f64; 2],
        a: [f64; 2],
        cage: [f64; 2],
        h: f64,
    ) -> Option<(f64, f64)> {
        self.next_contact_change_at(q, v, a, cage, self.cage_angular_speed, h)
    }

    /// [`NbbBearing::next_contact_change`] with the cage turning at `w` (rad/s): a transient's
    /// speed of the moment (§11.1).
    #[allow(clippy::too_many_arguments)] // the state, the cage and the step
    pub(crate) fn next_contact_change_at(
        &self,
        q: [f64; 2],
        v: [f64; 2],
        a: [f64; 2],
        cage: [f64; 2],
        w: f64,
        h: f64,
    ) -> Option<(f64, f64)> {
        let [c0, s0] = cage;
        let to_cage = |u: [f64; 2]| [c0 * u[0] + s0 * u[1], c0 * u[1] - s0 * u[0]];
        let (qc, vc, ac) = (to_cage(q), to_cage(v), to_cage(a));
        let velocity = [vc[0] + w * qc[1], vc[1] - w * qc[0]];
        let acceleration = [
            ac[0] + 2.0 * w * vc[1] - w * w * qc[0],
            ac[1] - 2.0 * w * vc[0] - w * w * qc[1],
        ];
        let mut first: Option<(f64, f64)> = None;
        for &[c, s] in &self.ball_directions {
            let d0 = qc[0] * c + qc[1] * s - self.clearance;
            let d1 = velocity[0] * c + velocity[1] * s;
            let d2 = 0.5 * (acceleration[0] * c + acceleration[1] * s);
            // Most balls stay too far from their clearance to reach it within the step.
            if d0.abs() > h * (d1.abs() + h * d2.abs()) {
                continue;
            }
            // The simple roots of d0 + d1 τ + d2 τ², in the stable form: each one in (0, h) is a
            // sign change (a double root only touches).
            let disc = d1 * d1 - 4.0 * d2 * d0;
            if disc <= 0.0 {
                continue;
            }
            let r = -0.5 * (d1 + d1.signum() * disc.sqrt());
            for tau in [d0 / r, r / d2] {
                if tau > 0.0 && tau < h && first.is_none_or(|(t, _)| tau < t) {
                    first = Some((tau, (d1 + 2.0 * d2 * tau).abs()));
                }
            }
        }
        first
    }

    /// Largest ball load of one bearing, N.
    pub(crate) fn max_ball_load(&self, q: [f64; 2], cage: [f64; 2]) -> f64 {
        self.ball_unit_vectors(cage)
            .map(|[c, s]| (q[0] * c + q[1] * s - self.clearance).max(0.0).powf(1.5))
            .fold(0.0, f64::max)
            * self.contact_stiffness
    }

    /// The cage-averaged radial law F̄(e) and dF̄/de (§5):
    /// F̄(e) = n_brg K_n (N/π) ∫₀^θc (e cos θ - γ0)^(3/2) cos θ dθ, θc = acos(γ0/e).
    ///
    /// Gauss-Legendre on θ = θc (1 - t²), which removes the (θc - θ)^(3/2) endpoint behaviour so
    /// the rule converges exponentially.
    pub(crate) fn averaged_radial_force(&self, e: f64) -> (f64, f64) {
        let g = self.clearance;
        if e <= 0.0 || g >= e {
            // No ball in contact; with preload at e = 0 the law is smooth and odd: F̄(0) = 0.
            return if g < 0.0 {
                (0.0, self.averaged_radial_force(1e-12 * g.abs()).1)
            } else {
                (0.0, 0.0)
            };
        }
        let theta_c = if g <= -e { PI } else { (g / e).acos() };
        let rule = gauss_legendre_64();
        let (mut force, mut stiffness) = (0.0, 0.0);
        for (t, w) in rule.iter().map(|(t, w)| (0.5 * (t + 1.0), 0.5 * w)) {
            let theta = theta_c * (1.0 - t * t);
            let jac = 2.0 * theta_c * t;
            let c = theta.cos();
            let delta = (e * c - g).max(0.0);
            force += w * jac * delta.powf(1.5) * c;
            stiffness += w * jac * 1.5 * delta.sqrt() * c * c;
        }
        let scale = self.count * self.contact_stiffness * self.balls() as f64 / PI;
        (scale * force, scale * stiffness)
    }

    /// The cage-averaged law at the displacement `q`: F̄(e) along q/e, with the radial
    /// stiffness dF̄/de and the tangential F̄/e (§5).
    pub(crate) fn averaged_force_and_stiffness(&self, q: [f64; 2]) -> ForceAndStiffness {
        let e = q[0].hypot(q[1]);
        let (f, k_r) = self.averaged_radial_force(e);
        if e <= 0.0 {
            return ([0.0; 2], isotropic(k_r));
        }
        let n = [q[0] / e, q[1] / e];
        ([f * n[0], f * n[1]], radial_tangential(k_r, f / e, n))
    }

    /// Solve F̄(e_s) = `load` (gravity alone) and take k_y = dF̄/de, k_x = F̄/e_s there (§5).
    pub fn equivalent_springs(&self, load: f64) -> Result<EquivalentSprings, SolverError> {
        let lo = self.clearance.max(0.0);
        if load <= 0.0 {
            // No load: no sag; the stiffness is that of the law where the balls first touch.
            let (_, k) = self.averaged_radial_force(lo);
            return Ok(EquivalentSprings {
                gravity_sag: 0.0,
                stiffness_x: k,
                stiffness_y: k,
            });
        }
        let mut hi = lo + (load / (self.count * self.contact_stiffness)).powf(2.0 / 3.0) + 1e-9;
        while self.averaged_radial_force(hi).0 < load {
            hi *= 2.0;
            if hi > 1.0 {
                return Err(SolverError::Static {
                    what: "gravity sag of the cage-averaged bearing law".into(),
                    detail: format!("no sag below 1 m carries {load} N"),
                });
            }
        }
        let mut conv = SimpleConvergency {
            eps: 1e-16,
            max_iter: 200,
        };
        let sag = find_root_brent(
            lo,
            hi,
            |e| self.averaged_radial_force(e).0 - load,
            &mut conv,
        )
        .map_err(|e| SolverError::Static {
            what: "gravity sag of the cage-averaged bearing law".into(),
            detail: format!("{e:?}"),
        })?;
        let (force, stiffness_y) = self.averaged_radial_force(sag);
        let stiffness_x = if sag > 0.0 { force / sag } else { stiffness_y };
        Ok(EquivalentSprings {
            gravity_sag: sag,
            stiffness_x,
            stiffness_y,
        })
    }
}

/// The linear springs equivalent to the cage-averaged law at the gravity sag (§5), all bearings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EquivalentSprings {
    /// e_s, m (a magnitude).
    pub gravity_sag: f64,
    /// k_x = F̄(e_s)/e_s (tangential), N/m.
    pub stiffness_x: f64,
    /// k_y = dF̄/de at e_s (radial), N/m.
    pub stiffness_y: f64,
}

/// The bearing calculator (§3.5, §9.3): one bearing under a radial load along ball 1 (θ0 = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StaticDeflection {
    /// Radial load F on the bearing, N.
    pub load_n: f64,
    /// Deflection δ along the load, m.
    pub deflection_m: f64,
    /// dF/dδ, N/m.
    pub stiffness_n_per_m: f64,
}

/// Deflection and stiffness of one bearing of `balls` balls (`contact_stiffness` K_n in N/m^1.5,
/// `clearance` γ0 per side in m) under the radial load `load` (N) along ball 1 (docs/model.md §3.5).
pub fn static_deflection(
    balls: u32,
    contact_stiffness: f64,
    clearance: f64,
    load: f64,
) -> Result<StaticDeflection, SolverError> {
    let one = NbbBearing::new(1, balls, contact_stiffness, clearance, 0.0, 0.0);
    let cage = [1.0, 0.0];
    let force = |d: f64| one.force_and_stiffness([d, 0.0], cage).0[0];
    let lo = clearance.max(0.0);
    let mut hi = lo + 2.0 * (load / contact_stiffness).powf(2.0 / 3.0) + 1e-12;
    while force(hi) < load {
        hi *= 2.0;
    }
    let mut conv = SimpleConvergency {
        eps: 1e-17,
        max_iter: 200,
    };
    let deflection = find_root_brent(lo, hi, |d| force(d) - load, &mut conv).map_err(|e| {
        SolverError::Static {
            what: "static bearing deflection".into(),
            detail: format!("{e:?}"),
        }
    })?;
    let stiffness = one.force_and_stiffness([deflection, 0.0], cage).1[0][0];
    Ok(StaticDeflection {
        load_n: load,
        deflection_m: deflection,
        stiffness_n_per_m: stiffness,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Zero clearance: F̄(e) = n K (N/π) e^(3/2) ∫_{-π/2}^{π/2}/2 cos^(5/2) = n K N e^(3/2) Γ(7/4)/(√π Γ(9/4)).
    #[test]
    fn averaged_law_at_zero_clearance_is_the_beta_function_closed_form() {
        let b = NbbBearing::new(2, 9, 9.3e9, 0.0, 0.0, 0.0);
        let e = 7e-6_f64;
        // ∫₀^{π/2} cos^{5/2} θ dθ = √π Γ(7/4) / (2 Γ(9/4)) (Gradshteyn 3.621.5)
        let integral = 0.718_884_140_841_355_4;
        let expect = 2.0 * 9.3e9 * 9.0 / PI * e.powf(1.5) * integral;
        let (f, k) = b.averaged_radial_force(e);
        assert!((f / expect - 1.0).abs() < 1e-10, "{f} vs {expect}");
        assert!((k / (1.5 * expect / e) - 1.0).abs() < 1e-10);
    }

    /// The predicted first contact change against the exact one: the shaft moves on the
    /// parabola q0 + v t + a t²/2 while the cage turns fast (ω_c h = 0.06 rad, so the Coriolis and
    /// centripetal terms matter), and the exact time is where some ball's approach
    /// q(t)·e_j(t) - γ0 first changes sign, found by scanning and bisection.
    #[test]
    fn predicted_contact_change_matches_the_exact_crossing() {
        let b = NbbBearing::new(2, 9, 9.3e9, 5e-6, 300.0, 0.1);
        let h = 2e-4;
        let approach = |q: [f64; 2], t: f64| -> Vec<f64> {
            b.ball_unit_vectors(b.cage_direction(t))
                .map(|[c, s]| q[0] * c + q[1] * s - b.clearance)
                .collect()
        };
        // Ball 1 sits at 0.1 rad: start just out of (or just in) its contact, off its line, so
        // that the cage's turn shifts the crossing by some 10 % of its time.
        let (e, n) = (
            [0.1_f64.cos(), 0.1_f64.sin()],
            [-0.1_f64.sin(), 0.1_f64.cos()],
        );
        let along = |r: f64, t: f64| [r * e[0] + t * n[0], r * e[1] + t * n[1]];
        let g = b.clearance;
        let motions = [
            (along(g - 2e-7, 1e-6), along(2e-3, 3e-3), along(50.0, 30.0)),
            (
                along(g + 1.5e-7, -1e-6),
                along(-1.2e-3, 1e-3),
                along(-20.0, 0.0),
            ),
            (along(g - 1e-7, 1e-6), along(1.5e-3, -2e-3), [0.0; 2]),
        ];
        let mut crossings = 0;
        for (q0, v, a) in motions {
            let at = |t: f64| {
                [
                    q0[0] + t * (v[0] + 0.5 * a[0] * t),
                    q0[1] + t * (v[1] + 0.5 * a[1] * t),
                ]
            };
            let d0 = approach(q0, 0.0);
            let changed = |t: f64| {
                approach(at(t), t)
                    .iter()
                    .zip(&d0)
                    .any(|(d, s)| (*d > 0.0) != (*s > 0.0))
            };
            let n = 2000;
            let exact = (1..=n)
                .map(|i| h * i as f64 / n as f64)
                .find(|&t| changed(t))
                .map(|hi| {
                    let (mut lo, mut hi) = (hi - h / n as f64, hi);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if changed(mid) {
                            hi = mid
                        } else {
                            lo = mid
                        }
                    }
                    hi
                });
            let predicted = b.next_contact_change(q0, v, a, b.cage_direction(0.0), h);
            match (exact, predicted) {
                (Some(e), Some((p, _))) => {
                    crossings += 1;
                    assert!((e - p).abs() < 1e-3 * h, "exact {e:e} s, predicted {p:e} s");
                }
                (None, None) => {}
                other => panic!("exact and predicted disagree on a crossing: {other:?}"),
            }
        }
        assert_eq!(crossings, 3, "each motion crosses within the step");
        // At rest away from the clearance nothing changes.
        assert_eq!(
            b.next_contact_change([0.0, -1e-6], [0.0; 2], [0.0; 2], [1.0, 0.0], h),
            None
        );
    }

    /// The first change does not depend on which ball is numbered first: of four balls, one
    /// enters contact at 2e-5 s and leaves at 8e-5 s, another enters at 5e-5 s; numbered from
    /// 0 or from a quarter turn on, the first change is at 2e-5 s.
    #[test]
    fn predicted_contact_change_does_not_depend_on_the_ball_numbering() {
        let g = 5e-6;
        let (q, v, a) = ([g - 1e-10, g - 1e-10], [6.25e-6, 2e-6], [-0.125, 0.0]);
        let first = |theta0: f64| {
            NbbBearing::new(2, 4, 9.3e9, g, 0.0, theta0)
                .next_contact_change(q, v, a, [1.0, 0.0], 1e-4)
                .map(|(tau, _)| tau)
        };
        let (from_zero, from_quarter) = (first(0.0), first(PI / 2.0));
        assert!(
            from_zero.is_some_and(|t| (t - 2e-5).abs() < 1e-9),
            "{from_zero:?}"
        );
        assert!(
            from_quarter.is_some_and(|t| (t - 2e-5).abs() < 1e-9),
            "{from_quarter:?}"
        );
    }
}

/// Loads above this (ten thousand times a 6205's static rating) are refused: the Hertz law has
/// long stopped meaning anything there, and the deflection solve would lose its bracket.
pub const MAX_CALCULATOR_LOAD_N: f64 = 1e8;

/// The bearing calculator (docs/model.md §9.3): the Hertz constant, the kinematic ratios, and
/// the static deflection and stiffness of one bearing under a radial load.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BearingReport {
    /// `bearing.designation`.
    pub designation: String,
    /// K_n in use, N/m^1.5.
    pub contact_stiffness_n_per_m1_5: f64,
    /// K_n from the geometry, N/m^1.5.
    pub hertz_constant_from_geometry_n_per_m1_5: f64,
    /// Ellipticity of the inner contact.
    pub inner_ellipticity: f64,
    /// Ellipticity of the outer contact.
    pub outer_ellipticity: f64,
    /// f_c / f_r.
    pub cage_ratio: f64,
    /// f_vc / f_r.
    pub ball_pass_ratio: f64,
    /// The fault frequencies per unit rotor frequency (§3.1): `bpfo`, `bpfi`, `bsf`, `ftf`.
    pub fault_ratios: FaultRatios,
    /// The radial load on the bearing, N.
    pub load_n: f64,
    /// Clearance per side at the reference temperature, µm.
    pub clearance_per_side_um: f64,
    /// Deflection along the load, µm.
    pub deflection_um: f64,
    /// dF/dδ there, N/m.
    pub stiffness_n_per_m: f64,
}

impl BearingReport {
    /// The report for the configuration's bearing under `load_n` (N, on one bearing; default
    /// m g / n_brg). A load outside (0, [`MAX_CALCULATOR_LOAD_N`]] is refused under the key
    /// `load_n`.
    pub fn of(config: &crate::config::Config, load_n: Option<f64>) -> Result<Self, Error> {
        let b = &config.bearing;
        let geometry = BearingGeometry::from_config(b)?;
        let load =
            load_n.unwrap_or(config.rotor.mass_kg * config.rotor.gravity_m_s2 / b.count as f64);
        if !(load.is_finite() && load > 0.0 && load <= MAX_CALCULATOR_LOAD_N) {
            return Err(match load_n {
                Some(v) if !v.is_finite() => ConfigError::NotFinite {
                    key: "load_n".into(),
                    value: v,
                },
                Some(v) => ConfigError::OutOfRange {
                    key: "load_n".into(),
                    value: v,
                    allowed: "(0, 1e8] N".into(),
                },
                None => ConfigError::Invalid {
                    key: "load_n".into(),
                    value: crate::error::number(load),
                    message: format!(
                        "the default load m g / n_brg is not positive (rotor.gravity_m_s2 = {}): \
                         give a load",
                        config.rotor.gravity_m_s2
                    ),
                },
            }
            .into());
        }
        let clearance = b.radial_clearance_um * 1e-6 / 2.0;
        let d = static_deflection(b.balls, geometry.contact_stiffness, clearance, load)?;
        Ok(BearingReport {
            designation: b.designation.clone(),
            contact_stiffness_n_per_m1_5: geometry.contact_stiffness,
            hertz_constant_from_geometry_n_per_m1_5: geometry.hertz_constant,
            inner_ellipticity: geometry.inner.ellipticity,
            outer_ellipticity: geometry.outer.ellipticity,
            cage_ratio: geometry.cage_ratio(),
            ball_pass_ratio: geometry.ball_pass_ratio(),
            fault_ratios: geometry.fault_ratios(),
            load_n: load,
            clearance_per_side_um: clearance * 1e6,
            deflection_um: d.deflection_m * 1e6,
            stiffness_n_per_m: d.stiffness_n_per_m,
        })
    }
}

/// The stiffness k_r along the unit vector `n` and k_t across it, N/m.
pub(crate) fn radial_tangential(k_r: f64, k_t: f64, n: [f64; 2]) -> [[f64; 2]; 2] {
    std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            let nn = n[a] * n[b];
            let eye = if a == b { 1.0 } else { 0.0 };
            k_r * nn + k_t * (eye - nn)
        })
    })
}

/// k times the identity, N/m.
pub(crate) fn isotropic(k: f64) -> [[f64; 2]; 2] {
    [[k, 0.0], [0.0, k]]
}
