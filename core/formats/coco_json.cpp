#include "core/formats/coco_json.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/formats/text_lines.h"

namespace s4d {

namespace {

using Json = nlohmann::json;

// Typed access to JSON values; every failure names the file and the JSON path.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw FormatError(file_, (path.empty() ? "top level" : path) + ": " + problem);
  }
  static std::string key(const std::string& path, const char* name) {
    return path.empty() ? name : path + "." + name;
  }
  static std::string index(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

  const Json& member(const Json& object, const std::string& path, const char* name) const {
    const Json* v = optionalMember(object, path, name);
    if (!v) fail(key(path, name), "missing");
    return *v;
  }
  const Json* optionalMember(const Json& object, const std::string& path, const char* name) const {
    if (!object.is_object())
      fail(path, std::string("expected an object, got ") + object.type_name());
    const auto it = object.find(name);
    return it == object.end() || it->is_null() ? nullptr : &*it;
  }
  const Json& array(const Json& v, const std::string& path) const {
    if (!v.is_array()) fail(path, std::string("expected an array, got ") + v.type_name());
    return v;
  }
  double number(const Json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, std::string("expected a number, got ") + v.type_name());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "not finite");
    return d;
  }
  std::int64_t integer(const Json& v, const std::string& path) const {
    if (v.is_number_integer()) return v.get<std::int64_t>();
    const double d = number(v, path);
    if (d != std::floor(d) || std::abs(d) > 9e15) fail(path, "expected an integer");
    return static_cast<std::int64_t>(d);
  }
  int smallInteger(const Json& v, const std::string& path) const {
    const std::int64_t i = integer(v, path);
    if (i < -2147483647 || i > 2147483647) fail(path, "integer out of range");
    return static_cast<int>(i);
  }
  std::string string(const Json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, std::string("expected a string, got ") + v.type_name());
    return v.get<std::string>();
  }

  // [x, y, w, h] into corners.
  Box2d bbox(const Json& v, const std::string& path) const {
    array(v, path);
    if (v.size() != 4)
      fail(path, "expected 4 values [x, y, width, height], got " + std::to_string(v.size()));
    double b[4];
    for (std::size_t i = 0; i < 4; ++i) b[i] = number(v[i], index(path, i));
    if (b[2] < 0 || b[3] < 0) fail(path, "negative width or height");
    return Box2d{b[0], b[1], b[0] + b[2], b[1] + b[3]};
  }

  // 17 x [x, y, v]. False for an empty list (annotations without keypoints).
  bool keypoints(const Json& v, const std::string& path, CocoSkeleton& out) const {
    array(v, path);
    if (v.empty()) return false;
    if (v.size() != 3 * kCocoJointCount)
      fail(path, "expected 51 values (17 x [x, y, v]), got " + std::to_string(v.size()));
    for (int j = 0; j < kCocoJointCount; ++j) {
      out[j].x = number(v[3 * j], index(path, 3 * j));
      out[j].y = number(v[3 * j + 1], index(path, 3 * j + 1));
      out[j].confidence = number(v[3 * j + 2], index(path, 3 * j + 2));
    }
    return true;
  }

  Json parse(const std::string& text) const {
    try {
      return Json::parse(text);
    } catch (const Json::parse_error& e) {
      throw FormatError(file_, std::string("invalid JSON: ") + e.what());
    } catch (const Json::exception& e) {
      throw FormatError(file_, std::string("invalid JSON: ") + e.what());
    }
  }

 private:
  std::string file_;
};

// image id -> frame: from the options' map, or the rank among `ids`.
class FrameOfImage {
 public:
  FrameOfImage(const CocoReadOptions& options, std::vector<std::int64_t> ids)
      : map_(options.frameOfImage), ids_(std::move(ids)) {
    std::sort(ids_.begin(), ids_.end());
    ids_.erase(std::unique(ids_.begin(), ids_.end()), ids_.end());
  }
  // -1 when the id is unknown.
  int frame(std::int64_t id) const {
    if (!map_.empty()) {
      const auto it = map_.find(id);
      return it == map_.end() ? -1 : it->second;
    }
    const auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
    return it != ids_.end() && *it == id ? static_cast<int>(it - ids_.begin()) : -1;
  }
  bool usesMap() const { return !map_.empty(); }

 private:
  const std::unordered_map<std::int64_t, int>& map_;
  std::vector<std::int64_t> ids_;
};

// Bounds of the keypoints with v > 0.
Box2d keypointBounds(const CocoSkeleton& k) {
  Box2d box;
  bool any = false;
  for (const Keypoint2d& p : k) {
    if (!(p.confidence > 0)) continue;
    if (!any) box = {p.x, p.y, p.x, p.y};
    box = {std::min(box.x1, p.x), std::min(box.y1, p.y), std::max(box.x2, p.x),
           std::max(box.y2, p.y)};
    any = true;
  }
  return box;
}

double rounded(double v, double scale) {
  return scale > 0 ? std::round(v * scale) / scale : v;
}

CocoCategory readCategory(const Reader& r, const Json& c, const std::string& path) {
  CocoCategory cat;
  cat.id = r.smallInteger(r.member(c, path, "id"), Reader::key(path, "id"));
  if (const Json* v = r.optionalMember(c, path, "name"))
    cat.name = r.string(*v, Reader::key(path, "name"));
  if (const Json* v = r.optionalMember(c, path, "supercategory"))
    cat.supercategory = r.string(*v, Reader::key(path, "supercategory"));
  if (const Json* v = r.optionalMember(c, path, "keypoints")) {
    const std::string p = Reader::key(path, "keypoints");
    r.array(*v, p);
    for (std::size_t i = 0; i < v->size(); ++i)
      cat.keypointNames.push_back(r.string((*v)[i], Reader::index(p, i)));
  }
  if (const Json* v = r.optionalMember(c, path, "skeleton")) {
    const std::string p = Reader::key(path, "skeleton");
    r.array(*v, p);
    const auto joints = static_cast<std::int64_t>(cat.keypointNames.size());
    for (std::size_t i = 0; i < v->size(); ++i) {
      const std::string edgePath = Reader::index(p, i);
      const Json& edge = r.array((*v)[i], edgePath);
      if (edge.size() != 2) r.fail(edgePath, "expected a pair of joint numbers");
      std::array<int, 2> e{};
      for (std::size_t k = 0; k < 2; ++k) {
        const std::int64_t j = r.integer(edge[k], Reader::index(edgePath, k));
        if (j < 1 || j > joints)
          r.fail(Reader::index(edgePath, k),
                 "joint number " + std::to_string(j) + " outside 1.." + std::to_string(joints));
        e[k] = static_cast<int>(j - 1);
      }
      cat.skeleton.push_back(e);
    }
  }
  return cat;
}

}  // namespace

CocoKeypointsFile readCocoKeypoints(const std::filesystem::path& path,
                                    const CocoReadOptions& options) {
  const Reader r(path.string());
  const Json root = r.parse(text::readTextFile(path));
  CocoKeypointsFile out;
  const Json& images = r.array(r.member(root, "", "images"), "images");
  std::vector<std::int64_t> ids;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string p = Reader::index("images", i);
    CocoImage image;
    image.id = r.integer(r.member(images[i], p, "id"), Reader::key(p, "id"));
    if (const Json* v = r.optionalMember(images[i], p, "file_name"))
      image.fileName = r.string(*v, Reader::key(p, "file_name"));
    if (const Json* v = r.optionalMember(images[i], p, "width"))
      image.width = r.smallInteger(*v, Reader::key(p, "width"));
    if (const Json* v = r.optionalMember(images[i], p, "height"))
      image.height = r.smallInteger(*v, Reader::key(p, "height"));
    ids.push_back(image.id);
    out.images.push_back(std::move(image));
  }
  if (const Json* cats = r.optionalMember(root, "", "categories")) {
    r.array(*cats, "categories");
    for (std::size_t i = 0; i < cats->size(); ++i)
      out.categories.push_back(readCategory(r, (*cats)[i], Reader::index("categories", i)));
  }
  const FrameOfImage frames(options, std::move(ids));
  const Json& anns = r.array(r.member(root, "", "annotations"), "annotations");
  out.annotations.reserve(anns.size());
  for (std::size_t i = 0; i < anns.size(); ++i) {
    const std::string p = Reader::index("annotations", i);
    const Json& a = anns[i];
    CocoAnnotation ann;
    ann.id = r.integer(r.member(a, p, "id"), Reader::key(p, "id"));
    ann.imageId = r.integer(r.member(a, p, "image_id"), Reader::key(p, "image_id"));
    ann.categoryId = r.smallInteger(r.member(a, p, "category_id"), Reader::key(p, "category_id"));
    ann.detection.frame = frames.frame(ann.imageId);
    if (ann.detection.frame < 0)
      r.fail(Reader::key(p, "image_id"),
             std::to_string(ann.imageId) +
                 (frames.usesMap() ? " is not in the given frame map" : " is not in images"));
    ann.detection.box = r.bbox(r.member(a, p, "bbox"), Reader::key(p, "bbox"));
    if (const Json* v = r.optionalMember(a, p, "keypoints"))
      ann.detection.hasKeypoints =
          r.keypoints(*v, Reader::key(p, "keypoints"), ann.detection.keypoints);
    if (const Json* v = r.optionalMember(a, p, "iscrowd"))
      ann.isCrowd =
          v->is_boolean() ? v->get<bool>() : r.integer(*v, Reader::key(p, "iscrowd")) != 0;
    if (const Json* v = r.optionalMember(a, p, "area"))
      ann.area = r.number(*v, Reader::key(p, "area"));
    if (const Json* v = r.optionalMember(a, p, "num_keypoints"))
      ann.numKeypoints = r.smallInteger(*v, Reader::key(p, "num_keypoints"));
    out.annotations.push_back(ann);
  }
  return out;
}

std::vector<CocoResult> readCocoResults(const std::filesystem::path& path,
                                        const CocoReadOptions& options) {
  const Reader r(path.string());
  const Json root = r.parse(text::readTextFile(path));
  r.array(root, "");
  std::vector<std::int64_t> ids;
  ids.reserve(root.size());
  for (std::size_t i = 0; i < root.size(); ++i) {
    const std::string p = Reader::index("", i);
    ids.push_back(r.integer(r.member(root[i], p, "image_id"), Reader::key(p, "image_id")));
  }
  const FrameOfImage frames(options, ids);
  std::vector<CocoResult> out(root.size());
  for (std::size_t i = 0; i < root.size(); ++i) {
    const std::string p = Reader::index("", i);
    const Json& e = root[i];
    CocoResult& res = out[i];
    res.imageId = ids[i];
    res.detection.frame = frames.frame(res.imageId);
    if (res.detection.frame < 0)
      r.fail(Reader::key(p, "image_id"),
             std::to_string(res.imageId) + " is not in the given frame map");
    if (const Json* v = r.optionalMember(e, p, "category_id"))
      res.categoryId = r.smallInteger(*v, Reader::key(p, "category_id"));
    res.detection.score = r.number(r.member(e, p, "score"), Reader::key(p, "score"));
    const Json* box = r.optionalMember(e, p, "bbox");
    const Json* kps = r.optionalMember(e, p, "keypoints");
    if (!box && !kps) r.fail(p, "a result needs \"bbox\" or \"keypoints\"");
    if (kps)
      res.detection.hasKeypoints =
          r.keypoints(*kps, Reader::key(p, "keypoints"), res.detection.keypoints);
    res.detection.box =
        box ? r.bbox(*box, Reader::key(p, "bbox")) : keypointBounds(res.detection.keypoints);
  }
  return out;
}

void writeCocoResults(const std::filesystem::path& path, const std::vector<CocoResult>& results,
                      const CocoResultsWriteOptions& options) {
  const double scale = options.decimals >= 0 ? std::pow(10.0, options.decimals) : 0.0;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const CocoResult& res : results) {
    const Detection& d = res.detection;
    nlohmann::ordered_json e;
    e["image_id"] = res.imageId;
    e["category_id"] = res.categoryId;
    if (options.writeBoxes)
      e["bbox"] = {rounded(d.box.x1, scale), rounded(d.box.y1, scale),
                   rounded(d.box.width(), scale), rounded(d.box.height(), scale)};
    if (options.writeKeypoints && d.hasKeypoints) {
      nlohmann::ordered_json k = nlohmann::ordered_json::array();
      for (const Keypoint2d& p : d.keypoints) {
        k.push_back(rounded(p.x, scale));
        k.push_back(rounded(p.y, scale));
        k.push_back(p.confidence);
      }
      e["keypoints"] = std::move(k);
    }
    e["score"] = d.score;
    list.push_back(std::move(e));
  }
  writeFileAtomic(path, list.dump());
}

std::vector<CocoResult> cocoResultsFromDetections(const std::vector<Detection>& detections,
                                                  const std::vector<std::int64_t>& imageIdOfFrame,
                                                  int categoryId) {
  std::vector<CocoResult> out;
  out.reserve(detections.size());
  for (const Detection& d : detections) {
    if (d.frame < 0 || d.frame >= static_cast<int>(imageIdOfFrame.size()))
      throw InvalidArgument("COCO results: frame " + std::to_string(d.frame) +
                            " has no image id (" + std::to_string(imageIdOfFrame.size()) +
                            " frames known)");
    out.push_back(CocoResult{d, imageIdOfFrame[std::size_t(d.frame)], categoryId});
  }
  return out;
}

}  // namespace s4d
