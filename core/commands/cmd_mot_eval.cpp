// `--headless mot-eval GT.txt TEST.txt [--iou 0.5] [--json]`: CLEAR MOT and identity metrics of
// a tracker's MOTChallenge file against ground truth, as py-motmetrics computes them.
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/eval/mot_metrics.h"

namespace s4d::cli {
namespace {

int runMotEval(CommandContext& ctx) {
  ArgParser args;
  args.flag("json").option("iou");
  args.parse(ctx.args, 2, 2);
  eval::MotEvalOptions options;
  options.iouThreshold = args.getDouble("iou", options.iouThreshold);
  try {
    options.check();
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
  const eval::MotMetrics m =
      eval::evaluateMotFiles(args.positional()[0], args.positional()[1], options);
  if (args.has("json")) {
    // NaN (undefined rates) becomes null.
    auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    nlohmann::json j = {{"frames", m.frames},
                        {"num_objects", m.numObjects},
                        {"num_predictions", m.numPredictions},
                        {"num_unique_objects", m.numUniqueObjects},
                        {"mota", num(m.mota)},
                        {"motp", num(m.motp)},
                        {"idf1", num(m.idf1)},
                        {"idp", num(m.idp)},
                        {"idr", num(m.idr)},
                        {"recall", num(m.recall)},
                        {"precision", num(m.precision)},
                        {"num_matches", m.matches},
                        {"num_switches", m.switches},
                        {"num_false_positives", m.falsePositives},
                        {"num_misses", m.misses},
                        {"num_fragmentations", m.fragmentations},
                        {"mostly_tracked", m.mostlyTracked},
                        {"partially_tracked", m.partiallyTracked},
                        {"mostly_lost", m.mostlyLost},
                        {"idtp", m.idtp},
                        {"idfp", m.idfp},
                        {"idfn", m.idfn},
                        {"iou_threshold", options.iouThreshold}};
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << "IDF1 " << m.idf1 << "  IDP " << m.idp << "  IDR " << m.idr << "  Rcll " << m.recall
          << "  Prcn " << m.precision << "\n"
          << "GT " << m.numUniqueObjects << "  MT " << m.mostlyTracked << "  PT "
          << m.partiallyTracked << "  ML " << m.mostlyLost << "  FP " << m.falsePositives << "  FN "
          << m.misses << "  IDs " << m.switches << "  FM " << m.fragmentations << "\n"
          << "MOTA " << m.mota << "  MOTP " << m.motp << "  (" << m.frames
          << " frames, IoU >= " << options.iouThreshold << ")\n";
  return kExitOk;
}

}  // namespace

void registerMotEvalCommand() {
  registerCommand({"mot-eval",
                   "MOT metrics (MOTA, MOTP, IDF1, ...) of a tracker file vs ground truth",
                   "mot-eval GT.txt TEST.txt [--iou 0.5] [--json]\n"
                   "  MOTChallenge text files; boxes pair when IoU >= --iou. MOTP is the mean\n"
                   "  1 - IoU of the matched pairs (py-motmetrics' convention).",
                   &runMotEval});
}

}  // namespace s4d::cli
