# The module and `stiffrt-analyze ... --json` run one implementation: on the
# paper's 2-link and 4-link configs and on the LWR 4 every key and value the
# CLI prints comes back from the module, numbers to 1e-12. The inputs (Kc,
# direction, poses) are read from the config files with PyYAML, not from the
# CLI's output, and the CLI's echo of them is checked too.
import math

import numpy as np
import pytest
import yaml

import stiffrt
from conftest import CONFIG_DIR


def assert_same(cli, mod, path="", skip=()):
    """Every key of the CLI's object has an equal value in the module's."""
    if isinstance(cli, dict):
        assert isinstance(mod, dict), path
        for key, value in cli.items():
            if key in skip:
                continue
            assert key in mod, f"{path}.{key} missing from the module's dict"
            assert_same(value, mod[key], f"{path}.{key}")
    elif isinstance(cli, list) and cli and not isinstance(cli[0], str):
        np.testing.assert_allclose(np.asarray(mod, dtype=float), np.asarray(cli, dtype=float),
                                   rtol=1e-12, atol=1e-12, err_msg=path)
    elif isinstance(cli, float):
        assert mod == pytest.approx(cli, rel=1e-12, abs=1e-12), path
    else:
        assert mod == cli, path


def analysis_config(name):
    path = CONFIG_DIR / name
    with open(path) as f:
        return str(path), yaml.safe_load(f)


def q_rad(deg):
    # As the CLI converts --q-deg: deg * pi / 180.
    return np.array([d * math.pi / 180.0 for d in deg])


def deg_text(deg):
    return ",".join(repr(float(d)) for d in deg)


@pytest.mark.parametrize("pose", ["A", "B"])
def test_region_2link(analyze_json, pose):
    path, cfg = analysis_config("paper_2link.yaml")
    deg = cfg["configurations"][pose]
    cli = analyze_json("region", "--config", path, "--q-deg", deg_text(deg), "--directions", "720")
    model = stiffrt.load_model(path)
    mod = stiffrt.region(model, q_rad(deg), np.array(cfg["stiffness_N_per_m"]), cfg["direction"])
    assert mod["sfr"]["directions"] == 720  # the module's default is the CLI's --directions 720
    assert_same(cli, mod)
    np.testing.assert_array_equal(mod["Kc_N_per_m"], np.array(cfg["stiffness_N_per_m"]))


def test_region_4link_dyn(analyze_json):
    path, cfg = analysis_config("paper_4link.yaml")
    deg = cfg["configurations"]["A"]
    cli = analyze_json("region", "--config", path, "--q-deg", deg_text(deg), "--directions", "360",
                       "--resolution", "dyn")
    model = stiffrt.load_model(path)
    mod = stiffrt.region(model, q_rad(deg), cfg["stiffness_N_per_m"], cfg["direction"], directions=360,
                         resolution="dyn")
    assert_same(cli, mod)


def test_optimize_4link(analyze_json):
    path, cfg = analysis_config("paper_4link.yaml")
    deg = cfg["configurations"]["D"]
    cli = analyze_json("optimize", "--config", path, "--q-deg", deg_text(deg), "--resolution", "dyn")
    model = stiffrt.load_model(path)
    mod = stiffrt.optimize(model, q_rad(deg), cfg["stiffness_N_per_m"], cfg["direction"], resolution="dyn")
    assert_same(cli, mod)
    assert mod["sigma_final_m"] >= mod["sigma_initial_m"]


LWR = str(CONFIG_DIR / "robots" / "kuka_lwr4.yaml")
LWR_DEG = [0.0, 30.0, 0.0, -60.0, 0.0, 45.0, 0.0]
LWR_KC = [2500.0, 2500.0, 2500.0, 250.0, 250.0, 250.0]


def test_region_lwr4(analyze_json):
    cli = analyze_json("region", "--config", LWR, "--q-deg", deg_text(LWR_DEG), "--kc", ",".join(map(str, LWR_KC)),
                       "--direction", "0,0,-1", "--directions", "200")
    model = stiffrt.load_model(LWR)
    # Kc as the diagonal (like --kc with 6 values), direction with 3 components.
    mod = stiffrt.region(model, q_rad(LWR_DEG), LWR_KC, [0, 0, -1], directions=200)
    assert_same(cli, mod)
    assert "volume_m3" in mod["sfr"]


def test_optimize_lwr4(analyze_json):
    cli = analyze_json("optimize", "--config", LWR, "--q-deg", deg_text(LWR_DEG), "--kc", ",".join(map(str, LWR_KC)),
                       "--direction", "1,0,0", "--iterations", "30")
    model = stiffrt.load_model(LWR)
    mod = stiffrt.optimize(model, q_rad(LWR_DEG), np.diag(LWR_KC), [1, 0, 0], iterations=30)
    assert_same(cli, mod)


@pytest.mark.parametrize("model_file,deg", [
    ("robots/paper_2link.yaml", [10.0, 110.0]),
    ("robots/paper_4link.yaml", [60.0, -30.0, -40.0, -50.0]),
    ("robots/kuka_lwr4.yaml", LWR_DEG),
    ("robots/kuka_lwr4.urdf", LWR_DEG),
])
def test_model_terms(analyze_json, model_file, deg):
    path = str(CONFIG_DIR / model_file)
    cli = analyze_json("model", "--config", path, "--q-deg", deg_text(deg))
    model = stiffrt.load_model(path)
    mod = stiffrt.model_terms(model, q_rad(deg))
    assert_same(cli, mod)
    assert set(mod) == set(cli)
    assert model.dof == cli["dof"] and model.task == cli["task"] and model.name == cli["model"]
    np.testing.assert_array_equal(model.torque_limits_Nm, np.array(cli["torque_limits_Nm"]))
