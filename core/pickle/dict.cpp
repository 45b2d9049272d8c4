#include "core/pickle/dict.h"

#include <functional>

namespace s4d::py {

Dict::Dict(std::initializer_list<Item> items) {
  for (const auto& [key, value] : items) set(key, value);
}

std::ptrdiff_t Dict::indexOf(const Value& key, std::size_t hash) const {
  if (index_.empty()) {
    for (std::size_t i = 0; i < items_.size(); ++i)
      if (items_[i].first.keyEquals(key)) return static_cast<std::ptrdiff_t>(i);
    return -1;
  }
  const auto [first, last] = index_.equal_range(hash);
  for (auto it = first; it != last; ++it)
    if (items_[it->second].first.keyEquals(key)) return static_cast<std::ptrdiff_t>(it->second);
  return -1;
}

const Value* Dict::find(const Value& key) const {
  if (!key.isHashable()) return nullptr;
  const std::ptrdiff_t i = indexOf(key, index_.empty() ? 0 : key.hash());
  return i < 0 ? nullptr : &items_[static_cast<std::size_t>(i)].second;
}

const Value* Dict::find(std::string_view key) const {
  if (index_.empty()) {
    for (const auto& item : items_)
      if (item.first.isStr() && item.first.asStr() == key) return &item.second;
    return nullptr;
  }
  const auto [first, last] = index_.equal_range(std::hash<std::string_view>{}(key));
  for (auto it = first; it != last; ++it) {
    const Value& k = items_[it->second].first;
    if (k.isStr() && k.asStr() == key) return &items_[it->second].second;
  }
  return nullptr;
}

const Value& Dict::at(std::string_view key) const {
  const Value* v = find(key);
  if (!v) throw TypeMismatch("missing key '" + std::string(key) + "'");
  return *v;
}

void Dict::set(Value key, Value value) {
  const std::size_t h = key.hash();  // throws for unhashable keys, as Python does
  const std::ptrdiff_t i = indexOf(key, h);
  if (i >= 0) {
    items_[static_cast<std::size_t>(i)].second = std::move(value);
    return;
  }
  items_.emplace_back(std::move(key), std::move(value));
  if (!index_.empty()) {
    index_.emplace(h, items_.size() - 1);
  } else if (items_.size() > kLinearLimit) {
    rebuildIndex();
  }
}

bool Dict::erase(const Value& key) {
  if (!key.isHashable()) return false;
  const std::ptrdiff_t i = indexOf(key, index_.empty() ? 0 : key.hash());
  if (i < 0) return false;
  items_.erase(items_.begin() + i);
  index_.clear();
  if (items_.size() > kLinearLimit) rebuildIndex();
  return true;
}

void Dict::clear() {
  items_.clear();
  index_.clear();
}

void Dict::rebuildIndex() {
  index_.clear();
  index_.reserve(items_.size() * 2);
  for (std::size_t i = 0; i < items_.size(); ++i) index_.emplace(items_[i].first.hash(), i);
}

bool Dict::operator==(const Dict& other) const {
  return items_ == other.items_;
}

}  // namespace s4d::py
