#pragma once
// DATA ascii of PCD: text rows to binary point records (so the binary path maps channels),
// and records back to text.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/pointcloud/pcd_header.h"

namespace s4d {

// Parses header.points rows of whitespace-separated values into records of
// header.pointBytes. Throws FormatError naming the file and the line on bad or missing rows.
std::vector<std::uint8_t> pcdAsciiToRecords(const std::string& file, const PcdHeader& header,
                                            const std::uint8_t* data, std::size_t size);

// Appends one text row per record (values in the shortest form that reads back exactly).
void appendPcdAsciiRows(const PcdHeader& header, const std::uint8_t* records, std::string& out);

}  // namespace s4d
