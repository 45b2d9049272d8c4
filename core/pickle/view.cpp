#include "core/pickle/view.h"

namespace s4d::py {
namespace {

std::string keyText(const Value& key) {
  return key.isStr() ? key.asStr() : key.repr(60);
}

// Appends the numbers of `v` to `out`, giving its shape; recursive over nested lists.
template <typename T>
void gather(const View& view, std::vector<std::int64_t>& shape, std::vector<T>& out) {
  const Value& v = view.value();
  shape.clear();
  if (v.isNumber()) {
    if constexpr (std::is_floating_point_v<T>)
      out.push_back(static_cast<T>(v.toDouble()));
    else
      out.push_back(static_cast<T>(v.toInt()));
    return;
  }
  if (v.isArray()) {
    const Array& a = v.asArray();
    try {
      const auto values = a.toVector<T>();
      out.insert(out.end(), values.begin(), values.end());
    } catch (const TypeMismatch& e) {
      view.fail(e.what());
    }
    shape = a.shape;
    return;
  }
  if (!v.isSequence()) view.fail("expected numbers, got " + std::string(kindName(v.kind())));
  const List& items = v.asList();
  std::vector<std::int64_t> first, current;
  for (std::size_t i = 0; i < items.size(); ++i) {
    gather<T>(view[i], current, out);
    if (i == 0) {
      first = current;
    } else if (current != first) {
      view.fail("ragged nested lists: element 0 has shape " + shapeToString(first) + ", element " +
                std::to_string(i) + " has " + shapeToString(current));
    }
  }
  shape.push_back(static_cast<std::int64_t>(items.size()));
  shape.insert(shape.end(), first.begin(), first.end());
}

}  // namespace

View::View(const Value& root, std::string file)
    : value_(&root), file_(std::make_shared<const std::string>(std::move(file))) {}

void View::fail(const std::string& problem) const {
  throw FormatError(*file_, (path_.empty() ? std::string() : path_ + ": ") + problem);
}

View View::child(const Value* value, std::string suffix, bool dotted) const {
  std::string p = path_;
  if (dotted && !p.empty()) p += ".";
  p += suffix;
  return View(value, file_, std::move(p));
}

bool View::isEmpty() const {
  if (value_->isSequence()) return value_->asList().empty();
  if (value_->isArray()) return value_->asArray().size() == 0;
  return false;
}

bool View::has(std::string_view key) const {
  return value_->isDict() && value_->asDict().find(key) != nullptr;
}

const Dict& View::dict() const {
  if (!value_->isDict()) fail("expected a dict, got " + std::string(kindName(kind())));
  return value_->asDict();
}

View View::at(std::string_view key) const {
  const Value* v = dict().find(key);
  if (!v) child(value_, std::string(key), true).fail("missing key");
  return child(v, std::string(key), true);
}

std::optional<View> View::find(std::string_view key) const {
  const Value* v = dict().find(key);
  if (!v || v->isNone()) return std::nullopt;
  return child(v, std::string(key), true);
}

View View::atKey(const Value& key) const {
  const Value* v = dict().find(key);
  const std::string suffix = key.isStr() ? keyText(key) : "[" + keyText(key) + "]";
  if (!v) child(value_, suffix, key.isStr()).fail("missing key");
  return child(v, suffix, key.isStr());
}

const List& View::list() const {
  if (!value_->isSequence()) fail("expected a list, got " + std::string(kindName(kind())));
  return value_->asList();
}

std::size_t View::size() const {
  if (value_->isDict()) return value_->asDict().size();
  if (value_->isArray()) {
    const Array& a = value_->asArray();
    return a.shape.empty() ? 0 : static_cast<std::size_t>(a.shape[0]);
  }
  return list().size();
}

View View::operator[](std::size_t index) const {
  const List& items = list();
  if (index >= items.size())
    fail("index " + std::to_string(index) + " out of range (" + std::to_string(items.size()) +
         " elements)");
  return child(&items[index], "[" + std::to_string(index) + "]", false);
}

const Array& View::array() const {
  if (!value_->isArray() && !value_->isScalar())
    fail("expected a numpy array, got " + std::string(kindName(kind())));
  return value_->asArray();
}

const std::string& View::str() const {
  if (!value_->isStr()) fail("expected a str, got " + std::string(kindName(kind())));
  return value_->asStr();
}

double View::toDouble() const {
  if (value_->isNumber()) return value_->toDouble();
  if (value_->isArray() && value_->asArray().size() == 1 && isNumeric(value_->asArray().dtype))
    return value_->asArray().toVector<double>()[0];
  fail("expected a number, got " + std::string(kindName(kind())));
}

std::int64_t View::toInt() const {
  try {
    if (value_->isNumber()) return value_->toInt();
  } catch (const TypeMismatch& e) {
    fail(e.what());
  }
  if (value_->isArray() && value_->asArray().size() == 1 && isInteger(value_->asArray().dtype))
    return value_->asArray().toVector<std::int64_t>()[0];
  fail("expected an integer, got " + value_->repr(60));
}

bool View::toBool() const {
  if (value_->isBool()) return value_->asBool();
  return toInt() != 0;
}

template <typename T>
Tensor<T> View::tensor() const {
  Tensor<T> t;
  gather<T>(*this, t.shape, t.values);
  return t;
}

template <typename T>
std::vector<T> View::numbers(const std::vector<std::int64_t>& shape) const {
  Tensor<T> t = tensor<T>();
  bool ok = t.shape.size() == shape.size();
  for (std::size_t i = 0; ok && i < shape.size(); ++i) ok = shape[i] < 0 || shape[i] == t.shape[i];
  if (!ok) fail("expected shape " + shapeToString(shape) + ", got " + shapeToString(t.shape));
  return std::move(t.values);
}

#define S4D_VIEW_INSTANTIATE(T)               \
  template Tensor<T> View::tensor<T>() const; \
  template std::vector<T> View::numbers<T>(const std::vector<std::int64_t>&) const;
S4D_VIEW_INSTANTIATE(double)
S4D_VIEW_INSTANTIATE(float)
S4D_VIEW_INSTANTIATE(std::int64_t)
S4D_VIEW_INSTANTIATE(std::int32_t)
S4D_VIEW_INSTANTIATE(std::uint16_t)
S4D_VIEW_INSTANTIATE(std::uint8_t)
#undef S4D_VIEW_INSTANTIATE

}  // namespace s4d::py
