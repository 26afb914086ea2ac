#include "faultnav/scene/occupancy_grid.hpp"

#include <cairo.h>

#include <cctype>
#include <cstring>
#include <fstream>
#include <memory>

#include "yaml_fields.hpp"

namespace faultnav {
namespace {

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> pixels;  // row-major, row 0 at the top
};

// 10⁸ cells (10 000 × 10 000, a 500 m square at 5 cm) bounds the memory a map may take before
// its pixels are read; a header claiming more is a corrupt or hostile file.
constexpr std::size_t kMaxGridCells = 100'000'000;

void require_supported_size(const std::filesystem::path& path, int width, int height) {
  if (static_cast<std::size_t>(width) * static_cast<std::size_t>(height) > kMaxGridCells) {
    throw Error(fmt::format("{}: image {}x{} has more than {} cells", path.string(), width, height, kMaxGridCells));
  }
}

GrayImage read_pgm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open image", path.string()));
  const auto token = [&]() {
    std::string t;
    char c = 0;
    while (in.get(c)) {
      if (c == '#') {
        std::string skip;
        std::getline(in, skip);
      } else if (!std::isspace(static_cast<unsigned char>(c))) {
        t += c;
        break;
      }
    }
    while (in.get(c) && !std::isspace(static_cast<unsigned char>(c))) t += c;
    return t;
  };
  const std::string magic = token();
  if (magic != "P5" && magic != "P2") throw Error(fmt::format("{}: not a PGM image (P2/P5)", path.string()));
  GrayImage image;
  int max_value = 0;
  try {
    image.width = std::stoi(token());
    image.height = std::stoi(token());
    max_value = std::stoi(token());
  } catch (const std::exception&) {
    throw Error(fmt::format("{}: malformed PGM header", path.string()));
  }
  if (image.width <= 0 || image.height <= 0 || image.width > 100000 || image.height > 100000 || max_value <= 0 ||
      max_value > 65535) {
    throw Error(fmt::format("{}: PGM size {}x{} or maxval {} out of range", path.string(), image.width, image.height,
                            max_value));
  }
  const auto count = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  require_supported_size(path, image.width, image.height);
  image.pixels.resize(count);
  const auto scale = [&](int v) { return static_cast<unsigned char>(std::lround(255.0 * v / max_value)); };
  for (std::size_t i = 0; i < count; ++i) {
    int v = 0;
    if (magic == "P2") {
      const std::string t = token();
      if (t.empty()) throw Error(fmt::format("{}: PGM data ends early", path.string()));
      v = std::atoi(t.c_str());
    } else if (max_value < 256) {
      const int c = in.get();
      if (c == EOF) throw Error(fmt::format("{}: PGM data ends early", path.string()));
      v = c;
    } else {
      const int hi = in.get();
      const int lo = in.get();
      if (lo == EOF) throw Error(fmt::format("{}: PGM data ends early", path.string()));
      v = (hi << 8) | lo;
    }
    image.pixels[i] = scale(std::clamp(v, 0, max_value));
  }
  return image;
}

GrayImage read_png(const std::filesystem::path& path) {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create_from_png(path.c_str()), cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw Error(fmt::format("{}: cannot read PNG: {}", path.string(),
                            cairo_status_to_string(cairo_surface_status(surface.get()))));
  }
  GrayImage image;
  image.width = cairo_image_surface_get_width(surface.get());
  image.height = cairo_image_surface_get_height(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  const cairo_format_t format = cairo_image_surface_get_format(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      unsigned char v = 0;
      if (format == CAIRO_FORMAT_A8) {
        v = data[y * stride + x];
      } else {
        std::uint32_t px = 0;
        std::memcpy(&px, data + y * stride + 4 * x, 4);
        const unsigned r = (px >> 16) & 0xFF;
        const unsigned g = (px >> 8) & 0xFF;
        const unsigned b = px & 0xFF;
        v = static_cast<unsigned char>((r + g + b) / 3);  // map_server averages the channels
      }
      image.pixels[static_cast<std::size_t>(y) * image.width + x] = v;
    }
  }
  return image;
}

// The map_server YAML's fields, checked.
struct MapFields {
  std::string image_name;
  double resolution = 0.0;
  std::vector<double> origin;
  double occupied_thresh = 0.65;
  bool negate = false;
  std::string mode = "trinary";
};

MapFields read_map_fields(const detail::YamlFile& file, const YAML::Node& root) {
  if (!root.IsMap()) throw Error(fmt::format("{}: expected a ROS map_server mapping", file.source()));
  MapFields f;
  f.image_name = file.text(root["image"], "image");
  f.resolution = file.positive(root["resolution"], "resolution");
  f.origin = file.numbers(root["origin"], "origin", 3, 3);
  if (root["occupied_thresh"]) f.occupied_thresh = file.number(root["occupied_thresh"], "occupied_thresh");
  if (root["negate"]) f.negate = file.number(root["negate"], "negate") != 0.0;
  if (root["mode"]) f.mode = file.text(root["mode"], "mode");
  if (f.occupied_thresh < 0.0 || f.occupied_thresh > 1.0)
    file.fail(root["occupied_thresh"], "occupied_thresh", "must be in [0, 1]");
  // free_thresh only separates free from unknown (both drivable here) but a value above
  // occupied_thresh means the thresholds were swapped.
  if (root["free_thresh"]) {
    const double free_thresh = file.number(root["free_thresh"], "free_thresh");
    if (free_thresh < 0.0 || free_thresh > f.occupied_thresh) {
      file.fail(root["free_thresh"], "free_thresh",
                fmt::format("must be in [0, occupied_thresh = {}], got {}", f.occupied_thresh, free_thresh));
    }
  }
  if (f.mode != "trinary" && f.mode != "scale" && f.mode != "raw")
    file.fail(root["mode"], "mode", "must be trinary, scale or raw");
  return f;
}

// The occupied cells as boxes: greedy rectangles, runs along rows extended upward while the
// next row has the same run.
void add_occupied_boxes(const GrayImage& image, const MapFields& f, double wall_height_m, const std::string& name,
                        OccupancyGridMap& map) {
  const auto occupied = [&](int col, int row_from_bottom) {
    const unsigned char v =
        image.pixels[static_cast<std::size_t>(image.height - 1 - row_from_bottom) * image.width + col];
    if (f.mode == "raw") return v != 255 && v / 100.0 > f.occupied_thresh;  // raw: percent, 255 unknown
    const double p = f.negate ? v / 255.0 : (255.0 - v) / 255.0;
    return p > f.occupied_thresh;
  };
  std::vector<char> used(image.pixels.size(), 0);
  const auto cell = [&](int c, int r) -> char& { return used[static_cast<std::size_t>(r) * image.width + c]; };
  const double yaw = f.origin[2];
  const double cy = std::cos(yaw);
  const double sy = std::sin(yaw);
  for (int r = 0; r < image.height; ++r) {
    for (int c = 0; c < image.width; ++c) {
      if (cell(c, r) || !occupied(c, r)) continue;
      int c_end = c;
      while (c_end + 1 < image.width && !cell(c_end + 1, r) && occupied(c_end + 1, r)) ++c_end;
      int r_end = r;
      const auto row_full = [&](int rr) {
        for (int k = c; k <= c_end; ++k) {
          if (cell(k, rr) || !occupied(k, rr)) return false;
        }
        return true;
      };
      while (r_end + 1 < image.height && row_full(r_end + 1)) ++r_end;
      for (int rr = r; rr <= r_end; ++rr) {
        for (int k = c; k <= c_end; ++k) cell(k, rr) = 1;
      }
      map.occupied_cells += static_cast<std::size_t>(c_end - c + 1) * (r_end - r + 1);
      // Cell (c, r) covers [c, c+1) × [r, r+1) in grid units from the origin (rotated by yaw).
      const double lx = 0.5 * (c + c_end + 1) * f.resolution;
      const double ly = 0.5 * (r + r_end + 1) * f.resolution;
      BoxObstacle box;
      box.center_x_m = f.origin[0] + cy * lx - sy * ly;
      box.center_y_m = f.origin[1] + sy * lx + cy * ly;
      box.length_m = (c_end - c + 1) * f.resolution;
      box.width_m = (r_end - r + 1) * f.resolution;
      box.yaw_rad = yaw;
      box.height_m = wall_height_m;
      map.obstacles.push_back({fmt::format("{}[{},{}]", name, c, r), box});
    }
  }
}

}  // namespace

OccupancyGridMap load_occupancy_grid(const std::filesystem::path& yaml_path, double wall_height_m) {
  const detail::YamlFile file(yaml_path.string());
  const MapFields fields = read_map_fields(file, file.load());
  std::filesystem::path image_path = fields.image_name;
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(image_path, ec)) {
    throw Error(fmt::format("{}: field 'image': {} not found", file.source(), image_path.string()));
  }
  const std::string ext = image_path.extension().string();
  const GrayImage image = (ext == ".png" || ext == ".PNG") ? read_png(image_path) : read_pgm(image_path);

  OccupancyGridMap map;
  map.width_cells = image.width;
  map.height_cells = image.height;
  map.resolution_m = fields.resolution;
  add_occupied_boxes(image, fields, wall_height_m, image_path.filename().string(), map);
  // The grid's area, rotated by the origin's yaw.
  const double yaw = fields.origin[2];
  BoxObstacle area;
  area.length_m = image.width * fields.resolution;
  area.width_m = image.height * fields.resolution;
  area.center_x_m = fields.origin[0] + std::cos(yaw) * 0.5 * area.length_m - std::sin(yaw) * 0.5 * area.width_m;
  area.center_y_m = fields.origin[1] + std::sin(yaw) * 0.5 * area.length_m + std::cos(yaw) * 0.5 * area.width_m;
  area.yaw_rad = yaw;
  map.extent = planar_extent(Obstacle{"grid", area});
  return map;
}

}  // namespace faultnav
