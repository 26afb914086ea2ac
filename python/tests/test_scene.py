"""load_map for every MAP form, World.query against `faultnav query`, check_motion, bad input."""

import math
import warnings

import numpy as np
import pytest

import faultnav
from conftest import source


def test_scene_fields(paper):
    assert paper.name == "paper"
    assert paper.bounds == (0.0, 0.0, 45.0, 45.0)
    assert paper.world.bounds == paper.bounds
    assert len(paper.missions) == 1
    mission = paper.missions[0]
    assert mission["start"][:2] == (10.0, 10.0)
    assert mission["goal"] == (35.0, 35.0)
    assert paper.robot.name == "kuka_omnirob_like"
    assert paper.world.footprint_m == (paper.robot.footprint_length_m, paper.robot.footprint_width_m)
    assert len(paper.world.obstacle_names) == 4


@pytest.mark.parametrize(
    "relative, options",
    [
        ("maps/office_grid.yaml", {"start": (2, 2, 0), "goal": (8, 8)}),  # ROS map_server map
        ("maps/house.world", {"model_paths": ["maps/models"], "start": (1, 1, 0), "goal": (3, 1)}),  # SDF
        ("maps/building.yaml", {}),  # scene with a COLLADA building
        ("meshes/paper_wall_1.stl", {"start": (10, 10, 0), "goal": (35, 35), "bounds": (0, 0, 45, 45)}),
    ],
)
def test_every_map_form_loads_like_check(relative, options, cli_json):
    options = dict(options)
    if "model_paths" in options:
        options["model_paths"] = [source(p) for p in options["model_paths"]]
    try:
        scene = faultnav.load_map(source(relative), **options)
    except faultnav.Error as e:
        pytest.fail(f"{relative}: {e}")
    flags = []
    for key, value in options.items():
        flag = "--" + key.replace("_", "-").removesuffix("s") if key == "model_paths" else "--" + key
        values = value if key == "model_paths" else [",".join(map(str, value))]
        for v in values:
            flags += [flag, v]
    checked = cli_json("check", source(relative), *flags)
    assert len(scene.world.obstacle_names) == len(checked["obstacles"])
    assert scene.world.obstacle_names == [o["name"] for o in checked["obstacles"]]
    assert scene.bounds == pytest.approx(tuple(checked["bounds"]), abs=1e-12)


def test_query_equals_the_cli_query(paper, cli_json):
    poses = np.array([[10, 10, 0.3], [20.4, 21.0, 1.2], [30, 5, -2.0], [44.6, 0.3, 0.0], [22.5, 22.5, 3.0]])
    q = paper.world.query(poses)
    for i, pose in enumerate(poses):
        ref = cli_json("query", source("maps/paper.yaml"), "--pose", ",".join(repr(float(v)) for v in pose))
        assert bool(q["valid"][i]) == ref["valid"]
        assert bool(q["in_collision"][i]) == ref["in_collision"]
        assert q["distance_m"][i] == pytest.approx(ref["distance_m"], abs=1e-9)
        assert q["bearing_rad"][i] == pytest.approx(ref["bearing_rad"], abs=1e-9)
        assert q["point_on_robot"][i] == pytest.approx(ref["nearest_point_robot"], abs=1e-9)
        assert q["point_on_obstacle"][i] == pytest.approx(ref["nearest_point_obstacle"], abs=1e-9)
        k = int(q["obstacle_index"][i])
        assert (paper.world.obstacle_names[k] if k >= 0 else "boundary") == ref["nearest_obstacle"]


def test_query_shapes_and_types(paper):
    q = paper.world.query(np.zeros((0, 3)))
    assert q["distance_m"].shape == (0,) and q["point_on_robot"].shape == (0, 2)
    q = paper.world.query([[10, 10, 0], [11, 10, 0]])  # lists are converted
    assert q["valid"].dtype == np.bool_ and q["valid"].all()
    for bad in (np.zeros((4, 2)), np.zeros(3), np.zeros((2, 3, 1))):
        with pytest.raises(faultnav.Error, match="N, 3"):
            paper.world.query(bad)


def test_query_of_many_poses_is_vectorised(paper):
    rng = np.random.default_rng(7)
    poses = rng.uniform([0, 0, -math.pi], [45, 45, math.pi], size=(100_000, 3))
    q = paper.world.query(poses)
    assert q["distance_m"].shape == (100_000,)
    # Valid poses keep their distance; a pose in collision is at distance 0.
    assert (q["distance_m"][q["in_collision"]] == 0).all()
    assert (q["distance_m"][q["valid"]] > 0).all()
    assert 0.5 < q["valid"].mean() < 1.0


def test_non_finite_poses_are_invalid(paper):
    q = paper.world.query([[math.nan, 10, 0], [10, 10, math.inf]])
    assert not q["valid"].any()
    assert q["in_collision"].all()
    assert not paper.world.check_motion((10, 10, 0), (math.nan, 30, 0)).free


def test_check_motion(paper):
    free = paper.world.check_motion((10, 10, 0), (12, 10, 0))
    assert free.free and bool(free) and free.last_free_fraction == 1.0
    blocked = paper.world.check_motion((10, 10, 0), (35, 35, 0))  # through wall_1
    assert not blocked and 0 < blocked.last_free_fraction < 1
    with pytest.raises(faultnav.Error, match="x, y, theta"):
        paper.world.check_motion((10, 10), (12, 10, 0))


def test_world_outlives_its_scene():
    world = faultnav.load_map(source("maps/paper.yaml")).world
    import gc

    gc.collect()
    assert world.is_valid((10, 10, 0))


def test_height_band_reaches_the_world():
    high = faultnav.load_map(source("maps/house.yaml"), max_obstacle_height=0.3)
    assert high.world.band_m[1] == 0.3


def test_robot_argument_changes_the_footprint(tmp_path):
    robot = tmp_path / "small.yaml"
    text = open(source("robot/kuka_omnirob.yaml")).read()
    text = text.replace("footprint_length_m: 1.2", "footprint_length_m: 0.6").replace(
        "footprint_width_m: 0.7", "footprint_width_m: 0.5"
    )
    robot.write_text(text)
    scene = faultnav.load_map(source("maps/paper.yaml"), robot=robot)
    assert scene.world.footprint_m == (0.6, 0.5)
    assert faultnav.load_robot(robot).footprint_length_m == 0.6


@pytest.mark.parametrize(
    "args, kwargs, message",
    [
        (("/nonexistent/map.yaml",), {}, "/nonexistent/map.yaml"),
        ((source("maps/paper.yaml"),), {"start": (1, 2, 3, 4)}, "start: expected"),
        ((source("maps/paper.yaml"),), {"start": "a,b"}, "start: expected numbers"),
        ((source("maps/paper.yaml"),), {"start": (math.nan, 2.0)}, "start"),
        ((source("maps/paper.yaml"),), {"start": (20.6, 22.0, 0.0)}, "start"),  # inside wall_1
        ((source("maps/paper.yaml"),), {"bounds": (10, 10, 5, 5)}, "bounds need finite x_min < x_max"),
        ((source("maps/paper.yaml"),), {"max_obstacle_height": -1}, "max_obstacle_height"),
        ((source("maps/paper.yaml"),), {"min_obstacle_height": "x"}, "min_obstacle_height"),
        ((source("maps/paper.yaml"),), {"min_obstacle_height": -0.5}, "min_obstacle_height"),
        ((source("maps/paper.yaml"),), {"robot": "/nonexistent/robot.yaml"}, "robot.yaml"),
        ((source("meshes/paper_wall_1.stl"),), {"goal": (1, 2, 3)}, "goal: expected"),
        ((source("maps/house.world"),), {"model_paths": ["/nonexistent"]}, "model path '/nonexistent'"),
    ],
)
def test_bad_input_raises_faultnav_error(args, kwargs, message):
    with pytest.raises(faultnav.Error, match=message.replace(".", r"\.")):
        faultnav.load_map(*args, **kwargs)


def test_error_is_a_value_error():
    assert issubclass(faultnav.Error, ValueError)


def test_missing_sdf_models_are_python_warnings():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scene = faultnav.load_map(source("maps/house.world"), skip_missing_models=True)
    assert scene.warnings
    assert any("faultnav:" in str(w.message) for w in caught)


def test_data_dir_holds_the_shipped_files():
    import os

    assert os.path.isfile(os.path.join(faultnav.data_dir(), "robot", "kuka_omnirob.yaml"))
    assert faultnav.find_data_file("maps/paper.yaml").endswith("maps/paper.yaml")
    with pytest.raises(faultnav.Error, match="FAULTNAV_DATA_DIR"):
        faultnav.find_data_file("maps/no_such_map.yaml")


def test_queries_from_threads_agree(paper):
    from concurrent.futures import ThreadPoolExecutor

    rng = np.random.default_rng(3)
    poses = rng.uniform(0, 45, size=(20_000, 3))
    expected = paper.world.query(poses)["distance_m"]
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda _: paper.world.query(poses)["distance_m"], range(8)))
    for r in results:
        np.testing.assert_array_equal(r, expected)


@pytest.mark.parametrize(
    "call",
    [
        lambda s: s.world.query("not an array"),
        lambda s: s.world.query([[1, 2, "x"]]),
        lambda s: s.world.check_motion("ab", (1, 2, 3)),
        lambda s: s.world.is_valid(None),
        lambda s: faultnav.load_map(None),
        lambda s: faultnav.load_map(source("maps/paper.yaml"), start=("a", 1)),
        lambda s: faultnav.run(5),
        lambda s: faultnav.run(s, faults=object()),
        lambda s: faultnav.Scene(),
    ],
)
def test_wrong_types_raise_not_crash(paper, call):
    with pytest.raises((TypeError, ValueError)):
        call(paper)
