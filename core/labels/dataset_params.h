#pragma once
// dataset_params.json of a SLOPER4D sequence (see FORMATS.md): synchronisation key times,
// frame rates, the processed frame range, each person's shape and the camera.
//
// Every key is optional when reading (a missing key keeps the default below), but a key
// that is present must have the right type: otherwise FormatError("<file>", "<key path>:
// ..."). Keys the studio does not know, at any level, are kept in `originalJson` and
// written back unchanged, in their original order.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/labels/labels.h"

namespace s4d::labels {

struct PersonParams {
  std::vector<double> betas;    // SMPL shape, usually 10 values
  std::string gender = "male";  // "male", "female" or "neutral"
};

struct DatasetParams {
  // Key times in seconds, one per marked jump, on each sensor's own clock.
  std::vector<double> lidarSync, mocapSync, rgbSync;
  std::optional<double> lidarFramerate, mocapFramerate;
  // Processed LiDAR frame range and the frames where the mocap dropped frames. A single
  // number in the file reads as one gap; integral floats (120.0) are accepted.
  std::optional<std::int64_t> start, end;
  std::vector<std::int64_t> gapFrame;
  // Top-level objects holding "betas" or "gender" ("first_person", "second_person"), in
  // file order. A nested single row of betas ([[...]]) reads as the row.
  std::vector<std::pair<std::string, PersonParams>> persons;
  std::optional<RgbInfo> rgbInfo;  // "RGB_info": lidar2cam 4x4 or nested 1x4x4

  // The file as read (JSON text); empty for new parameters.
  std::string originalJson;

  const PersonParams* person(std::string_view key) const;
  PersonParams& setPerson(const std::string& key, PersonParams params);  // replaces or appends
};

// `file` names errors.
DatasetParams parseDatasetParams(std::string_view json, const std::string& file);
DatasetParams readDatasetParams(const std::filesystem::path& path);

// JSON text (2-space indent): known keys from the struct, every other key of originalJson
// kept. Keys of `originalJson` that the struct no longer holds (a removed person, an
// RGB_info reset to nullopt, unset optionals) are dropped. Numbers that were integers in
// the file stay integers when still integral. Throws InvalidArgument for NaN or infinite
// values and invalid UTF-8 (JSON has no way to store them).
std::string datasetParamsToJson(const DatasetParams& params);
// Atomic (writeFileAtomic).
void writeDatasetParams(const std::filesystem::path& path, const DatasetParams& params);

}  // namespace s4d::labels
