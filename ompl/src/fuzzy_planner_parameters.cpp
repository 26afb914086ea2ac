// The fuzzy planner's OMPL parameters: every value a user may set, each with a setter that
// refuses what the run would refuse.

#include <fmt/format.h>

#include <ompl/util/Console.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "faultnav/core/error.hpp"
#include "faultnav/core/text_input.hpp"
#include "faultnav/ompl/fuzzy_planner.hpp"

namespace faultnav {

namespace ob = ompl::base;

namespace {

// The setter of a bool OMPL parameter that any value passes.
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

template <typename Struct>
void FuzzyPlanner::declare_table(span<const Parameter<Struct>> table, Struct& target) {
  const auto declare = [this, &target](auto type, const Parameter<Struct>& e) {
    using T = decltype(type);
    add_param<T>(
        std::string(e.ompl_name),
        [&target, e](const T& v) {
          if (!parameter_accepts(e.kind, e.range, v)) return false;
          e.set(target, v);
          return true;
        },
        [&target, e] { return static_cast<T>(e.get(target)); });
  };
  for (const Parameter<Struct>& e : table) {
    if (e.ompl_name.empty()) continue;  // a value the planner takes from the problem, not a parameter
    if (e.kind == UnitKind::flag) {
      declare(bool{}, e);
    } else if (e.kind == UnitKind::count || e.kind == UnitKind::periods) {
      declare(int{}, e);
    } else {
      declare(double{}, e);
    }
    if (!e.suggestion.empty()) params_[std::string(e.ompl_name)].setRangeSuggestion(std::string(e.suggestion));
  }
}

// Every tuning value of the run, the controller and the hybrid planner, so that a benchmark can
// sweep it.
void FuzzyPlanner::declare_tuning_parameters() {
  declare_table(run_parameter_table(), options_);
  declare_table(fdi_parameter_table(), options_.fdi);
  declare_table(controller_parameter_table(), options_.controller);
  declare_table(hybrid_parameter_table(), hybrid_options_);
  declare_table(route_parameter_table(), hybrid_options_.route);
  declare_table(route_tracking_table(), hybrid_options_.tracking);
  declare_table(safety_parameter_table(), options_.safety);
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
  add_param<unsigned int>(
      "seed",
      [this](unsigned int v) {
        options_.seed = v;
        return true;
      },
      [this] { return static_cast<unsigned int>(options_.seed); });
  add_param<bool>("hybrid", assign_to(hybrid_), [this] { return hybrid_; });
  declare_tuning_parameters();
  params_["hybrid"].setRangeSuggestion("0,1");
}

}  // namespace faultnav
