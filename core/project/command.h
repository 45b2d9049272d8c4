#pragma once
// An undoable edit of the project. Commands are written to the project's history table as
// (type name, JSON payload) and rebuilt through a CommandRegistry, so the undo history
// survives a restart. A command holds everything it needs to apply and revert itself; state
// captured while applying (an old value) belongs in its payload, which the UndoStack stores
// after apply().
//
// To add a command type: derive from Command, give it a unique typeName(), and register a
// factory that rebuilds it from toJson()'s output:
//   CommandRegistry::global().add("my_edit", [](const std::string& json, const auto&) {...});

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace s4d {

class ProjectStore;

class Command {
 public:
  virtual ~Command() = default;
  // Registry name, stable across versions ("set_annotation").
  virtual std::string typeName() const = 0;
  // Label for the UI ("Move sync peak").
  virtual std::string text() const = 0;
  // Both run inside a transaction the UndoStack opens; throwing rolls everything back.
  virtual void apply(ProjectStore& store) = 0;
  virtual void revert(ProjectStore& store) = 0;
  // JSON object text from which the registry's factory rebuilds an equal command.
  virtual std::string toJson() const = 0;
  // Absorb `next` (already applied just after this one) so both undo as one step, e.g. the
  // many small moves of one drag. Return false to keep them separate.
  virtual bool mergeWith(const Command& next) { return false; }
};

class CommandRegistry {
 public:
  using Factory =
      std::function<std::unique_ptr<Command>(const std::string& json, const CommandRegistry&)>;

  // The process-wide registry, with the built-in annotation commands already registered.
  static CommandRegistry& global();

  // Replaces an earlier factory of the same name.
  void add(const std::string& typeName, Factory factory);
  bool contains(const std::string& typeName) const;
  std::vector<std::string> typeNames() const;
  // Throws InvalidArgument for an unknown type or a payload the factory rejects.
  std::unique_ptr<Command> create(const std::string& typeName, const std::string& json) const;

 private:
  std::map<std::string, Factory, std::less<>> factories_;
};

}  // namespace s4d
