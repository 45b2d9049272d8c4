#include "app/project/project_snapshot.h"

#include <system_error>

#include "core/base/error.h"
#include "core/project/project_store.h"
#include "core/project/sqlite_db.h"

namespace s4d::app {

std::filesystem::path snapshotProject(ProjectStore& store, const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::remove(file, ec);  // VACUUM INTO refuses an existing file
  try {
    store.database().prepare("VACUUM INTO ?1").bind(1, file.string()).run();
  } catch (const std::exception& e) {
    throw FormatError(store.file().string(),
                      std::string("cannot snapshot the project: ") + e.what());
  }
  return file;
}

}  // namespace s4d::app
