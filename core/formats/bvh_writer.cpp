// BVH writer: hierarchy with tab indentation, then one line per frame.

#include <vector>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/formats/bvh.h"
#include "core/formats/text_lines.h"

namespace s4d {

namespace {

void appendNumber(std::string& out, double v, int decimals) {
  if (decimals < 0)
    text::appendShortest(out, v);
  else
    text::appendFixed(out, v, decimals);
}

}  // namespace

std::string formatBvh(const BvhMotion& motion, const BvhWriteOptions& options) {
  const std::size_t expected = std::size_t(motion.frameCount) * std::size_t(motion.channelCount);
  if (motion.frameCount < 0 || motion.values.size() != expected)
    throw InvalidArgument("BVH: " + std::to_string(motion.values.size()) + " frame values for " +
                          std::to_string(motion.frameCount) + " frames x " +
                          std::to_string(motion.channelCount) + " channels");
  const std::size_t n = motion.joints.size();
  std::vector<std::vector<int>> children(n);
  int channelColumn = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const BvhJoint& j = motion.joints[i];
    if (j.parent >= static_cast<int>(i))
      throw InvalidArgument("BVH joint '" + j.name + "' comes before its parent");
    if (j.parent >= 0) children[std::size_t(j.parent)].push_back(static_cast<int>(i));
    if (j.firstChannel != channelColumn)
      throw InvalidArgument("BVH joint '" + j.name + "': channel columns are not in order");
    channelColumn += static_cast<int>(j.channels.size());
  }
  if (channelColumn != motion.channelCount)
    throw InvalidArgument("BVH: channelCount does not match the joints' channels");

  const char* eol = options.crlf ? "\r\n" : "\n";
  std::string out;
  out.reserve(expected * std::size_t(options.decimals < 0 ? 12 : options.decimals + 5) + n * 96 +
              64);
  out += "HIERARCHY";
  out += eol;
  // Depth-first walk with an explicit stack: a hierarchy read from a file may be deep.
  struct Item {
    int joint;
    bool close;
  };
  std::vector<Item> stack;
  for (std::size_t i = n; i-- > 0;)
    if (motion.joints[i].parent < 0) stack.push_back({static_cast<int>(i), false});
  int depth = 0;
  // The frame values follow the hierarchy as written (a reader assigns columns in that
  // order), which differs from the joints' order when a joint was added before the
  // subtree of an earlier sibling.
  std::vector<int> writtenOrder;
  writtenOrder.reserve(n);
  auto indent = [&](int d) { out.append(std::size_t(d), '\t'); };
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    if (item.close) {
      indent(--depth);
      out += "}";
      out += eol;
      continue;
    }
    const BvhJoint& j = motion.joints[std::size_t(item.joint)];
    writtenOrder.push_back(item.joint);
    indent(depth);
    out += j.endSite ? "End Site" : (j.parent < 0 ? "ROOT " : "JOINT ") + j.name;
    out += eol;
    indent(depth);
    out += "{";
    out += eol;
    ++depth;
    indent(depth);
    out += "OFFSET";
    for (int a = 0; a < 3; ++a) {
      out += ' ';
      appendNumber(out, j.offset[a], options.decimals);
    }
    out += eol;
    if (!j.endSite) {
      indent(depth);
      out += "CHANNELS ";
      text::appendInt(out, static_cast<std::int64_t>(j.channels.size()));
      for (BvhChannel c : j.channels) {
        out += ' ';
        out += bvhChannelName(c);
      }
      out += eol;
    }
    stack.push_back({item.joint, true});
    const auto& kids = children[std::size_t(item.joint)];
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back({*it, false});
  }
  out += "MOTION";
  out += eol;
  out += "Frames: ";
  text::appendInt(out, motion.frameCount);
  out += eol;
  out += "Frame Time: ";
  text::appendShortest(out, motion.frameTime);
  out += eol;
  for (int f = 0; f < motion.frameCount; ++f) {
    const double* values = motion.frame(f);
    bool first = true;
    for (const int index : writtenOrder) {
      const BvhJoint& j = motion.joints[std::size_t(index)];
      for (std::size_t c = 0; c < j.channels.size(); ++c) {
        if (!first) out += ' ';
        first = false;
        appendNumber(out, values[std::size_t(j.firstChannel) + c], options.decimals);
      }
    }
    out += eol;
  }
  return out;
}

void writeBvh(const std::filesystem::path& path, const BvhMotion& motion,
              const BvhWriteOptions& options) {
  writeFileAtomic(path, formatBvh(motion, options));
}

}  // namespace s4d
