// `--headless fits SEQ --project FILE [--accept A:B|all] [--reject A:B|all] [--reopen A:B|all]
// [--json]`: lists the project's stored fits (segment, state, losses, errors against the
// truth, whether the inputs changed since) and decides them without the studio, one undo step
// per decision, as the Fit dock's Accept / Reject do.
#include <filesystem>
#include <limits>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/pipeline/fit_records.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"

namespace s4d::cli {
namespace {
namespace fs = std::filesystem;

const char* kUsage =
    "fits SEQ --project FILE [--accept A:B|all] [--reject A:B|all] [--reopen A:B|all] [--json]\n"
    "  Lists the fits stored in the project (fit --project, the Fit dock): key, frames, state\n"
    "  (pending, accepted, rejected, failed with its reason), loss, G-MPJPE against the truth\n"
    "  when known, and 'stale' when the sync, calibration or human points changed since.\n"
    "  --accept / --reject / --reopen set the state of every fit whose segment lies within\n"
    "  frames A..B (inclusive; 'all' for every fit) as one undoable step; failed fits are\n"
    "  never accepted. eval --project and export --project then use the accepted motion.";

struct FrameRange {
  int first = 0, last = std::numeric_limits<int>::max();
};

FrameRange parseRange(const std::string& option, const std::string& text) {
  if (text == "all") return {};
  const auto colon = text.find(':');
  FrameRange r;
  try {
    if (colon == std::string::npos) throw std::invalid_argument(text);
    std::size_t end = 0;
    r.first = std::stoi(text.substr(0, colon), &end);
    if (end != colon) throw std::invalid_argument(text);
    const std::string b = text.substr(colon + 1);
    r.last = std::stoi(b, &end);
    if (end != b.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw UsageError("--" + option + " must be A:B (frame numbers) or all, got '" + text + "'");
  }
  if (r.first < 0 || r.last < r.first)
    throw UsageError("--" + option + " " + text + ": need 0 <= A <= B");
  return r;
}

nlohmann::json summaryJson(const pipeline::FitSummary& s, const std::string& currentInput) {
  nlohmann::json j = {{"key", s.key},
                      {"first", s.first},
                      {"last", s.last},
                      {"state", s.state},
                      {"method", s.method},
                      {"seconds", s.seconds},
                      {"iterations", s.iterations},
                      {"initial_loss", s.initialLoss},
                      {"final_loss", s.finalLoss},
                      {"stale", !s.fingerprint.empty() && s.fingerprint != currentInput}};
  if (!s.failure.empty()) j["failure"] = s.failure;
  if (s.imuGlobalMpjpe) j["imu_g_mpjpe_mm"] = *s.imuGlobalMpjpe;
  if (s.fitGlobalMpjpe) j["fit_g_mpjpe_mm"] = *s.fitGlobalMpjpe;
  return j;
}

int run(CommandContext& ctx) {
  ArgParser args;
  args.option("project").option("accept").option("reject").option("reopen").flag("json");
  args.parse(ctx.args, 1, 1);
  const fs::path seq = args.positional()[0];
  if (!args.has("project")) throw UsageError("fits needs --project FILE");
  int decisions = 0;
  for (const char* o : {"accept", "reject", "reopen"}) decisions += args.has(o) ? 1 : 0;
  if (decisions > 1) throw UsageError("give one of --accept, --reject, --reopen");

  const fs::path projectFile = args.get("project");
  if (!fs::is_regular_file(projectFile))
    throw FormatError(projectFile.string(), "no such project file (fit --project makes one)");
  ProjectOpenOptions po;
  po.createIfMissing = false;
  ProjectStore store(projectFile, po);

  nlohmann::json report = {{"sequence", seq.string()}, {"project", store.file().string()}};
  if (decisions == 1) {
    const char* option = args.has("accept") ? "accept" : args.has("reject") ? "reject" : "reopen";
    const std::string state = args.has("accept")   ? "accepted"
                              : args.has("reject") ? "rejected"
                                                   : "pending";
    const FrameRange r = parseRange(option, args.get(option));
    pipeline::FitDecision d = pipeline::decideFitsCommand(store, r.first, r.last, state);
    if (d.command) {
      UndoStack undo(store);
      report["decision"] = {{"state", state}, {"text", d.command->text()}};
      undo.push(std::move(d.command));
    }
    report["changed"] = d.keys;
    report["skipped_failed"] = d.skippedFailed;
  }
  const std::string currentInput = pipeline::fitInputFingerprint(seq, &store);
  report["fits"] = nlohmann::json::array();
  for (const auto& s : pipeline::readFitSummaries(store))
    report["fits"].push_back(summaryJson(s, currentInput));

  if (args.has("json")) {
    ctx.out << jsonText(report, 2) << "\n";
    return kExitOk;
  }
  if (report.contains("changed")) {
    ctx.out << (report.contains("decision") ? report["decision"]["text"].get<std::string>()
                                            : std::string("no fit changed"))
            << "\n";
    for (const auto& k : report["skipped_failed"])
      ctx.out << "  not accepted (failed): " << k.get<std::string>() << "\n";
  }
  ctx.out << report["fits"].size() << " fit(s) in " << store.file().string() << "\n";
  for (const auto& f : report["fits"]) {
    ctx.out << "  " << f["key"].get<std::string>() << "  frames " << f["first"] << ".." << f["last"]
            << "  " << f["state"].get<std::string>() << (f["stale"].get<bool>() ? " (stale)" : "")
            << "  loss " << f["initial_loss"] << " -> " << f["final_loss"];
    if (f.contains("fit_g_mpjpe_mm"))
      ctx.out << "  G-MPJPE " << f["imu_g_mpjpe_mm"] << " -> " << f["fit_g_mpjpe_mm"] << " mm";
    if (f.contains("failure")) ctx.out << "  failure: " << f["failure"].get<std::string>();
    ctx.out << "\n";
  }
  return kExitOk;
}

}  // namespace

void registerFitsCommand() {
  registerCommand({"fits", "list the project's stored fits; accept or reject them", kUsage, &run});
}

}  // namespace s4d::cli
