#include "core/points/human_points_io.h"
#include "core/base/json_text.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/limits.h"

namespace s4d::points {
namespace {

std::vector<Eigen::Vector3f> readAdded(const nlohmann::json& a, const std::string& file,
                                       const std::string& where) {
  if (!a.is_array()) throw FormatError(file, where + ".added is not an array");
  std::vector<Eigen::Vector3f> out;
  out.reserve(a.size());
  for (const auto& p : a) {
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
        !p[2].is_number())
      throw FormatError(file, where + ".added holds an entry that is not [x, y, z]");
    const Eigen::Vector3f q(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
    if (!q.allFinite()) throw FormatError(file, where + ".added holds a non-finite point");
    out.push_back(q);
  }
  return out;
}

}  // namespace

std::filesystem::path humanPointsPath(const std::filesystem::path& sequenceRoot) {
  std::filesystem::path root = sequenceRoot;
  if (!root.has_filename()) root = root.parent_path();  // "seq/" -> "seq"
  return root / (root.filename().string() + "_human_points.json");
}

std::vector<HumanPointsFrame> readHumanPoints(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string text = readFileText(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_array()) throw FormatError(file, "expected an array of frames");
  std::vector<HumanPointsFrame> frames;
  frames.reserve(j.size());
  for (std::size_t k = 0; k < j.size(); ++k) {
    const auto& e = j[k];
    const std::string where = "entry " + std::to_string(k);
    if (!e.is_object()) throw FormatError(file, where + " is not an object");
    HumanPointsFrame f;
    const auto id = e.find("frame_id");
    if (id == e.end() || !id->is_number_integer() || id->get<std::int64_t>() < 0)
      throw FormatError(file, where + ": frame_id missing or not a non-negative integer");
    f.frameId = id->get<std::int64_t>();
    if (const auto p = e.find("pcd"); p != e.end()) {
      if (!p->is_string()) throw FormatError(file, where + ": pcd is not a string");
      f.pcd = p->get<std::string>();
    }
    const auto idx = e.find("indices");
    if (idx == e.end() || !idx->is_array())
      throw FormatError(file, where + ": indices missing or not an array");
    limits::checkAllocation(file, idx->size(), sizeof(std::uint32_t), "indices");
    f.indices.reserve(idx->size());
    for (const auto& v : *idx) {
      if (!v.is_number_integer() || v.get<std::int64_t>() < 0 ||
          v.get<std::int64_t>() > std::int64_t(UINT32_MAX))
        throw FormatError(file, where + ": an index is not a non-negative 32-bit integer");
      f.indices.push_back(v.get<std::uint32_t>());
    }
    if (const auto v = e.find("valid"); v != e.end()) {
      if (!v->is_boolean()) throw FormatError(file, where + ": valid is not a boolean");
      f.valid = v->get<bool>();
    }
    if (const auto r = e.find("reason"); r != e.end() && r->is_string())
      f.reason = r->get<std::string>();
    if (const auto a = e.find("added"); a != e.end()) f.added = readAdded(*a, file, where);
    frames.push_back(std::move(f));
  }
  return frames;
}

void writeHumanPoints(const std::filesystem::path& path,
                      const std::vector<HumanPointsFrame>& frames) {
  nlohmann::json j = nlohmann::json::array();
  for (const HumanPointsFrame& f : frames) {
    nlohmann::json e = {
        {"frame_id", f.frameId}, {"pcd", f.pcd}, {"indices", f.indices}, {"valid", f.valid}};
    if (!f.reason.empty()) e["reason"] = f.reason;
    if (!f.added.empty()) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& p : f.added) a.push_back({p.x(), p.y(), p.z()});
      e["added"] = std::move(a);
    }
    j.push_back(std::move(e));
  }
  writeFileAtomic(path, jsonText(j) + "\n");
}

}  // namespace s4d::points
