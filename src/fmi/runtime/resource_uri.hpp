#pragma once
// What the FMI 2.0 and 3.0 entry points share: the resource URI the importer
// passes, as a path.
#include <string>

namespace gravelsim::fmi {

// "file:///a/b%20c/resources" or "file:/a/b/resources" (both allowed) to "/a/b c/resources".
std::string resource_path(const char* uri);

}  // namespace gravelsim::fmi
