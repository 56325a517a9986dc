#pragma once
// modelDescription.xml of a gravelsim FMU (FMI 2.0, Co-Simulation).
#include <string>
#include <vector>

#include "gravelsim/driver/cosimulation.hpp"
#include "gravelsim/driver/fmu_manifest.hpp"

namespace gravelsim::fmi {

struct ModelDescriptionInput {
    std::string model_name;
    std::string model_identifier;
    std::string guid;
    std::string description;
};

// FMI 2.0.
std::string model_description_xml(const ModelDescriptionInput& model, const api::CoSimulationInterface& interface,
                                  const std::vector<api::FmuVariable>& variables);

// FMI 3.0: the same variables as Float64, and the independent variable
// `time` at value reference variables.size().
std::string model_description_fmi3_xml(const ModelDescriptionInput& model, const api::CoSimulationInterface& interface,
                                       const std::vector<api::FmuVariable>& variables);

}  // namespace gravelsim::fmi
