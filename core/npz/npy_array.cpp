// NpyArray: construction, typed conversion to C order, shape checks.
#include <cmath>
#include <cstring>

#include "core/base/error.h"
#include "core/base/limits.h"
#include "core/npz/npy.h"

namespace s4d {

std::string NpyDType::descr() const {
  const char order = itemSize == 1 ? '|' : '<';
  return std::string{order, static_cast<char>(kind)} + std::to_string(itemSize);
}

NpyArray::NpyArray(NpyDType dtype, std::vector<std::uint64_t> shape, bool fortranOrder)
    : dtype_(dtype), shape_(std::move(shape)), fortranOrder_(fortranOrder) {
  std::uint64_t n = 1;
  for (auto d : shape_) {
    if (d != 0 && n > limits::kMaxArrayBytes / d)
      throw FormatError("<memory>", "array shape " + shapeString() + " is too large");
    n *= d;
  }
  limits::checkAllocation("<memory>", n, dtype_.itemSize, "array");
  bytes_.assign(n * dtype_.itemSize, 0);
}

std::uint64_t NpyArray::count() const {
  std::uint64_t n = 1;
  for (auto d : shape_) n *= d;
  return n;
}

std::string npyShapeString(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

std::string NpyArray::shapeString() const {
  return npyShapeString(shape_);
}

namespace {

// Memory offset (in elements) of each C-order index, for Fortran-ordered data.
class FortranWalker {
 public:
  explicit FortranWalker(const std::vector<std::uint64_t>& shape)
      : shape_(shape), index_(shape.size(), 0), stride_(shape.size(), 1) {
    for (std::size_t i = 1; i < shape.size(); ++i) stride_[i] = stride_[i - 1] * shape[i - 1];
  }
  std::uint64_t offset() const { return offset_; }
  void next() {  // advance the last (fastest in C order) index first
    for (std::size_t k = shape_.size(); k-- > 0;) {
      offset_ += stride_[k];
      if (++index_[k] < shape_[k]) return;
      offset_ -= stride_[k] * index_[k];
      index_[k] = 0;
    }
  }

 private:
  const std::vector<std::uint64_t>& shape_;
  std::vector<std::uint64_t> index_;
  std::vector<std::uint64_t> stride_;
  std::uint64_t offset_ = 0;
};

template <class Src, class Out>
void convertTyped(const std::uint8_t* bytes, const std::vector<std::uint64_t>& shape, bool fortran,
                  std::uint64_t n, Out* out) {
  auto load = [bytes](std::uint64_t i) {
    Src v;
    std::memcpy(&v, bytes + i * sizeof(Src), sizeof(Src));
    return static_cast<Out>(v);
  };
  if (!fortran || shape.size() < 2) {
    for (std::uint64_t i = 0; i < n; ++i) out[i] = load(i);
    return;
  }
  FortranWalker walker(shape);
  for (std::uint64_t i = 0; i < n; ++i, walker.next()) out[i] = load(walker.offset());
}

template <class Out>
std::vector<Out> convertAll(const NpyArray& a) {
  const std::uint64_t n = a.count();
  std::vector<Out> out(n);
  const auto* b = a.bytes().data();
  const auto& s = a.shape();
  const bool f = a.fortranOrder();
  const int size = a.dtype().itemSize;
  switch (a.dtype().kind) {
    case NpyKind::Bool:
      convertTyped<std::uint8_t, Out>(b, s, f, n, out.data());
      for (auto& v : out) v = v != Out(0) ? Out(1) : Out(0);
      break;
    case NpyKind::Float:
      if (size == 4)
        convertTyped<float, Out>(b, s, f, n, out.data());
      else
        convertTyped<double, Out>(b, s, f, n, out.data());
      break;
    case NpyKind::Int:
      if (size == 1)
        convertTyped<std::int8_t, Out>(b, s, f, n, out.data());
      else if (size == 2)
        convertTyped<std::int16_t, Out>(b, s, f, n, out.data());
      else if (size == 4)
        convertTyped<std::int32_t, Out>(b, s, f, n, out.data());
      else
        convertTyped<std::int64_t, Out>(b, s, f, n, out.data());
      break;
    case NpyKind::UInt:
      if (size == 1)
        convertTyped<std::uint8_t, Out>(b, s, f, n, out.data());
      else if (size == 2)
        convertTyped<std::uint16_t, Out>(b, s, f, n, out.data());
      else if (size == 4)
        convertTyped<std::uint32_t, Out>(b, s, f, n, out.data());
      else
        convertTyped<std::uint64_t, Out>(b, s, f, n, out.data());
      break;
  }
  return out;
}

}  // namespace

std::vector<double> NpyArray::toDoubles() const {
  return convertAll<double>(*this);
}
std::vector<float> NpyArray::toFloats() const {
  return convertAll<float>(*this);
}
std::vector<std::int64_t> NpyArray::toInt64s() const {
  return convertAll<std::int64_t>(*this);
}

double NpyArray::valueAt(std::uint64_t cIndex) const {
  if (cIndex >= count()) throw std::out_of_range("NpyArray::valueAt: index out of range");
  std::uint64_t offset = cIndex;
  if (fortranOrder_ && shape_.size() > 1) {
    // C index -> multi-index (last fastest) -> Fortran offset (first fastest).
    offset = 0;
    std::uint64_t rest = cIndex, stride = 1;
    std::vector<std::uint64_t> idx(shape_.size());
    for (std::size_t k = shape_.size(); k-- > 0;) {
      idx[k] = rest % shape_[k];
      rest /= shape_[k];
    }
    for (std::size_t k = 0; k < shape_.size(); ++k) {
      offset += idx[k] * stride;
      stride *= shape_[k];
    }
  }
  NpyArray one;
  one.dtype_ = dtype_;
  one.bytes_.assign(bytes_.begin() + offset * dtype_.itemSize,
                    bytes_.begin() + (offset + 1) * dtype_.itemSize);
  return convertAll<double>(one)[0];
}

void NpyArray::expectNdim(std::size_t n) const {
  if (shape_.size() != n)
    throw FormatError(file_, "array '" + name_ + "': has " + std::to_string(shape_.size()) +
                                 " dimensions " + shapeString() + " but " + std::to_string(n) +
                                 " are expected");
}

void NpyArray::expectShape(std::initializer_list<std::int64_t> dims) const {
  bool ok = dims.size() == shape_.size();
  std::string expected = "(";
  std::size_t i = 0;
  for (auto d : dims) {
    if (i) expected += ", ";
    expected += d < 0 ? "any" : std::to_string(d);
    if (ok && d >= 0 && shape_[i] != static_cast<std::uint64_t>(d)) ok = false;
    ++i;
  }
  if (dims.size() == 1) expected += ",";
  expected += ")";
  if (!ok)
    throw FormatError(
        file_, "array '" + name_ + "': shape " + shapeString() + " but expected " + expected);
}

void NpyArray::expectFinite() const {
  if (dtype_.kind != NpyKind::Float) return;
  const auto values = toDoubles();
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw FormatError(
          file_, "array '" + name_ + "': element " + std::to_string(i) + " is not a finite number");
}

}  // namespace s4d
