// checkLabels: the one validation of a sequence's labels (labels.h).
#include <cmath>
#include <set>
#include <string>

#include "core/base/error.h"
#include "core/labels/labels.h"

namespace s4d::labels {
namespace {

class Checker {
 public:
  Checker(const Labels& l, const std::string& file) : l_(l), file_(file) {}

  void run() {
    const auto& f = l_.frameNum;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f[i] < 0)
        fail("frame_num", "entry " + std::to_string(i) + " is " + std::to_string(f[i]) +
                              ", a negative frame index");
      if (i > 0 && f[i] <= f[i - 1])
        fail("frame_num", "not increasing at entry " + std::to_string(i) + " (" +
                              std::to_string(f[i - 1]) + " then " + std::to_string(f[i]) + ")");
    }
    // The scanning person's body is data the studio does not use: its rows are counted, not
    // checked; its trajectory places the camera and the frames in time.
    const auto& fp = l_.firstPerson;
    rows("first_person.lidar_traj", fp.lidarTraj);
    rows("first_person.pose", fp.motion.poses, false);
    rows("first_person.mocap_trans", fp.motion.trans, false);
    optionalRows("first_person.opt_pose", fp.optPose, false);
    optionalRows("first_person.opt_trans", fp.optTrans, false);
    const auto& sp = l_.secondPerson;
    rows("second_person.pose", sp.motion.poses);
    rows("second_person.mocap_trans", sp.motion.trans);
    rows("second_person.trans", sp.trans);
    optionalRows("second_person.opt_pose", sp.optPose);
    optionalRows("second_person.opt_trans", sp.optTrans);
    optionalRows("second_person.manual_pose", sp.manualPose);
    const std::set<std::int64_t> ids(f.begin(), f.end());
    for (std::size_t i = 0; i < sp.pointFrame.size(); ++i)
      if (!ids.count(sp.pointFrame[i]))
        fail("second_person.point_frame", "entry " + std::to_string(i) + " (" +
                                              std::to_string(sp.pointFrame[i]) +
                                              ") is not in frame_num");
  }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw FormatError(file_, key + ": " + problem);
  }

  // A per-frame array: empty (not given) or one finite row per frame_num entry.
  template <class Rows>
  void rows(const std::string& key, const Rows& r, bool finite = true) const {
    if (r.empty()) return;
    if (r.size() != l_.frameNum.size())
      fail(key, std::to_string(r.size()) + " rows for the " + std::to_string(l_.frameNum.size()) +
                    " entries of frame_num");
    if (!finite) return;
    for (std::size_t i = 0; i < r.size(); ++i)
      for (const double x : values(r[i]))
        if (!std::isfinite(x)) fail(key, "row " + std::to_string(i) + " is NaN or infinite");
  }
  template <class Rows>
  void optionalRows(const std::string& key, const std::optional<Rows>& r,
                    bool finite = true) const {
    if (r) rows(key, *r, finite);
  }
  template <class Row>
  static std::vector<double> values(const Row& row) {
    return std::vector<double>(row.data(), row.data() + row.size());
  }

  const Labels& l_;
  const std::string& file_;
};

}  // namespace

void checkLabels(const Labels& labels, const std::string& file) {
  Checker(labels, file).run();
}

}  // namespace s4d::labels
