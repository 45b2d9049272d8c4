#include "core/project/macro_command.h"

#include <nlohmann/json.hpp>

#include "core/base/error.h"

namespace s4d {
using nlohmann::json;

MacroCommand::MacroCommand(std::string text, std::vector<std::unique_ptr<Command>> children)
    : text_(std::move(text)), children_(std::move(children)) {
  for (const auto& c : children_)
    if (!c) throw InvalidArgument("macro '" + text_ + "' has an empty child");
}

void MacroCommand::add(std::unique_ptr<Command> child) {
  if (!child) throw InvalidArgument("macro '" + text_ + "' given an empty child");
  children_.push_back(std::move(child));
}

void MacroCommand::apply(ProjectStore& store) {
  for (auto& c : children_) c->apply(store);
}

void MacroCommand::revert(ProjectStore& store) {
  for (auto it = children_.rbegin(); it != children_.rend(); ++it) (*it)->revert(store);
}

std::string MacroCommand::toJson() const {
  json children = json::array();
  for (const auto& c : children_)
    children.push_back({{"type", c->typeName()}, {"payload", json::parse(c->toJson())}});
  return json{{"text", text_}, {"children", std::move(children)}}.dump();
}

std::unique_ptr<Command> MacroCommand::fromJson(const std::string& text,
                                                const CommandRegistry& registry) {
  const json j = json::parse(text);
  auto macro = std::make_unique<MacroCommand>(j.at("text").get<std::string>());
  for (const auto& child : j.at("children"))
    macro->add(registry.create(child.at("type").get<std::string>(), child.at("payload").dump()));
  return macro;
}

}  // namespace s4d
