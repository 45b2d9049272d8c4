#include "core/project/project_paths.h"

namespace s4d {

std::filesystem::path projectCacheDir(const std::filesystem::path& projectFile,
                                      const std::filesystem::path& subfolder) {
  std::filesystem::path dir =
      projectFile.parent_path() / (projectFile.stem().string() + ".s4dcache");
  return subfolder.empty() ? dir : dir / subfolder;
}

}  // namespace s4d
