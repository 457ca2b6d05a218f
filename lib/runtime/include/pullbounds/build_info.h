#pragma once
/// \file
/// Version and commit of the pullbounds build, as recorded in every table.

#include "pullbounds/visibility.h"
PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {
const char* version_string();  ///< e.g. "0.2.0"
const char* git_commit();      ///< 40 hex digits, optionally "-dirty", or "unknown"
}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
