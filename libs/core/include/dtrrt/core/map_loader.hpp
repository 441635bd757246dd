#pragma once
// Loading of ROS map_server maps (YAML + PGM P5/P2 or PNG). Never throws: errors come back as text.
#include <string>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/expected.hpp"

namespace dtrrt::core {

/// The keys of a map_server YAML file.
struct MapMetadata {
  std::string image;  ///< resolved path of the image
  double resolution = 0.0;
  Pose2 origin;
  bool negate = false;
  double occupiedThresh = 0.65;
  double freeThresh = 0.196;
  std::string mode = "trinary";  ///< only trinary is supported; scale/raw are rejected with a clear error
};

/// Grey-level image, row 0 = top, 8-bit samples (16-bit PGMs are scaled down, alpha is dropped).
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< row-major, width*height
  int channels = 1;                  ///< channels averaged into `pixels`
};

Expected<MapMetadata> loadMapMetadata(const std::string& yamlPath);
Expected<GreyImage> loadPgm(const std::string& path);  ///< P5 (binary) and P2 (ASCII)
Expected<GreyImage> loadPng(const std::string& path);
Expected<GreyImage> loadImage(const std::string& path);  ///< by extension/magic: .pgm or .png

/// map_server trinary conversion: p = (255 - value)/255 (or value/255 with negate);
/// p > occupied_thresh -> 100, p < free_thresh -> 0, else -1. Image row 0 becomes grid row height-1.
OccupancyGrid gridFromImage(const GreyImage& image, const MapMetadata& meta);

/// loadMapMetadata + loadImage + gridFromImage.
Expected<OccupancyGrid> loadMap(const std::string& yamlPath);

}  // namespace dtrrt::core
