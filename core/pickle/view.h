#pragma once
// A read-only view of a Value that knows where it came from (the file and the key path),
// so that checks on untrusted data throw FormatError messages such as
//   "run_labels.pkl: second_person.pose: expected shape (N,72), got (203,69)".
// A View points into its root Value, which must outlive it.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/pickle/array.h"
#include "core/pickle/dict.h"
#include "core/pickle/value.h"

namespace s4d::py {

// Numbers with their shape, C order.
template <typename T>
struct Tensor {
  std::vector<std::int64_t> shape;
  std::vector<T> values;
};

class View {
 public:
  View(const Value& root, std::string file);

  const Value& value() const { return *value_; }
  const std::string& file() const { return *file_; }
  const std::string& path() const { return path_; }  // "" for the root
  Kind kind() const { return value_->kind(); }
  bool isNone() const { return value_->isNone(); }
  // [] or an array with no elements: the SLOPER4D way of saying "nothing in this frame".
  bool isEmpty() const;

  // Dict access. at() throws when the key is missing; find() returns nothing when the key
  // is missing or its value is None.
  bool has(std::string_view key) const;
  View at(std::string_view key) const;
  std::optional<View> find(std::string_view key) const;
  View atKey(const Value& key) const;  // any hashable key (int keys of GLAMR results)
  const Dict& dict() const;

  // List / tuple access.
  std::size_t size() const;  // elements of a list/tuple/dict, first dimension of an array
  View operator[](std::size_t index) const;
  const List& list() const;

  const Array& array() const;  // numpy array (or scalar)
  const std::string& str() const;
  double toDouble() const;     // any number
  std::int64_t toInt() const;  // any integer-valued number
  bool toBool() const;

  // A numeric numpy array, a number, or (nested) lists/tuples of numbers and arrays with
  // one common shape, converted to T.
  template <typename T>
  Tensor<T> tensor() const;
  // tensor() checked against `shape` (-1 = any length): "expected shape (N,72), got (5,69)".
  template <typename T>
  std::vector<T> numbers(const std::vector<std::int64_t>& shape) const;

  [[noreturn]] void fail(const std::string& problem) const;

 private:
  View(const Value* value, std::shared_ptr<const std::string> file, std::string path)
      : value_(value), file_(std::move(file)), path_(std::move(path)) {}
  View child(const Value* value, std::string suffix, bool dotted) const;

  const Value* value_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

}  // namespace s4d::py
