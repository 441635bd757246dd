#include "dtrrt/core/map_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace dtrrt::core {
namespace fs = std::filesystem;

Expected<MapMetadata> loadMapMetadata(const std::string& yamlPath) {
  using R = Expected<MapMetadata>;
  YAML::Node root;
  try {
    if (!fs::exists(yamlPath)) return R::failure("map file not found: " + yamlPath);
    root = YAML::LoadFile(yamlPath);
  } catch (const std::exception& e) {
    return R::failure("map file " + yamlPath + " is not valid YAML: " + e.what());
  }
  MapMetadata m;
  try {
    if (!root.IsMap()) return R::failure("map file " + yamlPath + ": expected a YAML mapping");
    if (!root["image"]) return R::failure("map file " + yamlPath + ": missing key 'image'");
    if (!root["resolution"]) return R::failure("map file " + yamlPath + ": missing key 'resolution'");
    if (!root["origin"]) return R::failure("map file " + yamlPath + ": missing key 'origin'");
    const fs::path image = root["image"].as<std::string>();
    m.image = image.is_absolute() ? image.string() : (fs::path(yamlPath).parent_path() / image).string();
    m.resolution = root["resolution"].as<double>();
    const YAML::Node o = root["origin"];
    if (!o.IsSequence() || o.size() < 2)
      return R::failure("map file " + yamlPath + ": 'origin' must be [x, y, yaw]");
    m.origin = {o[0].as<double>(), o[1].as<double>(), o.size() > 2 ? o[2].as<double>() : 0.0};
    if (root["negate"]) {
      // map_server writes 0/1; accept booleans too.
      const std::string n = root["negate"].as<std::string>();
      m.negate = (n == "1" || n == "true" || n == "True");
    }
    if (root["occupied_thresh"]) m.occupiedThresh = root["occupied_thresh"].as<double>();
    if (root["free_thresh"]) m.freeThresh = root["free_thresh"].as<double>();
    if (root["mode"]) m.mode = root["mode"].as<std::string>();
  } catch (const std::exception& e) {
    return R::failure("map file " + yamlPath + ": bad value: " + e.what());
  }
  if (!(std::isfinite(m.resolution) && m.resolution > 0.0)) {
    return R::failure("map file " + yamlPath + ": resolution must be a positive number");
  }
  if (!std::isfinite(m.origin.x) || !std::isfinite(m.origin.y) || !std::isfinite(m.origin.theta)) {
    return R::failure("map file " + yamlPath + ": origin must be finite");
  }
  if (!(m.freeThresh >= 0.0 && m.occupiedThresh <= 1.0 && m.freeThresh < m.occupiedThresh)) {
    return R::failure("map file " + yamlPath + ": need 0 <= free_thresh < occupied_thresh <= 1");
  }
  if (m.mode != "trinary") {
    return R::failure("map file " + yamlPath + ": mode '" + m.mode + "' is not supported (only trinary)");
  }
  return m;
}

namespace {

// Reads the next header token of a PGM, skipping whitespace and '#' comments.
bool pgmToken(const std::string& d, std::size_t& pos, std::string& tok) {
  while (pos < d.size()) {
    if (std::isspace(static_cast<unsigned char>(d[pos])) != 0) {
      ++pos;
    } else if (d[pos] == '#') {
      while (pos < d.size() && d[pos] != '\n') ++pos;
    } else {
      break;
    }
  }
  tok.clear();
  while (pos < d.size() && std::isspace(static_cast<unsigned char>(d[pos])) == 0 && d[pos] != '#')
    tok += d[pos++];
  return !tok.empty();
}

bool parseInt(const std::string& s, long& out) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) return false;
  }
  out = std::stol(s);
  return true;
}

}  // namespace

Expected<GreyImage> loadPgm(const std::string& path) {
  using R = Expected<GreyImage>;
  std::ifstream in(path, std::ios::binary);
  if (!in) return R::failure("cannot open image " + path);
  const std::string d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  std::string magic, tw, th, tm;
  if (!pgmToken(d, pos, magic) || (magic != "P5" && magic != "P2")) {
    return R::failure("image " + path + " is not a PGM (magic P5 or P2 expected)");
  }
  long w = 0, h = 0, maxval = 0;
  if (!pgmToken(d, pos, tw) || !pgmToken(d, pos, th) || !pgmToken(d, pos, tm) || !parseInt(tw, w) ||
      !parseInt(th, h) || !parseInt(tm, maxval)) {
    return R::failure("image " + path + ": bad PGM header (width height maxval)");
  }
  if (w <= 0 || h <= 0 || w > 100000 || h > 100000 || w * h > 400000000L) {
    return R::failure("image " + path + ": bad PGM size " + tw + "x" + th);
  }
  if (maxval <= 0 || maxval > 65535) return R::failure("image " + path + ": bad PGM maxval " + tm);
  GreyImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const std::size_t bytes = maxval > 255 ? 2 : 1;
  if (magic == "P5") {
    ++pos;  // exactly one whitespace byte after maxval
    // Checked before the pixels are allocated: a 20-byte header must not cost 400 MB.
    if (d.size() < pos + n * bytes) {
      return R::failure("image " + path + ": truncated PGM data (" +
                        std::to_string(d.size() - std::min(pos, d.size())) + " bytes, expected " +
                        std::to_string(n * bytes) + ")");
    }
  }
  img.pixels.resize(n);
  auto scale = [maxval](long value) {
    return static_cast<std::uint8_t>(std::lround(value * 255.0 / maxval));
  };
  if (magic == "P5") {
    for (std::size_t k = 0; k < n; ++k) {
      const auto* p = reinterpret_cast<const unsigned char*>(d.data() + pos + k * bytes);
      const long value = bytes == 2 ? (p[0] << 8) | p[1] : p[0];
      if (value > maxval) return R::failure("image " + path + ": sample above maxval");
      img.pixels[k] = scale(value);
    }
  } else {
    std::string tok;
    for (std::size_t k = 0; k < n; ++k) {
      long value = 0;
      if (!pgmToken(d, pos, tok)) return R::failure("image " + path + ": truncated PGM data (P2)");
      if (!parseInt(tok, value) || value > maxval)
        return R::failure("image " + path + ": bad P2 sample '" + tok + "'");
      img.pixels[k] = scale(value);
    }
  }
  return img;
}

Expected<GreyImage> loadImage(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Expected<GreyImage>::failure("cannot open image " + path);
  char magic[8] = {};
  in.read(magic, 8);
  if (in.gcount() >= 4 && static_cast<unsigned char>(magic[0]) == 0x89 && magic[1] == 'P' &&
      magic[2] == 'N' && magic[3] == 'G') {
    return loadPng(path);
  }
  if (in.gcount() >= 2 && magic[0] == 'P') return loadPgm(path);
  return Expected<GreyImage>::failure("image " + path + ": unsupported format (PGM P5/P2 or PNG expected)");
}

OccupancyGrid gridFromImage(const GreyImage& image, const MapMetadata& meta) {
  OccupancyGrid g;
  g.width = image.width;
  g.height = image.height;
  g.resolution = meta.resolution;
  g.origin = meta.origin;
  g.cells.resize(static_cast<std::size_t>(g.width) * g.height);
  for (int row = 0; row < image.height; ++row) {
    const int j = image.height - 1 - row;  // image row 0 is the top of the map
    for (int i = 0; i < image.width; ++i) {
      const double value = image.pixels[static_cast<std::size_t>(row) * image.width + i];
      const double p = meta.negate ? value / 255.0 : (255.0 - value) / 255.0;
      std::int8_t c = kUnknown;
      if (p > meta.occupiedThresh) c = kOccupied;
      if (p < meta.freeThresh) c = kFree;
      g.at(i, j) = c;
    }
  }
  return g;
}

Expected<OccupancyGrid> loadMap(const std::string& yamlPath) {
  auto meta = loadMapMetadata(yamlPath);
  if (!meta) return Expected<OccupancyGrid>::failure(meta.error());
  auto image = loadImage(meta->image);
  if (!image) return Expected<OccupancyGrid>::failure(image.error());
  return gridFromImage(*image, *meta);
}

}  // namespace dtrrt::core
