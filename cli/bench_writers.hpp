#pragma once
// `bench`'s outputs, built from the unit files: OMPL benchmark logs (one per experiment), the
// summary as Markdown, CSV and JSON, and its bar charts (PNG and SVG).

#include <filesystem>
#include <nlohmann/json.hpp>

namespace faultnav::cli::bench {

//! Logs, summary (Markdown, CSV, JSON) and plots from every unit file under out/units, each
//! written atomically; with `print`, the Markdown summary on stdout and the file list on
//! stderr. Returns the summary rows (summary.json).
nlohmann::json write_results(const std::filesystem::path& out, bool print);

}  // namespace faultnav::cli::bench
