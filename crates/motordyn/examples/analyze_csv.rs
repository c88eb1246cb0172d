//! Analyse a measured record as a simulated one is analysed: load a CSV (t_s, y_um and
//! optionally x_um, with an optional sidecar FILE.toml giving `speed_rpm`), find the running
//! speed, and read the named lines with their noise floor. Without an argument it first writes a
//! record of the default motor to analyse.
//!
//! `cargo run --release --example analyze_csv [RECORD.csv]`

use motordyn::measured::compare::analyze;
use motordyn::measured::{load, Sidecar};
use motordyn::{Config, ConfigBuilder, Error};

fn main() -> Result<(), Error> {
    let temporary = tempfile::tempdir().map_err(|e| Error::output(&std::env::temp_dir(), e))?;
    let path = match std::env::args().nth(1) {
        Some(p) => p.into(),
        None => {
            let config = ConfigBuilder::new()
                .with_set("solver.samples=8192")?
                .build()?;
            let result = motordyn::run(&config)?;
            let written = motordyn::output::write_run(temporary.path(), &result)?;
            written
                .into_iter()
                .find(|p| p.ends_with("response.csv"))
                .expect("write_run writes response.csv")
        }
    };
    // The default motor's speed, unless a sidecar says otherwise.
    let flags = Sidecar {
        speed_rpm: Some(1196.0),
        ..Sidecar::default()
    };
    let record = load(&path, &flags)?;
    let a = analyze(&record, &Config::default(), None)?;
    println!(
        "{}: {} samples at {} Hz, running speed {:.3} rpm, noise floor {:.5} µm",
        path.display(),
        a.samples,
        a.sample_rate_hz,
        a.speed_rpm,
        a.noise_floor_um
    );
    for (c, _) in a.components_with_floors().filter(|(_, f)| f.above_noise) {
        println!(
            "  {:>10} at {:8.3} Hz: {} {:.4} µm",
            c.name,
            c.hz,
            a.axis,
            c.amplitude_um(a.axis).unwrap_or(0.0)
        );
    }
    Ok(())
}
