#include "app/project/project_session.h"

#include <algorithm>
#include <string>

#include "core/project/annotation_commands.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"

namespace s4d::app {

std::unique_ptr<ProjectSession> ProjectSession::open(const std::filesystem::path& file) {
  std::unique_ptr<ProjectSession> s(new ProjectSession());
  s->store_ = std::make_unique<ProjectStore>(file);
  s->undo_ = std::make_unique<UndoStack>(*s->store_);
  return s;
}

ProjectSession::~ProjectSession() {
  undo_.reset();  // before the store it writes to
  store_.reset();
}

const std::filesystem::path& ProjectSession::file() const { return store_->file(); }

void ProjectSession::push(std::unique_ptr<Command> command) {
  undo_->push(std::move(command));  // applied and written through in one transaction
  emit changed();
}

bool ProjectSession::undo() {
  const bool done = undo_->undo();
  if (done) emit changed();
  return done;
}

bool ProjectSession::redo() {
  const bool done = undo_->redo();
  if (done) emit changed();
  return done;
}

std::vector<int> ProjectSession::bookmarkFrames() {
  std::vector<int> frames;
  for (const auto& e : store_->list(annotation_kinds::kBookmark)) {
    try {
      frames.push_back(std::stoi(e.key));
    } catch (const std::exception&) {
      // A key written by another tool: not a frame bookmark.
    }
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

bool ProjectSession::hasBookmark(int frame) {
  return store_->get(annotation_kinds::kBookmark, std::to_string(frame)).has_value();
}

void ProjectSession::toggleBookmark(int frame, double masterTime) {
  const std::string key = std::to_string(frame);
  if (hasBookmark(frame)) {
    push(std::make_unique<SetAnnotationCommand>(annotation_kinds::kBookmark, key, std::nullopt,
                                                "Remove bookmark at frame " + key));
  } else {
    char value[96];
    std::snprintf(value, sizeof value, "{\"frame\": %d, \"time\": %.6f, \"note\": \"\"}", frame, masterTime);
    push(std::make_unique<SetAnnotationCommand>(annotation_kinds::kBookmark, key, std::string(value),
                                                "Bookmark frame " + key));
  }
}

}  // namespace s4d::app
