#pragma once
// `bench`'s unit files: one OMPL benchmark record per unit (one run of every planner on one
// experiment) as JSON, and reading them back merged per experiment.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "faultnav/ompl/planner_benchmark.hpp"

namespace faultnav::cli::bench {

[[nodiscard]] nlohmann::json to_json(const ExperimentRecord& e);
//! Throws nlohmann::json::exception on a missing or mistyped field.
[[nodiscard]] ExperimentRecord record_from_json(const nlohmann::json& j);

//! Every unit file under out/units, merged per experiment, and the experiments' names ordered by
//! map then name. Throws faultnav::Error naming a file that is not a unit, or when there are none.
[[nodiscard]] std::pair<std::map<std::string, ExperimentRecord>, std::vector<std::string>> read_units(
    const std::filesystem::path& out);

//! A unit file is kept when it is complete (they are written atomically, but a file may also be
//! damaged by hand) and of the experiment its name says.
[[nodiscard]] bool unit_file_complete(const std::filesystem::path& file, const std::string& experiment);

}  // namespace faultnav::cli::bench
