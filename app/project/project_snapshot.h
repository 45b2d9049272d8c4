#pragma once
// A consistent copy of the open project for a worker: the studio holds the project's lock, so
// a worker (export, evaluation) cannot open the same file; it reads a snapshot written with
// SQLite's VACUUM INTO (a few ms for a typical project). Qt-free.

#include <filesystem>

namespace s4d {
class ProjectStore;
}

namespace s4d::app {

// Writes the snapshot to `file` (replaced when it exists) and returns it. Throws FormatError
// naming the project when SQLite refuses.
std::filesystem::path snapshotProject(ProjectStore& store, const std::filesystem::path& file);

}  // namespace s4d::app
