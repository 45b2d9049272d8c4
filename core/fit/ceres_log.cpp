#include "core/fit/ceres_log.h"

#include <mutex>
#include <string>
#include <string_view>

#include <glog/logging.h>

#include "core/base/log.h"

namespace s4d::fit {
namespace {

constexpr std::size_t kSummaryChars = 240;

class StudioLogSink final : public google::LogSink {
 public:
  void send(google::LogSeverity severity, const char* /*fullFilename*/, const char* baseFilename,
            int line, const google::LogMessageTime& /*time*/, const char* message,
            std::size_t length) override {
    const std::string_view text(message, length);
    const std::string where =
        std::string("ceres (") + baseFilename + ":" + std::to_string(line) + "): ";
    if (severity < google::GLOG_WARNING) {
      log::debug(where, text);
      return;
    }
    // The first line that says something (glog messages may start with a blank line).
    std::string_view rest = text;
    while (!rest.empty() && (rest.front() == '\n' || rest.front() == ' ')) rest.remove_prefix(1);
    std::string_view head = rest.substr(0, rest.find('\n'));
    if (head.size() > kSummaryChars) head = head.substr(0, kSummaryChars);
    const bool cut = head.size() < rest.size();
    if (severity >= google::GLOG_ERROR)
      log::error(where, head, cut ? " [...]" : "");
    else
      log::warning(where, head, cut ? " [...]" : "");
    if (cut) log::debug(where, text);
  }
};

}  // namespace

void routeCeresLogToStudioLog() {
  static std::once_flag once;
  std::call_once(once, [] {
    static StudioLogSink sink;
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("sloper4d-studio");
    // No log files, nothing on stderr below FATAL (a FATAL aborts, and its reason should be seen).
    for (const google::LogSeverity s :
         {google::GLOG_INFO, google::GLOG_WARNING, google::GLOG_ERROR, google::GLOG_FATAL})
      google::SetLogDestination(s, "");
    google::SetStderrLogging(google::GLOG_FATAL);
    FLAGS_logtostderr = false;
    google::AddLogSink(&sink);
  });
}

}  // namespace s4d::fit
