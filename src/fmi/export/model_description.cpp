#include "model_description.hpp"

#include <fmt/format.h>

#include "unit_definitions.hpp"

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
    std::string unit;        // empty where none is declared
};

std::string description(const api::CoSimulationInterface::Label& label, const std::string& otherwise) {
    return fmt::format("description=\"{}\"", escaped(label.description.empty() ? otherwise : label.description));
}

std::string unit(const api::CoSimulationInterface::Label& label) {
    return declarable_unit(label.unit) ? label.unit : std::string();
}

VariableAttributes attributes_of(const api::FmuVariable& v, const api::CoSimulationInterface& interface) {
    switch (v.kind) {
    case api::FmuVariableKind::parameter: {
        // Tunable where a new value only moves values (the integration
        // restarts from the state reached); fixed where it would change the
        // network's structure, which only a new start allows.
        const auto& p = interface.parameters[v.index];
        return {fmt::format("causality=\"parameter\" variability=\"{}\" initial=\"exact\" {}",
                            p.tunable ? "tunable" : "fixed", description(p.label, "top-level .param")),
                number(p.value), unit(p.label)};
    }
    case api::FmuVariableKind::calculated_parameter: {
        const auto& p = interface.parameters[v.index];
        return {fmt::format("causality=\"calculatedParameter\" variability=\"fixed\" initial=\"calculated\" {}",
                            description(p.label, "top-level .param defined by an expression")),
                {}, unit(p.label)};
    }
    case api::FmuVariableKind::input: {
        const auto& input = interface.inputs[v.index];
        return {fmt::format("causality=\"input\" variability=\"continuous\" {}",
                            description(input.label, "the value of independent source " + v.name)),
                number(input.start), unit(input.label)};
    }
    case api::FmuVariableKind::output: {
        const auto& output = interface.outputs[v.index];
        return {fmt::format("causality=\"output\" variability=\"continuous\" initial=\"calculated\" {}",
                            description(output.label, ".print tran column")),
                {}, unit(output.label)};
    }
    }
    return {};
}

std::string variable_xml(const api::FmuVariable& v, const api::CoSimulationInterface& interface) {
    const VariableAttributes a = attributes_of(v, interface);
    std::string real = "<Real";
    if (!a.start.empty()) real += fmt::format(" start=\"{}\"", a.start);
    if (!a.unit.empty()) real += fmt::format(" unit=\"{}\"", escaped(a.unit));
    real += "/>";
    return fmt::format("    <ScalarVariable name=\"{}\" valueReference=\"{}\" {}>\n      {}\n    </ScalarVariable>\n",
                       escaped(v.name), v.value_reference, a.attributes, real);
}

std::string variable_fmi3_xml(const api::FmuVariable& v, const api::CoSimulationInterface& interface) {
    const VariableAttributes a = attributes_of(v, interface);
    const std::string start = a.start.empty() ? "" : fmt::format(" start=\"{}\"", a.start);
    const std::string declared = a.unit.empty() ? "" : fmt::format(" unit=\"{}\"", escaped(a.unit));
    return fmt::format("    <Float64 name=\"{}\" valueReference=\"{}\" {}{}{}/>\n", escaped(v.name), v.value_reference,
                       a.attributes, declared, start);
}

// Every unit a variable carries, each once, in the variables' order.
std::string units_xml(const api::CoSimulationInterface& interface, const std::vector<api::FmuVariable>& variables,
                      std::vector<std::string> used = {}) {
    for (const auto& v : variables) used.push_back(attributes_of(v, interface).unit);
    return unit_definitions_xml(used);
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
    xml += units_xml(interface, variables, {"s"});  // the independent variable's
    xml += "  <LogCategories>\n    <Category name=\"logStatusWarning\"/>\n    <Category name=\"logStatusError\"/>\n"
           "  </LogCategories>\n";
    xml += fmt::format("  <DefaultExperiment startTime=\"0\" stopTime=\"{}\" tolerance=\"{}\" stepSize=\"{}\"/>\n",
                       number(interface.tstop), number(interface.reltol), number(interface.tstep));
    xml += "  <ModelVariables>\n";
    xml += fmt::format("    <Float64 name=\"time\" valueReference=\"{}\" causality=\"independent\" "
                       "variability=\"continuous\" description=\"simulation time\" unit=\"s\"/>\n",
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
    xml += units_xml(interface, variables);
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
