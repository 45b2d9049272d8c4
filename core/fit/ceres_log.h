#pragma once
// Ceres reports through glog, which writes to stderr on its own (a failed evaluation dumps
// every residual block's Jacobian: hundreds of kilobytes). routeCeresLogToStudioLog() sends
// glog's messages to s4d::log instead, and only there: a warning's first line at warning
// level, its whole text at debug level. Idempotent and thread-safe; every solver entry point
// calls it before its first Solve.

namespace s4d::fit {

void routeCeresLogToStudioLog();

}  // namespace s4d::fit
