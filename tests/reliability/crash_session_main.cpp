// The child of the SIGKILL test: runs the editing script on a project from step <first>
// until it is killed, writing "begin <n> <kind>" before each step and "ack <n> <kind>"
// once the step has returned (= committed). Lines go straight to fd 1 (no stdio buffer), so
// the parent sees every acknowledgement written before the kill.
//
//   s4d_crash_session <project.s4dproj> <export dir> <first step> [<steps>]
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "core/base/log.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "editing_script.h"

namespace {

void say(const char* what, long long n, const char* kind) {
  char line[128];
  const int len = std::snprintf(line, sizeof(line), "%s %lld %s\n", what, n, kind);
  if (::write(1, line, static_cast<size_t>(len)) != len) std::_Exit(3);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s <project> <export dir> <first step> [<steps>]\n", argv[0]);
    return 2;
  }
  s4d::log::setLevel(s4d::log::Level::Off);
  const long long first = std::atoll(argv[3]);
  const long long steps = argc > 4 ? std::atoll(argv[4]) : -1;
  try {
    s4d::ProjectStore store(argv[1]);
    s4d::UndoStackOptions options;
    options.limit = s4d::crash_script::kUndoLimit;
    s4d::UndoStack stack(store, options);
    say("open", first, "-");
    for (long long n = first; steps < 0 || n < first + steps; ++n) {
      say("begin", n, s4d::crash_script::stepKindName(s4d::crash_script::planStep(n, stack)));
      const auto kind = s4d::crash_script::runStep(n, store, stack, argv[2]);
      say("ack", n, s4d::crash_script::stepKindName(kind));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "s4d_crash_session: %s\n", e.what());
    return 1;
  }
  return 0;
}
