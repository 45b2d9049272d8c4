#pragma once
// The generic edits most of the studio is made of: set or delete one annotation or one
// per-frame item, remembering what was there before (a value or nothing) to revert it.

#include <cstdint>
#include <optional>
#include <string>

#include "core/project/command.h"

namespace s4d {

// Sets annotations(kind, key) to `newValue` (JSON text), or deletes it when newValue is
// nullopt. Consecutive commands on the same (kind, key) with the same non-empty mergeTag
// merge into one undo step (a drag).
class SetAnnotationCommand final : public Command {
 public:
  static constexpr const char* kTypeName = "set_annotation";
  // Throws InvalidArgument when newValue is not valid JSON. An empty text gives
  // "Set <kind>" or "Delete <kind>".
  SetAnnotationCommand(std::string kind, std::string key, std::optional<std::string> newValue,
                       std::string text = {}, std::string mergeTag = {});
  static std::unique_ptr<Command> fromJson(const std::string& json, const CommandRegistry&);

  std::string typeName() const override { return kTypeName; }
  std::string text() const override { return text_; }
  void apply(ProjectStore& store) override;
  void revert(ProjectStore& store) override;
  std::string toJson() const override;
  bool mergeWith(const Command& next) override;

  const std::string& kind() const { return kind_; }
  const std::string& key() const { return key_; }
  const std::optional<std::string>& newValue() const { return newValue_; }
  // What apply() found (nullopt = absent); meaningful after the first apply().
  const std::optional<std::string>& oldValue() const { return oldValue_; }

 private:
  SetAnnotationCommand() = default;
  std::string kind_, key_;
  std::optional<std::string> newValue_, oldValue_;
  std::string text_, mergeTag_;
};

// Sets frame_items(kind, track, frame), or deletes it when newValue is nullopt.
class SetFrameItemCommand final : public Command {
 public:
  static constexpr const char* kTypeName = "set_frame_item";
  SetFrameItemCommand(std::string kind, std::int64_t track, std::int64_t frame,
                      std::optional<std::string> newValue, std::string text = {},
                      std::string mergeTag = {});
  static std::unique_ptr<Command> fromJson(const std::string& json, const CommandRegistry&);

  std::string typeName() const override { return kTypeName; }
  std::string text() const override { return text_; }
  void apply(ProjectStore& store) override;
  void revert(ProjectStore& store) override;
  std::string toJson() const override;
  bool mergeWith(const Command& next) override;

  const std::optional<std::string>& oldValue() const { return oldValue_; }

 private:
  SetFrameItemCommand() = default;
  std::string kind_;
  std::int64_t track_ = 0, frame_ = 0;
  std::optional<std::string> newValue_, oldValue_;
  std::string text_, mergeTag_;
};

// Registers set_annotation, set_frame_item and macro (done by CommandRegistry::global()).
void registerAnnotationCommands(CommandRegistry& registry);

}  // namespace s4d
