//! The `linear` case against the exact steady state of the Jeffcott rotor,
//! X = m e ω² / |k - mω² + icω|, amplitude and phase, at three speeds (one near resonance): the
//! reference cases of `reference::linear_jeffcott_cases`.

use motordyn::reference::{linear_jeffcott_cases, Expected};

#[test]
fn linear_case_matches_the_closed_form_steady_state() {
    let cases = linear_jeffcott_cases();
    assert_eq!(cases.len(), 3);
    for case in cases {
        let Expected::SteadyUnbalance { x_m, y_m, sag_m } = case.expected else {
            panic!("{}: not a steady-unbalance case", case.name);
        };
        let result = motordyn::run(&case.config).unwrap();
        let fr = result
            .analysis
            .fit
            .components
            .iter()
            .find(|c| c.name == "fr")
            .unwrap();
        let p = fr.phasors.as_ref().unwrap();
        for (got, want, axis) in [(p[0], x_m, "x"), (p[1], y_m, "y")] {
            let amp_err = got.norm() / want.norm() - 1.0;
            let phase_err = (got / want).arg();
            println!(
                "{} {axis}: |X| {:.6} µm, amplitude error {amp_err:.2e}, phase error {phase_err:.2e} rad",
                case.name,
                want.norm() * 1e6
            );
            assert!(
                amp_err.abs() < 1e-3,
                "{} {axis}: amplitude {} vs {} µm",
                case.name,
                got.norm() * 1e6,
                want.norm() * 1e6
            );
            assert!(
                phase_err.abs() < 1e-3,
                "{} {axis}: phase off by {phase_err} rad",
                case.name
            );
        }
        // The static offset is the gravity sag m g / k.
        // The fit's signals are x, y.
        assert_eq!(result.analysis.axes, motordyn::analysis::Axis::BOTH);
        let mean_y = result.analysis.fit.constants[1];
        assert!((mean_y / sag_m - 1.0).abs() < 1e-6, "mean y {mean_y}");
    }
}
