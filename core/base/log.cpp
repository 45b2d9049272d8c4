#include "core/base/log.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>

#include "core/base/error.h"

namespace s4d::log {
namespace {

std::atomic<Level> g_level{Level::Info};
std::mutex g_mutex;
std::ofstream g_file;
Sink g_sink = nullptr;
void* g_sinkUser = nullptr;

const char* name(Level level) {
  switch (level) {
    case Level::Debug: return "debug";
    case Level::Info: return "info";
    case Level::Warning: return "warning";
    case Level::Error: return "error";
    default: return "off";
  }
}

std::string timestamp() {
  using namespace std::chrono;
  const auto now = system_clock::now();
  const std::time_t t = system_clock::to_time_t(now);
  const auto ms = duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%H:%M:%S", &tm);
  char out[40];
  std::snprintf(out, sizeof out, "%s.%03d", buf, static_cast<int>(ms));
  return out;
}

}  // namespace

void setLevel(Level level) { g_level = level; }
Level level() { return g_level; }

Level parseLevel(std::string_view n) {
  if (n == "debug") return Level::Debug;
  if (n == "info") return Level::Info;
  if (n == "warning" || n == "warn") return Level::Warning;
  if (n == "error") return Level::Error;
  if (n == "off") return Level::Off;
  throw InvalidArgument("unknown log level '" + std::string(n) +
                        "' (use debug, info, warning, error or off)");
}

bool openFile(const std::string& path) {
  std::lock_guard lock(g_mutex);
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  g_file.close();
  g_file.open(path, std::ios::app);
  return g_file.is_open();
}

void closeFile() {
  std::lock_guard lock(g_mutex);
  g_file.close();
}

void setSink(Sink sink, void* user) {
  std::lock_guard lock(g_mutex);
  g_sink = sink;
  g_sinkUser = user;
}

void write(Level level, const std::string& message) {
  if (level < g_level.load()) return;
  const std::string line = timestamp() + " [" + name(level) + "] " + message;
  std::lock_guard lock(g_mutex);
  std::cerr << line << '\n';
  if (g_file.is_open()) g_file << line << std::endl;
  if (g_sink) g_sink(level, message, g_sinkUser);
}

}  // namespace s4d::log
