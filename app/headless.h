#pragma once
// `sloper4d-studio --headless COMMAND [options]`: runs a core command without any window
// and without a display (QCoreApplication only).

namespace s4d::app {

// argv[0] is the program; argv[1] is "--headless". Returns the process exit code.
int runHeadless(int argc, char** argv);

}  // namespace s4d::app
