// The harder maps of maps/ and the hybrid planner: every map's mission has a collision-free
// path (found by the route planner, re-checked independently), the paper's reactive
// controller is trapped where the issue says it is, and route guidance gets through.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

#include <ompl/util/RandomNumbers.h>

#include "faultnav/collision/planar_distance.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/ompl/fuzzy_planner.hpp"
#include "faultnav/ompl/hybrid_planner.hpp"
#include "faultnav/ompl/ompl_problem.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

// Routes come from RRTConnect: seed OMPL before it creates any generator (each ctest case
// is its own process), so a run repeats; FAULTNAV_TEST_SEED varies it.
const bool kOmplSeeded = [] {
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(test::seed() % 4000000000ULL + 1));
  return true;
}();

struct LoadedMap {
  Scenario scenario;
  MecanumModel model;
  CollisionWorld world;
};

LoadedMap load(const std::string& name) {
  Scenario scenario = load_scenario(test::source_path("maps/" + name + ".yaml"));
  const RobotParameters robot = load_robot_parameters(scenario.robot_file);
  CollisionWorld world = make_collision_world(scenario, robot);
  return {std::move(scenario), MecanumModel(robot), std::move(world)};
}

const FuzzyRuleBases& rules() {
  static const FuzzyRuleBases r = FuzzyRuleBases::load(test::source_path("planner/rules"));
  return r;
}

// A reference for check_motion that shares none of its method: no FCL and no conservative
// advancement, but the footprint rectangle against every ground polygon (separating axis
// test) and the bounds, at poses no footprint point moves more than 1 cm between.
bool sampled_motion_is_free(const CollisionWorld& world, const Pose2& a, const Pose2& b) {
  const Footprint& f = world.footprint();
  const double radius = 0.5 * std::hypot(f.length_m, f.width_m);
  const double turn = std::remainder(b.theta_rad - a.theta_rad, 2.0 * M_PI);
  const double sweep = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) + radius * std::abs(turn);
  const int steps = std::max(1, static_cast<int>(std::ceil(sweep / 0.01)));
  const auto polygons = world.ground_polygons();
  const Bounds2& bounds = world.bounds();
  for (int k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    const Pose2 p{a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m), a.theta_rad + t * turn};
    const PlanarRectangle footprint{{p.x_m, p.y_m}, p.theta_rad, 0.5 * f.length_m, 0.5 * f.width_m};
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0}) {
        const double cx = p.x_m + sx * footprint.half_length_m * std::cos(p.theta_rad) -
                          sy * footprint.half_width_m * std::sin(p.theta_rad);
        const double cy = p.y_m + sx * footprint.half_length_m * std::sin(p.theta_rad) +
                          sy * footprint.half_width_m * std::cos(p.theta_rad);
        if (!bounds.contains(cx, cy)) return false;
      }
    }
    for (const auto& polygon : polygons) {
      if (rectangle_polygon_overlap(footprint, polygon)) return false;
    }
  }
  return true;
}

const std::vector<std::string> kMaps{"paper",  "u_trap",    "maze",   "narrow_passage", "goal_near_wall",
                                     "forest", "warehouse", "office", "house",          "building"};

TEST(Maps, TheSampledReferenceSeesWalls) {
  const LoadedMap paper = load("paper");
  EXPECT_TRUE(sampled_motion_is_free(paper.world, {10, 10, 0}, {12, 10, 0.5}));
  EXPECT_FALSE(sampled_motion_is_free(paper.world, {10, 10, M_PI / 4}, {35, 35, M_PI / 4}));  // wall between
  EXPECT_FALSE(sampled_motion_is_free(paper.world, {10, 10, 0}, {-5, 10, 0}));                // out of bounds
}

TEST(Maps, EveryMissionHasACollisionFreePath) {
  for (const auto& name : kMaps) {
    SCOPED_TRACE(name);
    const LoadedMap m = load(name);
    ASSERT_FALSE(m.scenario.missions.empty());
    validate_missions(m.scenario, m.world);
    const Mission& mission = m.scenario.missions[0];
    // A time limit the searches end within, also under the sanitizers.
    const auto route = plan_route(m.world, mission.start, mission.goal, m.scenario.goal_tolerance_m, 0.0, 60.0);
    ASSERT_TRUE(route.has_value());
    // Re-check the route independently of the planner's own motion check.
    Pose2 previous = mission.start;
    for (std::size_t i = 1; i < route->size(); ++i) {
      ASSERT_TRUE(sampled_motion_is_free(m.world, (*route)[i - 1], (*route)[i])) << "segment " << i;
      previous = (*route)[i];
    }
    EXPECT_LE(std::hypot(previous.x_m - mission.goal.x(), previous.y_m - mission.goal.y()),
              m.scenario.goal_tolerance_m);
  }
}

TEST(Maps, ScaleMapIsLargeAndLoadsQuickly) {
  const auto start = std::chrono::steady_clock::now();
  const LoadedMap m = load("warehouse");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(m.world.obstacles().size(), 5000U);
  EXPECT_GE(m.world.bounds().width_m(), 200.0);
  EXPECT_GE(m.world.bounds().height_m(), 200.0);
  EXPECT_LT(seconds, 30.0);  // interactive; docs/hybrid.md gives the Release figure
}

TEST(Hybrid, RouteParametersAreChecked) {
  HybridOptions h;
  EXPECT_NO_THROW(validate(h, "test"));
  h.route.tree.goal_bias = 0.8;  // with seed_bias 0.3: more than every sample
  EXPECT_THROW(validate(h, "test"), Error);
  h = {};
  h.route.tree.min_hop_m = 6.0;  // above max_hop_m
  EXPECT_THROW(validate(h, "test"), Error);
  RouteParameters bad;
  bad.passages.spacing_m = std::nan("");
  const LoadedMap m = load("u_trap");
  EXPECT_THROW(
      (void)plan_route(m.world, m.scenario.missions[0].start, m.scenario.missions[0].goal, 0.5, 0.3, 1.0, nullptr, bad),
      Error);
}

TEST(Hybrid, RouteClearanceFollowsTheFaultSet) {
  const HybridOptions o;
  EXPECT_EQ(route_clearance_m(FaultSet{}, o), o.full_mobility_clearance_m);
  EXPECT_EQ(route_clearance_m(FaultSet::parse("3"), o), o.full_mobility_clearance_m);
  for (const char* s : {"12", "23", "13"})
    EXPECT_EQ(route_clearance_m(FaultSet::parse(s), o), o.reduced_mobility_clearance_m);
}

TEST(Hybrid, GetsOutOfTrapsThePaperControllerIsStuckIn) {
  struct Case {
    const char* map;
    const char* faults;
  };
  for (const Case c : {Case{"u_trap", "none"}, Case{"u_trap", "24"}, Case{"narrow_passage", "14"}, Case{"maze", "2"},
                       Case{"office", "3"}, Case{"house", "24"}, Case{"building", "1"}}) {
    SCOPED_TRACE(std::string(c.map) + " faults " + c.faults);
    const LoadedMap m = load(c.map);
    RunOptions o;
    o.goal_tolerance_m = m.scenario.goal_tolerance_m;
    const RunResult fuzzy =
        run_closed_loop(m.model, m.world, rules(), m.scenario.missions[0], FaultSet::parse(c.faults), {}, o);
    // Detect, don't hang: the trap ends as stuck, long before the time-out.
    EXPECT_EQ(fuzzy.outcome, Outcome::stuck) << fuzzy.message;
    EXPECT_LT(fuzzy.time_s, o.max_sim_time_s / 2);
    // A generous planning budget: RRTConnect stops at its first route (milliseconds in
    // Release), but the maze takes seconds under the sanitizers.
    HybridOptions h;
    h.route_time_s = 20.0;
    const HybridRunResult hybrid =
        run_hybrid(m.model, m.world, rules(), m.scenario.missions[0], FaultSet::parse(c.faults), {}, o, h);
    EXPECT_EQ(hybrid.run.outcome, Outcome::reached) << hybrid.run.message;
    EXPECT_EQ(hybrid.run.collisions, 0);
    EXPECT_EQ(hybrid.run.boundary_violations, 0);
    for (const auto& s : hybrid.run.trajectory) ASSERT_TRUE(m.world.is_valid(s.state.pose)) << "t = " << s.time_s;
    EXPECT_FALSE(hybrid.routes.empty());
  }
}

// The untracked scheme (an any-heading SE(2) route, the fuzzy controller steering to via points
// on it) stays a working option.
TEST(Hybrid, UntrackedRoutesAreFollowedByViaPoints) {
  const LoadedMap m = load("u_trap");
  RunOptions o;
  o.goal_tolerance_m = m.scenario.goal_tolerance_m;
  HybridOptions h;
  h.track_route = false;
  h.route_time_s = 20.0;
  const HybridRunResult r = run_hybrid(m.model, m.world, rules(), m.scenario.missions[0], FaultSet{}, {}, o, h);
  EXPECT_EQ(r.run.outcome, Outcome::reached) << r.run.message;
  EXPECT_EQ(r.run.collisions, 0);
  ASSERT_FALSE(r.routes.empty());
  for (const auto& s : r.run.trajectory) ASSERT_TRUE(m.world.is_valid(s.state.pose)) << "t = " << s.time_s;
}

TEST(Hybrid, DriveKinematicsTurnAboutAStillPivotAndDriveAlongARealizableAxis) {
  const LoadedMap m = load("paper");
  for (const FaultSet faults : all_fault_sets()) {
    if (!analyze(m.model, faults).controllable) continue;
    SCOPED_TRACE(faults.to_string());
    const DriveKinematics k = drive_kinematics(m.model, faults);
    // Driving along the axis is a motion the healthy wheels make in steady state.
    const BodyVector drive(k.drive_axis.x(), k.drive_axis.y(), 0.0);
    EXPECT_LT((k.realizable * drive - drive).norm(), 1e-9);
    // Turning: the realizable twist with ω = 1 leaves the pivot still.
    const BodyVector turn =
        k.realizable * BodyVector(k.turn_lateral_mps_per_radps.x(), k.turn_lateral_mps_per_radps.y(), 1.0);
    const Eigen::Vector2d pivot_velocity = turn.head<2>() + turn.z() * Eigen::Vector2d(-k.pivot_m.y(), k.pivot_m.x());
    EXPECT_LT(pivot_velocity.norm(), 1e-9);
    const PaperState state = classify(faults);
    if (state == PaperState::S3 || state == PaperState::S4) {
      EXPECT_GT(k.pivot_m.norm(), 0.1);
      EXPECT_LT(std::abs(k.pivot_m.dot(Eigen::Vector2d(-k.drive_axis.y(), k.drive_axis.x()))), 1e-9);  // on the axis
      EXPECT_FALSE(k.reversible);
      EXPECT_TRUE(route_drive_kinematics(m.model, faults).reversible);
    } else {
      EXPECT_EQ(k.pivot_m.norm(), 0.0);
    }
  }
}

// A 10 x 6 m room split by a 0.3 m wall at x = 5 with a door centred on y = 3. At 1.5 m (the
// default) a diagonally driving (S5) omniRob, which sweeps 1.34 m, passes only straight through
// the middle, with its body at 45°.
CollisionWorld door_world(const RobotParameters& robot, double door_m = 1.5) {
  const double jamb_m = 3.0 - 0.5 * door_m;  // each wall piece's length
  std::vector<Obstacle> walls;
  walls.push_back({"lower", BoxObstacle{5.0, 0.5 * jamb_m, 0.3, jamb_m, 0.0, 0.0, 1.0}});
  walls.push_back({"upper", BoxObstacle{5.0, 6.0 - 0.5 * jamb_m, 0.3, jamb_m, 0.0, 0.0, 1.0}});
  return CollisionWorld(Bounds2{0.0, 0.0, 10.0, 6.0}, std::move(walls),
                        Footprint{robot.footprint_length_m, robot.footprint_width_m});
}

// Re-checks a tracked route independently: at every pose, a turn about the pivot (in 64 chords)
// to the heading of the next pose, then a straight drive, each keeping `clearance_m`.
void expect_drivable(const CollisionWorld& world, const DriveKinematics& k, const std::vector<Pose2>& route,
                     double clearance_m) {
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Pose2& a = route[i - 1];
    const Pose2& b = route[i];
    const Eigen::Vector2d qa = world_point(a, k.pivot_m);
    const Eigen::Vector2d qb = world_point(b, k.pivot_m);
    const SegmentDrive d = segment_drive(k, a.theta_rad, qa, qb);
    EXPECT_NEAR(wrap_angle(d.heading_rad - b.theta_rad), 0.0, 1e-9)
        << "pose " << i << " has the heading it arrives with";
    const double turn = wrap_angle(d.heading_rad - a.theta_rad);
    for (int c = 0; c < 64; ++c) {
      const Pose2 p0 = pose_with_point_at(qa, a.theta_rad + turn * c / 64.0, k.pivot_m);
      const Pose2 p1 = pose_with_point_at(qa, a.theta_rad + turn * (c + 1) / 64.0, k.pivot_m);
      ASSERT_TRUE(check_motion(world, p0, p1, clearance_m).free) << "turn before segment " << i;
    }
    ASSERT_TRUE(check_motion(world, pose_with_point_at(qa, d.heading_rad, k.pivot_m), b, clearance_m).free)
        << "segment " << i;
  }
}

TEST(Hybrid, TrackedRoutesAreDrivableTheWayTheFollowerDrives) {
  const LoadedMap m = load("paper");
  const CollisionWorld world = door_world(m.model.parameters());
  const Pose2 start{2.0, 3.0, 0.0};
  const Eigen::Vector2d goal(8.0, 3.0);
  for (const char* text : {"none", "13", "24", "12", "14"}) {
    SCOPED_TRACE(text);
    const DriveKinematics k = route_drive_kinematics(m.model, FaultSet::parse(text));
    // 6 cm: what the door leaves the S5 robot (a larger margin would only be given up after
    // the planning time runs out).
    const auto route = plan_route(world, start, goal, 0.3, 0.06, 10.0, &k);
    ASSERT_TRUE(route.has_value());
    expect_drivable(world, k, *route, 1e-4);
    EXPECT_LE(std::hypot(route->back().x_m - goal.x(), route->back().y_m - goal.y()), 0.3);
  }
}

// The office's doors leave a robot driving straight through 0.36 m a side: the route keeps the
// full 0.3 m margin wanted with no fault (RRTConnect, given 40 ms per margin, settled for 7.5 cm),
// and every two-wheel set still gets through with what the doors leave it.
TEST(Hybrid, OfficeRoutesKeepTheMarginTheDoorsLeaveRoomFor) {
  const LoadedMap m = load("office");
  const Mission& mission = m.scenario.missions.at(0);
  const HybridOptions options;
  for (const char* text : {"none", "1", "24", "12", "14"}) {
    SCOPED_TRACE(text);
    const FaultSet faults = FaultSet::parse(text);
    const DriveKinematics k = route_drive_kinematics(m.model, faults);
    // A time limit the budgets end the searches within, also under the sanitizers.
    const auto route = plan_route(m.world, mission.start, mission.goal, m.scenario.goal_tolerance_m,
                                  route_clearance_m(faults, options), 60.0, &k);
    ASSERT_TRUE(route.has_value());
    const bool drives_straight = faults.count() < 2;
    expect_drivable(m.world, k, *route, drives_straight ? 0.3 - 1e-6 : 0.03 - 1e-6);
  }
}

// The route tree is seeded by its problem, so a case plans the same route alone (`run`) as
// after other cases in one process (`verify`): the maze's S5 route needs the tree.
// The searches stop at sample budgets, with a time limit only as a guard: the first margin's
// tree finds this route in 0.4 s in a Release build, about 3 s under ASan; with a 2 s time
// budget, a slow CI machine got another margin's route. The limit here is far above that, so
// the test stays about the seed on any machine.
TEST(Hybrid, ARouteDoesNotDependOnWhatWasPlannedBefore) {
  const LoadedMap m = load("maze");
  const Mission& mission = m.scenario.missions.at(0);
  HybridOptions options;
  options.route_time_s = 60.0;
  const FaultSet faults = FaultSet::parse("24");
  const DriveKinematics k = route_drive_kinematics(m.model, faults);
  const auto plan = [&] {
    return plan_route(m.world, mission.start, mission.goal, m.scenario.goal_tolerance_m,
                      route_clearance_m(faults, options), options.route_time_s, &k);
  };
  const auto first = plan();
  ompl::RNG other;  // draws from OMPL's seed sequence, as an earlier case's planner would
  for (int i = 0; i < 100; ++i) (void)other.uniform01();
  (void)plan_route(m.world, mission.start, mission.goal, m.scenario.goal_tolerance_m, 0.3, 0.05);
  const auto second = plan();
  ASSERT_TRUE(first.has_value());
  ASSERT_TRUE(second.has_value());
  ASSERT_EQ(first->size(), second->size());
  for (std::size_t i = 0; i < first->size(); ++i) {
    EXPECT_EQ((*first)[i].x_m, (*second)[i].x_m) << i;
    EXPECT_EQ((*first)[i].y_m, (*second)[i].y_m) << i;
    EXPECT_EQ((*first)[i].theta_rad, (*second)[i].theta_rad) << i;
  }
}

// The tree's sample budget, not the time limit, decides the route: the maze's S5 route needs
// 20 600 samples at its first margin; with 10 000 that margin fails whatever the time limit, and
// the route comes from the next margin.
TEST(Hybrid, TheSampleBudgetNotTheTimeLimitDecidesTheRoute) {
  const LoadedMap m = load("maze");
  const Mission& mission = m.scenario.missions.at(0);
  const FaultSet faults = FaultSet::parse("24");
  const DriveKinematics k = route_drive_kinematics(m.model, faults);
  const auto plan = [&](long samples, double limit_s) {
    RouteParameters p;
    p.tree.samples = samples;
    auto route = plan_route(m.world, mission.start, mission.goal, m.scenario.goal_tolerance_m,
                            route_clearance_m(faults, HybridOptions{}), limit_s, &k, p);
    if (!route) ADD_FAILURE() << samples << " samples, " << limit_s << " s: no route";
    return route.value_or(std::vector<Pose2>{});
  };
  const auto same = [](const std::vector<Pose2>& a, const std::vector<Pose2>& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const Pose2& p, const Pose2& q) {
             return p.x_m == q.x_m && p.y_m == q.y_m && p.theta_rad == q.theta_rad;
           });
  };
  const auto small_budget = plan(10000, 20.0);
  EXPECT_TRUE(same(small_budget, plan(10000, 80.0)));
  EXPECT_FALSE(same(small_budget, plan(RouteParameters{}.tree.samples, 20.0)));
}

// The 1.5 m AGV on a shipped map, with the options derived from it.
struct AgvMap {
  Scenario scenario;
  RobotParameters robot = load_robot_parameters(test::source_path("robot/heavy_agv.yaml"));
  CollisionWorld world;
  HybridOptions options = hybrid_options_for(robot);
  explicit AgvMap(const std::string& name)
      : scenario(load_scenario(test::source_path("maps/" + name + ".yaml"))),
        world(make_collision_world(scenario, robot)) {}
  // The route for the first mission under `faults`; checked drivable with `margin_m` and
  // ending within the goal tolerance. The time limit is one the budgets end the searches
  // within, also under the sanitizers.
  std::optional<std::vector<Pose2>> route(FaultSet faults, const RouteParameters& parameters, double margin_m) const {
    const Mission& mission = scenario.missions.at(0);
    const DriveKinematics k = route_drive_kinematics(MecanumModel(robot), faults);
    constexpr double kTimeS = 120.0;
    auto route = plan_route(world, mission.start, mission.goal, scenario.goal_tolerance_m,
                            route_clearance_m(faults, options), kTimeS, &k, parameters);
    if (route) {
      expect_drivable(world, k, *route, margin_m);
      EXPECT_LE(std::hypot(route->back().x_m - mission.goal.x(), route->back().y_m - mission.goal.y()),
                scenario.goal_tolerance_m);
    }
    return route;
  }
};

// How often the route reverses its drive.
int reversals(const DriveKinematics& k, const std::vector<Pose2>& route) {
  int count = 0;
  double previous_sign = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Pose2& a = route[i - 1];
    const SegmentDrive d = segment_drive(k, a.theta_rad, world_point(a, k.pivot_m), world_point(route[i], k.pivot_m));
    count += previous_sign != 0.0 && d.sign != previous_sign ? 1 : 0;
    previous_sign = d.sign;
  }
  return count;
}

// The 1.5 m AGV's S3/S4 sets turn about a pivot 0.88 m off centre, sweeping a 3.05 m circle, in
// the maze's 2 m corridors: the pivot tree finds no route, the shuffle search does (turns of a
// few degrees between short drives), and the route is drivable with the margin.
TEST(Hybrid, AnOffsetPivotShufflesWhereItHasNoRoomToTurn) {
  const AgvMap maze("maze");
  const double margin_m = maze.options.route.margins.smallest_offset_pivot_m - 1e-6;
  for (const char* text : {"12", "23"}) {
    SCOPED_TRACE(text);
    const FaultSet faults = FaultSet::parse(text);
    const DriveKinematics k = route_drive_kinematics(MecanumModel(maze.robot), faults);
    ASSERT_GT(k.pivot_m.norm(), 0.8);
    const auto route = maze.route(faults, maze.options.route, margin_m);
    ASSERT_TRUE(route.has_value());
    // S3's body lies wholly to one side of its pivot: it turns in the corridor by reversing.
    if (faults == FaultSet::parse("12")) {
      EXPECT_GT(reversals(k, *route), 0);
    }
  }
  // Without the shuffle search (a budget of one expansion) there is no route: the pivot tree
  // alone fails.
  RouteParameters tree_only = maze.options.route;
  tree_only.shuffle.expansions = 1;
  EXPECT_FALSE(maze.route(FaultSet::parse("12"), tree_only, margin_m).has_value());
}

// S5 drives along the AGV's body diagonal, across which it is 1.70 m, and the office's doors are
// 1.5 m: it gets through each door only by zig-zagging (turn a little, drive, turn back), which
// the shuffle search finds, keeping its own margin floor.
TEST(Hybrid, ADiagonalDriveWiderThanTheDoorZigZagsThroughIt) {
  const AgvMap office("office");
  const auto route =
      office.route(FaultSet::parse("13"), office.options.route, office.options.route.shuffle.smallest_margin_m - 1e-6);
  EXPECT_TRUE(route.has_value());
}

// The shuffle search's tuning is checked with the rest.
TEST(Hybrid, ShuffleParametersAreChecked) {
  const std::vector<void (*)(RouteParameters&)> changes{
      [](RouteParameters& p) { p.shuffle.heading_bins = 4; },
      [](RouteParameters& p) { p.shuffle.step_m = 0.0; },
      [](RouteParameters& p) { p.shuffle.cell_m = -0.1; },
      [](RouteParameters& p) { p.shuffle.heuristic_weight = 0.5; },
      [](RouteParameters& p) { p.shuffle.cusp_cost_m = std::nan(""); },
      [](RouteParameters& p) { p.shuffle.budget_factor = 0.0; },
      [](RouteParameters& p) { p.shuffle.expansions = 0; },
      [](RouteParameters& p) { p.tree.samples = -1; },
      [](RouteParameters& p) { p.shuffle.smallest_margin_m = -0.05; },
  };
  for (std::size_t i = 0; i < changes.size(); ++i) {
    RouteParameters p;
    changes[i](p);
    EXPECT_THROW(validate(p, "test"), Error) << "change " << i;
  }
  EXPECT_NO_THROW(validate(RouteParameters{}, "test"));
}

// A door narrower than the robot: no fault set gets through, and the planner says so.
TEST(Hybrid, NoRouteThroughADoorNarrowerThanTheRobot) {
  const LoadedMap m = load("paper");
  const RobotParameters& robot = m.model.parameters();
  const CollisionWorld world = door_world(robot, 0.6);  // narrower than the robot
  for (const char* text : {"none", "24", "12"}) {
    SCOPED_TRACE(text);
    const DriveKinematics k = route_drive_kinematics(m.model, FaultSet::parse(text));
    EXPECT_FALSE(plan_route(world, {2.0, 3.0, 0.0}, {8.0, 3.0}, 0.3, 0.3, 0.2, &k).has_value());
  }
}

// A mission with no route from its start ends as no_route, saying where the way is narrowest;
// it drives nowhere, so it reports no clearance (not 0, which would read as contact), as an
// uncontrollable fault set does.
TEST(Hybrid, AMissionWithNoRouteReportsNoClearance) {
  const LoadedMap m = load("paper");
  const RobotParameters& robot = m.model.parameters();
  const CollisionWorld world = door_world(robot, 0.6);  // narrower than the robot
  Mission mission;
  mission.start = {2.0, 3.0, 0.0};
  mission.goal = {8.0, 3.0};
  RunOptions o = default_run_options(robot);
  o.goal_tolerance_m = 0.3;
  HybridOptions h = hybrid_options_for(robot);
  h.route_time_s = 0.2;
  const HybridRunResult r = run_hybrid(m.model, world, rules(), mission, FaultSet{}, {}, o, h);
  EXPECT_EQ(r.run.outcome, Outcome::no_route);
  EXPECT_NE(r.run.message.find("narrowest passage on the way is at (4."), std::string::npos) << r.run.message;
  EXPECT_NE(r.run.message.find("keeps at most 0.000 m and needs 0.030 m"), std::string::npos) << r.run.message;
  EXPECT_EQ(r.run.steps, 0);
  EXPECT_FALSE(r.run.min_clearance_m.has_value());
  const RunResult three = run_closed_loop(m.model, world, rules(), mission, FaultSet::parse("123"), {}, o);
  EXPECT_EQ(three.outcome, Outcome::uncontrollable);
  EXPECT_FALSE(three.min_clearance_m.has_value());
}

// The caller's stop request (an OMPL termination condition) ends a route search at once: the
// run is cancelled, not stuck.
TEST(Hybrid, AStopRequestCancelsTheRouteSearch) {
  const AgvMap maze("maze");
  const Mission& mission = maze.scenario.missions.at(0);
  const MecanumModel model(maze.robot);
  RunOptions o = run_options_for(maze.scenario, default_run_options(maze.robot));
  int polls = 0;
  o.stop_requested = [&polls] { return ++polls > 20; };
  const auto begin = std::chrono::steady_clock::now();
  const HybridRunResult r = run_hybrid(model, maze.world, rules(), mission, FaultSet::parse("12"), {}, o, maze.options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_EQ(r.run.outcome, Outcome::cancelled) << r.run.message;
  EXPECT_LT(seconds, 2.0);  // the same search runs for seconds unstopped (Hybrid.AnOffsetPivotShuffles...)
}

// Through door_world from one side to the other, checking what every door run must show:
// the goal reached with no contact, every recorded pose valid.
struct DoorMission {
  LoadedMap map = load("paper");
  CollisionWorld world = door_world(map.model.parameters());
  Mission mission;
  RunOptions options;
  HybridOptions hybrid;
  DoorMission() {
    mission.name = "door";
    mission.start = {2.0, 3.0, 0.0};
    mission.goal = Eigen::Vector2d(8.0, 3.0);
    options.max_sim_time_s = 120.0;
    hybrid.route_time_s = 10.0;
    hybrid.full_mobility_clearance_m = hybrid.reduced_mobility_clearance_m = 0.06;  // what the door leaves S5
  }
  HybridRunResult drive(FaultSet initial, const std::vector<FaultEvent>& schedule) const {
    HybridRunResult r = run_hybrid(map.model, world, rules(), mission, initial, schedule, options, hybrid);
    EXPECT_EQ(r.run.outcome, Outcome::reached) << r.run.message;
    EXPECT_EQ(r.run.collisions, 0);
    const auto invalid = std::count_if(r.run.trajectory.begin(), r.run.trajectory.end(),
                                       [&](const TrajectorySample& s) { return !world.is_valid(s.state.pose); });
    EXPECT_EQ(invalid, 0) << "recorded poses in contact";
    return r;
  }
};

TEST(Hybrid, DiagonalRobotTracksItsRouteThroughADoor) {
  // The case that failed before routes were planned for the drive kinematics: S5 at a 1.5 m door.
  const DoorMission door;
  for (const char* text : {"13", "12"}) {
    SCOPED_TRACE(text);
    (void)door.drive(FaultSet::parse(text), {});
  }
}

TEST(Hybrid, NewFaultBeforeADoorBrakesAndReplansForTheWheelsLeft) {
  // Driving at speed toward the door when the pair fails: the S1 route's heading does not fit
  // the door for the wheels left, so the robot must stop and get a route for them.
  const DoorMission door;
  for (const char* text : {"13", "12"}) {
    SCOPED_TRACE(text);
    const HybridRunResult r = door.drive(FaultSet{}, {{2.0, FaultSet::parse(text)}});
    EXPECT_GE(r.fault_replans, 1);
    EXPECT_EQ(r.replans, 0);  // a fault re-plan is not a stuck re-plan
    EXPECT_EQ(r.routes.size(), static_cast<std::size_t>(1 + r.fault_replans));
  }
}

TEST(Hybrid, MidRunFaultIsHandledAcrossLegs) {
  const LoadedMap m = load("u_trap");
  RunOptions o;
  const std::vector<FaultEvent> schedule{{10.0, FaultSet::parse("3")}};
  const HybridRunResult r = run_hybrid(m.model, m.world, rules(), m.scenario.missions[0], FaultSet{}, schedule, o);
  EXPECT_EQ(r.run.outcome, Outcome::reached) << r.run.message;
  EXPECT_EQ(r.run.faults, FaultSet::parse("3"));
  ASSERT_EQ(r.run.fdi.detections.size(), 1U);
  ASSERT_TRUE(r.run.fdi.detections[0].latency_s().has_value());
  EXPECT_LT(*r.run.fdi.detections[0].latency_s(), 0.1);
}

TEST(Hybrid, AsAnOmplPlannerItSolvesTheControlProblem) {
  const LoadedMap m = load("u_trap");
  auto model = std::make_shared<const MecanumModel>(m.model);
  auto world = std::make_shared<const CollisionWorld>(make_collision_world(m.scenario, m.model.parameters()));
  auto rule_bases = std::make_shared<const FuzzyRuleBases>(rules());
  auto setup = make_control_setup(model, world, m.scenario.missions[0], FaultSet::parse("13"), 0.5);
  auto planner =
      std::make_shared<FuzzyControlPlanner>(setup->getSpaceInformation(), model, world, rule_bases, "hybrid");
  planner->params().setParam("hybrid", "1");
  EXPECT_TRUE(planner->hybrid());
  setup->setPlanner(planner);
  ASSERT_EQ(setup->solve(10.0), ompl::base::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(setup->getSolutionPath().check());
}

}  // namespace
}  // namespace faultnav
