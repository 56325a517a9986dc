// The library's objects are compiled against Debian's libfmt, which the FMU
// runtime must not need when it is loaded. Of libfmt they call one function,
// fmt::vformat (every fmt::format does): this file, compiled header-only
// like the rest of the runtime, emits fmt's own inline definition of it, and
// the linker binds the objects' calls to that copy (checked at link time by
// -Wl,--no-undefined).
#include <fmt/format.h>

namespace gravelsim::fmi {

// Taking the address makes the compiler emit the function out of line.
extern auto (*const vformat_for_the_library)(fmt::string_view, fmt::format_args) -> std::string;
auto (*const vformat_for_the_library)(fmt::string_view, fmt::format_args) -> std::string = &fmt::vformat;

}  // namespace gravelsim::fmi
