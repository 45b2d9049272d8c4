#pragma once
// Well-known annotation kinds and the JSON shape of their values, so features built on the
// project agree on names. Keys are free text chosen by the feature (documented here).
// Add a kind here when you add a feature; readers must ignore members they do not know.

namespace s4d::annotation_kinds {

// --- annotations table: (kind, key) -> value
// key "<stream>/<index>" (stream = lidar | mocap | rgb): {"time": seconds, "source":
// "auto"|"manual"}
inline constexpr const char* kSyncPeak = "sync.peak";
// key = stream: {"offset": s, "scale": 1.0, "reference": "lidar"}  t_ref = scale*t + offset
// (the sync session, core/sync/sync_session.h, writes keys rgb | mocap and adds "drift",
// "rms", "pairs" and "segments": [{"stream_start": s or null, "offset", "scale"}], the
// piecewise model after a frame drop; the top-level offset/scale are its first segment's)
inline constexpr const char* kClockModel = "sync.clock";
// key "camera": {"fx","fy","cx","cy","width","height","dist": [k1,k2,p1,p2,k3]}
inline constexpr const char* kIntrinsics = "calib.intrinsics";
// key "lidar2cam": {"matrix": 16 numbers, row-major 4x4}
inline constexpr const char* kExtrinsics = "calib.extrinsics";
// key "ground": {"normal": [nx,ny,nz], "d": offset} (n . p + d = 0, world frame)
inline constexpr const char* kGroundPlane = "calib.ground";
// key "R_WI": {"matrix": 9 numbers, row-major 3x3}
inline constexpr const char* kImuToWorld = "calib.imu_world";
// key = id: {"frame": rgb frame, "pixel": [u, v], "point": [x, y, z]}
inline constexpr const char* kCorrespondence = "calib.correspondence";
// key = id: {"first": frame, "last": frame, "label": text}
inline constexpr const char* kSegment = "fit.segment";
// key = segment id: {"state": "pending"|"accepted"|"rejected", "metrics": {...}}
inline constexpr const char* kFitResult = "fit.result";
// key = segment id (same as kFitResult): the fitted motion of that segment, in world
// coordinates on the LiDAR frames first..last (inclusive, indices into frame_num):
// {"first": f, "last": f, "poses": (n x 72), "trans": (n x 3), "betas": (10),
//  "method": "joint"|"icp"}. The sequence's current motion = these where kFitResult is
// "accepted", the IMU motion of the label file elsewhere.
inline constexpr const char* kFitMotion = "fit.motion";
// key "performer": {"track": id} the 2D track (track.box id) that is the performer
inline constexpr const char* kPerformerTrack = "track.performer";
// key = id: {"frame": lidar frame, "label": text}
inline constexpr const char* kBookmark = "review.bookmark";
// key = id: {"frame": f, "problem": text, "state": "open"|"done"}
inline constexpr const char* kReviewItem = "review.item";
// key = "<lidar frame index>": the pose scan-to-map registration proposes for a frame the
// trajectory check flagged (core/mapping): {"frame": f, "frame_id": id, "time": t,
// "pose": [x, y, z, qx, qy, qz, qw] sensor -> world, "given": same for the trajectory's pose,
// "translation_error": m, "rotation_error_deg": deg, "state": "proposed"|"accepted"}; the
// sensor trajectory the studio uses is lidar_trajectory.txt (never rewritten) with the
// accepted poses in place (core/mapping/refined_trajectory.h)
inline constexpr const char* kTrajRefined = "traj.refined";

// --- frame_items table: (kind, track, frame) -> value
// {"box": [x1, y1, x2, y2], "conf": c, "source": "detector"|"manual"|"interpolated",
//  "keypoints": 17 x [x, y, conf] (optional, the detector's COCO skeleton)}; track = the
// 2D track ID, frame = 0-based video frame (one box per track and frame)
inline constexpr const char* kTrackBox = "track.box";
// {"state": "outside"|"occluded"}: the annotator says track `track` is out of the image or
// hidden on that video frame (so a missing box there is right, not a check failure)
inline constexpr const char* kTrackState = "track.state";
// {"keypoints": 17 x [x, y, conf]}
inline constexpr const char* kKeypointEdit = "track.keypoints";
// {"removed": [point indices], "added": [[x, y, z], ...], "invalid": bool} for track 0 =
// the performer (invalid: the annotator marked the frame's human points unusable)
inline constexpr const char* kHumanPointEdit = "human.points";

}  // namespace s4d::annotation_kinds
