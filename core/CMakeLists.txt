# The Qt-free, VTK-free core: one static library per folder (see cmake/S4DModules.cmake).
# Order follows the dependency rule: a module depends only on modules above it.
configure_file(${CMAKE_SOURCE_DIR}/core/base/version.h.in ${CMAKE_BINARY_DIR}/generated/core/base/version.h)

s4d_core_module(base DEPENDS Threads::Threads nlohmann_json::nlohmann_json)
s4d_core_module(model DEPENDS s4d_base Eigen3::Eigen)
s4d_core_module(pickle DEPENDS s4d_base)                      # Python pickle subset
s4d_core_module(npz DEPENDS s4d_base ZLIB::ZLIB)              # numpy .npy/.npz
s4d_core_module(pointcloud DEPENDS s4d_model)                 # PCD, PLY, frame folders, LOD
s4d_core_module(formats DEPENDS s4d_model nlohmann_json::nlohmann_json)  # trajectories, BVH, COCO, MOT
s4d_core_module(labels DEPENDS s4d_pickle s4d_model nlohmann_json::nlohmann_json)  # SLOPER4D labels, dataset_params
s4d_core_module(video DEPENDS s4d_model PkgConfig::FFMPEG)    # FFmpeg decode/seek/encode
s4d_core_module(body DEPENDS s4d_npz s4d_model)               # SMPL model, LBS, procedural body
s4d_core_module(project DEPENDS s4d_base SQLite::SQLite3 nlohmann_json::nlohmann_json)  # SQLite project store, commands, undo
s4d_core_module(sequence DEPENDS s4d_pointcloud s4d_formats s4d_labels s4d_video s4d_body s4d_npz nlohmann_json::nlohmann_json)
s4d_core_module(points DEPENDS s4d_model s4d_pointcloud s4d_labels nlohmann_json::nlohmann_json pcl_common pcl_kdtree pcl_search pcl_filters
                pcl_sample_consensus pcl_segmentation)        # PCL-backed point algorithms
s4d_core_module(synth DEPENDS s4d_body s4d_pointcloud s4d_video s4d_labels s4d_formats s4d_npz
                opencv_core opencv_imgproc)                   # synthetic capture generator
s4d_core_module(mocap DEPENDS s4d_body s4d_formats s4d_npz)  # BVH skeleton motion to SMPL
s4d_core_module(sync DEPENDS s4d_model s4d_body s4d_mocap s4d_labels s4d_formats s4d_project s4d_sequence nlohmann_json::nlohmann_json)  # jump peaks, clock models
s4d_core_module(calib DEPENDS s4d_model s4d_points s4d_project opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d
                opencv_videoio nlohmann_json::nlohmann_json)  # intrinsics, PnP, ground plane, R_WI
s4d_core_module(track DEPENDS s4d_model s4d_formats s4d_project)  # 2D tracker, track edits (undoable)
s4d_core_module(eval DEPENDS s4d_model s4d_body s4d_formats s4d_pickle s4d_track)  # MPJPE, APE/RPE, MOT metrics
s4d_core_module(overlay DEPENDS s4d_model s4d_body s4d_labels s4d_formats s4d_track)  # 2D overlays of a video frame
s4d_core_module(detect DEPENDS s4d_model s4d_video s4d_track s4d_formats opencv_core opencv_imgproc opencv_objdetect)  # people detection in video
s4d_core_module(mapping DEPENDS s4d_model s4d_pointcloud s4d_points s4d_formats s4d_sequence s4d_project pcl_common pcl_kdtree pcl_search
                pcl_filters pcl_registration)             # scene map, free-space carving, mesh, registration
s4d_core_module(fit DEPENDS s4d_body s4d_model s4d_points s4d_eval s4d_sequence s4d_labels Ceres::ceres nlohmann_json::nlohmann_json yaml-cpp)  # joint fitting
# The steps the studio and the headless commands share, written once (Qt-free): clocks,
# calibration, current motion, overlays' inputs, capture steps, fit records.
s4d_core_module(pipeline DEPENDS s4d_sequence s4d_labels s4d_project s4d_sync s4d_calib s4d_track s4d_eval s4d_mocap
                s4d_detect s4d_mapping s4d_points s4d_fit s4d_overlay s4d_body s4d_npz)
s4d_core_module(export DEPENDS s4d_pipeline s4d_sequence s4d_labels s4d_project s4d_eval s4d_track s4d_video s4d_formats
                opencv_core opencv_imgproc nlohmann_json::nlohmann_json)  # export of labels, tracks, video, report
s4d_core_module(commands DEPENDS s4d_pipeline s4d_sequence s4d_synth s4d_project s4d_sync s4d_calib s4d_track s4d_eval
                s4d_mocap s4d_detect s4d_mapping s4d_fit s4d_export)  # headless commands (no Qt)

add_library(sloper4d_core INTERFACE)
target_link_libraries(sloper4d_core INTERFACE s4d_commands s4d_pipeline s4d_points s4d_overlay)
