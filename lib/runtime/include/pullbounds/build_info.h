#pragma once
// Version and commit of the pullbounds build, as recorded in every table.

namespace pullbounds {
const char* version_string();  // e.g. "0.1.0"
const char* git_commit();      // 40 hex digits, optionally "-dirty", or "unknown"
}  // namespace pullbounds
