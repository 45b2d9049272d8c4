#pragma once
// A Python dict: insertion-ordered items, keys of any hashable kind (str, int, tuple, ...).
// Lookups are linear for small dicts and hashed beyond a few entries.

#include <cstddef>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/pickle/value.h"

namespace s4d::py {

class Dict {
 public:
  using Item = std::pair<Value, Value>;

  Dict() = default;
  Dict(std::initializer_list<Item> items);

  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  const std::vector<Item>& items() const { return items_; }
  std::vector<Item>::const_iterator begin() const { return items_.begin(); }
  std::vector<Item>::const_iterator end() const { return items_.end(); }

  const Value* find(const Value& key) const;
  const Value* find(std::string_view key) const;
  const Value* find(const char* key) const { return find(std::string_view(key)); }
  bool contains(std::string_view key) const { return find(key) != nullptr; }
  // Throws TypeMismatch naming the key when absent.
  const Value& at(std::string_view key) const;

  // Python's d[key] = value: replaces in place (the key keeps its position) or appends.
  // Throws TypeMismatch for unhashable keys.
  void set(Value key, Value value);
  bool erase(const Value& key);
  void clear();

  bool operator==(const Dict& other) const;  // same items in the same order

  // A collections.OrderedDict in the file: written back as one (plain dicts are ordered
  // too, so this only keeps the Python type).
  bool isOrderedDict = false;

 private:
  std::ptrdiff_t indexOf(const Value& key, std::size_t hash) const;
  void rebuildIndex();

  static constexpr std::size_t kLinearLimit = 8;
  std::vector<Item> items_;
  std::unordered_multimap<std::size_t, std::size_t> index_;  // hash -> position; big dicts
};

}  // namespace s4d::py
