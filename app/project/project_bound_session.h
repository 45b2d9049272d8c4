#pragma once
// A Qt-free editing session (sync::SyncSession, calib::CalibrationSession) bound to the
// window's open project: made when a sequence opens, its owner told on every project change,
// and dropped as soon as the window holds another project, so no edit reaches a stale store.

#include <QObject>
#include <memory>
#include <utility>

#include "app/project/project_session.h"
#include "core/project/command.h"

namespace s4d::app {

template <class Session>
class ProjectBoundSession {
 public:
  ProjectBoundSession() = default;
  ProjectBoundSession(const ProjectBoundSession&) = delete;
  ProjectBoundSession& operator=(const ProjectBoundSession&) = delete;
  ~ProjectBoundSession() { reset(); }

  // Binds a new session to `project` (none when it is null); `onChanged` runs on `receiver`
  // after every change of the project. Returns whether a session exists now.
  template <class Receiver, class Slot>
  bool bind(ProjectSession* project, Receiver* receiver, Slot onChanged) {
    reset();
    if (!project) return false;
    session_ = std::make_unique<Session>(
        project->store(), [project](std::unique_ptr<Command> c) { project->push(std::move(c)); });
    project_ = project;
    connection_ = QObject::connect(project, &ProjectSession::changed, receiver, onChanged);
    return true;
  }
  void reset() {
    QObject::disconnect(connection_);
    session_.reset();
    project_ = nullptr;
  }
  // Drops the session when `current` (the window's project now) is not the one it was made for.
  bool belongsTo(const ProjectSession* current) {
    if (session_ && project_ != current) reset();
    return session_ != nullptr;
  }
  // The project the session was made for (identity only: compare, never dereference later).
  const void* project() const { return project_; }

  Session* get() const { return session_.get(); }
  Session* operator->() const { return session_.get(); }
  explicit operator bool() const { return session_ != nullptr; }

 private:
  std::unique_ptr<Session> session_;
  const ProjectSession* project_ = nullptr;
  QMetaObject::Connection connection_;
};

}  // namespace s4d::app
