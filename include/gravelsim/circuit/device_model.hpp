#pragma once
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "gravelsim/diag/source_loc.hpp"

namespace gravelsim {

// A `.model NAME TYPE(...)` card, checked: its type is one gravelsim knows
// and every parameter is one of that type's, with its default where the
// card does not give it.
struct DeviceModel {
    std::string name;  // lower case
    std::string type;  // lower case: "d", "sw"
    SourceLoc loc;
    std::vector<std::pair<std::string, double>> values;  // every parameter of the type, canonical upper-case names
    std::vector<std::string> given;                      // the parameters the card gave

    [[nodiscard]] double get(std::string_view parameter) const;
    [[nodiscard]] bool was_given(std::string_view parameter) const;
};

using DeviceModelPtr = std::shared_ptr<const DeviceModel>;

// One parameter of a model type: its name, default and what it means.
struct ModelParameter {
    std::string_view name;
    double fallback;
    std::string_view help;
    std::vector<std::string_view> aliases = {};
};

// A model type: the letter ("D"), what it models, its parameters, the
// ngspice parameters it accepts but does not model (a warning names them),
// and descriptive entries of vendors' libraries that no simulator models
// (taken silently, their values not even read: MFG=OnSemi is a word).
struct ModelType {
    std::string_view key;
    std::string_view summary;
    std::vector<ModelParameter> parameters;
    std::vector<std::string_view> ignored;
    std::vector<std::string_view> descriptive;
};

// The model types gravelsim knows, in one list (src/elaborate/model_card.cpp).
const std::vector<ModelType>& model_types();

}  // namespace gravelsim
