#include "editing_script.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>

#include "core/base/file_util.h"
#include "core/project/annotation_commands.h"
#include "core/project/annotation_kinds.h"
#include "core/project/history_table.h"
#include "core/project/macro_command.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"

namespace s4d::crash_script {
namespace {

namespace kinds = annotation_kinds;
using Json = nlohmann::json;
using Rng = std::mt19937_64;

Rng planRng(std::int64_t n) {
  return Rng(static_cast<std::uint64_t>(n) * 0x9E3779B97F4A7C15ull + 1);
}
Rng contentRng(std::int64_t n) {
  return Rng(static_cast<std::uint64_t>(n) * 0xD1B54A32D192ED03ull + 7);
}
int uniformInt(Rng& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}
// Four decimals keep the JSON short and exactly reproducible.
double uniformReal(Rng& rng, double lo, double hi) {
  return std::round(std::uniform_real_distribution<double>(lo, hi)(rng) * 1e4) / 1e4;
}

void pushAnnotation(std::int64_t n, UndoStack& stack) {
  Rng rng = contentRng(n);
  const int which = uniformInt(rng, 0, 2);
  const int slot = uniformInt(rng, 0, 19);
  const bool erase = uniformInt(rng, 0, 4) == 0;
  std::string kind, key;
  Json value;
  if (which == 0) {
    kind = kinds::kBookmark, key = "b" + std::to_string(slot);
    value = {{"frame", uniformInt(rng, 0, 3000)}, {"label", "step " + std::to_string(n)}};
  } else if (which == 1) {
    kind = kinds::kReviewItem, key = "r" + std::to_string(slot);
    value = {{"frame", uniformInt(rng, 0, 3000)}, {"problem", "foot slides"}, {"state", "open"}};
  } else {
    kind = kinds::kSyncPeak, key = "lidar/" + std::to_string(slot % 5);
    value = {{"time", uniformReal(rng, 0, 300)}, {"source", "manual"}};
  }
  std::optional<std::string> text;
  if (!erase) text = value.dump();
  stack.push(std::make_unique<SetAnnotationCommand>(kind, key, text));
}

void pushTrackEdit(std::int64_t n, UndoStack& stack) {
  Rng rng = contentRng(n);
  const int track = uniformInt(rng, 1, 4);
  const int first = uniformInt(rng, 0, 2000);
  const int frames = uniformInt(rng, 5, 40);
  const bool erase = uniformInt(rng, 0, 5) == 0;
  auto macro = std::make_unique<MacroCommand>("Edit track " + std::to_string(track));
  for (int f = first; f < first + frames; ++f) {
    std::optional<std::string> text;
    if (!erase) {
      const double x = uniformReal(rng, 0, 1800), y = uniformReal(rng, 0, 1000);
      text = Json{{"box", {x, y, x + 80, y + 200}}, {"conf", 1.0}, {"source", "manual"}}.dump();
    }
    macro->add(std::make_unique<SetFrameItemCommand>(kinds::kTrackBox, track, f, text));
  }
  stack.push(std::move(macro));
}

// "Accepting a fit": segment, result, motion and the frames marked unusable, as one step.
void pushAcceptFit(std::int64_t n, UndoStack& stack) {
  Rng rng = contentRng(n);
  const std::string id = "s" + std::to_string(uniformInt(rng, 0, 5));
  const int first = uniformInt(rng, 0, 2500);
  const int count = uniformInt(rng, 30, 120);
  const int last = first + count - 1;
  Json poses = Json::array(), trans = Json::array(), betas = Json::array();
  for (int i = 0; i < count; ++i) {
    Json row = Json::array();
    for (int j = 0; j < 72; ++j) row.push_back(uniformReal(rng, -1, 1));
    poses.push_back(std::move(row));
    trans.push_back({uniformReal(rng, -5, 5), uniformReal(rng, -5, 5), uniformReal(rng, 0, 2)});
  }
  for (int j = 0; j < 10; ++j) betas.push_back(uniformReal(rng, -2, 2));
  auto macro = std::make_unique<MacroCommand>("Accept fit " + id);
  const auto set = [&](const char* kind, const Json& value) {
    macro->add(std::make_unique<SetAnnotationCommand>(kind, id, value.dump()));
  };
  set(kinds::kSegment, {{"first", first}, {"last", last}, {"label", "walk"}});
  set(kinds::kFitMotion, {{"first", first},
                          {"last", last},
                          {"poses", poses},
                          {"trans", trans},
                          {"betas", betas},
                          {"method", "joint"}});
  set(kinds::kFitResult,
      {{"state", "accepted"}, {"metrics", {{"mpjpe", uniformReal(rng, 0.01, 0.1)}}}});
  for (int f = first; f < first + 10; ++f) {
    const Json edit = {{"removed", Json::array()}, {"added", Json::array()}, {"invalid", true}};
    macro->add(std::make_unique<SetFrameItemCommand>(kinds::kHumanPointEdit, 0, f, edit.dump()));
  }
  stack.push(std::move(macro));
}

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string trailer(std::string_view body) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "\n#s4d-export bytes=%zu fnv=%016llx\n", body.size(),
                static_cast<unsigned long long>(fnv1a(body)));
  return buf;
}

// "Exporting": the accepted motions and every box to one file, then the state is clean.
void exportLabels(std::int64_t n, ProjectStore& store, UndoStack& stack,
                  const std::filesystem::path& exportDir) {
  Json body = {{"step", n}, {"motions", Json::object()}, {"boxes", Json::array()}};
  for (const auto& e : store.list(kinds::kFitMotion)) body["motions"][e.key] = Json::parse(e.value);
  for (std::int64_t track : store.tracks(kinds::kTrackBox))
    for (const auto& item : store.trackItems(kinds::kTrackBox, track))
      body["boxes"].push_back({item.track, item.frame, Json::parse(item.value)});
  std::string text = body.dump();
  text += trailer(text);
  writeFileAtomic(exportDir / ("labels_" + std::to_string(n % 3) + ".json"), text);
  stack.setClean();
}

}  // namespace

const char* stepKindName(StepKind kind) {
  switch (kind) {
    case StepKind::Annotation:
      return "annotation";
    case StepKind::FrameItems:
      return "frame-items";
    case StepKind::Undo:
      return "undo";
    case StepKind::Redo:
      return "redo";
    case StepKind::AcceptFit:
      return "accept-fit";
    case StepKind::Export:
      return "export";
  }
  return "?";
}

StepKind planStep(std::int64_t n, const UndoStack& stack) {
  Rng rng = planRng(n);
  const int r = uniformInt(rng, 0, 99);
  if (r < 28) return StepKind::Annotation;
  if (r < 46) return StepKind::FrameItems;
  if (r < 60) return stack.canUndo() ? StepKind::Undo : StepKind::Annotation;
  if (r < 70) return stack.canRedo() ? StepKind::Redo : StepKind::FrameItems;
  if (r < 86) return StepKind::AcceptFit;
  return StepKind::Export;
}

StepKind runStep(std::int64_t n, ProjectStore& store, UndoStack& stack,
                 const std::filesystem::path& exportDir) {
  const StepKind kind = planStep(n, stack);
  switch (kind) {
    case StepKind::Annotation:
      pushAnnotation(n, stack);
      break;
    case StepKind::FrameItems:
      pushTrackEdit(n, stack);
      break;
    case StepKind::Undo:
      stack.undo();
      break;
    case StepKind::Redo:
      stack.redo();
      break;
    case StepKind::AcceptFit:
      pushAcceptFit(n, stack);
      break;
    case StepKind::Export:
      exportLabels(n, store, stack, exportDir);
      break;
  }
  return kind;
}

std::string dumpProject(ProjectStore& store) {
  std::ostringstream out;
  for (const auto& kind : store.kinds())
    for (const auto& e : store.list(kind))
      out << "A " << kind << ' ' << e.key << ' ' << e.value << '\n';
  for (const char* kind : {kinds::kTrackBox, kinds::kHumanPointEdit})
    for (std::int64_t track : store.tracks(kind))
      for (const auto& item : store.trackItems(kind, track))
        out << "F " << kind << ' ' << item.track << ' ' << item.frame << ' ' << item.value << '\n';
  HistoryTable history(store);
  for (const auto& row : history.rows())
    out << "H " << row.seq << ' ' << row.type << ' ' << row.text << ' ' << row.payload << '\n';
  const HistoryState state = history.state();
  out << "S " << state.appliedSeq << ' ' << (state.cleanSeq ? std::to_string(*state.cleanSeq) : "-")
      << '\n';
  return out.str();
}

bool exportFileComplete(const std::filesystem::path& file, std::string* why) {
  const std::string text = readFileText(file);
  const auto mark = text.rfind("\n#s4d-export ");
  if (mark == std::string::npos) {
    if (why) *why = "no trailer";
    return false;
  }
  const std::string_view body(text.data(), mark);
  if (text.substr(mark) != trailer(body)) {
    if (why) *why = "trailer does not match the body";
    return false;
  }
  if (!Json::accept(body)) {
    if (why) *why = "body is not JSON";
    return false;
  }
  return true;
}

}  // namespace s4d::crash_script
