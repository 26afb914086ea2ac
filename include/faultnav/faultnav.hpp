#pragma once
//! Every public faultnav header, for code that uses the whole library (faultnav::faultnav).
//! Code that links only some modules includes their headers instead.

#include "faultnav/version.hpp"

#include "faultnav/robot/allocation.hpp"
#include "faultnav/core/data_dir.hpp"
#include "faultnav/robot/drive_kinematics.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/robot/fault_detection.hpp"
#include "faultnav/robot/fault_set.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/core/parameter_table.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"
#include "faultnav/core/pose.hpp"
#include "faultnav/robot/robot_parameters.hpp"
#include "faultnav/core/text_input.hpp"

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/collision/collision_world.hpp"
#include "faultnav/collision/geometry.hpp"
#include "faultnav/collision/height_band.hpp"
#include "faultnav/collision/planar_distance.hpp"

#include "faultnav/route/route_parameters.hpp"
#include "faultnav/route/route_planner.hpp"

#include "faultnav/scene/mesh_loader.hpp"
#include "faultnav/scene/occupancy_grid.hpp"
#include "faultnav/scene/scenario.hpp"
#include "faultnav/scene/sdf_world.hpp"

#include "faultnav/fuzzy/fis_io.hpp"
#include "faultnav/fuzzy/membership.hpp"
#include "faultnav/fuzzy/sugeno.hpp"

#include "faultnav/planner/closed_loop.hpp"
#include "faultnav/planner/fault_monitor.hpp"
#include "faultnav/planner/mission_runner.hpp"
#include "faultnav/planner/progress_monitor.hpp"
#include "faultnav/planner/route_tracker.hpp"
#include "faultnav/planner/fault_tolerant_controller.hpp"

#include "faultnav/ompl/fuzzy_planner.hpp"
#include "faultnav/ompl/hybrid_planner.hpp"
#include "faultnav/ompl/ompl_problem.hpp"
#include "faultnav/ompl/ompl_validity.hpp"
#include "faultnav/ompl/planner_benchmark.hpp"
