#include "pullbounds/build_info.h"

#include "pullbounds/git_commit.h"
#include "pullbounds/version.h"

namespace pullbounds {
const char* version_string() { return PULLBOUNDS_VERSION; }
const char* git_commit() { return PULLBOUNDS_GIT_COMMIT; }
}  // namespace pullbounds
