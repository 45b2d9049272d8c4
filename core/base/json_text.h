#pragma once
// JSON text of a value whose strings may hold bytes that are not UTF-8 (paths are bytes on
// Linux: a sequence folder may be named in Latin-1). nlohmann's dump throws on them; here each
// invalid byte is written as the text "\xNN" instead, so the output stays valid JSON and shows
// which byte it was.

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace s4d {

// `indent` as nlohmann::json::dump (-1: one line).
std::string jsonText(const nlohmann::json& value, int indent = -1);
// `text` with every byte that is not part of valid UTF-8 written as "\xNN".
std::string escapeInvalidUtf8(const std::string& text);

}  // namespace s4d
