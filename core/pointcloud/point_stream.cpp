#include "core/pointcloud/point_stream.h"

#include <algorithm>
#include <cctype>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/pointcloud/pcd.h"
#include "core/pointcloud/ply.h"

namespace s4d {
namespace {

std::string readHead(const std::filesystem::path& path) {
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path.string(), "cannot open");
  std::string head(1 << 20, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

template <typename T>
void appendSlice(std::vector<T>& dst, const std::vector<T>& src, std::size_t from, std::size_t n) {
  if (!src.empty())
    dst.assign(src.begin() + from, src.begin() + from + n);
  else
    dst.clear();
}

}  // namespace

PointStream::~PointStream() = default;

PointStream::PointStream(const std::filesystem::path& path, PointStreamOptions options)
    : name_(path.string()), options_(options) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  std::error_code ec;
  const std::uint64_t fileSize = std::filesystem::file_size(path, ec);
  if (ec) throw FormatError(name_, "cannot open: " + ec.message());
  std::size_t dataOffset = 0;
  bool streamable = false;
  if (ext == ".pcd") {
    const PcdHeader h = parsePcdHeader(name_, readHead(path));
    total_ = h.points;
    if (h.encoding == PcdEncoding::Binary) {
      map_ = pcdChannelMap(name_, h, false);
      recordBytes_ = h.pointBytes;
      dataOffset = h.dataOffset;
      streamable = true;
    }
  } else if (ext == ".ply") {
    const PlyHeader h = parsePlyHeader(name_, readHead(path));
    const PlyElement* vertex = h.element("vertex");
    if (!vertex) throw FormatError(name_, "PLY has no vertex element");
    total_ = vertex->count;
    // Streamable when binary and only list-free elements come before the vertices.
    dataOffset = h.dataOffset;
    streamable = h.encoding != PlyEncoding::Ascii && !vertex->hasLists;
    for (const auto& e : h.elements) {
      if (&e == vertex) break;
      if (e.hasLists) streamable = false;
      dataOffset += e.count * e.recordBytes;
    }
    if (streamable) {
      map_ = plyVertexChannelMap(name_, *vertex, h.encoding);
      recordBytes_ = vertex->recordBytes;
    }
  } else {
    throw FormatError(name_, "unknown point cloud extension '" + ext + "' (expected .pcd or .ply)");
  }
  if (!options_.withRingAndTime) map_.ring.present = map_.time.present = false;
  if (streamable) {
    const std::uint64_t need = total_ * recordBytes_;
    if (fileSize < dataOffset || fileSize - dataOffset < need)
      throw FormatError(name_,
                        "point data has " +
                            std::to_string(fileSize < dataOffset ? 0 : fileSize - dataOffset) +
                            " bytes but " + std::to_string(total_) + " points need " +
                            std::to_string(need) + " (truncated file)");
    in_.open(path, std::ios::binary);
    in_.seekg(static_cast<std::streamoff>(dataOffset));
    if (!in_) throw FormatError(name_, "cannot seek to the point data");
    return;
  }
  whole_ = std::make_unique<PointCloud>(
      ext == ".pcd" ? readPcd(path, PcdReadOptions{.dropNaN = false}).cloud : readPlyCloud(path));
  total_ = whole_->size();
  map_.intensity.present = whole_->hasIntensity();
  map_.rgbPacked.present = whole_->hasRgb();
  if (!options_.withRingAndTime) whole_->ring.clear(), whole_->time.clear();
}

bool PointStream::next(PointCloud& chunk, std::size_t maxPoints) {
  if (position_ >= total_ || maxPoints == 0) return false;
  const std::size_t n =
      static_cast<std::size_t>(std::min<std::uint64_t>(maxPoints, total_ - position_));
  if (whole_) {
    const std::size_t from = static_cast<std::size_t>(position_);
    appendSlice(chunk.xyz, whole_->xyz, from, n);
    appendSlice(chunk.intensity, whole_->intensity, from, n);
    appendSlice(chunk.ring, whole_->ring, from, n);
    appendSlice(chunk.time, whole_->time, from, n);
    appendSlice(chunk.rgb, whole_->rgb, from, n);
  } else {
    buffer_.resize(n * recordBytes_);
    in_.read(reinterpret_cast<char*>(buffer_.data()), static_cast<std::streamsize>(buffer_.size()));
    if (static_cast<std::size_t>(in_.gcount()) != buffer_.size())
      throw FormatError(name_, "read failed at point " + std::to_string(position_) +
                                   " (file changed or truncated while reading)");
    resizeCloudFor(map_, n, chunk);
    fillCloud(map_, buffer_.data(), 0, n, chunk, 0);
  }
  position_ += n;
  if (options_.dropNaN) dropped_ += dropNonFinitePoints(chunk);
  return true;
}

}  // namespace s4d
