#pragma once
// The content digest of a table (docs/theory.md §11, tables/SCHEMA.md): SHA-256 over a
// canonical serialisation of every attribute and dataset in the file, so that
// any change to any number (or string) after pullbounds-fit wrote it is seen.
//
// Walk: from the root, a node's attributes in name order (the root's
// content_sha256 itself excluded), then its children in name order, groups
// recursively. Each item appends a header line and its bytes:
//   "A <path>@<name> f8\n" + 8 bytes    (double attribute, little-endian)
//   "A <path>@<name> i8\n" + 8 bytes    (integer attribute, as int64)
//   "A <path>@<name> s <n>\n" + n bytes (string attribute, UTF-8, no padding)
//   "D <path> f8 <d0,d1>\n" + 8 bytes each (float dataset, as float64)
//   "D <path> i4 <d0>\n" + 4 bytes each    (integer dataset, as int32)
//   "D <path> s <n>\n" + n bytes           (string dataset)
// <path> is "" for the root and "/objects/rect1/..." below it. tools/read_table.py
// implements the same walk; the two must agree byte for byte (tested).

#include "pullbounds_internal/h5io.h"

#include <string>

namespace pullbounds::h5 {

std::string content_digest(const Node& root);
// Computes the digest of the closed file at `path` and stores it as the root's
// content_sha256 (the writer's last step; tests use it to re-sign an edit).
void write_content_digest(const std::string& path);

}  // namespace pullbounds::h5
