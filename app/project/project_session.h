#pragma once
// The open project of the current sequence: the SQLite store (every edit written through at
// once) and its persistent undo stack, with Qt signals for the GUI. Only the GUI thread
// touches it; workers get copies of what they need.

#include <QObject>
#include <filesystem>
#include <memory>
#include <vector>

namespace s4d {
class ProjectStore;
class UndoStack;
class Command;
}  // namespace s4d

namespace s4d::app {

class ProjectSession : public QObject {
  Q_OBJECT
 public:
  // Opens or creates the project file (refused with FormatError when another studio holds
  // it, or when its schema is newer than this build). Safe to call on a worker thread; move
  // the result to the GUI thread before use.
  static std::unique_ptr<ProjectSession> open(const std::filesystem::path& file);
  ~ProjectSession() override;

  const std::filesystem::path& file() const;
  ProjectStore& store() { return *store_; }
  UndoStack& undoStack() { return *undo_; }

  void push(std::unique_ptr<Command> command);
  bool undo();
  bool redo();

  // Bookmarks: review.bookmark annotations keyed by LiDAR frame index.
  std::vector<int> bookmarkFrames();
  bool hasBookmark(int frame);
  void toggleBookmark(int frame, double masterTime);

 signals:
  // After any change of the data or the undo stack (push, undo, redo).
  void changed();

 private:
  ProjectSession() = default;
  std::unique_ptr<ProjectStore> store_;
  std::unique_ptr<UndoStack> undo_;
};

}  // namespace s4d::app
