// Every route parameter is checked, and a bad one is refused naming its stage and field.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "faultnav/core/error.hpp"
#include "faultnav/route/route_parameters.hpp"

namespace faultnav {
namespace {

struct BadValue {
  std::string field;
  std::function<void(RouteParameters&)> change;
};

TEST(RouteParameters, EachBadValueIsRefusedNamingItsField) {
  const double nan = std::nan("");
  const std::vector<BadValue> cases{
      {"route.margins.smallest_m", [](RouteParameters& p) { p.margins.smallest_m = 0.0; }},
      {"route.margins.smallest_offset_pivot_m", [&](RouteParameters& p) { p.margins.smallest_offset_pivot_m = nan; }},
      {"route.margins.room_fraction", [](RouteParameters& p) { p.margins.room_fraction = 1.5; }},
      {"route.margins.last_budget_factor", [](RouteParameters& p) { p.margins.last_budget_factor = -1.0; }},
      {"route.guide.preferred_extra_room_m", [](RouteParameters& p) { p.guide.preferred_extra_room_m = -0.1; }},
      {"route.guide.tight_cost_factor", [&](RouteParameters& p) { p.guide.tight_cost_factor = nan; }},
      {"route.passages.spacing_m", [](RouteParameters& p) { p.passages.spacing_m = 0.0; }},
      {"route.passages.room_m", [](RouteParameters& p) { p.passages.room_m = -1.0; }},
      {"route.tree.samples", [](RouteParameters& p) { p.tree.samples = 0; }},
      {"route.tree.budget_fraction", [](RouteParameters& p) { p.tree.budget_fraction = 1.2; }},
      {"route.tree.hop_fraction", [](RouteParameters& p) { p.tree.hop_fraction = 0.0; }},
      {"route.tree.min_hop_m", [](RouteParameters& p) { p.tree.min_hop_m = 6.0; }},
      {"route.tree.max_hop_m", [&](RouteParameters& p) { p.tree.max_hop_m = nan; }},
      {"route.tree.goal_bias", [](RouteParameters& p) { p.tree.goal_bias = 0.8; }},
      {"route.tree.seed_bias", [](RouteParameters& p) { p.tree.seed_bias = -0.1; }},
      {"route.shuffle.heading_bins", [](RouteParameters& p) { p.shuffle.heading_bins = 4; }},
      {"route.shuffle.step_m", [](RouteParameters& p) { p.shuffle.step_m = 0.0; }},
      {"route.shuffle.cell_m", [](RouteParameters& p) { p.shuffle.cell_m = -0.1; }},
      {"route.shuffle.turn_cost", [](RouteParameters& p) { p.shuffle.turn_cost = -1.0; }},
      {"route.shuffle.cusp_cost_m", [&](RouteParameters& p) { p.shuffle.cusp_cost_m = nan; }},
      {"route.shuffle.heuristic_weight", [](RouteParameters& p) { p.shuffle.heuristic_weight = 0.5; }},
      {"route.shuffle.smallest_margin_m", [](RouteParameters& p) { p.shuffle.smallest_margin_m = -0.05; }},
      {"route.shuffle.expansions", [](RouteParameters& p) { p.shuffle.expansions = -5; }},
      {"route.shuffle.budget_factor", [](RouteParameters& p) { p.shuffle.budget_factor = 0.0; }},
  };
  EXPECT_NO_THROW(validate(RouteParameters{}, "test"));
  for (const BadValue& c : cases) {
    RouteParameters p;
    c.change(p);
    try {
      validate(p, "robot.yaml");
      ADD_FAILURE() << c.field << ": accepted";
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("robot.yaml"), std::string::npos) << message;
      // The field, or for a relation between fields, the stage and the field's own name.
      const std::string stage = c.field.substr(0, c.field.rfind('.'));
      const std::string name = c.field.substr(c.field.rfind('.') + 1);
      EXPECT_TRUE(message.find(c.field) != std::string::npos ||
                  (message.find(stage) != std::string::npos && message.find(name) != std::string::npos))
          << c.field << ": " << message;
    }
  }
}

}  // namespace
}  // namespace faultnav
