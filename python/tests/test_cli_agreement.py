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


# Every shipped analysis config (a YAML whose keys are those of an analysis
# config), every named configuration: the Python function given only the
# model and the pose, and its CLI twin given only --config and --pose, agree
# on every output. Kc, direction and resolution come from the config on both
# sides, through the one path of analysis_setup (stiffness_or_config,
# direction_or_config, resolution_or_config). --directions is not a config
# setting; both get the same count.
ANALYSIS_KEYS = {"robot", "stiffness_N_per_m", "direction", "resolution", "configurations"}


def shipped_analysis_configs():
    out = []
    for path in sorted(CONFIG_DIR.glob("*.yaml")):
        with open(path) as f:
            cfg = yaml.safe_load(f)
        if isinstance(cfg, dict) and set(cfg) <= ANALYSIS_KEYS and "robot" in cfg:
            for pose in (cfg.get("configurations") or {}):
                out.append((path.name, pose))
    return out


SHIPPED = shipped_analysis_configs()


def test_every_shipped_analysis_config_is_covered():
    names = {name for name, _ in SHIPPED}
    assert {"paper_2link.yaml", "paper_4link.yaml", "paper_coman_like.yaml"} <= names


@pytest.mark.parametrize("name,pose", SHIPPED)
def test_region_defaults_follow_the_config(analyze_json, name, pose):
    path = str(CONFIG_DIR / name)
    cli = analyze_json("region", "--config", path, "--pose", pose, "--directions", "48")
    model = stiffrt.load_model(path)
    q = q_rad(model.analysis["configurations_deg"][pose])
    mod = stiffrt.region(model, q, directions=48)
    assert_same(cli, mod, skip=("pose",))
    # The resolution the model reports is accepted back, with the same result.
    again = stiffrt.region(model, q, directions=48, resolution=model.analysis["resolution"] or "pinv")
    assert_same(cli, again, skip=("pose",))


@pytest.mark.parametrize("name,pose", SHIPPED)
def test_optimize_defaults_follow_the_config(analyze_json, name, pose):
    path = str(CONFIG_DIR / name)
    model = stiffrt.load_model(path)
    if model.dof <= model.task_dim:
        pytest.skip(f"{name}: not redundant, optimize refuses it")
    cli = analyze_json("optimize", "--config", path, "--pose", pose, "--iterations", "20")
    mod = stiffrt.optimize(model, q_rad(model.analysis["configurations_deg"][pose]), iterations=20)
    assert_same(cli, mod, skip=("pose",))


@pytest.mark.parametrize("text", ["pinv", "moore-penrose", "dyn", "dynamically-consistent"])
def test_every_reported_resolution_name_is_accepted(analyze_json, text):
    path, cfg = analysis_config("paper_4link.yaml")
    deg = cfg["configurations"]["A"]
    cli = analyze_json("region", "--config", path, "--q-deg", deg_text(deg), "--directions", "24",
                       "--resolution", text)
    mod = stiffrt.region(stiffrt.load_model(path), q_rad(deg), directions=24, resolution=text)
    assert_same(cli, mod)
    assert cli["resolution"] == ("moore-penrose" if text in ("pinv", "moore-penrose") else "dynamically-consistent")


# Runtime configs (config/demo_*.yaml, what `stiffrt --config` runs): the CLI
# and the module read their model, controller.stiffness, push direction and
# simulation.initial_q (the pose "initial"), checked here against PyYAML's
# reading of the same file; the two entry points agree on every output.
DEMOS = sorted(p.name for p in CONFIG_DIR.glob("demo_*.yaml"))


@pytest.mark.parametrize("name", DEMOS)
def test_runtime_config_gives_the_analysis_inputs(analyze_json, name):
    path = str(CONFIG_DIR / name)
    with open(path) as f:
        cfg = yaml.safe_load(f)
    model = stiffrt.load_model(path)
    m = model.task_dim
    k = np.array(cfg["controller"]["stiffness"], dtype=float)
    expected_kc = np.diag(k) if k.ndim == 1 else k
    push = cfg["controller"].get("disturbance_direction") or cfg["simulation"]["environment"]["direction"]
    push = np.array(push[:2] if m == 2 else push[:3], dtype=float)
    cli = analyze_json("region", "--config", path, "--pose", "initial", "--directions", "24")
    np.testing.assert_array_equal(np.array(cli["Kc_N_per_m"]), expected_kc)
    np.testing.assert_allclose(np.array(cli["direction"])[:len(push)], push / np.linalg.norm(push), rtol=0, atol=1e-15)
    np.testing.assert_allclose(cli["q_rad"], cfg["simulation"]["initial_q"], rtol=0, atol=1e-12)
    # The pose as the CLI took it (degrees and back: equal to the last bits or
    # so; the SFE's axes of a near-double eigenvalue turn with such bits).
    mod = stiffrt.region(model, np.array(cli["q_rad"]), directions=24)
    assert_same(cli, mod, skip=("pose",))


def test_region_text_labels_rotational_semi_axes_rad(analyze):
    # Issue 24 item 11: a 6-D task's text output does not call every semi-axis [m].
    rc, out, err = analyze("region", "--config", str(CONFIG_DIR / "demo_lwr4_sim.yaml"), "--pose", "initial")
    assert rc == 0, err
    assert "SFE semi-axes [m along x y z, rad along rx ry rz]" in out
    rc, out, err = analyze("region", "--config", str(CONFIG_DIR / "paper_2link.yaml"), "--pose", "A")
    assert rc == 0, err
    assert "SFE semi-axes [m] and axes" in out
