#include "sdformat_check.hpp"

#include <fmt/format.h>
#include <sdf/Console.hh>
#include <sdf/ParserConfig.hh>
#include <sdf/Root.hh>

#include <string>

#include "faultnav/core/error.hpp"

namespace faultnav::sdf_detail {

void check_with_sdformat(const std::filesystem::path& path, const std::vector<std::filesystem::path>& model_dirs) {
  // sdformat writes coloured lines to std::cerr; what it finds is reported below instead.
  sdf::Console::Instance()->SetQuiet(true);
  sdf::Console::Instance()->GetMsgStream().SetStream(nullptr);
  sdf::ParserConfig config;
  for (const auto& dir : model_dirs) config.AddURIPath("model://", dir.string());
  config.SetFindCallback([](const std::string&) { return std::string(); });  // never fetch
  sdf::Root root;
  const sdf::Errors errors = root.Load(path.string(), config);
  if (errors.empty()) return;
  std::vector<std::string> lines;
  for (const sdf::Error& e : errors) {
    if (lines.size() == 5) break;
    std::string where = e.FilePath() ? *e.FilePath() : path.string();
    if (e.LineNumber()) where += fmt::format(":{}", *e.LineNumber());
    lines.push_back(fmt::format("{}: {}", where, e.Message()));
  }
  throw Error(fmt::format("{}: libsdformat refuses the world (--strict), {} error{}: {}", path.string(), errors.size(),
                          errors.size() == 1 ? "" : "s", fmt::join(lines, "; ")));
}

}  // namespace faultnav::sdf_detail
