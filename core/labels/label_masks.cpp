#include "core/labels/label_masks.h"

#include <bit>
#include <cmath>
#include <cstring>

#include "core/pickle/pickle.h"

namespace s4d::labels {
namespace {

using py::Array;
using py::DType;
using py::Value;
using py::View;

static_assert(std::endian::native == std::endian::little,
              "MaskPixel bytes are copied as little-endian uint16");

// The common case, numpy's own uint16 (K,2) C-order array: one copy, no conversion.
bool copyNativeUInt16(const Array& a, FrameMask& out) {
  if (a.dtype != DType::UInt16 || a.bigEndian || a.fortranOrder) return false;
  out.resize(a.size() / 2);
  if (!out.empty()) std::memcpy(out.data(), a.data.data(), out.size() * sizeof(MaskPixel));
  return true;
}

FrameMask readFrame(const View& f) {
  FrameMask out;
  if (f.value().isArray()) {
    const Array& a = f.array();
    if (!py::isNumeric(a.dtype) || py::isFloating(a.dtype) || a.dtype == DType::Bool) {
      f.fail("expected an integer (K,2) array of (row, col), got dtype " +
             std::string(py::dtypeName(a.dtype)));
    }
    if (a.size() == 0 && a.ndim() == 1) return out;  // np.array([]) style empty frame
    if (a.ndim() != 2 || a.shape[1] != 2) {
      f.fail("expected shape (K,2), got " + a.shapeString());
    }
    if (copyNativeUInt16(a, out)) return out;
  } else if (f.value().isSequence() && f.isEmpty()) {
    return out;
  }
  // Other integer dtypes, byte orders, Fortran order, nested lists: convert and check range.
  const auto flat = f.numbers<double>({-1, 2});
  out.resize(flat.size() / 2);
  for (std::size_t i = 0; i < flat.size(); ++i) {
    const double x = flat[i];
    if (!(x >= 0 && x <= 65535) || std::floor(x) != x) {
      f.fail("pixel " + std::to_string(i / 2) + " has coordinate " + std::to_string(x) +
             ", not a uint16");
    }
    auto& p = out[i / 2];
    (i % 2 == 0 ? p.row : p.col) = static_cast<std::uint16_t>(x);
  }
  return out;
}

Value frameToValue(const FrameMask& m) {
  if (m.empty()) return Value::list();
  Array a;
  a.dtype = DType::UInt16;
  a.shape = {static_cast<std::int64_t>(m.size()), 2};
  a.data.resize(m.size() * sizeof(MaskPixel));
  std::memcpy(a.data.data(), m.data(), a.data.size());
  return Value(std::move(a));
}

}  // namespace

LabelMasks labelMasksFromValue(const Value& root, const std::string& file) {
  const View v(root, file);
  v.dict();
  const View masks = v.at("masks");
  if (!masks.value().isSequence()) {
    masks.fail("expected a list of per-frame masks, got " +
               std::string(py::kindName(masks.kind())));
  }
  LabelMasks out;
  out.masks.reserve(masks.size());
  for (std::size_t i = 0; i < masks.size(); ++i) out.masks.push_back(readFrame(masks[i]));
  out.original = root;
  return out;
}

Value labelMasksToValue(const LabelMasks& masks) {
  py::Dict root = masks.original.isDict() ? masks.original.asDict() : py::Dict{};
  py::List frames;
  frames.reserve(masks.masks.size());
  for (const auto& m : masks.masks) frames.push_back(frameToValue(m));
  root.set("masks", Value::list(std::move(frames)));
  return Value(std::move(root));
}

LabelMasks readLabelMasks(const std::filesystem::path& path) {
  return labelMasksFromValue(py::readPickle(path), path.string());
}

void writeLabelMasks(const std::filesystem::path& path, const LabelMasks& masks) {
  py::writePickle(path, labelMasksToValue(masks));
}

}  // namespace s4d::labels
