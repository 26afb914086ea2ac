#pragma once
// One row of `faultnav faults --json`: shared by the command and the Python bindings.

#include <nlohmann/json.hpp>

#include "faultnav/robot/fault_set.hpp"

namespace faultnav::cli {

[[nodiscard]] nlohmann::json analysis_json(const FaultAnalysis& analysis);

}  // namespace faultnav::cli
