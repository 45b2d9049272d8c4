#include "widgets/common/background_priority.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace s4d::ui {

void lowerThisThreadToBackground() {
#ifdef __linux__
  // On Linux PRIO_PROCESS with a thread id reads and sets that one thread's nice; the main
  // thread's id is the process id.
  errno = 0;
  const int mainNice = getpriority(PRIO_PROCESS, static_cast<id_t>(getpid()));
  if (errno != 0) return;
  const auto self = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int current = getpriority(PRIO_PROCESS, self);
  if (errno != 0) return;
  const char* env = std::getenv("S4D_BACKGROUND_NICE");
  const int offset = env ? std::atoi(env) : kBackgroundNiceOffset;
  const int target = std::min(19, mainNice + offset);
  if (current < target) setpriority(PRIO_PROCESS, self, target);  // best effort
#endif
}

}  // namespace s4d::ui
