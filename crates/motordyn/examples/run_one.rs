//! One operating point of the embedded default motor, changed through the typed builder: the
//! summary's headline figures, then every output file written into a folder.
//!
//! `cargo run --release --example run_one [OUT_DIR]`

use motordyn::config::Case;
use motordyn::{ConfigBuilder, Error};

fn main() -> Result<(), Error> {
    let out = std::env::args().nth(1);
    let config = ConfigBuilder::new()
        .with_case(Case::Coupled)
        .with_set("operating.speed_rpm=2096")?
        .build()?;
    let result = motordyn::run(&config)?;
    let s = &result.summary;
    println!(
        "{} rpm, {}: y peak-to-peak {:.3} µm, max |y| {:.3} µm",
        s.operating_point.speed_rpm, s.case, s.response.y_pp_um, s.response.y_max_abs_um
    );
    for name in ["fr", "2fs", "fvc"] {
        if let Some(c) = s.component(name) {
            println!("  {name:>4} at {:8.3} Hz: y {:?} µm", c.hz, c.y_um);
        }
    }
    println!(
        "solver {}: {} steps, {} rejected, {} force evaluations",
        s.solver.method, s.solver.steps, s.solver.rejected_steps, s.solver.force_evaluations
    );
    if let Some(dir) = out {
        for path in motordyn::output::write_run(std::path::Path::new(&dir), &result)? {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}
