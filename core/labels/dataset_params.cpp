#include "core/labels/dataset_params.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file_util.h"

namespace s4d::labels {
namespace {

using Json = nlohmann::ordered_json;  // keeps the file's key order for round trips

constexpr const char* kRgbInfo = "RGB_info";
constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53

std::string typeName(const Json& j) {
  return j.is_number() ? "a number" : std::string("a ") + j.type_name();
}

// Reads one JSON document; every problem names the file and the key path.
class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw FormatError(file_, key + ": " + problem);
  }

  double number(const Json& j, const std::string& key) const {
    if (!j.is_number()) fail(key, "expected a number, got " + typeName(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(key, "not a finite number");
    return v;
  }
  std::int64_t integer(const Json& j, const std::string& key) const {
    if (j.is_number_integer()) {
      if (j.is_number_unsigned() && j.get<std::uint64_t>() > std::uint64_t{INT64_MAX})
        fail(key, "integer out of range");
      return j.get<std::int64_t>();
    }
    const double v = number(j, key);
    if (std::floor(v) != v || std::fabs(v) > kMaxExactInteger)
      fail(key, "expected an integer, got " + j.dump());
    return static_cast<std::int64_t>(v);
  }
  std::string string(const Json& j, const std::string& key) const {
    if (!j.is_string()) fail(key, "expected a string, got " + typeName(j));
    return j.get<std::string>();
  }
  std::vector<double> numbers(const Json& j, const std::string& key) const {
    if (!j.is_array()) fail(key, "expected a list of numbers, got " + typeName(j));
    std::vector<double> out;
    out.reserve(j.size());
    for (std::size_t i = 0; i < j.size(); ++i)
      out.push_back(number(j[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::vector<double> numbers(const Json& j, const std::string& key, std::size_t count) const {
    auto out = numbers(j, key);
    if (out.size() != count)
      fail(key,
           "expected " + std::to_string(count) + " numbers, got " + std::to_string(out.size()));
    return out;
  }

  PersonParams person(const Json& j, const std::string& key) const {
    PersonParams p;
    if (const auto b = j.find("betas"); b != j.end()) {
      const bool nestedRow = b->is_array() && b->size() == 1 && (*b)[0].is_array();
      p.betas = numbers(nestedRow ? (*b)[0] : *b, key + (nestedRow ? ".betas[0]" : ".betas"));
    }
    if (const auto g = j.find("gender"); g != j.end()) p.gender = string(*g, key + ".gender");
    return p;
  }

  RgbInfo rgbInfo(const Json& j) const {
    const std::string key = kRgbInfo;
    if (!j.is_object()) fail(key, "expected an object, got " + typeName(j));
    RgbInfo info;
    CameraIntrinsics& k = info.camera;
    const auto field = [&](const char* name) -> const Json* {
      const auto it = j.find(name);
      return it == j.end() ? nullptr : &*it;
    };
    const auto dimension = [&](const char* name) {
      const Json* v = field(name);
      if (!v) fail(key + "." + name, "missing");
      const std::int64_t d = integer(*v, key + "." + name);
      if (d <= 0 || d > 1000000) fail(key + "." + name, "not a valid image size: " + v->dump());
      return static_cast<int>(d);
    };
    k.width = dimension("width");
    k.height = dimension("height");
    if (const Json* v = field("fps")) k.fps = number(*v, key + ".fps");
    const Json* intr = field("intrinsics");
    if (!intr) fail(key + ".intrinsics", "missing");
    const auto f = numbers(*intr, key + ".intrinsics", 4);
    k.fx = f[0], k.fy = f[1], k.cx = f[2], k.cy = f[3];
    if (const Json* v = field("dist")) {
      const auto d = numbers(*v, key + ".dist", 5);
      std::copy(d.begin(), d.end(), k.dist.begin());
    }
    if (const Json* v = field("lidar2cam")) lidarToCamera(*v, info);
    return info;
  }

 private:
  void lidarToCamera(const Json& j, RgbInfo& info) const {
    const std::string key = std::string(kRgbInfo) + ".lidar2cam";
    info.lidarToCameraNested = j.is_array() && j.size() == 1;
    const Json& rows = info.lidarToCameraNested ? j[0] : j;
    const std::string rowsKey = info.lidarToCameraNested ? key + "[0]" : key;
    if (!rows.is_array() || rows.size() != 4) fail(rowsKey, "expected a 4x4 matrix (or 1x4x4)");
    for (int r = 0; r < 4; ++r) {
      const auto row = numbers(rows[r], rowsKey + "[" + std::to_string(r) + "]", 4);
      for (int c = 0; c < 4; ++c) info.lidarToCamera(r, c) = row[static_cast<std::size_t>(c)];
    }
  }

  const std::string& file_;
};

// ---- writing ------------------------------------------------------------------------

Json finite(double v, const std::string& key) {
  if (!std::isfinite(v)) throw InvalidArgument("dataset_params: " + key + " is not finite");
  return Json(v);
}
// Keeps an integer of the original file an integer (Python code may use it as a count).
Json number(double v, const Json* original, const std::string& key) {
  if (original && original->is_number_integer() && std::floor(v) == v &&
      std::fabs(v) <= kMaxExactInteger)
    return Json(static_cast<std::int64_t>(v));
  return finite(v, key);
}
Json numberList(const std::vector<double>& values, const std::string& key) {
  Json a = Json::array();
  for (std::size_t i = 0; i < values.size(); ++i)
    a.push_back(finite(values[i], key + "[" + std::to_string(i) + "]"));
  return a;
}
const Json* find(const Json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}
// The object at `key` of the original (to keep its unknown keys), or a new one.
Json childObject(const Json& original, const std::string& key) {
  const auto it = original.find(key);
  return it != original.end() && it->is_object() ? *it : Json::object();
}

bool isPerson(const std::string& key, const Json& value) {
  return key != kRgbInfo && value.is_object() &&
         (value.contains("betas") || value.contains("gender"));
}

Json rgbInfoJson(const RgbInfo& info, Json j) {
  const CameraIntrinsics& k = info.camera;
  const std::string key = kRgbInfo;
  j["width"] = k.width;
  j["height"] = k.height;
  j["fps"] = number(k.fps, find(j, "fps"), key + ".fps");
  j["intrinsics"] = numberList({k.fx, k.fy, k.cx, k.cy}, key + ".intrinsics");
  j["dist"] = numberList(std::vector<double>(k.dist.begin(), k.dist.end()), key + ".dist");
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) {
    rows.push_back(numberList({info.lidarToCamera(r, 0), info.lidarToCamera(r, 1),
                               info.lidarToCamera(r, 2), info.lidarToCamera(r, 3)},
                              key + ".lidar2cam"));
  }
  j["lidar2cam"] = info.lidarToCameraNested ? Json::array({rows}) : rows;
  return j;
}

}  // namespace

const PersonParams* DatasetParams::person(std::string_view key) const {
  for (const auto& [name, p] : persons)
    if (name == key) return &p;
  return nullptr;
}

PersonParams& DatasetParams::setPerson(const std::string& key, PersonParams params) {
  for (auto& [name, p] : persons) {
    if (name == key) return p = std::move(params);
  }
  return persons.emplace_back(key, std::move(params)).second;
}

DatasetParams parseDatasetParams(std::string_view text, const std::string& file) {
  Json root;
  try {
    root = Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {
    throw FormatError(file, std::string("invalid JSON: ") + e.what());
  }
  const Reader r(file);
  if (!root.is_object()) r.fail("(root)", "expected a JSON object, got " + typeName(root));
  DatasetParams p;
  for (const auto& [key, value] : root.items()) {
    if (key == "lidar_sync") {
      p.lidarSync = r.numbers(value, key);
    } else if (key == "mocap_sync") {
      p.mocapSync = r.numbers(value, key);
    } else if (key == "rgb_sync") {
      p.rgbSync = r.numbers(value, key);
    } else if (key == "lidar_framerate") {
      p.lidarFramerate = r.number(value, key);
    } else if (key == "mocap_framerate") {
      p.mocapFramerate = r.number(value, key);
    } else if (key == "start") {
      p.start = r.integer(value, key);
    } else if (key == "end") {
      p.end = r.integer(value, key);
    } else if (key == "gap_frame") {
      if (value.is_array()) {
        for (std::size_t i = 0; i < value.size(); ++i)
          p.gapFrame.push_back(r.integer(value[i], key + "[" + std::to_string(i) + "]"));
      } else if (!value.is_null()) {
        p.gapFrame.push_back(r.integer(value, key));
      }
    } else if (key == kRgbInfo) {
      p.rgbInfo = r.rgbInfo(value);
    } else if (isPerson(key, value)) {
      p.persons.emplace_back(key, r.person(value, key));
    }
  }
  p.originalJson = std::string(text);
  return p;
}

DatasetParams readDatasetParams(const std::filesystem::path& path) {
  return parseDatasetParams(readFileText(path), path.string());
}

std::string datasetParamsToJson(const DatasetParams& p) {
  Json root = Json::object();
  if (!p.originalJson.empty()) {
    try {
      root = Json::parse(p.originalJson);
    } catch (const Json::exception& e) {
      throw InvalidArgument(std::string("dataset_params: originalJson is not JSON: ") + e.what());
    }
    if (!root.is_object()) throw InvalidArgument("dataset_params: originalJson is not an object");
  }
  const Json original = root;
  // Lists are written when they hold something or the file had them.
  const auto list = [&](const char* key, const std::vector<double>& values) {
    if (!values.empty() || root.contains(key)) root[key] = numberList(values, key);
  };
  const auto optionalNumber = [&](const char* key, const std::optional<double>& v) {
    if (v) {
      root[key] = number(*v, find(original, key), key);
    } else {
      root.erase(key);
    }
  };
  const auto optionalInteger = [&](const char* key, const std::optional<std::int64_t>& v) {
    if (v) {
      root[key] = *v;
    } else {
      root.erase(key);
    }
  };
  list("lidar_sync", p.lidarSync);
  list("mocap_sync", p.mocapSync);
  list("rgb_sync", p.rgbSync);
  optionalNumber("lidar_framerate", p.lidarFramerate);
  optionalNumber("mocap_framerate", p.mocapFramerate);
  optionalInteger("start", p.start);
  optionalInteger("end", p.end);
  if (const Json* g = find(original, "gap_frame"); g && !g->is_array() && p.gapFrame.size() == 1) {
    root["gap_frame"] = p.gapFrame.front();  // the file's single-number form
  } else if (!p.gapFrame.empty() || root.contains("gap_frame")) {
    root["gap_frame"] = p.gapFrame;
  }

  for (const auto& [key, value] : original.items()) {
    if (isPerson(key, value) && !p.person(key)) root.erase(key);
  }
  for (const auto& [key, person] : p.persons) {
    Json j = childObject(original, key);
    j["betas"] = numberList(person.betas, key + ".betas");
    j["gender"] = person.gender;
    root[key] = std::move(j);
  }
  if (p.rgbInfo) {
    root[kRgbInfo] = rgbInfoJson(*p.rgbInfo, childObject(original, kRgbInfo));
  } else {
    root.erase(kRgbInfo);
  }
  try {
    return root.dump(2) + "\n";
  } catch (const Json::exception& e) {  // invalid UTF-8 in a string
    throw InvalidArgument(std::string("dataset_params: ") + e.what());
  }
}

void writeDatasetParams(const std::filesystem::path& path, const DatasetParams& params) {
  writeFileAtomic(path, datasetParamsToJson(params));
}

}  // namespace s4d::labels
