#pragma once
//! faultnav's fault-tolerant fuzzy controller as an OMPL planner. It does not search: it runs
//! the closed loop from the start toward the goal and returns the trajectory it drove.
//!
//! - FuzzyPlanner: geometric problems (SE(2), or compound with SE(2) first); returns a
//!   PathGeometric of the poses at every control period.
//! - FuzzyControlPlanner: ompl::control problems set up by make_control_setup(); returns a
//!   PathControl whose controls are the applied wheel torques, built by propagating them with
//!   the problem's own propagator, so PathControl::check() accepts it.
//! - set_hybrid(true) (OMPL parameter "hybrid"): the same with route guidance (hybrid_planner.hpp).
//!
//! Status: INVALID_START (no valid start), INVALID_GOAL (the goal fits no footprint),
//! UNRECOGNIZED_GOAL_TYPE, ABORT (an uncontrollable fault set, or a control period that is no
//! whole number of propagation steps), TIMEOUT (the termination condition fired first),
//! EXACT_SOLUTION (reached), APPROXIMATE_SOLUTION (stuck or simulated time-out: the valid
//! trajectory so far, with its distance to the goal).

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <ompl/base/Path.h>
#include <ompl/base/Planner.h>

#include "faultnav/ompl/hybrid_planner.hpp"
#include "faultnav/planner/closed_loop.hpp"

namespace faultnav {

class FuzzyPlanner : public ompl::base::Planner {
 public:
  FuzzyPlanner(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const MecanumModel> model,
               std::shared_ptr<const CollisionWorld> world, std::shared_ptr<const FuzzyRuleBases> rules,
               const std::string& name = "FuzzyPlanner");
  ~FuzzyPlanner() override;
  FuzzyPlanner(const FuzzyPlanner&) = delete;
  FuzzyPlanner& operator=(const FuzzyPlanner&) = delete;

  //! With `hybrid`, also builds the map's clearance grid (CollisionWorld::clearance_grid()),
  //! which every later route on this map reuses, as OMPL's roadmap planners keep their roadmap.
  void setup() override;
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  //! Declared as OMPL parameters too: faults, influence_range, repulsion_gain,
  //! control_period, use_fdi, seed, max_sim_time, stuck_time, hybrid, exact_obstacle_distance,
  //! and every tuning value of ControllerParameters, HybridOptions and RouteParameters under its
  //! field's name less the unit (route ones prefixed route_; `params()` lists them all).
  //! `params().setParam` returns false and keeps the old value on a bad one (a fault set that
  //! does not parse, a NaN or non-positive range, period or time, a negative gain).
  //! Returns false when the set is refused (FuzzyControlPlanner: not the propagator's).
  virtual bool set_faults(FaultSet faults) {
    faults_ = faults;
    return true;
  }
  [[nodiscard]] FaultSet faults() const { return faults_; }
  [[nodiscard]] RunOptions& run_options() { return options_; }
  [[nodiscard]] const RunOptions& run_options() const { return options_; }
  //! Route guidance (run_hybrid) instead of the paper's purely reactive loop.
  void set_hybrid(bool hybrid) { hybrid_ = hybrid; }
  [[nodiscard]] bool hybrid() const { return hybrid_; }
  [[nodiscard]] HybridOptions& hybrid_options() { return hybrid_options_; }
  //! The closed-loop run behind the last solve().
  [[nodiscard]] const RunResult& last_run() const { return last_run_; }

 protected:
  //! Adds the solution path for the run to the problem definition.
  virtual ompl::base::PlannerStatus add_solution(const RunResult& run, bool exact, double distance_to_goal);
  [[nodiscard]] const MecanumModel& model() const { return *model_; }

 private:
  [[nodiscard]] std::optional<std::pair<Eigen::Vector2d, double>> goal_target() const;
  void declare_parameters();
  void declare_tuning_parameters();
  //! One OMPL parameter per entry of `table` (a count is an int parameter, the rest double),
  //! whose setter stores into `target` what the table's range accepts.
  template <typename Struct>
  void declare_table(span<const Parameter<Struct>> table, Struct& target);
  template <typename T>
  void add_param(const std::string& name, std::function<bool(const T&)> set, std::function<T()> get);
  std::shared_ptr<const MecanumModel> model_;
  std::shared_ptr<const CollisionWorld> world_;
  std::shared_ptr<const FuzzyRuleBases> rules_;
  void free_data_states() const;

  FaultSet faults_;
  RunOptions options_;
  bool hybrid_ = false;
  HybridOptions hybrid_options_;
  RunResult last_run_;
  mutable std::vector<ompl::base::State*> data_states_;  //!< owned; what getPlannerData() reported
};

class FuzzyControlPlanner : public FuzzyPlanner {
 public:
  //! `si` must be an ompl::control::SpaceInformation with a WheelTorquePropagator.
  FuzzyControlPlanner(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const MecanumModel> model,
                      std::shared_ptr<const CollisionWorld> world, std::shared_ptr<const FuzzyRuleBases> rules,
                      const std::string& name = "FuzzyControlPlanner");
  //! The fault set is the WheelTorquePropagator's, one source for the problem and the planner:
  //! any other set (by set_faults or the "faults" parameter) is refused.
  bool set_faults(FaultSet faults) override;

 protected:
  ompl::base::PlannerStatus add_solution(const RunResult& run, bool exact, double distance_to_goal) override;

 private:
  std::optional<FaultSet> propagator_faults_;
};

//! The run behind a setup's last solve when its planner is a FuzzyPlanner (or
//! FuzzyControlPlanner), else nullptr: outcome, FDI report, and path_length_m in metres.
[[nodiscard]] const RunResult* last_fuzzy_run(const ompl::base::PlannerPtr& planner);

//! The planar length [m] of the robot centre's path through a PathGeometric's or PathControl's
//! states. OMPL's own length() is not that: PathGeometric counts the heading in its SE(2)
//! distance, PathControl::length() is the duration in seconds.
[[nodiscard]] double planar_path_length_m(const ompl::base::Path& path);

}  // namespace faultnav
