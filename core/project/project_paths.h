#pragma once
// Where derived data of a project lives: beside the project file, so caches travel with
// the project and are shared by every user of it (the raw inputs are never written).

#include <filesystem>

namespace s4d {

// `<dir>/<stem>.s4dcache/` for the project file `<dir>/<stem>.s4dproj`; `subfolder` (for
// example "lod") is appended when given. Nothing is created.
std::filesystem::path projectCacheDir(const std::filesystem::path& projectFile,
                                      const std::filesystem::path& subfolder = {});

}  // namespace s4d
