#pragma once
// Runs a plugin's importer or exporter on a sequence folder and writes the result where
// the studio reads it. Shared by the headless commands and the GUI (call off the GUI
// thread). A PluginError from the plugin becomes a FormatError naming the input.

#include <QString>
#include <vector>

#include "core/model/detection.h"
#include "plugins/include/sloper4d/studio_plugin.h"

namespace s4d::app {

// Conversions between the plugin interface's plain values and the core's types.
Detection toCoreDetection(const plugin::PersonDetection& d);
plugin::PersonDetection toPluginDetection(const Detection& d);

// The SequenceData an exporter reads: the labels' performer motion and the detections
// file, each loaded when first asked for.
std::unique_ptr<plugin::SequenceData> openSequenceData(const QString& sequenceFolder);

struct ImportOptions {
  // Detections: "" = the sequence's COCO detections file (<seq>/<seq>_detections_coco.json
  // unless it has another). Motion: "" = <seq>/imported/<importer>_motion.npz.
  QString outFile;
  bool overwrite = false;  // else an existing output is refused (InvalidArgument)
};

struct RunResult {
  QString outPath;
  QString summary;  // one line
};

// Writes COCO results (image_id = 0-based frame, keypoints when present).
RunResult runDetectionImport(plugin::DetectionImporter& importer, const QString& input,
                             const QString& sequenceFolder, const ImportOptions& options = {});
// Writes an npz with poses (N,72), trans (N,3), betas (10,) and mocap_framerate ().
RunResult runMotionImport(plugin::MotionImporter& importer, const QString& input,
                          const QString& sequenceFolder, const ImportOptions& options = {});
// Creates outFolder and runs the exporter into it.
RunResult runExport(plugin::Exporter& exporter, const QString& sequenceFolder,
                    const QString& outFolder);

}  // namespace s4d::app
