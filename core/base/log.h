#pragma once
// Leveled, thread-safe logging to stderr and, once opened, a log file.
// Usage: s4d::log::info("opened ", path, " with ", n, " frames");

#include <sstream>
#include <string>
#include <string_view>

namespace s4d::log {

enum class Level { Debug = 0, Info = 1, Warning = 2, Error = 3, Off = 4 };

void setLevel(Level level);
Level level();
// Parses "debug", "info", "warning", "error", "off"; throws InvalidArgument otherwise.
Level parseLevel(std::string_view name);
// Also append to this file (created with parents). Returns false if it cannot be opened.
bool openFile(const std::string& path);
void closeFile();
// Copies of each message also go to this callback (the GUI's log panel); may be empty.
using Sink = void (*)(Level, const std::string&, void* user);
void setSink(Sink sink, void* user);

void write(Level level, const std::string& message);

template <typename... Args>
std::string concat(const Args&... args) {
  std::ostringstream s;
  (s << ... << args);
  return s.str();
}
template <typename... Args>
void debug(const Args&... a) {
  if (level() <= Level::Debug) write(Level::Debug, concat(a...));
}
template <typename... Args>
void info(const Args&... a) {
  if (level() <= Level::Info) write(Level::Info, concat(a...));
}
template <typename... Args>
void warning(const Args&... a) {
  if (level() <= Level::Warning) write(Level::Warning, concat(a...));
}
template <typename... Args>
void error(const Args&... a) {
  if (level() <= Level::Error) write(Level::Error, concat(a...));
}

}  // namespace s4d::log
