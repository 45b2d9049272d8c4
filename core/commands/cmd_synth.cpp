// `synth`: writes a synthetic SLOPER4D capture with its ground truth (core/synth).

#include <cstdio>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/synth/generator.h"

namespace s4d::cli {
namespace {

// "WxH" -> width, height.
void parseSize(const std::string& text, int& w, int& h) {
  const auto x = text.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t a = 0, b = 0;
    w = std::stoi(text.substr(0, x), &a);
    h = std::stoi(text.substr(x + 1), &b);
    if (a != x || b != text.size() - x - 1) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw UsageError("--video expects WIDTHxHEIGHT (e.g. 1920x1080), got '" + text + "'");
  }
}

int runSynth(CommandContext& ctx) {
  ArgParser args;
  args.option("out").option("seconds").option("seed").option("model");
  args.option("lidar-beams").option("lidar-columns").option("video").option("fps");
  args.option("threads").flag("json");
  args.parse(ctx.args, 0, 0);
  synth::SynthOptions o;
  const std::string out = args.require("out");
  o.seconds = args.getDouble("seconds", o.seconds);
  o.seed = static_cast<std::uint64_t>(args.getInt("seed", static_cast<long long>(o.seed)));
  o.modelNpz = args.get("model");
  o.lidarBeams = static_cast<int>(args.getInt("lidar-beams", o.lidarBeams));
  o.lidarColumns = static_cast<int>(args.getInt("lidar-columns", o.lidarColumns));
  if (args.has("video")) parseSize(args.get("video"), o.videoWidth, o.videoHeight);
  o.fps = args.getDouble("fps", o.fps);
  o.threads = static_cast<int>(args.getInt("threads", o.threads));
  try {
    o.check();
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
  const synth::SynthSummary s = synth::generateCapture(o, out, ctx.job);
  if (args.has("json")) {
    nlohmann::json j = {{"sequence_dir", s.sequenceDir.string()},
                        {"lidar_frames", s.lidarFrames},
                        {"video_frames", s.videoFrames},
                        {"imu_frames", s.imuFrames},
                        {"lidar_points", s.lidarPoints},
                        {"human_points", s.humanPoints},
                        {"detections", s.detections},
                        {"bytes_on_disk", s.bytesOnDisk},
                        {"lidar_start_time", s.lidarStartTime},
                        {"video_encoder", s.videoEncoder}};
    ctx.out << jsonText(j, 2) << "\n";
  } else {
    ctx.out << "wrote " << s.sequenceDir.string() << ": " << s.lidarFrames << " LiDAR frames ("
            << s.lidarPoints << " points, " << s.humanPoints << " on the performer), "
            << s.videoFrames << " video frames (" << s.videoEncoder << "), " << s.imuFrames
            << " IMU samples, " << s.detections << " detections, " << s.bytesOnDisk << " bytes\n";
  }
  return kExitOk;
}

}  // namespace

void registerSynthCommand() {
  registerCommand({"synth", "write a synthetic SLOPER4D capture with known ground truth",
                   "synth --out DIR [--seconds S] [--seed N] [--model NPZ] [--lidar-beams B] "
                   "[--lidar-columns C] [--video WxH] [--fps F] [--threads T] [--json]",
                   &runSynth});
}

}  // namespace s4d::cli
