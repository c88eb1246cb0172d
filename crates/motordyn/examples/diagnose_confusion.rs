//! The confusion table of `diagnose` on a held-out set of simulated records: the healthy
//! bearing and each defect site, at the study's eight speeds, for a factory-balanced rotor
//! (e_u = 10 µm) and the study rig's unbalance (400 µm). Nothing here was used to choose the
//! diagnosis's thresholds: the widths, defect positions, noise and the records' departures from
//! the judging model are drawn afresh, from their own seed.
//!
//! Each record is judged on the force on the bearing (the housing's signal, as an
//! accelerometer on it reads it) at 12 kHz, the rate of the CWRU drive-end records, and, for
//! comparison, on the shaft displacement at the default 2049 Hz.
//!
//! cargo run --release --example diagnose_confusion

use motordyn::analysis::diagnosis::{diagnose, Condition};
use motordyn::analysis::Axis;
use motordyn::config::FaultKind;
use motordyn::Config;

const SPEEDS_RPM: [f64; 8] = [597.0, 897.0, 1196.0, 1496.0, 1796.0, 2096.0, 2395.0, 2695.0];
/// Records of each condition at each speed.
const PER_CONDITION: usize = 2;
/// The seed of the set's draws: not one that chose the thresholds.
const SEED: u64 = 0x5eed_2026_1217;

/// How a record is measured.
#[derive(Clone, Copy)]
struct Channel {
    name: &'static str,
    force: bool,
    sample_rate_hz: f64,
    /// Gaussian measurement noise, in the signal's SI unit: 0.01 µm, or 0.27 N (0.01 µm through
    /// the bearing's 2.7e7 N/m).
    noise: f64,
}

const CHANNELS: [Channel; 2] = [
    Channel {
        name: "force on the bearing, 12 kHz",
        force: true,
        sample_rate_hz: 12_000.0,
        noise: 0.27,
    },
    Channel {
        name: "shaft displacement, 2049 Hz",
        force: false,
        sample_rate_hz: 2049.0,
        noise: 0.01e-6,
    },
];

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

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let conditions = [
        FaultKind::None,
        FaultKind::OuterRace,
        FaultKind::InnerRace,
        FaultKind::Ball,
    ];
    for channel in CHANNELS {
        for unbalance_um in [10.0, 400.0] {
            let mut rng = fastrand::Rng::with_seed(SEED);
            let mut table = [[0usize; 4]; 4];
            let mut by_speed = vec![(0usize, 0usize); SPEEDS_RPM.len()];
            for (i, &rpm) in SPEEDS_RPM.iter().enumerate() {
                let model = config(rpm, unbalance_um, channel);
                let healthy = motordyn::run(&model)?;
                let op = healthy.summary.operating_point.clone();
                for &kind in conditions.iter() {
                    for _ in 0..PER_CONDITION {
                        let mut c = model.clone();
                        // The rotor is not quite the model's: ±10 % unbalance, ±1 µm play.
                        let unbalance = unbalance_um * (0.9 + 0.2 * rng.f64());
                        c.set("rotor.unbalance_eccentricity_um", unbalance)?;
                        c.set("bearing.radial_clearance_um", 9.0 + 2.0 * rng.f64())?;
                        c.set("fault.kind", kind.name())?;
                        // Between the CWRU sizes 0.178 and 0.533 mm.
                        c.set("fault.width_mm", 0.178 + (0.533 - 0.178) * rng.f64())?;
                        // An outer-race defect in the load zone, within ±30° of the bottom;
                        // the others anywhere.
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
                                let g =
                                    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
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
                        let index =
                            |c: Condition| Condition::ALL.iter().position(|&a| a == c).unwrap();
                        let truth = Condition::from(kind);
                        table[index(truth)][index(d.most_likely())] += 1;
                        by_speed[i].1 += 1;
                        by_speed[i].0 += usize::from(truth == d.most_likely());
                    }
                }
            }
            let right: usize = (0..4).map(|i| table[i][i]).sum();
            let all: usize = table.iter().flatten().sum();
            println!(
                "{}, e_u = {unbalance_um} µm, against the healthy model: {right}/{all} right \
                 ({:.0} %)",
                channel.name,
                100.0 * right as f64 / all as f64
            );
            println!("  true \\ said  healthy outer_race inner_race  ball");
            for (i, row) in table.iter().enumerate() {
                println!(
                    "  {:<11} {:>7} {:>10} {:>10} {:>5}",
                    Condition::ALL[i].name(),
                    row[0],
                    row[1],
                    row[2],
                    row[3]
                );
            }
            let speeds: Vec<String> = SPEEDS_RPM
                .iter()
                .zip(&by_speed)
                .map(|(s, (r, n))| format!("{s:.0}: {r}/{n}"))
                .collect();
            println!("  by speed (rpm): {}", speeds.join(", "));
        }
    }
    Ok(())
}
