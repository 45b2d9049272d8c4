#include "core/project/annotation_commands.h"

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/project/macro_command.h"
#include "core/project/project_store.h"

namespace s4d {
using nlohmann::json;

namespace {
std::optional<std::string> normalised(const std::optional<std::string>& value,
                                      const std::string& what) {
  if (!value) return std::nullopt;
  try {
    return json::parse(*value).dump();
  } catch (const json::exception& e) {
    throw InvalidArgument("new value of " + what + " is not valid JSON: " + e.what());
  }
}

// Optional values are stored as a present or absent member, so JSON null stays a value.
void putOptional(json& j, const char* name, const std::optional<std::string>& value) {
  if (value) j[name] = json::parse(*value);
}
std::optional<std::string> getOptional(const json& j, const char* name) {
  if (!j.contains(name)) return std::nullopt;
  return j.at(name).dump();
}

std::string defaultText(const std::optional<std::string>& newValue, const std::string& kind) {
  return (newValue ? "Set " : "Delete ") + kind;
}
}  // namespace

// ---------------------------------------------------------------- SetAnnotationCommand

SetAnnotationCommand::SetAnnotationCommand(std::string kind, std::string key,
                                           std::optional<std::string> newValue, std::string text,
                                           std::string mergeTag)
    : kind_(std::move(kind)),
      key_(std::move(key)),
      newValue_(normalised(newValue, kind_ + "/" + key_)),
      text_(text.empty() ? defaultText(newValue, kind_) : std::move(text)),
      mergeTag_(std::move(mergeTag)) {
  if (kind_.empty()) throw InvalidArgument("annotation kind is empty");
}

void SetAnnotationCommand::apply(ProjectStore& store) {
  oldValue_ = store.get(kind_, key_);
  if (newValue_)
    store.put(kind_, key_, *newValue_);
  else
    store.erase(kind_, key_);
}

void SetAnnotationCommand::revert(ProjectStore& store) {
  if (oldValue_)
    store.put(kind_, key_, *oldValue_);
  else
    store.erase(kind_, key_);
}

std::string SetAnnotationCommand::toJson() const {
  json j = {{"kind", kind_}, {"key", key_}, {"text", text_}};
  if (!mergeTag_.empty()) j["merge"] = mergeTag_;
  putOptional(j, "new", newValue_);
  putOptional(j, "old", oldValue_);
  return j.dump();
}

std::unique_ptr<Command> SetAnnotationCommand::fromJson(const std::string& text,
                                                        const CommandRegistry&) {
  const json j = json::parse(text);
  std::unique_ptr<SetAnnotationCommand> c(new SetAnnotationCommand);
  c->kind_ = j.at("kind").get<std::string>();
  c->key_ = j.at("key").get<std::string>();
  c->text_ = j.at("text").get<std::string>();
  c->mergeTag_ = j.value("merge", std::string());
  c->newValue_ = getOptional(j, "new");
  c->oldValue_ = getOptional(j, "old");
  return c;
}

bool SetAnnotationCommand::mergeWith(const Command& next) {
  const auto* other = dynamic_cast<const SetAnnotationCommand*>(&next);
  if (!other || mergeTag_.empty() || other->mergeTag_ != mergeTag_ || other->kind_ != kind_ ||
      other->key_ != key_)
    return false;
  newValue_ = other->newValue_;
  return true;
}

// ---------------------------------------------------------------- SetFrameItemCommand

SetFrameItemCommand::SetFrameItemCommand(std::string kind, std::int64_t track, std::int64_t frame,
                                         std::optional<std::string> newValue, std::string text,
                                         std::string mergeTag)
    : kind_(std::move(kind)),
      track_(track),
      frame_(frame),
      newValue_(normalised(
          newValue, kind_ + " track " + std::to_string(track) + " frame " + std::to_string(frame))),
      text_(text.empty() ? defaultText(newValue, kind_) : std::move(text)),
      mergeTag_(std::move(mergeTag)) {
  if (kind_.empty()) throw InvalidArgument("frame item kind is empty");
}

void SetFrameItemCommand::apply(ProjectStore& store) {
  oldValue_ = store.getFrameItem(kind_, track_, frame_);
  if (newValue_)
    store.putFrameItem(kind_, track_, frame_, *newValue_);
  else
    store.eraseFrameItem(kind_, track_, frame_);
}

void SetFrameItemCommand::revert(ProjectStore& store) {
  if (oldValue_)
    store.putFrameItem(kind_, track_, frame_, *oldValue_);
  else
    store.eraseFrameItem(kind_, track_, frame_);
}

std::string SetFrameItemCommand::toJson() const {
  json j = {{"kind", kind_}, {"track", track_}, {"frame", frame_}, {"text", text_}};
  if (!mergeTag_.empty()) j["merge"] = mergeTag_;
  putOptional(j, "new", newValue_);
  putOptional(j, "old", oldValue_);
  return j.dump();
}

std::unique_ptr<Command> SetFrameItemCommand::fromJson(const std::string& text,
                                                       const CommandRegistry&) {
  const json j = json::parse(text);
  std::unique_ptr<SetFrameItemCommand> c(new SetFrameItemCommand);
  c->kind_ = j.at("kind").get<std::string>();
  c->track_ = j.at("track").get<std::int64_t>();
  c->frame_ = j.at("frame").get<std::int64_t>();
  c->text_ = j.at("text").get<std::string>();
  c->mergeTag_ = j.value("merge", std::string());
  c->newValue_ = getOptional(j, "new");
  c->oldValue_ = getOptional(j, "old");
  return c;
}

bool SetFrameItemCommand::mergeWith(const Command& next) {
  const auto* other = dynamic_cast<const SetFrameItemCommand*>(&next);
  if (!other || mergeTag_.empty() || other->mergeTag_ != mergeTag_ || other->kind_ != kind_ ||
      other->track_ != track_ || other->frame_ != frame_)
    return false;
  newValue_ = other->newValue_;
  return true;
}

void registerAnnotationCommands(CommandRegistry& registry) {
  registry.add(SetAnnotationCommand::kTypeName, &SetAnnotationCommand::fromJson);
  registry.add(SetFrameItemCommand::kTypeName, &SetFrameItemCommand::fromJson);
  registry.add(MacroCommand::kTypeName, &MacroCommand::fromJson);
}

}  // namespace s4d
