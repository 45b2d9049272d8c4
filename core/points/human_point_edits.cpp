#include "core/points/human_point_edits.h"

#include <algorithm>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "core/base/error.h"

namespace s4d::points {

HumanSegment applyHumanPointEdits(const HumanSegment& segment, std::string_view editJson,
                                  const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(editJson.begin(), editJson.end());
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(where, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw FormatError(where, "a human.points edit must be a JSON object");
  HumanSegment out = segment;
  if (const auto r = j.find("removed"); r != j.end()) {
    if (!r->is_array()) throw FormatError(where, "removed is not an array");
    std::unordered_set<std::uint32_t> removed;
    removed.reserve(r->size());
    for (const auto& v : *r) {
      if (!v.is_number_integer() || v.get<std::int64_t>() < 0 ||
          v.get<std::int64_t>() > std::int64_t(UINT32_MAX))
        throw FormatError(where, "removed holds something that is not a point index");
      removed.insert(v.get<std::uint32_t>());
    }
    std::erase_if(out.indices, [&](std::uint32_t i) { return removed.count(i) > 0; });
  }
  if (const auto a = j.find("added"); a != j.end()) {
    if (!a->is_array()) throw FormatError(where, "added is not an array");
    for (const auto& p : *a) {
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
          !p[2].is_number())
        throw FormatError(where, "added holds an entry that is not [x, y, z]");
      const Eigen::Vector3f q(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
      if (!q.allFinite()) throw FormatError(where, "added holds a non-finite point");
      out.added.push_back(q);
    }
  }
  if (const auto v = j.find("invalid"); v != j.end()) {
    if (!v->is_boolean()) throw FormatError(where, "invalid is not a boolean");
    if (v->get<bool>()) {
      out.valid = false;
      out.reason = "marked invalid by the annotator";
    }
  }
  return out;
}

}  // namespace s4d::points
