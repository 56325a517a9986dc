#pragma once
// NAME=VALUE command-line arguments as the library's overrides.
#include <optional>
#include <string>
#include <vector>

#include "gravelsim/driver/loaded_netlist.hpp"

namespace gravelsim {

// nullopt (after printing why on stderr) for an argument without '=' or a name.
std::optional<std::vector<api::Override>> parameter_arguments(const std::vector<std::string>& given);

}  // namespace gravelsim
