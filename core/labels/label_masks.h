#pragma once
// <seq>_labels_mask.pkl (see FORMATS.md): a dict whose `masks` holds, per video frame, the
// performer's pixels as a (K,2) uint16 array of (row, col), or [] when the frame has none.
//
// readLabelMasks() accepts any integer dtype with values in 0..65535 (other tools write
// int32/int64) and (0,2) arrays for empty frames; writeLabelMasks() writes uint16 (K,2)
// arrays and [] for empty frames, keeping every other key of the file it was read from.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/pickle/value.h"

namespace s4d::labels {

struct MaskPixel {
  std::uint16_t row = 0;
  std::uint16_t col = 0;
  bool operator==(const MaskPixel&) const = default;
};
static_assert(sizeof(MaskPixel) == 4, "MaskPixel must match a (K,2) uint16 row");

using FrameMask = std::vector<MaskPixel>;  // empty: [] in the file

struct LabelMasks {
  std::vector<FrameMask> masks;  // one per video frame
  // The file as read: keys other than `masks` survive writeLabelMasks. None for new masks.
  py::Value original;
};

// Throws FormatError naming the file and the key ("masks[12]: expected shape (K,2) ...").
LabelMasks labelMasksFromValue(const py::Value& root, const std::string& file);
py::Value labelMasksToValue(const LabelMasks& masks);

LabelMasks readLabelMasks(const std::filesystem::path& path);
// Atomic (writeFileAtomic through writePickle), pickle protocol 4.
void writeLabelMasks(const std::filesystem::path& path, const LabelMasks& masks);

}  // namespace s4d::labels
