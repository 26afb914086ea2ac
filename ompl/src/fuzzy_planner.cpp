#include "faultnav/ompl/fuzzy_planner.hpp"

#include <fmt/format.h>

#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <type_traits>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/ompl/ompl_problem.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/core/text_input.hpp"

namespace faultnav {

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace {

void set_pose(const ob::StateSpace& space, ob::State* state, const Pose2& pose) {
  ob::State* se2 = state;
  if (space.getType() != ob::STATE_SPACE_SE2) se2 = state->as<ob::CompoundState>()->components[0];
  se2->as<ob::SE2StateSpace::StateType>()->setXY(pose.x_m, pose.y_m);
  se2->as<ob::SE2StateSpace::StateType>()->setYaw(pose.theta_rad);
}

bool positive(double v) {
  return std::isfinite(v) && v > 0.0;
}
bool non_negative(double v) {
  return std::isfinite(v) && v >= 0.0;
}
bool at_least_one(double v) {
  return v >= 1.0 && std::isfinite(v);
}
bool fraction(double v) {
  return std::isfinite(v) && v > 0.0 && v <= 1.0;
}

// Setters for CheckedParam: store the value (when it passes `check`).
std::function<bool(const double&)> assign_if(bool (*check)(double), double& field) {
  return [check, &field](const double& v) {
    if (!check(v)) return false;
    field = v;
    return true;
  };
}

std::function<bool(const bool&)> assign_to(bool& field) {
  return [&field](const bool& v) {
    field = v;
    return true;
  };
}

// An OMPL parameter whose setter may refuse a value: ParamSet::setParam then returns false.
template <typename T>
class CheckedParam final : public ob::GenericParam {
 public:
  CheckedParam(const std::string& name, std::function<bool(const T&)> set, std::function<T()> get)
      : GenericParam(name), set_(std::move(set)), get_(std::move(get)) {}

  bool setValue(const std::string& text) override {
    const std::optional<T> value = parse(text);
    if (!value || !set_(*value)) {
      OMPL_WARN("Invalid value '%s' for parameter '%s'", text.c_str(), name_.c_str());
      return false;
    }
    return true;
  }
  [[nodiscard]] std::string getValue() const override {
    if constexpr (std::is_same_v<T, std::string>) {
      return get_();
    } else if constexpr (std::is_same_v<T, bool>) {
      return get_() ? "1" : "0";
    } else {
      return fmt::format("{}", get_());
    }
  }

 private:
  static std::optional<T> parse(const std::string& text) {
    if constexpr (std::is_same_v<T, std::string>) {
      return text;
    } else if constexpr (std::is_same_v<T, bool>) {
      if (text == "1" || text == "true") return true;
      if (text == "0" || text == "false") return false;
      return std::nullopt;
    } else if constexpr (std::is_same_v<T, double>) {
      return parse_finite_number(text);
    } else {
      const auto v = parse_finite_number(text);
      if (!v || *v < 0 || *v != std::floor(*v) || *v > static_cast<double>(std::numeric_limits<T>::max()))
        return std::nullopt;
      return static_cast<T>(*v);
    }
  }
  std::function<bool(const T&)> set_;
  std::function<T()> get_;
};

}  // namespace

template <typename T>
void FuzzyPlanner::add_param(const std::string& name, std::function<bool(const T&)> set, std::function<T()> get) {
  params_.add(std::make_shared<CheckedParam<T>>(name, std::move(set), std::move(get)));
}

FuzzyPlanner::FuzzyPlanner(const ob::SpaceInformationPtr& si, std::shared_ptr<const MecanumModel> model,
                           std::shared_ptr<const CollisionWorld> world, std::shared_ptr<const FuzzyRuleBases> rules,
                           const std::string& name)
    : ob::Planner(si, name),
      model_(std::move(model)),
      world_(std::move(world)),
      rules_(std::move(rules)),
      options_(default_run_options(model_->parameters())),
      hybrid_options_(hybrid_options_for(model_->parameters())) {
  specs_.approximateSolutions = true;
  specs_.directed = true;
  declare_parameters();
}

// Every tuning value of the controller and the hybrid planner, under its field's name less the
// unit, so that a benchmark can sweep it.
void FuzzyPlanner::declare_tuning_parameters() {
  struct Tuning {
    const char* name;
    double* field;
    bool (*check)(double);
    const char* range;
  };
  ControllerParameters& c = options_.controller;
  HybridOptions& h = hybrid_options_;
  const std::initializer_list<Tuning> tunings{
      {"max_speed", &c.max_speed_mps, positive, "0.1:0.1:2.0"},
      {"max_yaw_rate", &c.max_yaw_rate_radps, positive, "0.1:0.1:2.0"},
      {"goal_slow_radius", &c.goal_slow_radius_m, positive, "0.5:0.5:5.0"},
      {"slowest_speed_fraction", &c.slowest_speed_fraction, fraction, "0.05:0.05:0.5"},
      {"turn_slowdown", &c.turn_slowdown, non_negative, "0.0:0.1:1.0"},
      {"segment_turn_slowdown", &c.segment_turn_slowdown_per_rad, non_negative, "0.0:0.5:3.0"},
      {"segment_slowest_speed_fraction", &c.segment_slowest_speed_fraction, fraction, "0.05:0.05:0.5"},
      {"closing_cosine_threshold", &c.closing_cosine_threshold, fraction, "0.0:0.05:0.5"},
      {"twist_gain", &c.twist_gain_per_s, positive, "1:1:10"},
      {"speed_margin", &c.speed_margin, fraction, "0.5:0.1:1.0"},
      {"reverse_angle", &c.reverse_angle_rad, positive, "1.6:0.2:3.1"},
      {"approach_gain", &c.approach_gain_per_s, positive, "0.2:0.2:2.0"},
      {"stop_margin", &c.stop_margin_m, non_negative, "0.0:0.02:0.2"},
      {"look_ahead_range", &c.look_ahead_range_m, non_negative, "0.2:0.2:2.0"},
      {"look_ahead_time", &c.look_ahead_time_s, positive, "0.1:0.1:1.0"},
      {"frontal_angle", &c.frontal_angle_rad, positive, "0.4:0.2:1.6"},
      {"frontal_range", &c.frontal_range_m, non_negative, "0.5:0.25:2.0"},
      {"frontal_minimum", &c.frontal_minimum, non_negative, "0.0:0.1:1.0"},
      {"escape_speed_fraction", &c.escape_speed_fraction, positive, "0.1:0.1:1.0"},
      {"align_angle", &c.align_angle_rad, positive, "0.2:0.1:1.5"},
      {"segment_stop_deceleration", &c.segment_stop_deceleration_mps2, positive, "0.1:0.1:1.0"},
      {"heading_gain", &c.heading_gain_per_s, positive, "0.5:0.5:5.0"},
      {"offset_pivot_yaw_rate", &c.offset_pivot_yaw_rate_radps, positive, "0.05:0.05:0.5"},
      {"stuck_progress", &options_.stuck_progress_m, positive, "0.1:0.1:2.0"},
      {"route_time", &h.route_time_s, positive, "1:1:30"},
      {"full_mobility_clearance", &h.full_mobility_clearance_m, non_negative, "0.0:0.1:1.0"},
      {"reduced_mobility_clearance", &h.reduced_mobility_clearance_m, non_negative, "0.0:0.1:1.5"},
      {"hybrid_stuck_time", &h.stuck_time_s, positive, "5:5:60"},
      {"hybrid_influence_range", &h.influence_range_m, positive, "0.5:0.1:3.0"},
      {"route_smallest_margin", &h.route.smallest_margin_m, positive, "0.01:0.01:0.1"},
      {"route_smallest_margin_offset_pivot", &h.route.smallest_margin_offset_pivot_m, positive, "0.01:0.01:0.1"},
      {"route_room_fraction", &h.route.room_fraction, fraction, "0.5:0.1:1.0"},
      {"route_last_budget_factor", &h.route.last_budget_factor, positive, "1:1:8"},
      {"route_tree_budget_fraction", &h.route.tree_budget_fraction, fraction, "0.5:0.1:1.0"},
      {"route_tree_hop_fraction", &h.route.tree_hop_fraction, positive, "0.05:0.05:0.3"},
      {"route_tree_min_hop", &h.route.tree_min_hop_m, positive, "0.5:0.5:3"},
      {"route_tree_max_hop", &h.route.tree_max_hop_m, positive, "2:1:10"},
      {"route_goal_bias", &h.route.goal_bias, non_negative, "0.0:0.05:0.5"},
      {"route_seed_bias", &h.route.seed_bias, non_negative, "0.0:0.1:0.8"},
      {"route_preferred_extra_room", &h.route.preferred_extra_room_m, non_negative, "0.0:0.25:2.0"},
      {"route_tight_cost_factor", &h.route.tight_cost_factor, non_negative, "0:1:10"},
      {"route_passage_spacing", &h.route.passage_spacing_m, positive, "0.25:0.25:2.0"},
      {"route_passage_room", &h.route.passage_room_m, non_negative, "0.0:0.1:1.0"},
      {"route_lattice_step", &h.route.lattice_step_m, positive, "0.05:0.05:0.5"},
      {"route_lattice_cell", &h.route.lattice_cell_m, positive, "0.05:0.05:0.5"},
      {"route_lattice_turn_cost", &h.route.lattice_turn_cost, non_negative, "0:0.5:4"},
      {"route_lattice_cusp_cost", &h.route.lattice_cusp_cost_m, non_negative, "0:0.5:4"},
      {"route_lattice_heuristic_weight", &h.route.lattice_heuristic_weight, at_least_one, "1:1:10"},
      {"route_lattice_smallest_margin", &h.route.lattice_smallest_margin_m, positive, "0.01:0.01:0.1"},
      {"route_lattice_budget_factor", &h.route.lattice_budget_factor, positive, "1:1:8"},
  };
  for (const Tuning& t : tunings) {
    double* field = t.field;
    add_param<double>(t.name, assign_if(t.check, *field), [field] { return *field; });
    params_[t.name].setRangeSuggestion(t.range);
  }
  add_param<int>(
      "escape_steps",
      [&c](const int& v) {
        if (v < 1 || v > 100000) return false;
        c.escape_steps = v;
        return true;
      },
      [&c] { return c.escape_steps; });
  add_param<int>(
      "max_replans",
      [&h](const int& v) {
        if (v < 0 || v > 1000) return false;
        h.max_replans = v;
        return true;
      },
      [&h] { return h.max_replans; });
  add_param<int>(
      "route_lattice_heading_bins",
      [&h](const int& v) {
        if (v < 8 || v > 65536) return false;
        h.route.lattice_heading_bins = v;
        return true;
      },
      [&h] { return h.route.lattice_heading_bins; });
  // The searches' budgets are counts (see RouteParameters::tree_samples).
  for (auto [name, field] : {std::pair<const char*, long*>{"route_tree_samples", &h.route.tree_samples},
                             std::pair<const char*, long*>{"route_lattice_expansions", &h.route.lattice_expansions}}) {
    add_param<int>(
        name,
        [field](const int& v) {
          if (v < 1) return false;
          *field = v;
          return true;
        },
        [field] { return static_cast<int>(*field); });
  }
}

void FuzzyPlanner::declare_parameters() {
  // The parameters live in RunOptions; each setter checks its value, so that setParam returns
  // false (with OMPL's warning) on a bad one instead of storing it or throwing.
  add_param<std::string>(
      "faults",
      [this](const std::string& text) {
        try {
          return set_faults(FaultSet::parse(text, "faults"));
        } catch (const Error& e) {
          OMPL_WARN("%s: %s", getName().c_str(), e.what());
          return false;
        }
      },
      [this] { return faults_.to_string(); });
  add_param<double>("influence_range", assign_if(positive, options_.controller.influence_range_m),
                    [this] { return options_.controller.influence_range_m; });
  add_param<double>("repulsion_gain", assign_if(non_negative, options_.controller.repulsion_gain),
                    [this] { return options_.controller.repulsion_gain; });
  add_param<double>("control_period", assign_if(positive, options_.control_period_s),
                    [this] { return options_.control_period_s; });
  add_param<bool>("use_fdi", assign_to(options_.use_fdi), [this] { return options_.use_fdi; });
  add_param<unsigned int>(
      "seed",
      [this](unsigned int v) {
        options_.seed = v;
        return true;
      },
      [this] { return static_cast<unsigned int>(options_.seed); });
  // An explicit time limit is the limit: it no longer grows to fit the mission.
  add_param<double>(
      "max_sim_time",
      [this](const double& v) {
        if (!positive(v)) return false;
        options_.max_sim_time_s = v;
        options_.time_limit_fits_mission = false;
        return true;
      },
      [this] { return options_.max_sim_time_s; });
  add_param<double>("stuck_time", assign_if(positive, options_.stuck_time_s), [this] { return options_.stuck_time_s; });
  add_param<bool>("hybrid", assign_to(hybrid_), [this] { return hybrid_; });
  add_param<bool>("exact_obstacle_distance", assign_to(options_.exact_obstacle_distance),
                  [this] { return options_.exact_obstacle_distance; });
  declare_tuning_parameters();
  params_["hybrid"].setRangeSuggestion("0,1");
  params_["exact_obstacle_distance"].setRangeSuggestion("0,1");
  params_["influence_range"].setRangeSuggestion("0.5:0.1:5.0");
  params_["repulsion_gain"].setRangeSuggestion("0.0:0.1:3.0");
  params_["control_period"].setRangeSuggestion("0.005:0.005:0.1");
  params_["use_fdi"].setRangeSuggestion("0,1");
  params_["max_sim_time"].setRangeSuggestion("10:10:3600");
  params_["stuck_time"].setRangeSuggestion("5:5:120");
}

void FuzzyPlanner::clear() {
  ob::Planner::clear();
  last_run_ = {};
  free_data_states();
}

ob::PlannerStatus FuzzyPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const ob::State* start = pis_.nextStart();
  if (start == nullptr) {
    OMPL_ERROR("%s: no valid start state", getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  const ob::GoalPtr& goal = pdef_->getGoal();
  Eigen::Vector2d goal_position;
  double tolerance_m = 0.5;
  if (const auto* position_goal = dynamic_cast<const PositionGoal*>(goal.get())) {
    goal_position = position_goal->position_m();
    tolerance_m = position_goal->getThreshold();
  } else if (const auto* state_goal = dynamic_cast<const ob::GoalState*>(goal.get())) {
    const Pose2 p = pose_of(*si_->getStateSpace(), state_goal->getState());
    goal_position = {p.x_m, p.y_m};
    tolerance_m = state_goal->getThreshold();
  } else if (auto* region = dynamic_cast<ob::GoalSampleableRegion*>(goal.get())) {
    ob::State* sample = si_->allocState();
    region->sampleGoal(sample);
    const Pose2 p = pose_of(*si_->getStateSpace(), sample);
    si_->freeState(sample);
    goal_position = {p.x_m, p.y_m};
    tolerance_m = region->getThreshold();
  } else {
    OMPL_ERROR("%s: the goal must be a PositionGoal, a GoalState or a sampleable region", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  if (!world_->fits_at_some_heading(goal_position) || !std::isfinite(tolerance_m) || tolerance_m <= 0.0) {
    OMPL_ERROR("%s: the goal (%g, %g) fits no footprint, or its tolerance %g is not positive", getName().c_str(),
               goal_position.x(), goal_position.y(), tolerance_m);
    return ob::PlannerStatus::INVALID_GOAL;
  }

  Mission mission;
  mission.start = pose_of(*si_->getStateSpace(), start);
  mission.goal = goal_position;
  RunOptions options = options_;
  options.goal_tolerance_m = tolerance_m;
  options.record_trajectory = true;
  options.stop_requested = [&ptc] { return ptc(); };
  if (si_->getStateSpace()->getType() != ob::STATE_SPACE_SE2 && dynamic_cast<const oc::SpaceInformation*>(si_.get())) {
    options.start_twist = robot_state_of(start).twist;
  }
  try {
    last_run_ = hybrid_ ? run_hybrid(*model_, *world_, *rules_, mission, faults_, {}, options, hybrid_options_).run
                        : run_closed_loop(*model_, *world_, *rules_, mission, faults_, {}, options);
  } catch (const Error& e) {
    OMPL_ERROR("%s: %s", getName().c_str(), e.what());
    return ob::PlannerStatus::ABORT;
  }
  switch (last_run_.outcome) {
    case Outcome::uncontrollable:
      OMPL_ERROR("%s: %s", getName().c_str(), last_run_.message.c_str());
      return ob::PlannerStatus::ABORT;
    case Outcome::cancelled: return ob::PlannerStatus::TIMEOUT;
    case Outcome::reached: return add_solution(last_run_, true, 0.0);
    default: {
      const auto& last = last_run_.trajectory.empty() ? Pose2{} : last_run_.trajectory.back().state.pose;
      OMPL_INFORM("%s: %s", getName().c_str(), last_run_.message.c_str());
      return add_solution(last_run_, false, std::hypot(last.x_m - goal_position.x(), last.y_m - goal_position.y()));
    }
  }
}

void FuzzyPlanner::setup() {
  ob::Planner::setup();
  // Built once per map, as the FCL trees are: the closed loop reads it every period and the
  // hybrid's guide route searches it.
  (void)world_->clearance_grid();
}

ob::PlannerStatus FuzzyPlanner::add_solution(const RunResult& run, bool exact, double distance_to_goal) {
  auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
  ob::State* state = si_->allocState();
  const bool compound = si_->getStateSpace()->getType() != ob::STATE_SPACE_SE2;
  const auto append = [&](const RobotState& robot) {
    if (compound) {
      set_robot_state(state, robot);
    } else {
      set_pose(*si_->getStateSpace(), state, robot.pose);
    }
    path->append(state);
  };
  for (const auto& sample : run.trajectory) append(sample.state);
  // The state the run ended in, unless the run ended by touching something.
  if (run.outcome != Outcome::collision && run.outcome != Outcome::out_of_bounds) append(run.final_state);
  si_->freeState(state);
  if (path->getStateCount() == 0) return ob::PlannerStatus::APPROXIMATE_SOLUTION;
  ob::PlannerSolution solution(path);
  solution.setPlannerName(getName());
  if (!exact) solution.setApproximate(distance_to_goal);
  pdef_->addSolutionPath(solution);
  return exact ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

FuzzyControlPlanner::FuzzyControlPlanner(const ob::SpaceInformationPtr& si, std::shared_ptr<const MecanumModel> model,
                                         std::shared_ptr<const CollisionWorld> world,
                                         std::shared_ptr<const FuzzyRuleBases> rules, const std::string& name)
    : FuzzyPlanner(si, std::move(model), std::move(world), std::move(rules), name) {
  const auto* csi = dynamic_cast<const oc::SpaceInformation*>(si.get());
  if (csi == nullptr) throw Error("FuzzyControlPlanner needs an ompl::control::SpaceInformation");
  // The fault set is the propagator's: the planner drives the robot the problem describes.
  if (const auto* propagator = dynamic_cast<const WheelTorquePropagator*>(csi->getStatePropagator().get())) {
    propagator_faults_ = propagator->faults();
    FuzzyPlanner::set_faults(*propagator_faults_);
  }
}

bool FuzzyControlPlanner::set_faults(FaultSet faults) {
  if (propagator_faults_ && faults != *propagator_faults_) {
    OMPL_WARN("%s: the fault set is the propagator's (%s); %s refused", getName().c_str(),
              propagator_faults_->to_string().c_str(), faults.to_string().c_str());
    return false;
  }
  return FuzzyPlanner::set_faults(faults);
}

ob::PlannerStatus FuzzyControlPlanner::add_solution(const RunResult& run, bool exact, double distance_to_goal) {
  const auto* csi = static_cast<const oc::SpaceInformation*>(si_.get());
  const double step_s = csi->getPropagationStepSize();
  const double steps_exact = run_options().control_period_s / step_s;
  const auto steps = static_cast<unsigned int>(std::lround(steps_exact));
  if (steps == 0 || std::abs(steps_exact - steps) > 1e-9) {
    OMPL_ERROR("%s: control period %g s is not a whole number of propagation steps (%g s)", getName().c_str(),
               run_options().control_period_s, step_s);
    return ob::PlannerStatus::ABORT;
  }
  if (run.trajectory.empty()) return ob::PlannerStatus::APPROXIMATE_SOLUTION;
  // The states the closed loop recorded at every control period are exactly what the
  // problem's propagator computes from the previous state and the applied torques: the same
  // RK4 steps of the same size on the same model, with the torques already limited and the
  // failed wheels at zero (PathControl::check() recomputes them; tested). So the path is
  // built from them directly instead of integrating the whole drive a second time.
  auto path = std::make_shared<oc::PathControl>(si_);
  // A run that ended by touching something keeps only the motions before the contact.
  const bool touched = run.outcome == Outcome::collision || run.outcome == Outcome::out_of_bounds;
  const std::size_t controls = touched ? run.trajectory.size() - 1 : run.trajectory.size();
  path->getStates().reserve(controls + 1);
  path->getControls().reserve(controls);
  path->getControlDurations().reserve(controls);
  ob::State* state = si_->allocState();
  set_robot_state(state, run.trajectory.front().state);
  path->getStates().push_back(state);
  for (std::size_t i = 0; i < controls; ++i) {
    oc::Control* control = csi->allocControl();
    auto* u = control->as<oc::RealVectorControlSpace::ControlType>();
    for (int w = 0; w < 4; ++w) u->values[w] = run.trajectory[i].applied_Nm[w];
    path->getControls().push_back(control);
    path->getControlDurations().push_back(steps * step_s);
    state = si_->allocState();
    set_robot_state(state, i + 1 < run.trajectory.size() ? run.trajectory[i + 1].state : run.final_state);
    path->getStates().push_back(state);
  }
  // The path owns every state and control now; `state` is its last.
  const double final_distance = pdef_->getGoal()->isSatisfied(state) ? 0.0 : distance_to_goal;
  if (exact && final_distance > 0.0) exact = false;
  ob::PlannerSolution solution(path);
  solution.setPlannerName(getName());
  if (!exact) solution.setApproximate(std::max(final_distance, 1e-9));
  pdef_->addSolutionPath(solution);
  return exact ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

void FuzzyPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  // The planner builds no graph: report the start and where the drive ended, joined.
  if (last_run_.trajectory.empty()) return;
  free_data_states();
  const bool compound = si_->getStateSpace()->getType() != ob::STATE_SPACE_SE2;
  for (const RobotState& robot : {last_run_.trajectory.front().state, last_run_.final_state}) {
    ob::State* state = si_->allocState();
    if (compound) {
      set_robot_state(state, robot);
    } else {
      set_pose(*si_->getStateSpace(), state, robot.pose);
    }
    data_states_.push_back(state);  // PlannerData keeps pointers: they live until clear()
  }
  const unsigned int start = data.addStartVertex(ob::PlannerDataVertex(data_states_[0]));
  const unsigned int end = data.addGoalVertex(ob::PlannerDataVertex(data_states_[1]));
  data.addEdge(start, end);
  data.properties["closed loop steps INTEGER"] = std::to_string(last_run_.steps);
}

void FuzzyPlanner::free_data_states() const {
  for (ob::State* s : data_states_) si_->freeState(s);
  data_states_.clear();
}

FuzzyPlanner::~FuzzyPlanner() {
  free_data_states();
}

const RunResult* last_fuzzy_run(const ob::PlannerPtr& planner) {
  const auto* fuzzy = dynamic_cast<const FuzzyPlanner*>(planner.get());
  return fuzzy == nullptr ? nullptr : &fuzzy->last_run();
}

double planar_path_length_m(const ob::Path& path) {
  std::vector<const ob::State*> states;
  if (const auto* geometric = dynamic_cast<const ompl::geometric::PathGeometric*>(&path)) {
    for (std::size_t i = 0; i < geometric->getStateCount(); ++i) states.push_back(geometric->getState(i));
  } else if (const auto* control = dynamic_cast<const oc::PathControl*>(&path)) {
    for (std::size_t i = 0; i < control->getStateCount(); ++i) states.push_back(control->getState(i));
  } else {
    throw Error("planar_path_length_m: not a PathGeometric or PathControl");
  }
  const ob::StateSpace& space = *path.getSpaceInformation()->getStateSpace();
  double length_m = 0.0;
  for (std::size_t i = 1; i < states.size(); ++i) {
    const Pose2 a = pose_of(space, states[i - 1]);
    const Pose2 b = pose_of(space, states[i]);
    length_m += std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
  }
  return length_m;
}

}  // namespace faultnav
