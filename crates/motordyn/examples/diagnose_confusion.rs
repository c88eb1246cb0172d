//! The confusion tables of `diagnose` on a held-out set of simulated records (docs/model.md
//! §7.7): the healthy bearing and each defect site at the study's eight speeds, for a
//! factory-balanced rotor (e_u = 10 µm) and the study rig's unbalance (400 µm), judged on the
//! force on the bearing at 12 kHz and, for comparison, on the shaft's displacement at 2049 Hz.
//! The set is the one the accuracy test judges (`tests/support/held_out.rs`).
//!
//! cargo run --release --example diagnose_confusion

#[path = "../tests/support/held_out.rs"]
mod held_out;

use held_out::{confusion, DISPLACEMENT_2049_HZ, FORCE_12_KHZ, SPEEDS_RPM};
use motordyn::analysis::diagnosis::Condition;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for channel in [FORCE_12_KHZ, DISPLACEMENT_2049_HZ] {
        for unbalance_um in [10.0, 400.0] {
            let c = confusion(channel, unbalance_um)?;
            let (right, all) = c.right();
            println!(
                "{}, e_u = {unbalance_um} µm, against the healthy model: {right}/{all} right \
                 ({:.0} %)",
                channel.name,
                100.0 * right as f64 / all as f64
            );
            println!("  true \\ said  healthy outer_race inner_race  ball");
            for (i, row) in c.table.iter().enumerate() {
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
                .zip(&c.by_speed)
                .map(|(s, (r, n))| format!("{s:.0}: {r}/{n}"))
                .collect();
            println!("  by speed (rpm): {}", speeds.join(", "));
        }
    }
    Ok(())
}
