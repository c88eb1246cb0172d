//! A time-varying operating point (docs/model.md §11.1): the inverter's supply frequency as a
//! piecewise-linear function of time, the slip rule of §1 at a constant slip, and the phases of the
//! shaft, the cage and the pull's pulsation integrated exactly from it, never as ω(t)·t.

use serde::Serialize;
use std::f64::consts::TAU;

use crate::error::ConfigError;

/// f_s(t), Hz: linear between the points `(times_s[i], supply_hz[i])`, held at its first value
/// before the first time and at its last value after the last.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SupplyProfile {
    /// Strictly increasing times, s; the first is 0.
    pub times_s: Vec<f64>,
    /// Supply frequencies at those times, Hz.
    pub supply_hz: Vec<f64>,
    /// ∫₀^{t_i} f_s dt at each point, cycles: the exact integral up to each breakpoint.
    cycles: Vec<f64>,
}

/// The allowed supply frequencies of a profile, Hz (those of `operating.supply_frequency_hz`).
pub const SUPPLY_RANGE_HZ: (f64, f64) = (0.0, 5000.0);

impl SupplyProfile {
    /// The profile through the given points, or an error naming `key` and what is wrong: at
    /// least two points, times from 0 strictly increasing and finite, frequencies in
    /// (0, 5000] Hz.
    pub fn table(times_s: Vec<f64>, supply_hz: Vec<f64>, key: &str) -> Result<Self, ConfigError> {
        let bad = |message: String| ConfigError::Inconsistent {
            keys: key.into(),
            message,
        };
        if times_s.len() != supply_hz.len() {
            return Err(bad(format!(
                "times_s has {} values and supply_hz has {}: give one frequency per time",
                times_s.len(),
                supply_hz.len()
            )));
        }
        if times_s.len() < 2 {
            return Err(bad(format!(
                "a profile needs at least two points; {} given",
                times_s.len()
            )));
        }
        if times_s[0] != 0.0 {
            return Err(bad(format!(
                "the first time must be 0 s (the start of the record); it is {}",
                times_s[0]
            )));
        }
        for (i, w) in times_s.windows(2).enumerate() {
            if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) || !w[1].is_finite() {
                return Err(bad(format!(
                    "times_s must increase strictly: times_s[{}] = {} follows {}",
                    i + 1,
                    w[1],
                    w[0]
                )));
            }
        }
        if let Some((i, f)) = supply_hz
            .iter()
            .enumerate()
            .find(|(_, f)| !(**f > SUPPLY_RANGE_HZ.0 && **f <= SUPPLY_RANGE_HZ.1))
        {
            return Err(ConfigError::OutOfRange {
                key: format!("{key}: supply_hz[{i}]"),
                value: *f,
                allowed: "(0, 5000] Hz".into(),
            });
        }
        let mut cycles = vec![0.0; times_s.len()];
        for i in 1..times_s.len() {
            let dt = times_s[i] - times_s[i - 1];
            cycles[i] = cycles[i - 1] + 0.5 * (supply_hz[i] + supply_hz[i - 1]) * dt;
        }
        Ok(SupplyProfile {
            times_s,
            supply_hz,
            cycles,
        })
    }

    /// A linear ramp from `from_hz` to `to_hz` over `duration_s`.
    pub fn ramp(from_hz: f64, to_hz: f64, duration_s: f64, key: &str) -> Result<Self, ConfigError> {
        for (name, f) in [("from_hz", from_hz), ("to_hz", to_hz)] {
            if !(f > SUPPLY_RANGE_HZ.0 && f <= SUPPLY_RANGE_HZ.1) {
                return Err(ConfigError::OutOfRange {
                    key: format!("{key}: --{} (transient.{name})", name.replace('_', "-")),
                    value: f,
                    allowed: "(0, 5000] Hz".into(),
                });
            }
        }
        if !(duration_s > 0.0 && duration_s.is_finite()) {
            return Err(ConfigError::OutOfRange {
                key: format!("{key}: duration_s"),
                value: duration_s,
                allowed: "(0, ∞) s".into(),
            });
        }
        Self::table(vec![0.0, duration_s], vec![from_hz, to_hz], key)
    }

    /// A constant frequency over `duration_s`.
    pub fn constant(supply_hz: f64, duration_s: f64, key: &str) -> Result<Self, ConfigError> {
        Self::ramp(supply_hz, supply_hz, duration_s, key)
    }

    /// The profile's end, s.
    pub fn duration_s(&self) -> f64 {
        *self.times_s.last().expect("at least two points")
    }

    /// The piece holding `t`: the index i with t_i ≤ t < t_{i+1}, clamped to the ends.
    fn piece(&self, t: f64) -> usize {
        let n = self.times_s.len();
        self.times_s.partition_point(|&ti| ti <= t).clamp(1, n - 1) - 1
    }

    /// f_s(t) and its rate df_s/dt (Hz, Hz/s); the rate is 0 outside the profile.
    pub fn frequency(&self, t: f64) -> (f64, f64) {
        let last = self.times_s.len() - 1;
        if t <= 0.0 {
            return (self.supply_hz[0], 0.0);
        }
        if t >= self.times_s[last] {
            return (self.supply_hz[last], 0.0);
        }
        let i = self.piece(t);
        let slope =
            (self.supply_hz[i + 1] - self.supply_hz[i]) / (self.times_s[i + 1] - self.times_s[i]);
        (self.supply_hz[i] + slope * (t - self.times_s[i]), slope)
    }

    /// Φ(t) = ∫₀ᵗ f_s dt, cycles, in closed form on each piece (negative before 0).
    pub fn cycles(&self, t: f64) -> f64 {
        let last = self.times_s.len() - 1;
        if t <= 0.0 {
            return self.supply_hz[0] * t;
        }
        if t >= self.times_s[last] {
            return self.cycles[last] + self.supply_hz[last] * (t - self.times_s[last]);
        }
        let i = self.piece(t);
        let (f, _) = self.frequency(t);
        self.cycles[i] + 0.5 * (self.supply_hz[i] + f) * (t - self.times_s[i])
    }

    /// Φ(t0 + dt) - Φ(t0), cycles, without the cancellation of two large phases: f(t0) dt +
    /// ḟ dt²/2 when no breakpoint lies between, else the difference of the closed forms.
    #[inline]
    pub fn cycles_between(&self, t0: f64, dt: f64) -> f64 {
        let (f, slope) = self.frequency(t0);
        let t1 = t0 + dt;
        // The end of the linear region holding t0: 0 before the profile, the next breakpoint
        // inside it, none after it.
        let last = self.times_s.len() - 1;
        let region_end = if t0 < 0.0 {
            0.0
        } else if t0 >= self.times_s[last] {
            f64::INFINITY
        } else {
            self.times_s[self.piece(t0) + 1]
        };
        let crosses = t1 > region_end;
        if crosses {
            self.cycles(t1) - self.cycles(t0)
        } else {
            f * dt + 0.5 * slope * dt * dt
        }
    }
}

/// The speed schedule of a transient: the supply profile, the constant slip and the pole pairs
/// (f_r = f_s (1 - s)/p, §1), and the cage's share of the shaft speed (§3.1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedSchedule {
    /// f_s(t).
    pub profile: SupplyProfile,
    /// Slip s, held through the transient.
    pub slip: f64,
    /// Pole pairs p.
    pub pole_pairs: u32,
    /// ω_c/ω_r = (1 - D_b0 cos α/d_m)/2.
    pub cage_ratio: f64,
}

/// The angles and rates of one instant, rad and rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phases {
    /// θ_r = 2π (1 - s)/p ∫ f_s dt.
    pub shaft: f64,
    /// ω_r.
    pub shaft_speed: f64,
    /// dω_r/dt, rad/s².
    pub shaft_acceleration: f64,
    /// θ_c = (ω_c/ω_r) θ_r.
    pub cage: f64,
    /// θ_s = 2π ∫ f_s dt: the pull pulsates as e^{2iθ_s} (§4).
    pub supply: f64,
}

impl SpeedSchedule {
    /// f_r/f_s = (1 - s)/p.
    pub fn rotor_per_supply(&self) -> f64 {
        (1.0 - self.slip) / self.pole_pairs as f64
    }

    /// The rotor speed at `t`, rpm.
    pub fn speed_rpm(&self, t: f64) -> f64 {
        60.0 * self.profile.frequency(t).0 * self.rotor_per_supply()
    }

    /// The phases and rates at `t`.
    pub fn phases(&self, t: f64) -> Phases {
        let (f, slope) = self.profile.frequency(t);
        let supply = TAU * self.profile.cycles(t);
        let k = self.rotor_per_supply();
        Phases {
            shaft: k * supply,
            shaft_speed: TAU * k * f,
            shaft_acceleration: TAU * k * slope,
            cage: self.cage_ratio * k * supply,
            supply,
        }
    }

    /// The shaft angle θ_r(t), rad.
    pub fn shaft_angle(&self, t: f64) -> f64 {
        TAU * self.rotor_per_supply() * self.profile.cycles(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form integral against the trapezoidal sum of f over a fine grid, which is
    /// exact for a piecewise-linear f whose breakpoints lie on the grid.
    #[test]
    fn cycles_are_the_exact_integral_of_the_table() {
        let p = SupplyProfile::table(vec![0.0, 2.0, 5.0], vec![10.0, 30.0, 20.0], "t").unwrap();
        // A grid through both breakpoints (2 s, 5 s).
        let n = 70_000;
        let dt = 7.0 / n as f64;
        let mut sum = 0.0;
        for i in 0..n {
            let (a, b) = (i as f64 * dt, (i + 1) as f64 * dt);
            sum += 0.5 * (p.frequency(a).0 + p.frequency(b).0) * dt;
            let rel = (p.cycles(b) - sum).abs() / sum;
            assert!(rel < 1e-12, "t = {b}: {} vs {sum}", p.cycles(b));
        }
        // Hand value: 40 + 75 + 2 · 20 cycles.
        assert!((p.cycles(7.0) - 155.0).abs() < 1e-12);
        for (t0, dt) in [
            (1.9, 0.2),
            (0.5, 0.01),
            (4.99, 0.02),
            (-0.1, 0.3),
            (6.0, 1.0),
        ] {
            let exact = p.cycles(t0 + dt) - p.cycles(t0);
            assert!(
                (p.cycles_between(t0, dt) - exact).abs() < 1e-12,
                "{t0} {dt}"
            );
        }
    }

    #[test]
    fn bad_tables_are_refused_by_name() {
        for (t, f) in [
            (vec![0.0], vec![10.0]),
            (vec![0.0, 1.0], vec![10.0]),
            (vec![1.0, 2.0], vec![10.0, 20.0]),
            (vec![0.0, 0.0], vec![10.0, 20.0]),
            (vec![0.0, f64::NAN], vec![10.0, 20.0]),
            (vec![0.0, 1.0], vec![10.0, -1.0]),
            (vec![0.0, 1.0], vec![10.0, 6000.0]),
        ] {
            let e = SupplyProfile::table(t, f, "transient").unwrap_err();
            assert!(e.to_string().contains("transient"), "{e}");
        }
    }
}
