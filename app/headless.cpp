#include "app/headless.h"

#include <QCoreApplication>
#include <csignal>
#include <iostream>
#include <string>
#include <vector>

#include "app/plugins/plugin_commands.h"
#include "core/base/log.h"
#include "core/base/version.h"
#include "core/commands/command.h"

namespace s4d::app {
namespace {

// Progress to stderr as a single updating line when stderr is a terminal, and SIGINT/SIGTERM
// cancel the running command cleanly (it stops at its next cancellation check).
class ConsoleJob final : public JobContext {
 public:
  void reportProgress(double fraction, std::string_view stage) override {
    if (!isatty(2)) return;
    std::cerr << "\r" << static_cast<int>(fraction * 100) << "% " << stage << "\033[K" << std::flush;
    dirty_ = true;
  }
  bool isCancelled() const override { return cancelRequested != 0; }
  ~ConsoleJob() override {
    if (dirty_) std::cerr << "\r\033[K" << std::flush;
  }
  static volatile std::sig_atomic_t cancelRequested;

 private:
  bool dirty_ = false;
};
volatile std::sig_atomic_t ConsoleJob::cancelRequested = 0;

void printHelp(std::ostream& out) {
  out << "usage: sloper4d-studio --headless COMMAND [options]\n"
         "       sloper4d-studio --headless help [COMMAND]\n\ncommands:\n";
  for (const auto& c : cli::commands()) {
    std::string name = c.name;
    name.resize(std::max<std::size_t>(name.size(), 18), ' ');
    out << "  " << name << " " << c.summary << "\n";
  }
  out << "\nexit codes: 0 success, 1 internal error, 2 usage error, 3 bad input, 4 cancelled\n";
}

}  // namespace

int runHeadless(int argc, char** argv) {
  QCoreApplication app(argc, argv);  // no GUI, no display needed
  QCoreApplication::setApplicationName("sloper4d-studio");
  QCoreApplication::setApplicationVersion(S4D_VERSION_STRING);
  cli::registerBuiltinCommands();
  registerPluginCommands();  // plugin importers and exporters work headless too
  log::setLevel(log::Level::Warning);
  std::vector<std::string> args(argv + 2, argv + argc);
  // Options before the command that apply to every command.
  while (!args.empty() && args.front().rfind("--log-level", 0) == 0) {
    std::string value;
    if (args.front().find('=') != std::string::npos) {
      value = args.front().substr(args.front().find('=') + 1);
      args.erase(args.begin());
    } else if (args.size() >= 2) {
      value = args[1];
      args.erase(args.begin(), args.begin() + 2);
    } else {
      std::cerr << "error: --log-level needs a value\n";
      return cli::kExitUsage;
    }
    try {
      log::setLevel(log::parseLevel(value));
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return cli::kExitUsage;
    }
  }
  if (args.empty()) {
    std::cerr << "error: --headless needs a command\n";
    printHelp(std::cerr);
    return cli::kExitUsage;
  }
  const std::string name = args.front();
  args.erase(args.begin());
  if (name == "help" || name == "--help" || name == "-h") {
    if (!args.empty()) {
      const cli::CommandInfo* c = cli::findCommand(args.front());
      if (!c) {
        std::cerr << "error: unknown command '" << args.front() << "'\n";
        return cli::kExitUsage;
      }
      std::cout << "usage: sloper4d-studio --headless " << c->usage << "\n\n" << c->summary << "\n";
      return cli::kExitOk;
    }
    printHelp(std::cout);
    return cli::kExitOk;
  }
  const cli::CommandInfo* command = cli::findCommand(name);
  if (!command) {
    std::cerr << "error: unknown command '" << name << "'\n";
    printHelp(std::cerr);
    return cli::kExitUsage;
  }
  std::signal(SIGINT, [](int) { ConsoleJob::cancelRequested = 1; });
  std::signal(SIGTERM, [](int) { ConsoleJob::cancelRequested = 1; });
  ConsoleJob job;
  cli::CommandContext context{args, std::cout, std::cerr, job};
  return cli::runCommand(*command, context);
}

}  // namespace s4d::app
