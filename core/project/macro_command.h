#pragma once
// Several commands as one undo step: applied in order, reverted in reverse order. Inside
// the UndoStack's transaction, so a failing child leaves nothing of the others behind.

#include <memory>
#include <string>
#include <vector>

#include "core/project/command.h"

namespace s4d {

class MacroCommand final : public Command {
 public:
  static constexpr const char* kTypeName = "macro";
  explicit MacroCommand(std::string text, std::vector<std::unique_ptr<Command>> children = {});
  // Children are rebuilt through `registry`, so a macro may hold any registered command.
  static std::unique_ptr<Command> fromJson(const std::string& json,
                                           const CommandRegistry& registry);

  void add(std::unique_ptr<Command> child);
  std::size_t size() const { return children_.size(); }
  const Command& child(std::size_t i) const { return *children_.at(i); }

  std::string typeName() const override { return kTypeName; }
  std::string text() const override { return text_; }
  void apply(ProjectStore& store) override;
  void revert(ProjectStore& store) override;
  std::string toJson() const override;

 private:
  std::string text_;
  std::vector<std::unique_ptr<Command>> children_;
};

}  // namespace s4d
