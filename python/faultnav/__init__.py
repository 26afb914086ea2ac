"""faultnav: fault-tolerant fuzzy motion planning for four-Mecanum-wheel robots.

The same code as the ``faultnav`` command-line tool, from Python::

    import faultnav
    scene = faultnav.load_map(faultnav.find_data_file("maps/paper.yaml"))
    result = faultnav.run(scene, faults="24")
    print(result.outcome, result.path_length_m)
    xs, ys = result.trajectory["x_m"], result.trajectory["y_m"]

Every bad input raises :class:`faultnav.Error` (a ``ValueError``) with the message the CLI prints.
"""

from __future__ import annotations

import os
import warnings
from typing import Any, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _faultnav
from ._faultnav import (
    ControllerParameters,
    Error,
    FdiParameters,
    FisEngine,
    HybridOptions,
    MotionCheck,
    RobotParameters,
    RouteParameters,
    RouteTracking,
    RunOptions,
    SafetyParameters,
    Scene,
    World,
    data_dir,
    default_run_options,
    find_data_file,
    hybrid_options_for,
)
from . import fis

__all__ = [
    "ControllerParameters",
    "Error",
    "FaultSet",
    "FdiParameters",
    "FisEngine",
    "HybridOptions",
    "MotionCheck",
    "RobotParameters",
    "RouteParameters",
    "RouteTracking",
    "RunOptions",
    "RunResult",
    "SafetyParameters",
    "Scene",
    "World",
    "bench",
    "data_dir",
    "default_run_options",
    "fault_table",
    "find_data_file",
    "hybrid_options_for",
    "fis",
    "load_map",
    "load_robot",
    "run",
    "verify",
]

#: The 11 controllable fault sets, in the paper's order of states (what ``faults="all"`` means).
CONTROLLABLE_FAULT_SETS = ("none", "1", "2", "3", "4", "12", "34", "23", "14", "13", "24")

PathLike = Union[str, "os.PathLike[str]"]
Numbers = Union[str, Sequence[float], np.ndarray]


def _floats(value: Optional[Numbers], name: str) -> Optional[list]:
    """A coordinate argument as floats ("a,b,c" is split at the commas), None when None."""
    if value is None:
        return None
    try:
        items = value.split(",") if isinstance(value, str) else np.asarray(value, dtype=float).ravel()
        return [float(v) for v in items]
    except (TypeError, ValueError) as e:
        raise Error(f"{name}: expected numbers, got {value!r}") from e


def _height(value: Optional[float], name: str) -> Optional[float]:
    if value is None:
        return None
    try:
        return float(value)
    except (TypeError, ValueError) as e:
        raise Error(f"{name}: expected a number of metres, got {value!r}") from e


def _path(value: Optional[PathLike]) -> str:
    return "" if value is None else os.fspath(value)


def _paths(values: Optional[Iterable[PathLike]]) -> list:
    if values is None:
        return []
    if isinstance(values, (str, os.PathLike)):
        return [os.fspath(values)]
    return [os.fspath(v) for v in values]


def _overrides(
    start: Optional[Numbers] = None,
    goal: Optional[Numbers] = None,
    bounds: Optional[Numbers] = None,
    min_obstacle_height: Optional[float] = None,
    max_obstacle_height: Optional[float] = None,
    model_paths: Optional[Iterable[PathLike]] = None,
    exclude_models: Optional[Iterable[str]] = None,
    skip_missing_models: bool = False,
) -> "_faultnav._Overrides":
    return _faultnav._Overrides(
        start=_floats(start, "start"),
        goal=_floats(goal, "goal"),
        bounds=_floats(bounds, "bounds"),
        min_obstacle_height=_height(min_obstacle_height, "min_obstacle_height"),
        max_obstacle_height=_height(max_obstacle_height, "max_obstacle_height"),
        model_paths=_paths(model_paths),
        exclude_models=[str(m) for m in (exclude_models or [])],
        skip_missing_models=bool(skip_missing_models),
    )


def load_map(
    path: PathLike,
    start: Optional[Numbers] = None,
    goal: Optional[Numbers] = None,
    bounds: Optional[Numbers] = None,
    robot: Optional[PathLike] = None,
    *,
    min_obstacle_height: Optional[float] = None,
    max_obstacle_height: Optional[float] = None,
    model_paths: Optional[Iterable[PathLike]] = None,
    exclude_models: Optional[Iterable[str]] = None,
    skip_missing_models: bool = False,
) -> Scene:
    """Loads a map as every faultnav command does: a scene YAML, a ROS map_server YAML, a Gazebo
    SDF world (.world, .sdf) or a bare mesh (STL, OBJ, DAE, ...).

    start: (x, y[, theta]) [m, m, rad]; goal: (x, y) [m]; bounds: (x_min, y_min, x_max, y_max) [m]
    (required for a bare mesh, else they override the map's). robot: a robot YAML (default: the
    map's, else the shipped omniRob). The height band (min/max_obstacle_height [m]) and the SDF
    options (model_paths, exclude_models, skip_missing_models) are the CLI's flags of the same
    names; each is checked (a bounds box with x_min < x_max, a band floor >= 0, model paths that
    exist). The missions' starts and goals are checked against the world. What loading passed over
    (an SDF include that does not resolve) is issued as a Python warning and kept in
    Scene.warnings.
    """
    overrides = _overrides(
        start, goal, bounds, min_obstacle_height, max_obstacle_height, model_paths, exclude_models, skip_missing_models
    )
    scene = _faultnav.load_map(os.fspath(path), overrides, _path(robot))
    for message in scene.warnings:
        warnings.warn(f"faultnav: {message}", stacklevel=2)
    return scene


def load_robot(path: Optional[PathLike] = None) -> RobotParameters:
    """A robot parameter YAML; None: the shipped default (robot/kuka_omnirob.yaml)."""
    return _faultnav.load_robot(_path(path))


class FaultSet:
    """A set of failed wheels: FaultSet("24"), FaultSet("none"), FaultSet([2, 4])."""

    def __init__(self, wheels: Union[str, Iterable[int], "FaultSet"] = "none", robot: Optional[RobotParameters] = None):
        if isinstance(wheels, FaultSet):
            text = str(wheels)
        elif isinstance(wheels, str):
            text = wheels
        else:
            text = "".join(str(int(w)) for w in sorted(wheels)) or "none"
        self._core = _faultnav._FaultSetCore(text)
        self._robot = robot
        self._analysis: Optional[dict] = None

    @property
    def failed(self) -> list:
        """The failed wheels, 1..4."""
        return list(self._core.failed)

    @property
    def mask(self) -> int:
        """Bit w-1 set when wheel w failed."""
        return self._core.mask

    @property
    def state(self) -> str:
        """The paper's state S1..S6."""
        return self._core.state

    @property
    def state_description(self) -> str:
        return self._core.state_description

    def analysis(self) -> dict:
        """The row of ``faultnav faults --json`` for this set (for the robot given, else the default)."""
        if self._analysis is None:
            robot = self._robot if self._robot is not None else load_robot()
            self._analysis = self._core.analysis(robot)
        return self._analysis

    @property
    def controllable(self) -> bool:
        """Whether the healthy wheels can still steer the robot anywhere (S1..S5)."""
        return bool(self.analysis()["controllable"])

    def __str__(self) -> str:
        return str(self._core)

    def __repr__(self) -> str:
        return f"FaultSet('{self}')  # {self.state}"

    def __eq__(self, other: object) -> bool:
        if isinstance(other, str):
            other = FaultSet(other)
        return isinstance(other, FaultSet) and self.mask == other.mask

    def __hash__(self) -> int:
        return self.mask


def fault_table(robot: Optional[Union[RobotParameters, PathLike]] = None) -> list:
    """The 16 rows of ``faultnav faults --json``: every fault set, its state and what it can drive."""
    if robot is None or not isinstance(robot, RobotParameters):
        robot = load_robot(robot)
    return _faultnav.fault_table(robot)


class RunResult:
    """The result of :func:`run`: the fields of ``faultnav run --json`` as attributes (outcome,
    reached, message, collisions, boundary_violations, path_length_m, min_clearance_m,
    time_to_goal_s, time_s, control_effort_N2m2s, steps, wall_time_s, state, faults,
    initial_faults, fault_schedule, fdi, mission) and ``trajectory``: a dict of NumPy arrays, one
    per column of trajectory.csv (time_s, x_m, y_m, theta_rad, vx_mps, vy_mps, omega_radps,
    tau1..4_Nm applied, cmd1..4_Nm commanded, goal_distance_m, obstacle_distance_m,
    obstacle_bearing_rad, attraction, repulsion, actual_faults, known_faults), with x, y and theta
    as short names of x_m, y_m and theta_rad."""

    def __init__(self, summary: dict, trajectory: dict):
        self._summary = summary
        trajectory = dict(trajectory)
        trajectory["x"] = trajectory["x_m"]
        trajectory["y"] = trajectory["y_m"]
        trajectory["theta"] = trajectory["theta_rad"]
        self.trajectory = trajectory

    def __getattr__(self, name: str) -> Any:
        summary = self.__dict__.get("_summary", {})
        if name in summary:
            return summary[name]
        raise AttributeError(f"RunResult has no field {name!r}")

    def __dir__(self) -> list:
        return sorted(set(super().__dir__()) | set(self._summary))

    def to_dict(self) -> dict:
        """What ``faultnav run --json`` prints, as a dict."""
        return dict(self._summary)

    def __repr__(self) -> str:
        s = self._summary
        clearance = "None" if s["min_clearance_m"] is None else f"{s['min_clearance_m']:.3f}"
        return (
            f"RunResult(outcome='{s['outcome']}', faults={s['faults']}, path_length_m={s['path_length_m']:.2f}, "
            f"min_clearance_m={clearance}, steps={s['steps']})"
        )


def _fault_set(wheels: Union[str, int, Iterable[int], "FaultSet"], name: str) -> "_faultnav._FaultSetCore":
    try:
        if isinstance(wheels, int) and not isinstance(wheels, bool):
            wheels = [wheels]
        return FaultSet(wheels)._core
    except Error as e:
        raise Error(f"{name}: {e}") from e


def _fault_event(event: Union[str, Tuple[float, Union[str, int, Iterable[int]]]]) -> tuple:
    """(time_s, wheels) or the CLI's "T:W"."""
    try:
        time_s, wheels = event.split(":", 1) if isinstance(event, str) else event
        time_s = float(time_s)
    except (TypeError, ValueError) as e:
        raise Error(f"fault_at: {event!r} must be (time_s, wheels), e.g. (12.5, '1'), or '12.5:1'") from e
    if not np.isfinite(time_s) or time_s < 0.0:
        raise Error(f"fault_at: time {time_s} must be finite and >= 0")
    core = _fault_set(wheels, "fault_at")
    if core.mask == 0:
        raise Error(f"fault_at: {event!r} names no wheel")
    return (time_s, core)


def _scene(scene: Union[Scene, PathLike]) -> Scene:
    return scene if isinstance(scene, Scene) else load_map(scene)


def _max_time(value: Optional[float]) -> Optional[float]:
    if value is None:
        return None
    value = float(value)
    if not np.isfinite(value) or value <= 0.0:
        raise Error(f"max_time_s: must be a finite positive number of seconds, got {value}")
    return value


def _index(value: int, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise Error(f"{name}: must be a non-negative integer, got {value!r}")
    return int(value)


def _planner(planner: str) -> str:
    if planner not in ("fuzzy", "hybrid"):
        raise Error(f"planner: '{planner}' is not fuzzy or hybrid")
    return planner


def _run_options(
    scene: Scene, options: Optional[RunOptions], overrides: Mapping[str, Any], controller: Mapping[str, Any]
) -> RunOptions:
    """options (else the scene's robot's defaults, with the exact obstacle distance in the
    trajectory as `faultnav run` records it) with the arguments given set over it."""
    if options is None:
        result = RunOptions.for_scene(scene)
        result.exact_obstacle_distance = True
    else:
        result = options.copy()
    for name, value in overrides.items():
        if value is not None:
            setattr(result, name, value)
    for name, value in controller.items():
        if value is not None:
            setattr(result.controller, name, value)
    return result


def run(
    scene: Union[Scene, PathLike],
    faults: Optional[Union[str, FaultSet, Iterable[int]]] = None,
    planner: str = "fuzzy",
    fault_at: Iterable[Union[str, Tuple[float, Union[str, int]]]] = (),
    mission: int = 0,
    *,
    options: Optional[RunOptions] = None,
    hybrid_options: Optional[HybridOptions] = None,
    seed: Optional[int] = None,
    max_time_s: Optional[float] = None,
    control_period_s: Optional[float] = None,
    influence_range_m: Optional[float] = None,
    repulsion_gain: Optional[float] = None,
    fdi: Optional[bool] = None,
    rules: Optional[PathLike] = None,
    out: Optional[PathLike] = None,
    plant_robot: Optional[Union[PathLike, RobotParameters]] = None,
    integration_step_s: Optional[float] = None,
) -> RunResult:
    """Drives one mission of the scene on the library's closed loop, as ``faultnav run``.

    faults: wheels failed from the start ("24", "none", FaultSet, [2, 4]); None: the map's.
    planner: "fuzzy" (the paper's controller) or "hybrid" (route guidance, re-planned when stuck).
    fault_at: wheels failing during the run, [(12.5, "1"), ...] or ["12.5:1"], added to the map's
    schedule. mission: index into scene.missions.
    options: a RunOptions to run with (default: RunOptions.for_scene(scene), the robot's defaults
    with the scene's goal tolerance and time limit); hybrid_options: a HybridOptions for the
    hybrid planner (default: HybridOptions.for_scene(scene)). Their attributes are the parameter
    tables' (docs/parameters.md), each checked against its range when set.
    The other keywords set one value over options: seed (sensor noise), max_time_s (time-out;
    RunOptions.max_sim_time_s), control_period_s, integration_step_s (the RK4 sub-step; 0: follow
    the robot), influence_range_m (d_o) and repulsion_gain (alpha) of options.controller, fdi
    (False: the controller knows the faults at once; RunOptions.use_fdi). rules: a directory with
    the two .fis files. out: also write the CLI's trajectory.csv, plots and result.json there.
    plant_robot: a robot (YAML path or RobotParameters) simulated instead of the scene's robot,
    which the controller still believes in (model error: mass, friction, torque; same footprint).
    """
    scene = _scene(scene)
    opts = _run_options(
        scene,
        options,
        {
            "seed": None if seed is None else _index(seed, "seed"),
            "max_sim_time_s": _max_time(max_time_s),
            "control_period_s": control_period_s,
            "integration_step_s": integration_step_s,
            "use_fdi": None if fdi is None else bool(fdi),
        },
        {"influence_range_m": influence_range_m, "repulsion_gain": repulsion_gain},
    )
    initial = _fault_set(scene.faults if faults is None else faults, "faults")
    schedule = [_fault_event(e) for e in scene.fault_schedule] + [_fault_event(e) for e in fault_at]
    if plant_robot is not None and not isinstance(plant_robot, RobotParameters):
        plant_robot = load_robot(plant_robot)
    summary, trajectory = _faultnav.drive(
        scene,
        planner=_planner(planner),
        mission=_index(mission, "mission"),
        faults=initial,
        schedule=schedule,
        options=opts,
        hybrid=HybridOptions.for_scene(scene) if hybrid_options is None else hybrid_options,
        rules=_path(rules),
        plant_robot=plant_robot,
        out=_path(out),
    )
    return RunResult(summary, trajectory)


def _step(value: Optional[float]) -> Optional[float]:
    if value is None:
        return None
    try:
        return float(value)
    except (TypeError, ValueError) as e:
        raise Error(f"integration_step_s: expected a number of seconds, got {value!r}") from e


def _fault_list(faults: Union[str, Iterable[Union[str, FaultSet]]]) -> list:
    """ "all" (the 11 controllable sets), "none,1,24" or a list of fault sets, as FaultSet values."""
    if isinstance(faults, str):
        faults = CONTROLLABLE_FAULT_SETS if faults == "all" else faults.split(",")
    sets = [_fault_set(f.strip() if isinstance(f, str) else f, "faults") for f in faults]
    if not sets:
        raise Error("faults: names no fault set")
    return sets


def _positive_int(value: int, name: str, top: int) -> int:
    if isinstance(value, bool) or int(value) != value or not 1 <= value <= top:
        raise Error(f"{name}: must be in 1..{top}")
    return int(value)


def verify(
    maps: Union[PathLike, Iterable[PathLike]],
    faults: Union[str, Iterable[Union[str, FaultSet]]] = "all",
    planner: str = "fuzzy",
    *,
    robot: Optional[PathLike] = None,
    jobs: int = 1,
    seed: int = 1,
    max_time_s: Optional[float] = None,
    rules: Optional[PathLike] = None,
    junit: Optional[PathLike] = None,
    progress: bool = False,
    plant_robot: Optional[PathLike] = None,
    integration_step_s: Optional[float] = None,
    **map_options: Any,
) -> list:
    """Runs every map x mission x fault set as ``faultnav verify --json`` and returns its cases:
    dicts with map, map_name, mission, faults, faults_name, state, passed, outcome, message,
    path_length_m, min_clearance_m and wall_time_s. A case passes when the goal is reached and an
    independent re-check of the trajectory finds no collision.

    faults: "all" (the 11 controllable sets) or a list ("none,1,24", ["1", "24"]); S6 sets fail.
    map_options: start, goal, bounds and the band and SDF options of :func:`load_map`, for every
    map. junit: also write JUnit XML there. progress: one line per case on stderr. plant_robot:
    the robot simulated while the controller believes each map's (or ``robot``), as
    ``--plant-robot``. integration_step_s: as ``--integration-step`` (default: follow the robot).
    """
    return _faultnav.verify(
        _paths(maps),
        overrides=_overrides(**map_options),
        robot=_path(robot),
        faults=_fault_list(faults),
        planner=_planner(planner),
        jobs=_positive_int(jobs, "jobs", 256),
        seed=int(seed),
        max_time_s=_max_time(max_time_s),
        rules=_path(rules),
        junit=_path(junit),
        progress=bool(progress),
        plant_robot=_path(plant_robot),
        integration_step_s=_step(integration_step_s),
    )


def bench(
    maps: Union[PathLike, Iterable[PathLike]],
    planners: Union[str, Iterable[str]] = _faultnav.DEFAULT_BENCH_PLANNERS,
    faults: Union[str, Iterable[Union[str, FaultSet]]] = "all",
    *,
    runs: int = 10,
    time_s: float = 5.0,
    memory_mb: float = 4096.0,
    jobs: int = 1,
    out: PathLike = "bench-out",
    shard: str = "1/1",
    seed: int = 1,
    progress: bool = False,
    robot: Optional[PathLike] = None,
    **map_options: Any,
) -> list:
    """The benchmark of ``faultnav bench``: the fuzzy planner against OMPL's geometric and
    kinodynamic planners under wheel faults, one worker process per unit. Writes the OMPL logs,
    summary.{md,csv,json} and plots into ``out`` and returns the summary rows (summary.json).

    planners: "fuzzy,RRTConnect,..." or a list; faults: "all" or a list of controllable sets;
    runs per planner and experiment; time_s and memory_mb: limits per planner run; shard "k/n".
    map_options: start, goal, bounds, robot and the band and SDF options of :func:`load_map`.
    """
    if not isinstance(planners, str):
        planners = ",".join(planners)
    return _faultnav.bench(
        _paths(maps),
        overrides=_overrides(**map_options),
        robot=_path(robot),
        planners=planners,
        faults=_fault_list(faults),
        runs=_positive_int(runs, "runs", 100000),
        time_s=float(time_s),
        memory_mb=float(memory_mb),
        jobs=_positive_int(jobs, "jobs", 256),
        out=os.fspath(out),
        shard=str(shard),
        seed=int(seed),
        progress=bool(progress),
    )
