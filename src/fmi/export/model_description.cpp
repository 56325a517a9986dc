#include "model_description.hpp"

#include <fmt/format.h>

namespace gravelsim::fmi {
namespace {

std::string escaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&apos;"; break;
        default: out += c;
        }
    }
    return out;
}

std::string number(double v) { return fmt::format("{:.17g}", v); }

// What FMI 2.0 and 3.0 both say of a variable; only the XML around it differs.
struct VariableAttributes {
    std::string attributes;  // causality, variability, initial, description
    std::string start;       // empty where the variable has no start value
};

VariableAttributes attributes_of(const api::FmuVariable& v, const api::CoSimulationInterface& interface) {
    switch (v.kind) {
    case api::FmuVariableKind::parameter:
        // Fixed: a changed stiffness is a new elaboration, which only the start allows.
        return {"causality=\"parameter\" variability=\"fixed\" initial=\"exact\" description=\"top-level .param\"",
                number(interface.parameters[v.index].value)};
    case api::FmuVariableKind::calculated_parameter:
        return {"causality=\"calculatedParameter\" variability=\"fixed\" initial=\"calculated\" "
                "description=\"top-level .param defined by an expression\"",
                {}};
    case api::FmuVariableKind::input:
        return {fmt::format("causality=\"input\" variability=\"continuous\" description=\"the value of independent "
                            "source {}\"",
                            escaped(v.name)),
                number(interface.inputs[v.index].start)};
    case api::FmuVariableKind::output:
        return {"causality=\"output\" variability=\"continuous\" initial=\"calculated\" description=\".print tran "
                "column\"",
                {}};
    }
    return {};
}

std::string variable_xml(const api::FmuVariable& v, const api::CoSimulationInterface& interface) {
    const VariableAttributes a = attributes_of(v, interface);
    const std::string real = a.start.empty() ? "<Real/>" : fmt::format("<Real start=\"{}\"/>", a.start);
    return fmt::format("    <ScalarVariable name=\"{}\" valueReference=\"{}\" {}>\n      {}\n    </ScalarVariable>\n",
                       escaped(v.name), v.value_reference, a.attributes, real);
}

std::string variable_fmi3_xml(const api::FmuVariable& v, const api::CoSimulationInterface& interface) {
    const VariableAttributes a = attributes_of(v, interface);
    const std::string start = a.start.empty() ? "" : fmt::format(" start=\"{}\"", a.start);
    return fmt::format("    <Float64 name=\"{}\" valueReference=\"{}\" {}{}/>\n", escaped(v.name), v.value_reference,
                       a.attributes, start);
}

}  // namespace

std::string model_description_fmi3_xml(const ModelDescriptionInput& model, const api::CoSimulationInterface& interface,
                                       const std::vector<api::FmuVariable>& variables) {
    std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    xml += fmt::format("<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{}\" instantiationToken=\"{}\" "
                       "description=\"{}\" generationTool=\"gravelsim {}\" variableNamingConvention=\"flat\">\n",
                       escaped(model.model_name), model.guid, escaped(model.description), GRAVELSIM_VERSION);
    xml += fmt::format("  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" "
                       "canGetAndSetFMUState=\"false\" canSerializeFMUState=\"false\" "
                       "providesDirectionalDerivatives=\"false\" providesAdjointDerivatives=\"false\" "
                       "hasEventMode=\"false\"/>\n",
                       model.model_identifier);
    xml += "  <LogCategories>\n    <Category name=\"logStatusWarning\"/>\n    <Category name=\"logStatusError\"/>\n"
           "  </LogCategories>\n";
    xml += fmt::format("  <DefaultExperiment startTime=\"0\" stopTime=\"{}\" tolerance=\"{}\" stepSize=\"{}\"/>\n",
                       number(interface.tstop), number(interface.reltol), number(interface.tstep));
    xml += "  <ModelVariables>\n";
    xml += fmt::format("    <Float64 name=\"time\" valueReference=\"{}\" causality=\"independent\" "
                       "variability=\"continuous\" description=\"simulation time\"/>\n",
                       variables.size());
    for (const auto& v : variables) xml += variable_fmi3_xml(v, interface);
    xml += "  </ModelVariables>\n  <ModelStructure>\n";
    for (const auto& v : variables)
        if (v.kind == api::FmuVariableKind::output)
            xml += fmt::format("    <Output valueReference=\"{}\"/>\n", v.value_reference);
    for (const auto& v : variables)
        if (v.kind == api::FmuVariableKind::output || v.kind == api::FmuVariableKind::calculated_parameter)
            xml += fmt::format("    <InitialUnknown valueReference=\"{}\"/>\n", v.value_reference);
    xml += "  </ModelStructure>\n</fmiModelDescription>\n";
    return xml;
}

std::string model_description_xml(const ModelDescriptionInput& model, const api::CoSimulationInterface& interface,
                                  const std::vector<api::FmuVariable>& variables) {
    std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    xml += fmt::format("<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\" description=\"{}\" "
                       "generationTool=\"gravelsim {}\" variableNamingConvention=\"flat\" "
                       "numberOfEventIndicators=\"0\">\n",
                       escaped(model.model_name), model.guid, escaped(model.description), GRAVELSIM_VERSION);
    xml += fmt::format("  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" "
                       "canInterpolateInputs=\"true\" maxOutputDerivativeOrder=\"0\" "
                       "canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\" "
                       "canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>\n",
                       model.model_identifier);
    xml += "  <LogCategories>\n    <Category name=\"logStatusWarning\"/>\n    <Category name=\"logStatusError\"/>\n"
           "  </LogCategories>\n";
    xml += fmt::format("  <DefaultExperiment startTime=\"0\" stopTime=\"{}\" tolerance=\"{}\" stepSize=\"{}\"/>\n",
                       number(interface.tstop), number(interface.reltol), number(interface.tstep));
    xml += "  <ModelVariables>\n";
    for (const auto& v : variables) xml += variable_xml(v, interface);
    xml += "  </ModelVariables>\n  <ModelStructure>\n";
    // Unknown@index is the 1-based position in ModelVariables; without a
    // dependencies attribute an unknown depends on every known.
    std::string outputs, initial;
    for (const auto& v : variables) {
        if (v.kind == api::FmuVariableKind::output)
            outputs += fmt::format("      <Unknown index=\"{}\"/>\n", v.value_reference + 1);
        if (v.kind == api::FmuVariableKind::output || v.kind == api::FmuVariableKind::calculated_parameter)
            initial += fmt::format("      <Unknown index=\"{}\"/>\n", v.value_reference + 1);
    }
    if (!outputs.empty()) xml += "    <Outputs>\n" + outputs + "    </Outputs>\n";
    if (!initial.empty()) xml += "    <InitialUnknowns>\n" + initial + "    </InitialUnknowns>\n";
    xml += "  </ModelStructure>\n</fmiModelDescription>\n";
    return xml;
}

}  // namespace gravelsim::fmi
