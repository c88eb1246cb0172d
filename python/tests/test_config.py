"""Config: the embedded default, TOML in and out, set/get, the immutable with_."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

import motordyn


def test_the_default_is_the_embedded_motor():
    c = motordyn.Config()
    assert c.get("rotor.mass_kg") == 5.0
    assert c.get("bearing.balls") == 9
    assert c.get("operating.speed_rpm") == 1196.0
    assert c.get("operating.case") == "coupled"
    assert c.get("bearing.contact_stiffness_n_per_m1_5") is None  # unset: from the geometry
    assert repr(c) == "Config()"


def test_set_changes_one_key_in_place_and_get_reads_it_back():
    c = motordyn.Config()
    c.set("rotor.unbalance_eccentricity_um", 10)  # an int serves for a number
    c.set("thermal.mode", "computed")
    c.set("solver.samples", np.int64(8192))
    c.set("rotor.mass_kg", np.float64(6.5))
    assert c.get("rotor.unbalance_eccentricity_um") == 10.0
    assert isinstance(c.get("rotor.unbalance_eccentricity_um"), float)
    assert c.get("thermal.mode") == "computed"
    assert c.get("solver.samples") == 8192
    assert c.get("rotor.mass_kg") == 6.5
    assert "rotor.unbalance_eccentricity_um" in repr(c)


def test_with_returns_a_new_config_and_leaves_the_old_one():
    base = motordyn.Config()
    new = base.with_(**{"rotor.unbalance_eccentricity_um": 100, "operating.speed_rpm": 2096})
    also = base.with_({"rotor.unbalance_eccentricity_um": 100}, **{"operating.speed_rpm": 2096})
    assert new.get("rotor.unbalance_eccentricity_um") == 100.0
    assert base.get("rotor.unbalance_eccentricity_um") == 400.0
    assert new == also
    assert new != base
    with pytest.raises(motordyn.ConfigError):
        base.with_(**{"bearing.ball_diameter_mm": 50.0})  # larger than the pitch diameter
    assert base == motordyn.Config()


def test_toml_round_trips_through_text_and_files(tmp_path):
    c = motordyn.Config().with_({"bearing.radial_clearance_um": 20, "motor.mmf_a": 400.0, "operating.slip": 0.01})
    text = c.to_toml()
    assert motordyn.Config.from_toml(text) == c
    path = tmp_path / "motor.toml"
    path.write_text(text, encoding="utf-8")
    assert motordyn.Config.from_toml(path) == c
    assert motordyn.Config.from_toml(str(path)) == c
    partial = motordyn.Config.from_toml("[rotor]\nmass_kg = 7\n")
    assert partial.get("rotor.mass_kg") == 7.0
    assert partial.get("bearing.balls") == 9


def test_to_dict_nests_groups_or_flattens_keys():
    c = motordyn.Config()
    nested = c.to_dict()
    flat = c.to_dict(flat=True)
    assert nested["rotor"]["mass_kg"] == 5.0
    assert flat["rotor.mass_kg"] == 5.0
    assert set(nested) == {"rotor", "bearing", "lubricant", "motor", "thermal", "air", "operating", "solver", "analysis"}
    for key, value in flat.items():
        assert c.get(key) == value


def test_copies_and_pickles_are_equal_and_independent():
    c = motordyn.Config().with_({"rotor.mass_kg": 6})
    for other in (c.copy(), copy.copy(c), copy.deepcopy(c), pickle.loads(pickle.dumps(c))):
        assert other == c
        other.set("rotor.mass_kg", 7)
        assert c.get("rotor.mass_kg") == 6.0


def test_fault_keys_set_on_a_healthy_bearing_survive_a_file_round_trip():
    c = motordyn.Config()
    c.set("fault.depth_um", 2.0)
    c.set("fault.width_mm", 0.5)
    back = motordyn.Config.from_toml(c.to_toml())
    assert back == c
    assert back.get("fault.depth_um") == 2.0


def test_eccentricity_keys_pass_through_set_toml_and_to_dict():
    c = motordyn.Config().with_({"motor.static_eccentricity_um": 35, "motor.dynamic_eccentricity_angle_deg": 90.0})
    assert c.get("motor.static_eccentricity_um") == 35.0
    assert motordyn.Config.from_toml(c.to_toml()) == c
    assert c.to_dict()["motor"]["dynamic_eccentricity_um"] == 0.0
    # At their defaults the four keys are left out of the file and the dict, as a healthy [fault] is.
    assert "static_eccentricity_um" not in motordyn.Config().to_dict()["motor"]
    assert motordyn.Config().get("motor.static_eccentricity_um") == 0.0
    with pytest.raises(motordyn.ConfigError) as e:
        motordyn.Config().with_({"motor.static_eccentricity_um": 315.0})  # 0.9 of the 0.35 mm gap
    assert "motor.static_eccentricity_um" in str(e.value)
