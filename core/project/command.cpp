#include "core/project/command.h"

#include "core/base/error.h"
#include "core/project/annotation_commands.h"

namespace s4d {

CommandRegistry& CommandRegistry::global() {
  static CommandRegistry* registry = [] {
    auto* r = new CommandRegistry;  // never destroyed: commands may outlive statics
    registerAnnotationCommands(*r);
    return r;
  }();
  return *registry;
}

void CommandRegistry::add(const std::string& typeName, Factory factory) {
  if (typeName.empty() || !factory) throw InvalidArgument("command type needs a name and factory");
  factories_[typeName] = std::move(factory);
}

bool CommandRegistry::contains(const std::string& typeName) const {
  return factories_.count(typeName) > 0;
}

std::vector<std::string> CommandRegistry::typeNames() const {
  std::vector<std::string> out;
  for (const auto& [name, f] : factories_) out.push_back(name);
  return out;
}

std::unique_ptr<Command> CommandRegistry::create(const std::string& typeName,
                                                 const std::string& json) const {
  const auto it = factories_.find(typeName);
  if (it == factories_.end()) throw InvalidArgument("unknown command type '" + typeName + "'");
  std::unique_ptr<Command> command;
  try {
    command = it->second(json, *this);
  } catch (const InvalidArgument&) {
    throw;
  } catch (const std::exception& e) {
    throw InvalidArgument("cannot rebuild command '" + typeName + "': " + e.what());
  }
  if (!command) throw InvalidArgument("factory of '" + typeName + "' returned nothing");
  return command;
}

}  // namespace s4d
