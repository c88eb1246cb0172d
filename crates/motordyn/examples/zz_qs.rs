use motordyn::transient::{simulate, TransientSpec};
fn main() {
    let config = motordyn::Config::default();
    let r: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let mut spec = TransientSpec::runup(10.0, 45.0, 600.0, false).unwrap();
    spec.revolutions_per_block = Some(r);
    let t = std::time::Instant::now();
    let res = simulate(&config, &spec, &mut |_| Ok(())).unwrap();
    eprintln!("{:?}", t.elapsed());
    for fs in [15.0, 20.0, 25.0, 30.0, 35.0, 40.0] {
        let mut c = config.clone();
        c.set_operating(motordyn::config::OperatingSpec::Supply {
            supply_frequency_hz: fs,
            slip: Some(0.0033),
        })
        .unwrap();
        let steady = motordyn::run(&c).unwrap();
        let fr = steady.component("fr").unwrap();
        let rpm = fs * 0.9967 * 60.0;
        let rows = &res.orders.rows;
        let i = rows.iter().position(|r| r.speed_rpm > rpm).unwrap();
        let (a, b) = (&rows[i - 1], &rows[i]);
        let w = (rpm - a.speed_rpm) / (b.speed_rpm - a.speed_rpm);
        let amp = |ax: usize| {
            1e6 * ((1.0 - w) * a.values[0][ax].amplitude + w * b.values[0][ax].amplitude)
        };
        println!(
            "{fs} steady x {:.4} y {:.4}  ramp x {:.4} y {:.4}  err {:.3}% {:.3}%",
            fr.x_um.unwrap(),
            fr.y_um.unwrap(),
            amp(0),
            amp(1),
            100.0 * (amp(0) / fr.x_um.unwrap() - 1.0),
            100.0 * (amp(1) / fr.y_um.unwrap() - 1.0)
        );
    }
}
