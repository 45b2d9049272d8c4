// The project file (.s4dproj, SQLite): open without creating, check, reload the undo
// history and read every annotation. A refused file must be left as it was.
#include <filesystem>

#include "core/base/file_util.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const auto file = s4d::fuzz::inputFile(data, size, "input.s4dproj");
  for (const char* extra : {"-wal", "-shm", ".bak-v1"}) fs::remove(file.string() + extra);
  s4d::ProjectOpenOptions options;
  options.createIfMissing = false;
  bool opened = false;
  s4d::fuzz::refusesOnlyWithFormatError([&] {
    s4d::ProjectStore store(file, options);
    opened = true;
    store.integrityCheck();
    for (const auto& kind : store.kinds()) store.list(kind);
    s4d::UndoStack stack(store);
    if (stack.canUndo()) stack.undo();
  });
  if (!opened && size > 0) {
    // Refused: not one byte changed (a newer schema, a foreign or damaged file).
    const auto after = s4d::readFileBytes(file);
    if (after.size() != size || !std::equal(after.begin(), after.end(), data)) __builtin_trap();
  }
  return 0;
}
