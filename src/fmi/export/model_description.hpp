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

std::string model_description_xml(const ModelDescriptionInput& model, const api::CoSimulationInterface& interface,
                                  const std::vector<api::FmuVariable>& variables);

}  // namespace gravelsim::fmi
