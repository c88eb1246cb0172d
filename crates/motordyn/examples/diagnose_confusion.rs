//! The confusion table of `diagnose` on simulated records: each defect site at two sizes and
//! the healthy bearing, at the study's eight speeds, with seeded measurement noise, for a
//! factory-balanced rotor (e_u = 10 µm) and the study rig's unbalance (400 µm), judged against
//! the healthy model and by SNR alone. The records' rotor is not quite the model's.
//!
//! cargo run --release --example diagnose_confusion

use motordyn::analysis::diagnosis::{diagnose, Condition};
use motordyn::analysis::Axis;
use motordyn::config::FaultKind;
use motordyn::Config;

const SPEEDS_RPM: [f64; 8] = [597.0, 897.0, 1196.0, 1496.0, 1796.0, 2096.0, 2395.0, 2695.0];
const NOISE_UM: f64 = 0.01;
/// The records' rotor differs from the diagnosis's model: 10 % more unbalance, and 1 µm more
/// bearing play than the default 10 µm.
const MISMATCH_UNBALANCE: f64 = 1.1;
const MISMATCH_CLEARANCE_UM: f64 = 1.0;

fn config(kind: FaultKind, width_mm: f64, rpm: f64, unbalance_um: f64) -> Config {
    let mut c = Config::default();
    let set = |c: &mut Config, k: &str, v: toml::Value| c.set(k, v).unwrap();
    set(&mut c, "fault.kind", kind.name().into());
    set(&mut c, "fault.width_mm", width_mm.into());
    if kind == FaultKind::OuterRace {
        set(&mut c, "fault.position_deg", (-90.0).into());
    }
    set(&mut c, "operating.speed_rpm", rpm.into());
    set(
        &mut c,
        "rotor.unbalance_eccentricity_um",
        unbalance_um.into(),
    );
    set(&mut c, "solver.samples", 16384_i64.into());
    c
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for unbalance_um in [10.0, 400.0] {
        for with_baseline in [true, false] {
            let mut table = [[0usize; 4]; 4];
            let mut by_speed = vec![(0usize, 0usize); SPEEDS_RPM.len()];
            let mut seed = 0u64;
            for (i, &rpm) in SPEEDS_RPM.iter().enumerate() {
                let healthy = motordyn::run(&config(FaultKind::None, 0.356, rpm, unbalance_um))?;
                let op = healthy.summary.operating_point.clone();
                let cases = [
                    (FaultKind::None, 0.356),
                    (FaultKind::None, 0.356),
                    (FaultKind::OuterRace, 0.356),
                    (FaultKind::OuterRace, 0.533),
                    (FaultKind::InnerRace, 0.356),
                    (FaultKind::InnerRace, 0.533),
                    (FaultKind::Ball, 0.356),
                    (FaultKind::Ball, 0.533),
                ];
                for (kind, width) in cases {
                    let mut c = config(kind, width, rpm, unbalance_um * MISMATCH_UNBALANCE);
                    c.set("bearing.radial_clearance_um", 10.0 + MISMATCH_CLEARANCE_UM)?;
                    let r = motordyn::run(&c)?;
                    seed += 1;
                    let mut rng = fastrand::Rng::with_seed(seed);
                    let y: Vec<f64> = r
                        .record
                        .y
                        .iter()
                        .map(|v| {
                            let (u1, u2) = (rng.f64().max(1e-300), rng.f64());
                            let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
                            v + NOISE_UM * 1e-6 * g
                        })
                        .collect();
                    let baseline = with_baseline.then_some(healthy.record.y.as_slice());
                    let rate = r.record.sample_rate_hz;
                    let d = diagnose(&y, baseline, rate, Axis::Y, &op.faults, op.rotor_hz, None)
                        .ok_or("no band holds the fault frequencies")?;
                    let truth = Condition::from(kind);
                    let said = d.most_likely();
                    let index = |c: Condition| Condition::ALL.iter().position(|&a| a == c).unwrap();
                    table[index(truth)][index(said)] += 1;
                    by_speed[i].1 += 1;
                    by_speed[i].0 += usize::from(truth == said);
                }
            }
            let right: usize = (0..4).map(|i| table[i][i]).sum();
            let all: usize = table.iter().flatten().sum();
            println!(
                "e_u = {unbalance_um} µm, noise {NOISE_UM} µm, {}: {right}/{all} right ({:.0} %)",
                if with_baseline {
                    "against the healthy model"
                } else {
                    "SNR alone"
                },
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
