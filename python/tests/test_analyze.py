"""analyze recovers known lines from synthetic records, from arrays and from files."""

from __future__ import annotations

import numpy as np
import pytest

import motordyn

FS = 2049.0
SPEED_RPM = 1196.0
FR = SPEED_RPM / 60.0


def tone(n=20_000, amplitude_um=3.0, phase=0.4, noise_um=0.01, seed=7):
    t = np.arange(n) / FS
    rng = np.random.default_rng(seed)
    return amplitude_um * np.cos(2 * np.pi * FR * t + phase) + noise_um * rng.standard_normal(n)


def test_a_sinusoid_at_the_rotor_frequency_is_read_back_at_its_amplitude():
    a = motordyn.analyze(tone(), sample_rate_hz=FS, speed_rpm=SPEED_RPM)
    fr = a.components["fr"]
    assert fr["y_um"] == pytest.approx(3.0, rel=1e-3)
    assert fr["hz"] == pytest.approx(FR, rel=1e-5)
    assert fr["above_noise"] is True
    assert a.speed_rpm == pytest.approx(SPEED_RPM, rel=1e-5)
    assert a.samples == 20_000 and a.sample_rate_hz == FS
    # The other named lines are at the noise level.
    assert a.components["fvc"]["y_um"] < 0.01


def test_x_and_the_unit_are_taken_into_account():
    y = tone(amplitude_um=3.0)
    x = tone(amplitude_um=1.5, phase=2.0, seed=8)
    a = motordyn.analyze(y / 1000.0, sample_rate_hz=FS, speed_rpm=SPEED_RPM, x=x / 1000.0, unit="mm")
    assert a.components["fr"]["y_um"] == pytest.approx(3.0, rel=1e-3)
    assert a.components["fr"]["x_um"] == pytest.approx(1.5, rel=1e-3)
    f, sy, sx = a.spectrum()
    assert sx is not None and f.shape == sy.shape == sx.shape
    assert abs(f[np.argmax(sy)] - FR) < 2 * FS / 20_000


def test_a_file_with_a_time_column_and_a_sidecar_reads_as_the_array_does(tmp_path):
    y = tone()
    path = tmp_path / "rig.csv"
    t = np.arange(len(y)) / FS
    np.savetxt(path, np.column_stack([t, y]), delimiter=",", header="t_s,y_um", comments="")
    (tmp_path / "rig.toml").write_text(f"speed_rpm = {SPEED_RPM}\n", encoding="utf-8")
    a = motordyn.analyze(path)
    assert a.components["fr"]["y_um"] == pytest.approx(3.0, rel=1e-3)
    assert a.sample_rate_hz == pytest.approx(FS, rel=1e-9)
    assert a.nominal_speed_rpm == SPEED_RPM


def test_to_pandas_lists_the_named_lines():
    pytest.importorskip("pandas")
    df = motordyn.analyze(tone(), sample_rate_hz=FS, speed_rpm=SPEED_RPM).to_pandas()
    assert "fr" in df.index and df.loc["fr", "y_um"] == pytest.approx(3.0, rel=1e-3)


def test_the_envelope_finds_impacts_at_the_inner_race_pass_frequency():
    # The 6205 (9 balls of 7.938 mm on 38.5 mm): BPFI = (N f_r / 2)(1 + D/d_m), Harris & Kotzalas.
    bpfi = 4.5 * FR * (1 + 7.938 / 38.5)
    n = 20_000
    t = np.arange(n) / FS
    y = tone(n=n)
    for t_k in np.arange(0.01, n / FS, 1 / bpfi):
        dt = t - t_k
        ring = (dt >= 0) & (dt < 0.02)
        y[ring] += 0.5 * np.exp(-dt[ring] / 2e-3) * np.sin(2 * np.pi * 700.0 * dt[ring])
    a = motordyn.analyze(y, sample_rate_hz=FS, speed_rpm=SPEED_RPM)
    e = a.envelope
    assert e == a.report["envelope"]
    inner = next(f for f in e["faults"] if f["kind"] == "inner_race")
    assert inner["fault_hz"] == pytest.approx(bpfi, rel=1e-4)
    assert inner["lines"][0]["hz"] == pytest.approx(bpfi, abs=2 * FS / n)
    assert inner["lines"][0]["snr_db"] > 10.0


def test_diagnose_names_a_simulated_inner_race_defect_and_a_healthy_bearing():
    # A factory-balanced rotor; the healthy model the verdicts are judged against is cfg itself.
    cfg = motordyn.Config().with_(**{
        "rotor.unbalance_eccentricity_um": 10.0,
        "solver.samples": 16384,
        "fault.width_mm": 0.356,
    })
    for kind, expected in (("inner_race", "inner_race"), ("none", "healthy")):
        r = motordyn.run(cfg.with_(**{"fault.kind": kind}), speed_rpm=SPEED_RPM)
        d = motordyn.diagnose(r.y_um, sample_rate_hz=FS, speed_rpm=SPEED_RPM, cfg=cfg)
        kinds = [v["kind"] for v in d["verdicts"]]
        assert kinds[0] == expected, d["verdicts"]
        assert sorted(kinds) == ["ball", "healthy", "inner_race", "outer_race"]
        scores = [v["score"] for v in d["verdicts"]]
        assert scores == sorted(scores, reverse=True)
        assert d["against_baseline"] is True
        assert d["bpfi_hz"] == pytest.approx(r.operating_point["bpfi_hz"], rel=1e-3)
    with pytest.raises(motordyn.ConfigError):
        motordyn.diagnose(r.y_um, sample_rate_hz=FS, speed_rpm=SPEED_RPM, baseline="yes")


def test_diagnose_reads_the_force_on_the_bearing_and_analyze_refuses_it():
    cfg = motordyn.Config().with_(**{
        "rotor.unbalance_eccentricity_um": 10.0,
        "solver.samples": 16384,
        "fault.width_mm": 0.356,
    })
    r = motordyn.run(cfg.with_(**{"fault.kind": "inner_race"}), speed_rpm=SPEED_RPM)
    fby = r.record_forces()["fby_n"]
    d = motordyn.diagnose(fby, sample_rate_hz=FS, speed_rpm=SPEED_RPM, unit="N", cfg=cfg)
    assert d["signal"] == "force"
    assert d["verdicts"][0]["kind"] == "inner_race", d["verdicts"]
    with pytest.raises(motordyn.RecordError, match="force"):
        motordyn.analyze(fby, sample_rate_hz=FS, speed_rpm=SPEED_RPM, unit="N")
