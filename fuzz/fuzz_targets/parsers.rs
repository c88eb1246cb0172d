//! The config and record parsers under libFuzzer. The first byte picks the parser: a TOML
//! configuration, a delimited-text record or a MATLAB v5 record; the rest is its input. A record
//! that loads is also analysed. Crashes are panics (the parsers' promise is a clear error) and
//! non-finite readings.
#![no_main]

use libfuzzer_sys::fuzz_target;
use motordyn::measured::compare::analyze;
use motordyn::measured::{parse, Sidecar};
use motordyn::Config;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, input)) = data.split_first() else {
        return;
    };
    match selector % 3 {
        0 => {
            if let Ok(text) = std::str::from_utf8(input) {
                if let Err(e) = Config::from_toml_str(text) {
                    assert!(!e.to_string().is_empty());
                }
            }
        }
        kind => {
            let name = if kind == 1 { "record.csv" } else { "record.mat" };
            let meta = Sidecar {
                speed_rpm: Some(1196.0),
                ..Sidecar::default()
            };
            let Ok(record) = parse(Path::new(name), input, &meta) else {
                return;
            };
            if let Ok(a) = analyze(&record, &Config::default(), None) {
                assert!(a.speed_rpm.is_finite() && a.noise_floor_um.is_finite());
                for c in a.components() {
                    for v in [c.y_um, c.x_um].into_iter().flatten() {
                        assert!(v.is_finite(), "{}: {v}", c.name);
                    }
                }
            }
        }
    }
});
