// The 2D-3D pairs text file of the PnP solve: "u v x y z" per line, '#' comments.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/base/file_util.h"
#include "core/calib/pnp_solver.h"

namespace s4d::calib {

std::vector<Correspondence> readCorrespondences(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw FormatError(file, "is a folder, not a pairs file");
  const std::string text = readFileText(path);
  std::vector<Correspondence> pairs;
  std::size_t lineNo = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++lineNo;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const char* p = line.c_str();
    double v[5];
    int count = 0;
    for (;;) {
      while (*p == ' ' || *p == '\t' || *p == '\r' || *p == ',') ++p;
      if (*p == '\0') break;
      if (count == 5)
        throw FormatError(
            file, "line " + std::to_string(lineNo) + ": more than 5 values (want u v x y z)");
      char* after = nullptr;
      errno = 0;
      v[count] = std::strtod(p, &after);
      if (after == p || errno == ERANGE)
        throw FormatError(file, "line " + std::to_string(lineNo) + ": '" +
                                    std::string(p).substr(0, 20) + "' is not a number");
      if (!std::isfinite(v[count]))
        throw FormatError(file, "line " + std::to_string(lineNo) + ": NaN or infinity");
      ++count;
      p = after;
    }
    if (count == 0) continue;
    if (count != 5)
      throw FormatError(file, "line " + std::to_string(lineNo) + ": " + std::to_string(count) +
                                  " values, want 5 (u v x y z)");
    pairs.push_back({Eigen::Vector2d(v[0], v[1]), Eigen::Vector3d(v[2], v[3], v[4])});
  }
  return pairs;
}

void writeCorrespondences(const std::filesystem::path& path,
                          const std::vector<Correspondence>& pairs) {
  std::string out = "# u v x y z (pixel, world point)\n";
  char buf[200];
  for (const auto& c : pairs) {
    std::snprintf(buf, sizeof buf, "%.4f %.4f %.6f %.6f %.6f\n", c.pixel.x(), c.pixel.y(),
                  c.world.x(), c.world.y(), c.world.z());
    out += buf;
  }
  writeFileAtomic(path, out);
}

}  // namespace s4d::calib
