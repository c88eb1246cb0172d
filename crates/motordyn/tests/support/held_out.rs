//! A held-out set of simulated records for judging `diagnose` (docs/model.md §7.7), shared by
//! the test of its accuracy and the example that prints its confusion tables. Nothing here was
//! used to choose the diagnosis's thresholds: the widths, defect positions, noise and the
//! records' departures from the judging model are drawn afresh, from their own seed.

// The test uses one channel, the example both and their names.
#![allow(dead_code)]

use motordyn::analysis::diagnosis::{diagnose, Condition};
use motordyn::analysis::Axis;
use motordyn::config::FaultKind;
use motordyn::Config;

/// The study's eight speeds, rpm.
pub const SPEEDS_RPM: [f64; 8] = [597.0, 897.0, 1196.0, 1496.0, 1796.0, 2096.0, 2395.0, 2695.0];
/// Records of each condition at each speed.
const PER_CONDITION: usize = 2;
/// The seed of the set's draws: not one that chose the thresholds.
const SEED: u64 = 0x5eed_2026_1217;

/// How a record is measured.
#[derive(Clone, Copy)]
pub struct Channel {
    pub name: &'static str,
    force: bool,
    sample_rate_hz: f64,
    /// Gaussian measurement noise, in the signal's SI unit: 0.01 µm, or 0.27 N (0.01 µm
    /// through the bearing's 2.7e7 N/m).
    noise: f64,
}

/// The force on the bearing (the housing's signal) at 12 kHz, the rate of the CWRU drive-end
/// records.
pub const FORCE_12_KHZ: Channel = Channel {
    name: "force on the bearing, 12 kHz",
    force: true,
    sample_rate_hz: 12_000.0,
    noise: 0.27,
};

/// The shaft's displacement at the default 2049 Hz.
pub const DISPLACEMENT_2049_HZ: Channel = Channel {
    name: "shaft displacement, 2049 Hz",
    force: false,
    sample_rate_hz: 2049.0,
    noise: 0.01e-6,
};

/// What `diagnose` said of the set.
pub struct Confusion {
    /// Records by true condition (rows) and verdict (columns), in [`Condition::ALL`]'s order.
    pub table: [[usize; 4]; 4],
    /// Records right and all, per speed of [`SPEEDS_RPM`].
    pub by_speed: Vec<(usize, usize)>,
}

impl Confusion {
    /// Records right, and all.
    pub fn right(&self) -> (usize, usize) {
        let right = (0..4).map(|i| self.table[i][i]).sum();
        (right, self.table.iter().flatten().sum())
    }
}

fn config(rpm: f64, unbalance_um: f64, channel: Channel) -> Config {
    let mut c = Config::default();
    let set = |c: &mut Config, k: &str, v: toml::Value| c.set(k, v).expect("a valid key");
    set(&mut c, "operating.speed_rpm", rpm.into());
    set(
        &mut c,
        "rotor.unbalance_eccentricity_um",
        unbalance_um.into(),
    );
    set(&mut c, "solver.samples", 16384_i64.into());
    set(
        &mut c,
        "solver.sample_rate_hz",
        channel.sample_rate_hz.into(),
    );
    c
}

fn signal(r: &motordyn::RunResult, channel: Channel) -> &[f64] {
    if channel.force {
        &r.record.bearing_y
    } else {
        &r.record.y
    }
}

/// Diagnose the set against the healthy model of a rotor with `unbalance_um`: at each of the
/// study's speeds, two records of each condition, widths uniform in 0.178-0.533 mm (the CWRU
/// sizes), an outer-race defect within ±30° of the bottom of the load zone and the others at
/// any angle, the records' rotor ±10 % off the model in unbalance and ±1 µm in play, with
/// Gaussian noise.
pub fn confusion(
    channel: Channel,
    unbalance_um: f64,
) -> Result<Confusion, Box<dyn std::error::Error>> {
    let mut rng = fastrand::Rng::with_seed(SEED);
    let mut table = [[0usize; 4]; 4];
    let mut by_speed = vec![(0usize, 0usize); SPEEDS_RPM.len()];
    for (i, &rpm) in SPEEDS_RPM.iter().enumerate() {
        let model = config(rpm, unbalance_um, channel);
        let healthy = motordyn::run(&model)?;
        let op = healthy.summary.operating_point.clone();
        for kind in FaultKind::ALL {
            for _ in 0..PER_CONDITION {
                let mut c = model.clone();
                c.set(
                    "rotor.unbalance_eccentricity_um",
                    unbalance_um * (0.9 + 0.2 * rng.f64()),
                )?;
                c.set("bearing.radial_clearance_um", 9.0 + 2.0 * rng.f64())?;
                c.set("fault.kind", kind.name())?;
                c.set("fault.width_mm", 0.178 + (0.533 - 0.178) * rng.f64())?;
                let position = if kind == FaultKind::OuterRace {
                    -90.0 + 60.0 * (rng.f64() - 0.5)
                } else {
                    360.0 * rng.f64()
                };
                c.set("fault.position_deg", position)?;
                let r = motordyn::run(&c)?;
                let noisy: Vec<f64> = signal(&r, channel)
                    .iter()
                    .map(|v| {
                        let (u1, u2) = (rng.f64().max(1e-300), rng.f64());
                        let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
                        v + channel.noise * g
                    })
                    .collect();
                let d = diagnose(
                    &noisy,
                    Some(signal(&healthy, channel)),
                    channel.sample_rate_hz,
                    Axis::Y,
                    &op.faults,
                    op.rotor_hz,
                    None,
                )
                .ok_or("no band holds the fault frequencies")?;
                let index = |c: Condition| Condition::ALL.iter().position(|&a| a == c).unwrap();
                let (truth, said) = (Condition::from(kind), d.most_likely());
                table[index(truth)][index(said)] += 1;
                by_speed[i].1 += 1;
                by_speed[i].0 += usize::from(truth == said);
            }
        }
    }
    Ok(Confusion { table, by_speed })
}
