#pragma once

namespace ftcsim {
const char* version();     // semantic version of this build
const char* git_commit();  // short commit it was built from, "-dirty" when the tree had changes
}  // namespace ftcsim
