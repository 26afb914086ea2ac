// faultnav's controller as an OMPL planner (geometric and control), the kinodynamic problem
// OMPL's planners share with it, and route following with via points.

#include <gtest/gtest.h>

#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>

#include <ompl/util/Console.h>
#include <chrono>
#include <cmath>
#include <memory>
#include <tuple>

#include <fmt/format.h>

#include "faultnav/core/error.hpp"
#include "faultnav/ompl/fuzzy_planner.hpp"
#include "faultnav/ompl/hybrid_planner.hpp"
#include "faultnav/ompl/ompl_problem.hpp"
#include "faultnav/ompl/planner_benchmark.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;

struct Problem {
  Scenario scenario = load_scenario(test::source_path("maps/paper.yaml"));
  std::shared_ptr<const MecanumModel> model =
      std::make_shared<const MecanumModel>(load_robot_parameters(scenario.robot_file));
  std::shared_ptr<const CollisionWorld> world =
      std::make_shared<const CollisionWorld>(make_collision_world(scenario, model->parameters()));
  std::shared_ptr<const FuzzyRuleBases> rules =
      std::make_shared<const FuzzyRuleBases>(FuzzyRuleBases::load(test::source_path("planner/rules")));
};

const Problem& paper() {
  static const Problem problem;
  return problem;
}

// OMPL's own bounds test lets a NaN through; faultnav's checkers and factories do not.
TEST(OmplProblem, NonFiniteStatesAndParametersAreRefused) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto& p = paper();
  auto setup = make_control_setup(p.model, p.world, p.scenario.missions[0], FaultSet{}, 0.5);
  const auto& si = setup->getSpaceInformation();
  ob::ScopedState<> state(si->getStateSpace());
  const RobotState free{p.scenario.missions[0].start, {0.1, 0.0, 0.0}};
  set_robot_state(state.get(), free);
  EXPECT_TRUE(si->isValid(state.get()));
  for (int field = 0; field < 3; ++field) {
    RobotState bad = free;
    (field == 0 ? bad.twist.vx_mps : field == 1 ? bad.twist.vy_mps : bad.twist.omega_radps) = std::nan("");
    set_robot_state(state.get(), bad);
    double distance = 0.0;
    EXPECT_FALSE(si->isValid(state.get())) << field;
    EXPECT_FALSE(si->getStateValidityChecker()->isValid(state.get(), distance)) << field;
  }
  Mission nan_start = p.scenario.missions[0];
  nan_start.start.theta_rad = std::nan("");
  EXPECT_THROW((void)make_geometric_setup(p.world, nan_start, 0.5), Error);
  EXPECT_THROW((void)make_control_setup(p.model, p.world, nan_start, FaultSet{}, 0.5), Error);
  Mission nan_goal = p.scenario.missions[0];
  nan_goal.goal.x() = std::nan("");
  EXPECT_THROW((void)make_geometric_setup(p.world, nan_goal, 0.5), Error);
  EXPECT_THROW((void)make_geometric_setup(p.world, p.scenario.missions[0], 0.0), Error);
  KinodynamicSettings bad_settings;
  bad_settings.projection_cell_m = std::nan("");
  EXPECT_THROW((void)make_control_setup(p.model, p.world, p.scenario.missions[0], FaultSet{}, 0.5, bad_settings),
               Error);
  bad_settings = {};
  bad_settings.min_control_steps = 0;
  EXPECT_THROW((void)make_control_setup(p.model, p.world, p.scenario.missions[0], FaultSet{}, 0.5, bad_settings),
               Error);
  EXPECT_THROW(ClearanceMotionValidator(si, p.world, std::nan("")), Error);
  EXPECT_THROW(ClearanceMotionValidator(si, p.world, -1.0), Error);
}

TEST(FuzzyPlanner, GeometricProblemGivesAValidExactPath) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const auto& p = paper();
  auto setup = make_geometric_setup(p.world, p.scenario.missions[0], 0.5);
  auto planner = std::make_shared<FuzzyPlanner>(setup->getSpaceInformation(), p.model, p.world, p.rules);
  planner->params().setParam("faults", "24");
  EXPECT_EQ(planner->faults(), FaultSet::parse("24"));
  EXPECT_EQ(planner->params().getParam("faults")->getValue(), "24");
  EXPECT_FALSE(planner->run_options().exact_obstacle_distance);
  planner->params().setParam("exact_obstacle_distance", "1");
  EXPECT_TRUE(planner->run_options().exact_obstacle_distance);
  setup->setPlanner(planner);
  ASSERT_EQ(setup->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  auto& path = setup->getSolutionPath();
  EXPECT_TRUE(path.check());
  EXPECT_TRUE(setup->getGoal()->isSatisfied(path.getStates().back()));
  EXPECT_EQ(planner->last_run().outcome, Outcome::reached);
  // The path is the trajectory the robot drove: its planar length is the run's.
  double length = 0.0;
  for (std::size_t i = 1; i < path.getStateCount(); ++i) {
    const Pose2 a = pose_of(*setup->getStateSpace(), path.getState(i - 1));
    const Pose2 b = pose_of(*setup->getStateSpace(), path.getState(i));
    length += std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
  }
  EXPECT_NEAR(length, planner->last_run().path_length_m, 0.05 * length);
  EXPECT_DOUBLE_EQ(planar_path_length_m(path), length);
  // The run is reachable from the setup's planner.
  ASSERT_NE(last_fuzzy_run(setup->getPlanner()), nullptr);
  EXPECT_EQ(last_fuzzy_run(setup->getPlanner())->path_length_m, planner->last_run().path_length_m);
  EXPECT_EQ(last_fuzzy_run(nullptr), nullptr);
}

TEST(FuzzyPlanner, ControlProblemGivesAPathControlThatChecks) {
  const auto& p = paper();
  auto setup = make_control_setup(p.model, p.world, p.scenario.missions[0], FaultSet::parse("13"), 0.5);
  auto planner = std::make_shared<FuzzyControlPlanner>(setup->getSpaceInformation(), p.model, p.world, p.rules);
  EXPECT_EQ(planner->faults(), FaultSet::parse("13"));  // taken from the propagator
  setup->setPlanner(planner);
  ASSERT_EQ(setup->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  oc::PathControl& path = setup->getSolutionPath();
  EXPECT_TRUE(path.check());
  EXPECT_TRUE(setup->getGoal()->isSatisfied(path.getStates().back()));
  // Failed wheels 1 and 3 carry no torque in any control.
  for (const oc::Control* c : path.getControls()) {
    const auto* u = c->as<oc::RealVectorControlSpace::ControlType>();
    EXPECT_EQ(u->values[0], 0.0);
    EXPECT_EQ(u->values[2], 0.0);
  }
  // Its duration is the simulated time to the goal; its planar length the run's path.
  EXPECT_NEAR(path.length(), planner->last_run().time_to_goal_s, 1e-6);
  EXPECT_NEAR(planar_path_length_m(path), planner->last_run().path_length_m, 0.05 * planner->last_run().path_length_m);
}

// One source for the fault set: a control problem's propagator. Another set is refused, by the
// parameter and by set_faults, and the solution still checks.
TEST(FuzzyPlanner, ControlPlannerKeepsThePropagatorsFaultSet) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto& p = paper();
  auto setup = make_control_setup(p.model, p.world, p.scenario.missions[0], FaultSet::parse("24"), 0.5);
  auto planner = std::make_shared<FuzzyControlPlanner>(setup->getSpaceInformation(), p.model, p.world, p.rules);
  EXPECT_FALSE(planner->params().setParam("faults", "none"));
  EXPECT_FALSE(planner->set_faults(FaultSet::parse("1")));
  EXPECT_TRUE(planner->params().setParam("faults", "24"));
  EXPECT_EQ(planner->faults(), FaultSet::parse("24"));
  EXPECT_EQ(planner->params().getParam("faults")->getValue(), "24");
  setup->setPlanner(planner);
  ASSERT_EQ(setup->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(setup->getSolutionPath().check());
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

// The geometric fuzzy planner on the paper map, OMPL's log at `level`: the parameter tests'
// planner (it keeps the space information alive).
std::unique_ptr<FuzzyPlanner> paper_fuzzy_planner(ompl::msg::LogLevel level = ompl::msg::LOG_NONE) {
  ompl::msg::setLogLevel(level);
  const auto& p = paper();
  auto setup = make_geometric_setup(p.world, p.scenario.missions[0], 0.5);
  return std::make_unique<FuzzyPlanner>(setup->getSpaceInformation(), p.model, p.world, p.rules);
}

// Every tuning value of the controller and the hybrid planner is an OMPL parameter, so a
// benchmark can sweep it; each reaches the field it names and refuses a bad value.
TEST(FuzzyPlanner, TuningValuesAreParameters) {
  const auto owned = paper_fuzzy_planner();
  FuzzyPlanner& planner = *owned;
  auto& params = planner.params();
  EXPECT_TRUE(params.setParam("look_ahead_time", "0.7"));
  EXPECT_DOUBLE_EQ(planner.run_options().controller.look_ahead_time_s, 0.7);
  EXPECT_TRUE(params.setParam("heading_gain", "3"));
  EXPECT_DOUBLE_EQ(planner.run_options().controller.heading_gain_per_s, 3.0);
  EXPECT_TRUE(params.setParam("escape_steps", "40"));
  EXPECT_EQ(planner.run_options().controller.escape_steps, 40);
  EXPECT_TRUE(params.setParam("route_time", "4"));
  EXPECT_DOUBLE_EQ(planner.hybrid_options().route_time_s, 4.0);
  EXPECT_TRUE(params.setParam("route_goal_bias", "0.2"));
  EXPECT_DOUBLE_EQ(planner.hybrid_options().route.tree.goal_bias, 0.2);
  EXPECT_TRUE(params.setParam("route_lattice_heuristic_weight", "3"));
  EXPECT_DOUBLE_EQ(planner.hybrid_options().route.shuffle.heuristic_weight, 3.0);
  EXPECT_TRUE(params.setParam("route_lattice_heading_bins", "36"));
  EXPECT_EQ(planner.hybrid_options().route.shuffle.heading_bins, 36);
  EXPECT_TRUE(params.setParam("route_tree_samples", "20000"));
  EXPECT_EQ(planner.hybrid_options().route.tree.samples, 20000);
  EXPECT_TRUE(params.setParam("route_lattice_expansions", "5000"));
  EXPECT_EQ(planner.hybrid_options().route.shuffle.expansions, 5000);
  EXPECT_TRUE(params.setParam("max_replans", "2"));
  EXPECT_EQ(planner.hybrid_options().max_replans, 2);
  EXPECT_EQ(params.getParam("stop_margin")->getValue(), "0.08");
  EXPECT_TRUE(params.setParam("turn_slowdown", "0.5"));
  EXPECT_DOUBLE_EQ(planner.run_options().controller.turn_slowdown, 0.5);
  for (const auto& [name, value] :
       std::vector<std::pair<std::string, std::string>>{{"speed_margin", "1.5"},
                                                        {"look_ahead_time", "0"},
                                                        {"escape_steps", "0"},
                                                        {"stop_margin", "-0.1"},
                                                        {"route_time", "nan"},
                                                        {"max_replans", "-1"},
                                                        {"route_lattice_heuristic_weight", "0.5"},
                                                        {"route_lattice_heading_bins", "4"},
                                                        {"route_tree_samples", "0"},
                                                        {"route_lattice_expansions", "-5"},
                                                        {"slowest_speed_fraction", "1.2"},
                                                        {"closing_cosine_threshold", "-0.1"}}) {
    EXPECT_FALSE(params.setParam(name, value)) << name << " = " << value;
  }
  EXPECT_DOUBLE_EQ(planner.run_options().controller.look_ahead_time_s, 0.7);  // kept
  // Each declared value passes the validators the run applies.
  EXPECT_NO_THROW(validate(planner.run_options(), "parameters"));
  EXPECT_NO_THROW(validate(planner.hybrid_options(), "parameters"));
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

// setParam answers false on a bad value and keeps the old one; it never throws out of OMPL.
// The route planner's table, entry by entry: each finite end of its range (or the value just
// inside an open one) is accepted, the value just beyond it refused, and NaN refused, by
// validate() and by the planner's OMPL parameter alike; every entry is an OMPL parameter.
// (Around each value, the fields it is related to are set so that the relation holds.)
// Values at each end of a table entry's range, and just beyond it, with whether they belong.
template <typename Struct>
std::vector<std::pair<double, bool>> range_probes(const Parameter<Struct>& e) {
  const bool whole = e.kind == UnitKind::count || e.kind == UnitKind::periods || e.kind == UnitKind::flag;
  std::vector<std::pair<double, bool>> values{{std::nan(""), false}};
  for (const auto& [end, open, away] : {std::tuple{e.range.lowest, e.range.lowest_open, -1.0},
                                        std::tuple{e.range.highest, e.range.highest_open, 1.0}}) {
    if (std::isinf(end)) {
      values.emplace_back(away * 1e6, away > 0);  // any finite value that way
      continue;
    }
    // Just inside an open end; not the next double, a denormal that no text parser reads.
    const double inside = open ? end - away * std::max(1e-12, 1e-12 * std::abs(end)) : end;
    const double beyond = whole ? end + away : (open ? end : std::nextafter(end, away * INFINITY));
    values.emplace_back(inside, true);
    values.emplace_back(beyond, false);
  }
  return values;
}

// A default struct with one field set: the `prepare` of a table without relations.
template <typename Struct>
Struct with_value(const Parameter<Struct>& e, double value) {
  Struct s;
  e.set(s, value);
  return s;
}

// Whether validate() accepts `s`.
template <typename Struct>
bool validates(const Struct& s) {
  try {
    validate(s, "test");
  } catch (const Error&) {
    return false;
  }
  return true;
}

// Every entry's ends accepted and beyond refused, by validate() and setParam alike; an accepted
// value is the one the planner then holds. `prepare` sets up a struct for the value (relations).
template <typename Struct, typename Prepare, typename Held>
void expect_table_checked(span<const Parameter<Struct>> table, FuzzyPlanner& planner, Prepare prepare, Held held) {
  for (const Parameter<Struct>& e : table) {
    SCOPED_TRACE(std::string(e.name));
    ASSERT_TRUE(planner.params().hasParam(std::string(e.ompl_name)));
    for (const auto& [value, accepted] : range_probes(e)) {
      // A bool holds no value beyond a flag's range, and an integer field no NaN: setParam alone
      // can refuse those (storing NaN in an integer is undefined).
      const bool whole = e.kind == UnitKind::count || e.kind == UnitKind::periods || e.kind == UnitKind::flag;
      if (!(whole && std::isnan(value)) && (accepted || e.kind != UnitKind::flag)) {
        EXPECT_EQ(validates(prepare(e, value)), accepted) << "validate, " << value;
      }
      EXPECT_EQ(planner.params().setParam(std::string(e.ompl_name), fmt::format("{}", value)), accepted)
          << "setParam, " << value;
      if (accepted) {
        EXPECT_EQ(e.get(held()), value);
      }
    }
  }
}

TEST(FuzzyPlanner, RouteParameterTableIsWhatValidateAndSetParamCheck) {
  const auto owned = paper_fuzzy_planner();
  FuzzyPlanner& planner = *owned;
  ASSERT_EQ(route_parameter_table().size(), 26U);
  const auto prepare = [](const Parameter<RouteParameters>& e, double value) {
    RouteParameters r;
    r.tree.goal_bias = r.tree.seed_bias = 0.0;
    e.set(r, value);
    if (e.name == "tree.min_hop_m") r.tree.max_hop_m = std::max(value, 1.0);
    if (e.name == "tree.max_hop_m") r.tree.min_hop_m = std::min(value, 1.0);
    return r;
  };
  expect_table_checked(route_parameter_table(), planner, prepare,
                       [&planner]() -> const RouteParameters& { return planner.hybrid_options().route; });
}

TEST(FuzzyPlanner, ControllerParameterTableIsWhatValidateAndSetParamCheck) {
  const auto owned = paper_fuzzy_planner();
  FuzzyPlanner& planner = *owned;
  ASSERT_EQ(controller_parameter_table().size(), 28U);  // every field of ControllerParameters
  expect_table_checked(controller_parameter_table(), planner, with_value<ControllerParameters>,
                       [&planner]() -> const ControllerParameters& { return planner.run_options().controller; });
  // 0 starts closing_cosine_threshold's range: both accept it.
  EXPECT_TRUE(planner.params().setParam("closing_cosine_threshold", "0"));
}

TEST(FuzzyPlanner, HybridParameterTableIsWhatValidateAndSetParamCheck) {
  const auto owned = paper_fuzzy_planner();
  FuzzyPlanner& planner = *owned;
  ASSERT_EQ(hybrid_parameter_table().size(), 8U);  // every number of HybridOptions but its nested structs
  expect_table_checked(hybrid_parameter_table(), planner, with_value<HybridOptions>,
                       [&planner]() -> const HybridOptions& { return planner.hybrid_options(); });
}

TEST(FuzzyPlanner, SafetyAndTrackingTablesAreWhatValidateAndSetParamCheck) {
  const auto owned = paper_fuzzy_planner();
  FuzzyPlanner& planner = *owned;
  ASSERT_EQ(safety_parameter_table().size(), 6U);  // every number of SafetyParameters
  expect_table_checked(safety_parameter_table(), planner, with_value<SafetyParameters>,
                       [&planner]() -> const SafetyParameters& { return planner.run_options().safety; });
  ASSERT_EQ(route_tracking_table().size(), 6U);  // every field of RouteTracking
  expect_table_checked(route_tracking_table(), planner, with_value<RouteTracking>,
                       [&planner]() -> const RouteTracking& { return planner.hybrid_options().tracking; });
}

TEST(FuzzyPlanner, RunAndFdiTablesAreWhatValidateAndSetParamCheck) {
  const auto owned = paper_fuzzy_planner();
  FuzzyPlanner& planner = *owned;
  ASSERT_EQ(fdi_parameter_table().size(), 4U);  // every field of FdiParameters
  expect_table_checked(fdi_parameter_table(), planner, with_value<FdiParameters>,
                       [&planner]() -> const FdiParameters& { return planner.run_options().fdi; });
  // Every number and switch of RunOptions but the run's inputs; the goal tolerance is the OMPL
  // goal's threshold, so it is not a parameter (and is checked by validate() alone).
  ASSERT_EQ(run_parameter_table().size(), 11U);
  span<const Parameter<RunOptions>> table = run_parameter_table();
  std::vector<Parameter<RunOptions>> declared;
  for (const auto& e : table) {
    if (e.ompl_name.empty()) {
      EXPECT_EQ(e.name, "goal_tolerance_m");
    } else {
      declared.push_back(e);
    }
  }
  // The relations: the sub-step fits in the period, the run in 1e8 periods.
  const auto prepare = [](const Parameter<RunOptions>& e, double value) {
    RunOptions o;
    e.set(o, value);
    if (e.name == "integration_step_s" && std::isfinite(value)) o.control_period_s = std::max(value, 0.02);
    if (e.name == "control_period_s" && value > 0.0) o.max_sim_time_s = value * 1e6;
    return o;
  };
  expect_table_checked(span<const Parameter<RunOptions>>(declared), planner, prepare,
                       [&planner]() -> const RunOptions& { return planner.run_options(); });
  // An explicit time limit is the limit.
  ASSERT_TRUE(planner.params().setParam("time_limit_fits_mission", "1"));
  ASSERT_TRUE(planner.params().setParam("max_sim_time", "50"));
  EXPECT_FALSE(planner.run_options().time_limit_fits_mission);
}

TEST(KinodynamicSettings, TableIsWhatValidateChecks) {
  ASSERT_EQ(kinodynamic_settings_table().size(), 5U);  // every field
  for (const Parameter<KinodynamicSettings>& e : kinodynamic_settings_table()) {
    SCOPED_TRACE(std::string(e.name));
    EXPECT_TRUE(e.ompl_name.empty());  // a setup's, not a planner's
    for (const auto& [value, accepted] : range_probes(e)) {
      const bool whole = e.kind == UnitKind::count;
      if (whole && !std::isfinite(value)) continue;  // an unsigned field cannot hold it
      KinodynamicSettings k;
      k.min_control_steps = 1;
      k.max_control_steps = 1000000;
      e.set(k, whole ? std::max(value, 0.0) : value);  // unsigned: -1 is held as 0, refused alike
      EXPECT_EQ(validates(k), accepted) << value;
    }
  }
  KinodynamicSettings inverted;
  inverted.min_control_steps = 10;
  inverted.max_control_steps = 9;
  EXPECT_THROW(validate(inverted, "test"), Error);
}

TEST(SafetyParameters, ScalingFollowsEachFieldsUnitKind) {
  const RobotScale scale{2.0, 0.5};
  const SafetyParameters reference;
  const SafetyParameters s = scaled(reference, scale);
  EXPECT_DOUBLE_EQ(s.margin_m, 2.0 * reference.margin_m);                // length
  EXPECT_DOUBLE_EQ(s.longest_coast_s, 4.0 * reference.longest_coast_s);  // time
  EXPECT_DOUBLE_EQ(s.rest_speed_mps, 0.5 * reference.rest_speed_mps);    // speed
  EXPECT_DOUBLE_EQ(s.coast_stretch, reference.coast_stretch);            // factor
  EXPECT_EQ(s.halvings, reference.halvings);                             // count
  const RouteTracking tracking;
  const RouteTracking t = scaled(tracking, scale);
  EXPECT_DOUBLE_EQ(t.look_ahead_m, 2.0 * tracking.look_ahead_m);
  EXPECT_DOUBLE_EQ(t.rest_yaw_rate_radps, 0.25 * tracking.rest_yaw_rate_radps);
  EXPECT_DOUBLE_EQ(t.heading_tolerance_rad, tracking.heading_tolerance_rad);
  EXPECT_DOUBLE_EQ(t.arrival_tolerance_m, tracking.arrival_tolerance_m);  // a length kept as tuned
}

TEST(ControllerParameters, ScalingFollowsEachFieldsUnitKind) {
  const RobotScale scale{2.0, 0.5};
  const ControllerParameters reference;
  const ControllerParameters s = scaled(reference, scale);
  EXPECT_DOUBLE_EQ(s.influence_range_m, 2.0 * reference.influence_range_m);     // length
  EXPECT_DOUBLE_EQ(s.max_speed_mps, 0.5 * reference.max_speed_mps);             // speed
  EXPECT_DOUBLE_EQ(s.look_ahead_time_s, 4.0 * reference.look_ahead_time_s);     // time
  EXPECT_DOUBLE_EQ(s.heading_gain_per_s, 0.25 * reference.heading_gain_per_s);  // rate
  EXPECT_DOUBLE_EQ(s.segment_stop_deceleration_mps2, 0.125 * reference.segment_stop_deceleration_mps2);
  EXPECT_EQ(s.escape_steps, 4 * reference.escape_steps);                // control periods
  EXPECT_DOUBLE_EQ(s.frontal_angle_rad, reference.frontal_angle_rad);   // angle
  EXPECT_DOUBLE_EQ(s.speed_margin, reference.speed_margin);             // fraction
  EXPECT_DOUBLE_EQ(s.repulsion_gain, reference.repulsion_gain);         // factor
  EXPECT_EQ(scaled(reference, RobotScale{0.01, 1.0}).escape_steps, 1);  // at least one period
}

TEST(FuzzyPlanner, SetParamRefusesBadValues) {
  const auto owned = paper_fuzzy_planner(ompl::msg::LOG_ERROR);
  FuzzyPlanner& planner = *owned;
  auto& params = planner.params();
  const double range = planner.run_options().controller.influence_range_m;
  for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{{"faults", "5"},
                                                                                    {"faults", "x"},
                                                                                    {"influence_range", "nan"},
                                                                                    {"influence_range", "-1"},
                                                                                    {"influence_range", "abc"},
                                                                                    {"repulsion_gain", "-0.5"},
                                                                                    {"control_period", "0"},
                                                                                    {"max_sim_time", "inf"},
                                                                                    {"stuck_time", "-3"},
                                                                                    {"seed", "-1"},
                                                                                    {"seed", "1.5"},
                                                                                    {"use_fdi", "maybe"},
                                                                                    {"hybrid", "2"}}) {
    EXPECT_FALSE(params.setParam(name, value)) << name << " = " << value;
  }
  EXPECT_EQ(planner.run_options().controller.influence_range_m, range);
  EXPECT_EQ(planner.faults(), FaultSet{});
  EXPECT_TRUE(params.setParam("influence_range", "2.5"));
  EXPECT_EQ(planner.run_options().controller.influence_range_m, 2.5);
  EXPECT_EQ(params.getParam("influence_range")->getValue(), "2.5");
  EXPECT_TRUE(params.setParam("use_fdi", "false"));
  EXPECT_FALSE(planner.run_options().use_fdi);
  EXPECT_TRUE(params.setParam("seed", "7"));
  EXPECT_EQ(planner.run_options().seed, 7U);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

TEST(FuzzyPlanner, ReportsInvalidStartUncontrollableAndTimeout) {
  const auto& p = paper();
  Mission blocked = p.scenario.missions[0];
  blocked.start = {12.0, 30.0, 0.0};  // inside wall 2
  auto setup = make_geometric_setup(p.world, blocked, 0.5);
  setup->setPlanner(std::make_shared<FuzzyPlanner>(setup->getSpaceInformation(), p.model, p.world, p.rules));
  EXPECT_EQ(setup->solve(1.0), ob::PlannerStatus::INVALID_START);

  auto s6 = make_geometric_setup(p.world, p.scenario.missions[0], 0.5);
  auto s6_planner = std::make_shared<FuzzyPlanner>(s6->getSpaceInformation(), p.model, p.world, p.rules);
  s6_planner->set_faults(FaultSet::parse("123"));
  s6->setPlanner(s6_planner);
  EXPECT_EQ(s6->solve(1.0), ob::PlannerStatus::ABORT);

  auto timed = make_geometric_setup(p.world, p.scenario.missions[0], 0.5);
  auto timed_planner = std::make_shared<FuzzyPlanner>(timed->getSpaceInformation(), p.model, p.world, p.rules);
  timed->setPlanner(timed_planner);
  timed->setup();
  timed_planner->setProblemDefinition(timed->getProblemDefinition());
  EXPECT_EQ(timed_planner->solve(ob::IterationTerminationCondition(100)), ob::PlannerStatus::TIMEOUT);
  EXPECT_EQ(timed_planner->last_run().outcome, Outcome::cancelled);
}

TEST(KinodynamicProblem, PropagatorMatchesTheClosedLoopAndOmplPathsCheck) {
  const auto& p = paper();
  auto setup = make_control_setup(p.model, p.world, p.scenario.missions[0], FaultSet::parse("2"), 0.5);
  setup->setup();
  const auto si = setup->getSpaceInformation();
  // One propagation step of a torque = two RK4 steps of 10 ms, the closed loop's integration.
  ob::ScopedState<> start(si->getStateSpace());
  set_robot_state(start.get(), RobotState{{10, 10, 0.3}, {0.2, -0.1, 0.05}});
  oc::Control* u = si->allocControl();
  auto* values = u->as<oc::RealVectorControlSpace::ControlType>()->values;
  values[0] = 4;
  values[1] = 9;  // wheel 2 failed: ignored
  values[2] = -3;
  values[3] = 20;  // beyond τ_max: limited to 10
  ob::ScopedState<> next(si->getStateSpace());
  si->propagate(start.get(), u, 1, next.get());
  RobotState expected{{10, 10, 0.3}, {0.2, -0.1, 0.05}};
  for (int k = 0; k < 2; ++k) expected = integrate_rk4(*p.model, expected, WheelVector(4, 0, -3, 10), 0.01);
  const RobotState got = robot_state_of(next.get());
  EXPECT_DOUBLE_EQ(got.pose.x_m, expected.pose.x_m);
  EXPECT_DOUBLE_EQ(got.twist.omega_radps, expected.twist.omega_radps);
  si->freeControl(u);

  // A kinodynamic peer on the same problem: whatever it returns is consistent with the model.
  auto rrt = std::make_shared<oc::RRT>(si);
  setup->setPlanner(rrt);
  // OMPL's control RRT returns its best branch when time runs out, so there is always a path
  // to check.
  const auto status = setup->solve(0.5);
  ASSERT_TRUE(status == ob::PlannerStatus::EXACT_SOLUTION || status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
      << status.asString();
  EXPECT_TRUE(setup->getSolutionPath().check());
}

// BIT* adds every goal sample the goal allows at setup: a position goal must offer a finite
// number (an unbounded count made it sample goals for minutes, found by `faultnav bench`).
TEST(GeometricProblem, SamplingPlannersSolveItAndGoalSamplesAreFinite) {
  const auto& p = paper();
  auto setup = make_geometric_setup(p.world, p.scenario.missions[0], 0.5);
  EXPECT_LE(setup->getGoal()->as<ob::GoalSampleableRegion>()->maxSampleCount(), 1000U);
  setup->setPlanner(std::make_shared<ompl::geometric::BITstar>(setup->getSpaceInformation()));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(setup->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 6.0);
  EXPECT_TRUE(setup->getSolutionPath().check());
}

TEST(ClosedLoop, FollowsViaPointsInOrder) {
  const auto& p = paper();
  Mission detour = p.scenario.missions[0];
  detour.via_m = {{10.0, 40.0}, {30.0, 40.0}};  // up the left side, then across the top
  RunOptions o;
  const auto r = run_closed_loop(*p.model, *p.world, *p.rules, detour, FaultSet{}, {}, o);
  ASSERT_EQ(r.outcome, Outcome::reached) << r.message;
  double closest_first = 1e9, closest_second = 1e9;
  std::size_t first_index = 0, second_index = 0;
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    const auto& q = r.trajectory[i].state.pose;
    const double d1 = std::hypot(q.x_m - 10.0, q.y_m - 40.0);
    const double d2 = std::hypot(q.x_m - 30.0, q.y_m - 40.0);
    if (d1 < closest_first) closest_first = d1, first_index = i;
    if (d2 < closest_second) closest_second = d2, second_index = i;
  }
  EXPECT_LT(closest_first, o.via_radius_m + 0.1);
  EXPECT_LT(closest_second, o.via_radius_m + 0.1);
  EXPECT_LT(first_index, second_index);
  EXPECT_GT(r.path_length_m, 50.0);  // the detour, not the 40 m direct route
}

}  // namespace
}  // namespace faultnav

namespace faultnav {
namespace {

// Every registry entry makes a planner of its name on its own kind of problem, and the kind
// decides the split of a benchmark's planners.
TEST(PlannerRegistry, EveryEntryMakesItsPlannerOnItsProblem) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const auto& p = paper();
  BenchmarkProblem problem{"paper", p.model, p.world, p.rules, p.scenario.missions[0], FaultSet{}};
  const auto geometric = make_geometric_setup(p.world, p.scenario.missions[0], 0.5);
  const auto control = make_control_setup(p.model, p.world, p.scenario.missions[0], FaultSet{}, 0.5);
  std::size_t geometric_count = 0;
  for (const PlannerEntry& entry : planner_registry()) {
    const bool is_geometric = entry.kind == PlannerKind::geometric;
    geometric_count += is_geometric ? 1 : 0;
    EXPECT_EQ(is_geometric_planner(entry.name), is_geometric) << entry.name;
    EXPECT_EQ(find_planner(entry.name), &entry);
    const ob::SpaceInformationPtr si =
        is_geometric ? geometric->getSpaceInformation() : ob::SpaceInformationPtr(control->getSpaceInformation());
    const ob::PlannerPtr planner = entry.make(si, problem);
    ASSERT_NE(planner, nullptr) << entry.name;
    EXPECT_EQ(planner->getSpaceInformation(), si) << entry.name;
  }
  EXPECT_EQ(geometric_count, 8U);
  EXPECT_EQ(benchmark_planner_names().size(), 15U);
  EXPECT_EQ(find_planner("cRRTConnect"), nullptr);
  EXPECT_FALSE(is_geometric_planner("nonsense"));
}

}  // namespace
}  // namespace faultnav
