//! The `motordyn` command line: a thin layer over the library.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Parser, Subcommand};
use serde::Serialize;

use motordyn::bearing::{static_deflection, BearingGeometry};
use motordyn::config::{OperatingOverride, Window, DEFAULT_TOML};
use motordyn::{Case, Config, ConfigBuilder, RunResult};

#[derive(Parser)]
#[command(
    name = "motordyn",
    version,
    about = "Coupled magnetic-solid-thermal vibration of an induction motor rotor on two ball bearings",
    long_about = "Simulates the rotor of an induction motor on two deep-groove ball bearings: Hertzian ball \
contacts with clearance and ball passage, the unbalanced magnetic pull of the eccentric air gap, mass \
unbalance and gravity, and thermal expansion of the clearance and the air gap. Without --config the \
embedded default motor (2-pole, 6205 bearings) is used."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one operating point and analyse the record (summary, components, spectrum, plots).
    Run(RunArgs),
    /// Print the full default configuration, commented, every key with its unit.
    Init,
    /// The bearing calculator: Hertz constant, kinematic ratios, static deflection under a load.
    Bearing(BearingArgs),
}

#[derive(Args)]
struct ConfigArgs {
    /// TOML configuration file; missing keys take the embedded defaults.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Override one key, e.g. --set bearing.radial_clearance_um=20 (repeatable).
    #[arg(long = "set", value_name = "GROUP.KEY=VALUE")]
    set: Vec<String>,
}

impl ConfigArgs {
    fn builder(&self) -> anyhow::Result<ConfigBuilder> {
        let mut b = ConfigBuilder::new();
        if let Some(path) = &self.config {
            b = b.with_file(path)?;
        }
        for s in &self.set {
            b = b.with_set(s)?;
        }
        Ok(b)
    }
}

#[derive(Args)]
struct RunArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// Study case: coupled | ump-only | nbb-only | linear.
    #[arg(long)]
    case: Option<Case>,
    /// Rotor speed in rpm; replaces the file's speed, supply frequency and slip.
    #[arg(long, value_name = "RPM", allow_negative_numbers = true)]
    speed_rpm: Option<f64>,
    /// Supply frequency in Hz; replaces the file's speed, supply frequency and slip.
    #[arg(long = "supply-hz", value_name = "HZ", allow_negative_numbers = true)]
    supply_hz: Option<f64>,
    /// Slip (with --speed-rpm or --supply-hz, or alone over the file's speed).
    #[arg(long, allow_negative_numbers = true)]
    slip: Option<f64>,
    /// Prescribe this temperature (°C) for both the bearing balls and the rotor core.
    #[arg(
        long = "temperature-c",
        value_name = "C",
        allow_negative_numbers = true
    )]
    temperature_c: Option<f64>,
    /// Spectrum window: rectangular | hann (coherent-gain corrected).
    #[arg(long, value_parser = parse_window)]
    window: Option<Window>,
    /// Write summary.json, response.csv, spectrum.csv and SVG plots into this folder.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    json: bool,
}

fn parse_window(s: &str) -> Result<Window, String> {
    match s {
        "rectangular" => Ok(Window::Rectangular),
        "hann" => Ok(Window::Hann),
        _ => Err(format!("unknown window `{s}`; allowed: rectangular | hann")),
    }
}

#[derive(Args)]
struct BearingArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// Radial load on one bearing, N (default m g / n_brg).
    #[arg(long = "load-n", value_name = "N", allow_negative_numbers = true)]
    load_n: Option<f64>,
    /// Print the result as JSON on stdout.
    #[arg(long)]
    json: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Run(args) => run(args),
        Command::Init => {
            print!("{DEFAULT_TOML}");
            Ok(())
        }
        Command::Bearing(args) => bearing(args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run(args: RunArgs) -> anyhow::Result<()> {
    let mut builder = args.config.builder()?.with_operating(&OperatingOverride {
        speed_rpm: args.speed_rpm,
        supply_frequency_hz: args.supply_hz,
        slip: args.slip,
    });
    if let Some(t) = args.temperature_c {
        builder = builder.with_temperature(t);
    }
    if let Some(c) = args.case {
        builder = builder.with_case(c);
    }
    if let Some(w) = args.window {
        builder = builder.with_set(&format!(
            "analysis.window={}",
            if w == Window::Hann {
                "\"hann\""
            } else {
                "\"rectangular\""
            }
        ))?;
    }
    let config = builder.build()?;
    let started = std::time::Instant::now();
    let result = motordyn::run(&config)?;
    let wall = started.elapsed().as_secs_f64();
    if let Some(dir) = &args.out {
        let files = motordyn::output::write_run(dir, &result)
            .with_context(|| format!("writing {}", dir.display()))?;
        if !args.json {
            for f in files {
                eprintln!("wrote {}", f.display());
            }
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&result.summary)?);
    } else {
        print_summary(&result, wall);
    }
    Ok(())
}

fn print_summary(result: &RunResult, wall_s: f64) {
    let s = &result.summary;
    let op = &s.operating_point;
    let th = &s.thermal;
    println!("motordyn run — {} case", s.case);
    println!(
        "  operating point  {:.1} rpm (f_r = {:.4} Hz), supply {:.4} Hz, slip {:.4} %, f_c = {:.3} Hz, f_vc = {:.3} Hz",
        op.speed_rpm,
        op.rotor_hz,
        op.supply_hz,
        op.slip * 100.0,
        op.cage_hz,
        op.ball_pass_hz
    );
    print!(
        "  thermal ({:?})  bearing {:.2} °C, core {:.2} °C, clearance {:.3} µm per side, air gap {:.4} mm",
        th.mode, th.bearing_temperature_c, th.core_temperature_c, th.clearance_per_side_um, th.air_gap_mm
    );
    if let Some(h) = th.bearing_heat_w {
        print!(", bearing heat {h:.3} W");
    }
    println!();
    println!(
        "  bearing          K_n = {:.4e} N/m^1.5, k_x = {:.4e}, k_y = {:.4e} N/m, gravity sag {:.3} µm",
        s.bearing.contact_stiffness_n_per_m1_5,
        s.bearing.stiffness_x_n_per_m,
        s.bearing.stiffness_y_n_per_m,
        s.bearing.gravity_sag_um
    );
    println!(
        "  UMP              k_m = {:.4e} N/m ({}), static position x = {:.4} µm, y = {:.4} µm",
        s.ump.stiffness_n_per_m,
        if s.ump.active {
            "active"
        } else {
            "inactive in this case"
        },
        s.static_position.x_um,
        s.static_position.y_um
    );
    println!("  components (µm)  name       f (Hz)        y         x");
    for c in &s.components {
        let fmt = |v: Option<f64>| v.map_or("      —".to_string(), |a| format!("{a:9.4}"));
        let note = c
            .merged_into
            .map(|m| format!("  (merged into {m})"))
            .unwrap_or_default();
        println!(
            "                   {:<8} {:>9.4} {} {}{}",
            c.name,
            c.hz,
            fmt(c.y_um),
            fmt(c.x_um),
            note
        );
    }
    println!(
        "  response         y: mean {:.4} µm, peak-to-peak {:.4} µm, max |y| {:.4} µm; x: peak-to-peak {:.4} µm",
        s.response.y_mean_um, s.response.y_pp_um, s.response.y_max_abs_um, s.response.x_pp_um
    );
    println!(
        "  forces           max |F_by| {:.3} N, max |F_uy| {:.3} N",
        s.forces.bearing_y_max_n, s.forces.ump_y_max_n
    );
    println!(
        "  solver           Δt = {:.4e} s, {} steps, Newton iterations mean {:.3} max {}, worst residual {:.3e} N",
        s.solver.time_step_s, s.solver.steps, s.solver.newton_iterations_mean, s.solver.newton_iterations_max, s.solver.worst_residual_n
    );
    println!("  wall time        {wall_s:.3} s");
}

#[derive(Serialize)]
struct BearingReport {
    designation: String,
    contact_stiffness_n_per_m1_5: f64,
    hertz_constant_from_geometry_n_per_m1_5: f64,
    inner_ellipticity: f64,
    outer_ellipticity: f64,
    cage_ratio: f64,
    ball_pass_ratio: f64,
    load_n: f64,
    clearance_per_side_um: f64,
    deflection_um: f64,
    stiffness_n_per_m: f64,
}

fn bearing(args: BearingArgs) -> anyhow::Result<()> {
    let config: Config = args.config.builder()?.build()?;
    let b = &config.bearing;
    let geometry = BearingGeometry::from_config(b)?;
    let load = args
        .load_n
        .unwrap_or(config.rotor.mass_kg * config.rotor.gravity_m_s2 / b.count as f64);
    if !(load.is_finite() && load > 0.0) {
        match args.load_n {
            Some(_) => anyhow::bail!("--load-n = {load} must be a positive finite load in N"),
            None => anyhow::bail!(
                "the default load m g / n_brg is {load} N (rotor.gravity_m_s2 = {}): give --load-n",
                config.rotor.gravity_m_s2
            ),
        }
    }
    let clearance = b.radial_clearance_um * 1e-6 / 2.0;
    let d = static_deflection(b.balls, geometry.contact_stiffness, clearance, load)?;
    let report = BearingReport {
        designation: b.designation.clone(),
        contact_stiffness_n_per_m1_5: geometry.contact_stiffness,
        hertz_constant_from_geometry_n_per_m1_5: geometry.hertz_constant,
        inner_ellipticity: geometry.inner.ellipticity,
        outer_ellipticity: geometry.outer.ellipticity,
        cage_ratio: geometry.cage_ratio(),
        ball_pass_ratio: geometry.ball_pass_ratio(),
        load_n: load,
        clearance_per_side_um: clearance * 1e6,
        deflection_um: d.deflection_m * 1e6,
        stiffness_n_per_m: d.stiffness_n_per_m,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!("bearing {} ({} balls)", report.designation, b.balls);
        println!(
            "  contact stiffness K_n   {:.4e} N/m^1.5 (from geometry {:.4e})",
            report.contact_stiffness_n_per_m1_5, report.hertz_constant_from_geometry_n_per_m1_5
        );
        println!(
            "  ellipticity inner/outer {:.4} / {:.4}",
            report.inner_ellipticity, report.outer_ellipticity
        );
        println!("  cage ratio f_c/f_r      {:.6}", report.cage_ratio);
        println!("  ball-pass ratio f_vc/f_r {:.6}", report.ball_pass_ratio);
        println!(
            "  under {:.3} N on one bearing (clearance {:.3} µm per side, one ball on the load line):",
            report.load_n, report.clearance_per_side_um
        );
        println!("  deflection              {:.4} µm", report.deflection_um);
        println!(
            "  stiffness dF/dδ         {:.4e} N/m",
            report.stiffness_n_per_m
        );
    }
    Ok(())
}
