# stiffrt.capability_map (issue 23): a map of the paper's 4-link arm equals
# stiffrt.region / stiffrt.optimize run point by point at the posture the
# map's IK reached (and that posture reaches the point, within the limits);
# an unreachable point is a row, not an error; threads, chunks, a Dask
# LocalCluster of two worker processes and a worker killed mid-map change no
# bit of the frame; bad inputs are one-line ValueErrors; Ctrl-C stops a local
# run; the rows equal stiffrt-analyze map's CSV for the same points (when the
# CLI has `map`). The cluster binds 127.0.0.1 only.
import math
import os
import pickle
import signal

import numpy as np
import pytest
import yaml

pd = pytest.importorskip("pandas")
import pandas.testing as pdt  # noqa: E402

import stiffrt
from conftest import CONFIG_DIR

MARCH_TOLERANCE = 1e-4  # SfrOptions::tolerance, the relative bracket of a crossing

FOUR = str(CONFIG_DIR / "paper_4link.yaml")
LWR = str(CONFIG_DIR / "robots" / "kuka_lwr4.yaml")
KC = np.array([[1000.0, 200.0], [200.0, 2000.0]])
PUSH = np.array([1.0, 0.5])
UNIT_PUSH = PUSH / np.linalg.norm(PUSH)
RESOLUTION = "pinv"


@pytest.fixture(scope="module")
def four():
    return stiffrt.load_model(FOUR)


@pytest.fixture(scope="module")
def lwr():
    return stiffrt.load_model(LWR)


def grid(n=10, half=0.75):
    """n x n points over [-half, half]^2: inside the 0.8 m reach, near it, and beyond (corners)."""
    xs = np.linspace(-half, half, n)
    return np.array([[x, y] for x in xs for y in xs])


@pytest.fixture(scope="module")
def four_map(four):
    return stiffrt.capability_map(four, grid(), KC, PUSH, resolution=RESOLUTION, threads=2)


def four_limits():
    spec = yaml.safe_load((CONFIG_DIR / "robots" / "paper_4link.yaml").read_text())
    return np.array([j["position_limits_rad"] for j in spec["joints"]])


def q_of(row, which, n):
    return np.array([row[f"q_{which}_{j}"] for j in range(1, n + 1)])


def test_columns_are_the_tables(four, four_map):
    assert list(four_map.columns[:4]) == ["x_m", "y_m", "z_m", "reachable"]
    assert "q_final_4" in four_map.columns and "q_final_5" not in four_map.columns
    assert four_map["reachable"].dtype == bool
    assert four_map["seed"].dtype == np.int64 and four_map["saturating_joint_final"].dtype == "Int64"
    assert set(four_map["status"]) <= {"ok", "unreachable", "singular"}
    np.testing.assert_array_equal(four_map[["x_m", "y_m"]].to_numpy(), grid())  # input order
    assert (four_map["z_m"] == 0.0).all()


def test_reached_posture_reaches_the_point_within_limits(four, four_map):
    limits = four_limits()
    ok = four_map[four_map["status"] == "ok"]
    assert len(ok) > 40
    for _, row in ok.iterrows():
        q = q_of(row, "initial", 4)
        xy = stiffrt.model_terms(four, q)["pose"]["xy_m"]
        np.testing.assert_allclose(xy, [row["x_m"], row["y_m"]], atol=1e-9)
        margin = min(np.min(q - limits[:, 0]), np.min(limits[:, 1] - q))
        assert margin >= 0.0 and row["joint_margin_initial"] == pytest.approx(margin, abs=1e-15)
        # the config's start pose, the middle of the ranges, 8 spread postures
        assert 1 <= row["seed"] <= 2 + stiffrt._stiffrt._capability_default_seed_count


def test_map_equals_region_and_optimize_point_by_point(four, four_map):
    limits = four_limits()
    stiffness_along_push = UNIT_PUSH @ KC @ UNIT_PUSH
    ok = four_map[four_map["status"] == "ok"]
    compared_final = 0
    for _, row in ok.iterrows():
        q0 = q_of(row, "initial", 4)
        region = stiffrt.region(four, q0, KC, PUSH, directions=8, resolution=RESOLUTION)
        assert row["sigma_initial_m"] == pytest.approx(region["extent_m"]["sfe"], rel=1e-12)
        # The SFR march refines a crossing to a bracket of 1e-4 of the extent
        # (SfrOptions::tolerance): two marches along directions normalised
        # by different code (the last bit of d) agree to that, not to the bit.
        assert row["sfr_extent_initial_m"] == pytest.approx(region["extent_m"]["sfr"], rel=MARCH_TOLERANCE)
        assert row["saturating_joint_initial"] == region["saturating_joint"]
        assert row["force_max_initial_N"] == pytest.approx(row["sfr_extent_initial_m"] * stiffness_along_push,
                                                           rel=1e-14)
        assert row["force_max_initial_N"] == pytest.approx(region["extent_m"]["sfr"] * stiffness_along_push,
                                                           rel=MARCH_TOLERANCE)
        opt = stiffrt.optimize(four, q0, KC, PUSH, iterations=200, resolution=RESOLUTION)
        assert row["sigma_initial_m"] == pytest.approx(opt["sigma_initial_m"], rel=1e-12)
        q_final = opt["q_final_rad"]
        # The map's optimiser refuses steps past a joint limit; stiffrt.optimize
        # does not: their climbs are the same where neither comes near one.
        inside = np.all(q_final > limits[:, 0] + 1e-3) and np.all(q_final < limits[:, 1] - 1e-3)
        if inside and row["joint_margin_final"] > 1e-3:
            compared_final += 1
            np.testing.assert_array_equal(q_of(row, "final", 4), q_final)
            # sigma and the march along the push, normalised by each in its own
            # way (the last bit may differ)
            assert row["sigma_final_m"] == pytest.approx(opt["sigma_final_m"], rel=1e-12)
            assert row["sfr_extent_final_m"] == pytest.approx(opt["sfr_extent_final_m"], rel=MARCH_TOLERANCE)
            assert row["optimizer_iterations"] == opt["iterations"]
            assert row["force_gain"] == pytest.approx(row["sfr_extent_final_m"] / row["sfr_extent_initial_m"],
                                                      rel=1e-13)
            assert row["force_gain"] == pytest.approx(opt["sfr_extent_final_m"] / opt["sfr_extent_initial_m"],
                                                      rel=2 * MARCH_TOLERANCE)
        assert row["sigma_final_m"] >= row["sigma_initial_m"] - 1e-15  # the climb never loses sigma
        assert row["joint_margin_final"] >= 0.0  # where it met a limit, it stayed within
    assert compared_final > 0.7 * len(ok)  # 60 of 76 here


def test_unreachable_point_is_marked_not_fatal(four):
    points = np.array([[0.3, 0.2], [1.2, 0.0], [0.0, -0.5]])
    frame = stiffrt.capability_map(four, points, KC, PUSH, threads=1)
    far = frame.iloc[1]
    assert not far["reachable"] and far["status"] == "unreachable" and far["seed"] == 0
    assert far["ik_error"] > 0.35  # 1.2 m away from a 0.8 m reach, at least 0.4 m off
    assert math.isnan(far["sigma_initial_m"]) and far["saturating_joint_initial"] is pd.NA
    assert list(frame["status"][[0, 2]]) == ["ok", "ok"]


def test_threads_and_chunks_change_no_bit(four, four_map):
    one = stiffrt.capability_map(four, grid(), KC, PUSH, resolution=RESOLUTION, threads=1)
    pdt.assert_frame_equal(one, four_map, check_exact=True)
    pieces = [stiffrt.capability_map(four, grid()[a:a + 17], KC, PUSH, resolution=RESOLUTION, threads=2)
              for a in range(0, 100, 17)]
    pdt.assert_frame_equal(pd.concat(pieces, ignore_index=True), four_map, check_exact=True)


def test_pickled_model_gives_the_same_numbers(four, lwr):
    for model in (four, lwr):
        copy = pickle.loads(pickle.dumps(model))
        assert (copy.name, copy.dof, copy.task, copy.source, copy.joint_names) == \
               (model.name, model.dof, model.task, model.source, model.joint_names)
        q = np.linspace(0.3, -0.4, model.dof)
        a, b = stiffrt.model_terms(model, q), stiffrt.model_terms(copy, q)
        for key in ("jacobian", "mass_matrix", "gravity_Nm"):
            np.testing.assert_array_equal(a[key], b[key])
    assert pickle.loads(pickle.dumps(four)).analysis["resolution"] == four.analysis["resolution"]


def test_a_pickled_model_needs_no_file(tmp_path):
    # A Dask worker on another machine has no config: the pickle carries the numbers.
    robot = tmp_path / "arm.yaml"
    robot.write_text((CONFIG_DIR / "robots" / "paper_4link.yaml").read_text())
    model = stiffrt.load_model(str(robot))
    expected = stiffrt.capability_map(model, grid(4), KC, PUSH, threads=1)
    data = pickle.dumps(model)
    robot.unlink()
    copy = pickle.loads(data)
    pdt.assert_frame_equal(stiffrt.capability_map(copy, grid(4), KC, PUSH, threads=1), expected, check_exact=True)


def test_client_arguments_that_do_not_apply_are_errors(four):
    with pytest.raises(ValueError, match="threads: not used with a client"):
        stiffrt.capability_map(four, grid(2), KC, PUSH, client=object(), threads=2)
    with pytest.raises(ValueError, match="progress: a callable is for local runs"):
        stiffrt.capability_map(four, grid(2), KC, PUSH, client=object(), progress=lambda done, total: None)


def test_a_damaged_pickle_state_is_a_value_error(four):
    state = four.__getstate__()
    with pytest.raises(ValueError, match="version"):
        stiffrt.Model.__new__(stiffrt.Model).__setstate__((99,) + tuple(state[1:]))
    robot = list(state[1])
    robot[2] = robot[2][:1]  # one joint for a planar arm of four links' inertias
    with pytest.raises(ValueError):
        stiffrt.Model.__new__(stiffrt.Model).__setstate__((state[0], tuple(robot)) + tuple(state[2:]))


def down_orientations():
    """Tool z down (180 deg about x) and tilted 30 deg about y from it (w, x, y, z)."""
    tilt = math.radians(30) / 2
    down = np.array([0.0, 1.0, 0.0, 0.0])
    about_y = np.array([math.cos(tilt), 0.0, math.sin(tilt), 0.0])
    w1, v1 = about_y[0], about_y[1:]
    w2, v2 = down[0], down[1:]
    tilted = np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])
    return np.array([down, tilted])


LWR_POINTS = np.array([[0.5, 0.0, 0.4], [0.4, 0.3, 0.3], [0.0, 0.5, 0.6], [3.0, 0.0, 0.0]])
LWR_KC = np.diag([2000.0, 2000.0, 1000.0, 100.0, 100.0, 100.0])
LWR_PUSH = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]


def test_six_d_rows_are_orientation_major_with_the_orientation_index(lwr):
    frame = stiffrt.capability_map(lwr, LWR_POINTS, LWR_KC, LWR_PUSH, orientations=down_orientations(), threads=2)
    assert len(frame) == 8
    assert list(frame["orientation"]) == [0] * 4 + [1] * 4  # as stiffrt-analyze map: orientation outermost
    np.testing.assert_array_equal(frame[["x_m", "y_m", "z_m"]].to_numpy(), np.tile(LWR_POINTS, (2, 1)))
    assert not frame["reachable"].iloc[[3, 7]].any()  # 3 m away
    assert frame["reachable"].iloc[[0, 4]].all()
    for _, row in frame[frame["status"] == "ok"].iterrows():  # the IK reached position and orientation
        pose = stiffrt.model_terms(lwr, q_of(row, "initial", 7))["pose"]
        np.testing.assert_allclose(pose["p_m"], [row["x_m"], row["y_m"], row["z_m"]], atol=1e-9)
        np.testing.assert_allclose(pose["R"], rotation(down_orientations()[row["orientation"]]), atol=1e-9)


def rotation(q):
    """The rotation matrix of a quaternion (w, x, y, z), written out."""
    w, x, y, z = np.asarray(q) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def test_six_d_without_orientations_holds_the_tool_orientation_of_the_start_pose(lwr):
    # kuka_lwr4.yaml names no configuration: the start pose is the middle of
    # the (symmetric) joint ranges, q = 0, the arm straight up.
    R0 = stiffrt.model_terms(lwr, np.zeros(7))["pose"]["R"]
    points = np.array([[0.1, 0.0, 1.0], [0.0, 0.15, 0.95], [0.2, 0.1, 0.9]])
    frame = stiffrt.capability_map(lwr, points, LWR_KC, LWR_PUSH, threads=2)
    assert (frame["orientation"] == 0).all()
    for _, row in frame.iterrows():
        np.testing.assert_allclose(rotation(row[["qw", "qx", "qy", "qz"]].to_numpy(float)), R0, atol=1e-12)
    ok = frame[frame["status"] == "ok"]
    assert len(ok) >= 1
    for _, row in ok.iterrows():
        np.testing.assert_allclose(stiffrt.model_terms(lwr, q_of(row, "initial", 7))["pose"]["R"], R0, atol=1e-9)


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None, silence_logs=50) as c, distributed.Client(c) as client:
        assert all(w.startswith("tcp://127.0.0.1:") for w in client.scheduler_info()["workers"])
        yield client


def test_dask_cluster_gives_the_local_frame(four, four_map, lwr, cluster):
    for chunk_size in (7, 100):
        on_dask = stiffrt.capability_map(four, grid(), KC, PUSH, resolution=RESOLUTION, client=cluster,
                                         chunk_size=chunk_size)
        pdt.assert_frame_equal(on_dask, four_map, check_exact=True)
    local = stiffrt.capability_map(lwr, LWR_POINTS, LWR_KC, LWR_PUSH, orientations=down_orientations(), threads=1)
    on_dask = stiffrt.capability_map(lwr, LWR_POINTS, LWR_KC, LWR_PUSH, orientations=down_orientations(),
                                     client=cluster, chunk_size=3)
    pdt.assert_frame_equal(on_dask, local, check_exact=True)


def test_a_killed_worker_is_retried_and_the_map_is_complete(four, four_map, cluster, tmp_path):
    marker = tmp_path / "killed"
    workers_before = set(cluster.scheduler_info()["workers"])
    frame = stiffrt.capability_map(four, grid(), KC, PUSH, resolution=RESOLUTION, client=cluster, chunk_size=10,
                                   _kill_first_attempt=(3, str(marker)))
    assert marker.exists(), "the hook did not kill a worker"
    pdt.assert_frame_equal(frame, four_map, check_exact=True)
    cluster.wait_for_workers(2)
    assert set(cluster.scheduler_info()["workers"]) != workers_before  # the nanny started a new one


def test_ctrl_c_stops_a_local_run(four):
    points = np.tile(grid(), (600, 1))  # 60000 points: about 10 s of CPU on this arm
    calls = []

    def interrupt(done, total):
        calls.append(done)
        if len(calls) == 1:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt, match=r"interrupted after (\d+) of 60000 points") as e:
        stiffrt.capability_map(four, points, KC, PUSH, threads=2, progress=interrupt)
    assert int(e.value.args[0].split()[4]) < 60000


def test_progress_line_on_stderr(four, capsys):
    stiffrt.capability_map(four, grid(5), KC, PUSH, threads=1, progress=True)
    err = capsys.readouterr().err
    # how many lines come before the last depends on the threads' pace; the last is 25/25
    lines = err.rstrip("\n").split("\r")[1:]
    assert lines and all(line.startswith("capability map: ") and "/25 points" in line for line in lines)
    assert lines[-1].startswith("capability map: 25/25 points") and err.endswith("\n")


BAD = [
    (dict(points=np.zeros((0, 2))), "points: no points"),
    (dict(points=[[0.3, float("nan")]]), r"points: entry \(0, 1\) is nan"),
    (dict(points=[[0.3, 0.2, 0.1]]), r"points: expected an \(N, 2\) array"),
    (dict(points=[0.3, 0.2]), r"points: expected an \(N, 2\) array"),
    (dict(points=[[True, False]]), "points: expected real numbers"),
    (dict(stiffness=[[1000.0, 0.0], [0.0, -5.0]]), "symmetric positive definite"),
    (dict(stiffness=np.eye(3)), "stiffness"),
    (dict(push=[0.0, 0.0]), "push"),
    (dict(push=[1.0, 0.0, 0.0]), "push"),
    (dict(threads=0), "threads: 0 is not an integer >= 1"),
    (dict(seeds=np.zeros((2, 3))), r"seeds: got a 2 x 3 array"),
    (dict(seeds=-1), "seeds: -1 is not a seed count"),
    (dict(seeds=1001), "seeds: 1001 is not a seed count in 0..1000"),
    (dict(iterations=0), "iterations: 0 is not an integer >= 1"),
    (dict(resolution="sideways"), "resolution: expected 'pinv'"),
    (dict(orientations=[[1.0, 0.0, 0.0, 0.0]]), "orientations: the planar_xy task"),
]


@pytest.mark.parametrize("change,message", BAD, ids=[m for _, m in BAD])
def test_bad_input_is_a_one_line_value_error(four, change, message):
    args = dict(points=[[0.3, 0.2]], stiffness=KC, push=PUSH)
    args.update(change)
    with pytest.raises(ValueError, match=message) as e:
        stiffrt.capability_map(four, args.pop("points"), args.pop("stiffness"), args.pop("push"), **args)
    assert "\n" not in str(e.value)


def test_bad_six_d_orientations_and_model(lwr):
    for orientations, message in (([[0.0, 0.0, 0.0, 0.0]], "zero length"),
                                  ([[1.0, 0.0, 0.0]], r"\(K, 4\)")):
        with pytest.raises(ValueError, match=message):
            stiffrt.capability_map(lwr, LWR_POINTS, LWR_KC, LWR_PUSH, orientations=orientations)
    with pytest.raises(ValueError, match="model: expected a stiffrt.Model"):
        stiffrt.capability_map("config/paper_4link.yaml", [[0.3, 0.2]], KC, PUSH)


def cli_has_map(analyze):
    rc, out, err = analyze("map", "--help")
    return rc == 0 and "--box" in out + err


def read_cli_map(path):
    # shortest round-trip numbers: parsed back to the same doubles
    return pd.read_csv(path, float_precision="round_trip", keep_default_na=False, na_values=["nan"])


def same_as_cli(frame, cli):
    assert list(cli.columns) == list(frame.columns)
    assert list(cli["status"]) == list(frame["status"])
    for name in frame.columns:
        if name == "status":
            continue
        np.testing.assert_array_equal(cli[name].to_numpy(float), frame[name].to_numpy(float, na_value=np.nan),
                                      err_msg=name)


def test_same_numbers_as_the_cli(analyze, four, tmp_path):
    if not cli_has_map(analyze):
        pytest.skip("stiffrt-analyze has no map subcommand in this build")
    out = tmp_path / "map.csv"
    rc, _, err = analyze("map", "--config", FOUR, "--box", "-0.6:0.6:0.15,-0.6:0.6:0.15", "--kc",
                         "1000,200,200,2000", "--direction", "1,0.5", "--resolution", RESOLUTION, "--threads", "2",
                         "--out", str(out))
    assert rc == 0, err
    cli = read_cli_map(out)
    frame = stiffrt.capability_map(four, cli[["x_m", "y_m"]].to_numpy(), KC, PUSH, resolution=RESOLUTION)
    same_as_cli(frame, cli)


def test_same_numbers_as_the_cli_six_d(analyze, lwr, tmp_path):
    if not cli_has_map(analyze):
        pytest.skip("stiffrt-analyze has no map subcommand in this build")
    orientations = tmp_path / "orientations.txt"
    orientations.write_text("".join(" ".join(repr(float(v)) for v in q) + "\n" for q in down_orientations()))
    out = tmp_path / "map.csv"
    rc, _, err = analyze("map", "--config", LWR, "--box", "0.3:0.5:0.2,-0.2:0.2:0.2,0.3:0.5:0.2", "--orientations",
                         str(orientations), "--kc", ",".join(str(v) for v in np.diag(LWR_KC)), "--direction",
                         "0,0,-1,0,0,0", "--out", str(out))
    assert rc == 0, err
    cli = read_cli_map(out)
    points = cli[cli["orientation"] == 0][["x_m", "y_m", "z_m"]].to_numpy()
    frame = stiffrt.capability_map(lwr, points, LWR_KC, LWR_PUSH, orientations=down_orientations())
    same_as_cli(frame, cli)
