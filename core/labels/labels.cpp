#include "core/labels/labels.h"

#include <cmath>
#include <cstdlib>

#include "core/base/file_util.h"
#include "core/pickle/pickle.h"

namespace s4d::labels {
namespace {

using py::Array;
using py::Dict;
using py::DType;
using py::Value;
using py::View;

class Reader {
 public:
  explicit Reader(Labels& labels) : labels_(labels) {}

  void noteDType(const View& v) {
    if (v.value().isArray()) labels_.arrayDTypes[v.path()] = v.array().dtype;
  }
  template <std::size_t N>
  std::vector<std::array<double, N>> rows(const View& v) {
    noteDType(v);
    const auto flat = v.numbers<double>({-1, static_cast<std::int64_t>(N)});
    std::vector<std::array<double, N>> out(flat.size() / N);
    for (std::size_t i = 0; i < out.size(); ++i)
      std::copy_n(flat.begin() + static_cast<std::ptrdiff_t>(i * N), N, out[i].begin());
    return out;
  }
  std::vector<Eigen::Vector3d> vec3(const View& v) {
    std::vector<Eigen::Vector3d> out;
    for (const auto& r : rows<3>(v)) out.emplace_back(r[0], r[1], r[2]);
    return out;
  }
  std::optional<std::vector<SmplPose>> optionalPoses(const View& person, const char* key) {
    const auto v = person.find(key);
    if (!v || v->isEmpty()) return std::nullopt;
    return rows<72>(*v);
  }
  std::optional<std::vector<Eigen::Vector3d>> optionalVec3(const View& person, const char* key) {
    const auto v = person.find(key);
    if (!v || v->isEmpty()) return std::nullopt;
    return vec3(*v);
  }
  void betas(const View& person, SmplMotion& m) {
    const View b = person.at("beta");
    noteDType(b);
    auto t = b.tensor<double>();
    if (t.values.size() != 10) b.fail("expected 10 betas, got shape " + py::shapeToString(t.shape));
    std::copy(t.values.begin(), t.values.end(), m.betas.begin());
  }
  void motion(const View& person, SmplMotion& m, bool genderRequired) {
    m.poses = rows<72>(person.at("pose"));
    m.trans = vec3(person.at("mocap_trans"));
    if (m.trans.size() != m.poses.size())
      person.at("mocap_trans")
          .fail("has " + std::to_string(m.trans.size()) + " rows, pose has " +
                std::to_string(m.poses.size()));
    betas(person, m);
    if (genderRequired || person.has("gender")) m.gender = person.at("gender").str();
    m.framerate = labels_.framerate;
  }
  Eigen::Matrix4d matrix4(const View& v, std::vector<std::int64_t> shape) {
    const auto flat = v.numbers<double>(shape);
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = flat[static_cast<std::size_t>(r * 4 + c)];
    return m;
  }

  void rgbInfo(const View& v) {
    RgbInfo info;
    info.camera.width = static_cast<int>(v.at("width").toInt());
    info.camera.height = static_cast<int>(v.at("height").toInt());
    info.camera.fps = v.at("fps").toDouble();
    const auto k = v.at("intrinsics").numbers<double>({4});
    noteDType(v.at("intrinsics"));
    info.camera.fx = k[0];
    info.camera.fy = k[1];
    info.camera.cx = k[2];
    info.camera.cy = k[3];
    const auto d = v.at("dist").numbers<double>({5});
    noteDType(v.at("dist"));
    std::copy(d.begin(), d.end(), info.camera.dist.begin());
    const View l2c = v.at("lidar2cam");
    const auto t = l2c.tensor<double>();
    info.lidarToCameraNested = t.shape.size() == 3;
    noteDType(l2c);
    info.lidarToCamera = matrix4(l2c, info.lidarToCameraNested ? std::vector<std::int64_t>{1, 4, 4}
                                                               : std::vector<std::int64_t>{4, 4});
    labels_.rgbInfo = info;
  }

  void rgbFrames(const View& v) {
    RgbFrames f;
    const View names = v.at("file_basename");
    for (std::size_t i = 0; i < names.size(); ++i) f.fileBasename.push_back(names[i].str());
    const View stamps = v.at("lidar_tstamps");
    noteDType(stamps);
    f.lidarTstamps = stamps.numbers<double>({-1});
    const View boxes = v.at("bbox");
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const View b = boxes[i];
      if (b.isEmpty() || b.isNone()) {
        f.bbox.emplace_back();
        continue;
      }
      const auto x = b.numbers<double>({4});
      if (b.value().isArray()) labels_.arrayDTypes[v.path() + ".bbox"] = b.array().dtype;
      f.bbox.push_back(Box2d{x[0], x[1], x[2], x[3]});
    }
    const View skels = v.at("skel_2d");
    for (std::size_t i = 0; i < skels.size(); ++i) {
      const View s = skels[i];
      if (s.isEmpty() || s.isNone()) {
        f.skel2d.emplace_back();
        continue;
      }
      const auto x = s.numbers<double>({kCocoJointCount, 3});
      if (s.value().isArray()) labels_.arrayDTypes[v.path() + ".skel_2d"] = s.array().dtype;
      CocoSkeleton sk;
      for (int j = 0; j < kCocoJointCount; ++j) sk[j] = {x[j * 3], x[j * 3 + 1], x[j * 3 + 2]};
      f.skel2d.push_back(sk);
    }
    const View poses = v.at("cam_pose");
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const View p = poses[i];
      if (p.isEmpty() || p.isNone()) {
        f.camPose.emplace_back();
        continue;
      }
      const Eigen::Matrix4d m = matrix4(p, {4, 4});
      if (p.value().isArray()) labels_.arrayDTypes[v.path() + ".cam_pose"] = p.array().dtype;
      f.camPose.push_back(m);
    }
    labels_.rgbFrames = std::move(f);
  }

  void secondPerson(const View& v) {
    SecondPerson& p = labels_.secondPerson;
    motion(v, p.motion, false);
    p.trans = vec3(v.at("trans"));
    const View clouds = v.at("point_clouds");
    p.pointClouds.resize(clouds.size());
    for (std::size_t i = 0; i < clouds.size(); ++i) {
      const View c = clouds[i];
      if (c.isEmpty()) continue;
      if (c.value().isArray()) labels_.arrayDTypes[v.path() + ".point_clouds"] = c.array().dtype;
      const auto xyz = c.numbers<float>({-1, 3});
      auto& cloud = p.pointClouds[i];
      cloud.resize(xyz.size() / 3);
      for (std::size_t k = 0; k < cloud.size(); ++k)
        cloud[k] = Eigen::Vector3f(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
    }
    noteDType(v.at("point_frame"));
    p.pointFrame = v.at("point_frame").numbers<std::int64_t>({-1});
    if (p.pointFrame.size() != p.pointClouds.size())
      v.at("point_frame")
          .fail("has " + std::to_string(p.pointFrame.size()) + " entries, point_clouds has " +
                std::to_string(p.pointClouds.size()));
    p.optPose = optionalPoses(v, "opt_pose");
    p.optTrans = optionalVec3(v, "opt_trans");
    p.manualPose = optionalPoses(v, "manual_pose");
  }

 private:
  Labels& labels_;
};

// ---- writing ------------------------------------------------------------------------

class Writer {
 public:
  explicit Writer(const Labels& labels) : labels_(labels) {}

  Value array(const std::string& key, std::vector<std::int64_t> shape,
              const std::vector<double>& values) const {
    const auto it = labels_.arrayDTypes.find(key);
    if (it != labels_.arrayDTypes.end() && it->second == DType::Float32) {
      const std::vector<float> f(values.begin(), values.end());
      return Value(Array::fromValues<float>(std::move(shape), f));
    }
    return Value(Array::fromValues<double>(std::move(shape), values));
  }
  // A list of Python numbers, or an array when the file held an array there.
  template <typename T>
  Value sequence(const std::string& key, const std::vector<T>& values) const {
    const auto it = labels_.arrayDTypes.find(key);
    if (it == labels_.arrayDTypes.end()) {
      py::List items(values.begin(), values.end());
      return Value::list(std::move(items));
    }
    const auto n = static_cast<std::int64_t>(values.size());
    if constexpr (std::is_integral_v<T>) {
      return Value(Array::fromValues<std::int64_t>({n}, values));
    } else {
      return array(key, {n}, values);
    }
  }
  template <std::size_t N>
  Value rows(const std::string& key, const std::vector<std::array<double, N>>& r) const {
    std::vector<double> flat;
    flat.reserve(r.size() * N);
    for (const auto& row : r) flat.insert(flat.end(), row.begin(), row.end());
    return array(key, {static_cast<std::int64_t>(r.size()), static_cast<std::int64_t>(N)}, flat);
  }
  Value vec3(const std::string& key, const std::vector<Eigen::Vector3d>& v) const {
    std::vector<double> flat;
    flat.reserve(v.size() * 3);
    for (const auto& p : v) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
    return array(key, {static_cast<std::int64_t>(v.size()), 3}, flat);
  }
  Value matrix4(const std::string& key, const Eigen::Matrix4d& m, bool nested = false) const {
    std::vector<double> flat;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) flat.push_back(m(r, c));
    return array(key, nested ? std::vector<std::int64_t>{1, 4, 4} : std::vector<std::int64_t>{4, 4},
                 flat);
  }
  void motion(Dict& d, const std::string& path, const SmplMotion& m) const {
    d.set("beta", array(path + ".beta", {10}, std::vector<double>(m.betas.begin(), m.betas.end())));
    d.set("gender", Value(m.gender));
    d.set("pose", rows<72>(path + ".pose", m.poses));
    d.set("mocap_trans", vec3(path + ".mocap_trans", m.trans));
  }
  static Dict childDict(const Dict& parent, const char* key) {
    const Value* v = parent.find(key);
    return v && v->isDict() ? v->asDict() : Dict();
  }

  Value build() const {
    Dict root = labels_.original.isDict() ? labels_.original.asDict() : Dict();
    root.set("frame_num", sequence("frame_num", labels_.frameNum));
    root.set("framerate", Value(labels_.framerate));
    root.set("total_frames", Value(labels_.totalFrames));

    const FirstPerson& fp = labels_.firstPerson;
    Dict first = childDict(root, "first_person");
    first.set("lidar_traj", rows<9>("first_person.lidar_traj", fp.lidarTraj));
    motion(first, "first_person", fp.motion);
    setOptionalPoses(first, "first_person", "opt_pose", fp.optPose);
    if (fp.optTrans) first.set("opt_trans", vec3("first_person.opt_trans", *fp.optTrans));
    root.set("first_person", Value(std::move(first)));

    const SecondPerson& sp = labels_.secondPerson;
    Dict second = childDict(root, "second_person");
    motion(second, "second_person", sp.motion);
    second.set("trans", vec3("second_person.trans", sp.trans));
    py::List clouds;
    const auto dt = labels_.arrayDTypes.find("second_person.point_clouds");
    const bool f64 = dt != labels_.arrayDTypes.end() && dt->second == DType::Float64;
    for (const auto& cloud : sp.pointClouds) {
      const auto n = static_cast<std::int64_t>(cloud.size());
      if (f64) {
        std::vector<double> xyz;
        for (const auto& p : cloud) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
        clouds.emplace_back(Array::fromValues<double>({n, 3}, xyz));
      } else {
        std::vector<float> xyz;
        for (const auto& p : cloud) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
        clouds.emplace_back(Array::fromValues<float>({n, 3}, xyz));
      }
    }
    second.set("point_clouds", Value::list(std::move(clouds)));
    second.set("point_frame", sequence("second_person.point_frame", sp.pointFrame));
    setOptionalPoses(second, "second_person", "opt_pose", sp.optPose);
    if (sp.optTrans) second.set("opt_trans", vec3("second_person.opt_trans", *sp.optTrans));
    setOptionalPoses(second, "second_person", "manual_pose", sp.manualPose);
    root.set("second_person", Value(std::move(second)));

    if (labels_.rgbInfo) root.set("RGB_info", Value(rgbInfo(root)));
    if (labels_.rgbFrames) root.set("RGB_frames", Value(rgbFrames(root)));
    return Value(std::move(root));
  }

 private:
  void setOptionalPoses(Dict& d, const std::string& path, const char* key,
                        const std::optional<std::vector<SmplPose>>& poses) const {
    if (poses) d.set(key, rows<72>(path + "." + key, *poses));
  }
  Dict rgbInfo(const Dict& root) const {
    const RgbInfo& info = *labels_.rgbInfo;
    const CameraIntrinsics& k = info.camera;
    Dict d = childDict(root, "RGB_info");
    d.set("width", Value(k.width));
    d.set("height", Value(k.height));
    d.set("fps", Value(k.fps));
    d.set("intrinsics",
          sequence("RGB_info.intrinsics", std::vector<double>{k.fx, k.fy, k.cx, k.cy}));
    d.set("dist", sequence("RGB_info.dist", std::vector<double>(k.dist.begin(), k.dist.end())));
    d.set("lidar2cam", matrix4("RGB_info.lidar2cam", info.lidarToCamera, info.lidarToCameraNested));
    return d;
  }
  Dict rgbFrames(const Dict& root) const {
    const RgbFrames& f = *labels_.rgbFrames;
    const std::size_t n = f.fileBasename.size();
    if (f.lidarTstamps.size() != n || f.bbox.size() != n || f.skel2d.size() != n ||
        f.camPose.size() != n)
      throw InvalidArgument(
          "RGB_frames: file_basename, lidar_tstamps, bbox, skel_2d and cam_pose "
          "must have one entry per frame");
    Dict d = childDict(root, "RGB_frames");
    py::List names, stamps, boxes, skels, poses;
    for (std::size_t i = 0; i < n; ++i) {
      names.emplace_back(f.fileBasename[i]);
      stamps.emplace_back(f.lidarTstamps[i]);
      if (f.bbox[i]) {
        const Box2d& b = *f.bbox[i];
        boxes.push_back(array("RGB_frames.bbox", {4}, {b.x1, b.y1, b.x2, b.y2}));
      } else {
        boxes.push_back(Value::list());
      }
      if (f.skel2d[i]) {
        std::vector<double> flat;
        for (const auto& kp : *f.skel2d[i]) flat.insert(flat.end(), {kp.x, kp.y, kp.confidence});
        skels.push_back(array("RGB_frames.skel_2d", {kCocoJointCount, 3}, flat));
      } else {
        skels.push_back(Value::list());
      }
      poses.push_back(f.camPose[i] ? matrix4("RGB_frames.cam_pose", *f.camPose[i]) : Value::list());
    }
    d.set("file_basename", Value::list(std::move(names)));
    d.set("lidar_tstamps", Value::list(std::move(stamps)));
    d.set("bbox", Value::list(std::move(boxes)));
    d.set("skel_2d", Value::list(std::move(skels)));
    d.set("cam_pose", Value::list(std::move(poses)));
    return d;
  }

  const Labels& labels_;
};

}  // namespace

Labels labelsFromValue(const Value& root, const std::string& file) {
  Labels labels;
  const View v(root, file);
  v.dict();
  Reader reader(labels);
  labels.frameNum = v.at("frame_num").numbers<std::int64_t>({-1});
  labels.framerate = v.at("framerate").toDouble();
  labels.totalFrames = v.at("total_frames").toInt();
  const View first = v.at("first_person");
  labels.firstPerson.lidarTraj = reader.rows<9>(first.at("lidar_traj"));
  reader.motion(first, labels.firstPerson.motion, true);
  labels.firstPerson.optPose = reader.optionalPoses(first, "opt_pose");
  labels.firstPerson.optTrans = reader.optionalVec3(first, "opt_trans");
  reader.secondPerson(v.at("second_person"));
  if (const auto info = v.find("RGB_info")) reader.rgbInfo(*info);
  if (const auto frames = v.find("RGB_frames")) reader.rgbFrames(*frames);
  labels.original = root;
  checkLabels(labels, file);
  return labels;
}

Value labelsToValue(const Labels& labels) {
  return Writer(labels).build();
}

Labels readLabels(const std::filesystem::path& path) {
  return labelsFromValue(py::readPickle(path), path.string());
}

void writeLabels(const std::filesystem::path& path, const Labels& labels) {
  py::writePickle(path, labelsToValue(labels));
}

std::optional<int> videoFrameOfBasename(const std::string& basename, double fps) {
  if (!(fps > 0)) return std::nullopt;
  const char* begin = basename.c_str();
  char* end = nullptr;
  const double t = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(t) || t < 0) return std::nullopt;
  const double frame = std::round(t * fps);
  if (frame > 1e9) return std::nullopt;
  return static_cast<int>(frame);
}

}  // namespace s4d::labels
