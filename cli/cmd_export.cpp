// `faultnav export-map`: a world as the robot meets it, rasterised for Nav2 (ROS map_server
// format), conservatively: a cell is occupied when any part of it is.

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "commands.hpp"
#include "faultnav/core/error.hpp"
#include "plot.hpp"

namespace faultnav::cli {
namespace {

struct ExportOptions {
  MapOptions map;
  double resolution_m = 0.05;
  std::string out_dir;
};

struct Grid {
  int width = 0;
  int height = 0;
  std::vector<bool> occupied;  // row 0 at the bottom (y_min)
};

// A cell is occupied when its square overlaps (or touches) any slice piece: the world's exact
// overlap test with a footprint the size of one cell.
Grid rasterise(const CollisionWorld& world, double resolution_m) {
  const Bounds2& b = world.bounds();
  Grid g;
  g.width = static_cast<int>(std::ceil(b.width_m() / resolution_m - 1e-9));
  g.height = static_cast<int>(std::ceil(b.height_m() / resolution_m - 1e-9));
  const CollisionWorld cells(b, world.obstacles(), Footprint{resolution_m, resolution_m}, world.band());
  g.occupied.resize(static_cast<std::size_t>(g.width) * g.height);
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const Pose2 centre{b.x_min_m + (c + 0.5) * resolution_m, b.y_min_m + (r + 0.5) * resolution_m, 0.0};
      g.occupied[static_cast<std::size_t>(r) * g.width + c] = cells.collides_with_obstacle(centre);
    }
  }
  return g;
}

// P5 PGM, first row at the top: 0 occupied, 254 free (map_server's trinary reading with negate 0).
std::string pgm(const Grid& g) {
  std::string out = fmt::format("P5\n# faultnav export-map\n{} {}\n255\n", g.width, g.height);
  for (int r = g.height - 1; r >= 0; --r) {
    for (int c = 0; c < g.width; ++c) out += g.occupied[static_cast<std::size_t>(r) * g.width + c] ? '\0' : '\xfe';
  }
  return out;
}

int run_export(const ExportOptions& options) {
  if (!std::isfinite(options.resolution_m) || options.resolution_m <= 0.0) {
    throw Error(fmt::format("--resolution: must be a finite positive number of metres, got {}", options.resolution_m));
  }
  if (options.out_dir.empty()) throw Error("--out: an output directory is required");
  const LoadedMap loaded = load_map(options.map);
  const Bounds2& b = loaded.world.bounds();
  if (b.width_m() / options.resolution_m * (b.height_m() / options.resolution_m) > 1e8) {
    throw Error(fmt::format("--resolution: {} m gives more than 1e8 cells over these bounds", options.resolution_m));
  }
  const Grid grid = rasterise(loaded.world, options.resolution_m);
  const std::filesystem::path out = options.out_dir;
  std::filesystem::create_directories(out);
  write_file_atomically(out / "map.pgm", pgm(grid));
  write_file_atomically(
      out / "map.yaml",
      fmt::format("# {} as faultnav reads it (band {:g}..{:g} m), from faultnav export-map\n"
                  "image: map.pgm\nmode: trinary\nresolution: {}\norigin: [{}, {}, 0.0]\n"
                  "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n",
                  loaded.scenario.source.filename().string(), loaded.world.band().min_obstacle_height_m,
                  loaded.world.band().max_obstacle_height_m, options.resolution_m, b.x_min_m, b.y_min_m));
  write_occupancy_plot(out / "map.png", fmt::format("{} at {} m", loaded.scenario.name, options.resolution_m),
                       loaded.world, grid.occupied, grid.width, grid.height);
  std::size_t occupied = 0;
  for (const bool o : grid.occupied) occupied += o ? 1 : 0;
  std::cout << fmt::format("wrote {}/map.{{pgm,yaml,png}}: {} x {} cells of {} m, {} occupied\n", out.string(),
                           grid.width, grid.height, options.resolution_m, occupied);
  return kExitOk;
}

}  // namespace

void add_export_commands(CLI::App& app, CommandRunner& runner) {
  auto options = std::make_shared<ExportOptions>();
  auto* command = app.add_subcommand("export-map", "Write a map as the robot meets it in ROS map_server format (Nav2)");
  options->map.add_to(*command);
  command->add_option("--resolution", options->resolution_m, "Cell size [m] (default 0.05)");
  command->add_option("--out", options->out_dir, "Directory for map.pgm, map.yaml and map.png")->required();
  command->callback([&runner, options] { runner = [options] { return run_export(*options); }; });
}

}  // namespace faultnav::cli
