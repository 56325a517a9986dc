#pragma once
// The unit and description an FMU declares for each of its variables, read
// off the elaborated circuit: units from what a column's probe measures, an
// input's source kind or the card option a parameter alone gives; the
// description from the comment on the card's line.
#include "gravelsim/circuit/circuit.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/driver/cosimulation.hpp"

namespace gravelsim::api::detail {

using Label = CoSimulationInterface::Label;

// The unit of the card option whose value is this parameter and nothing
// else (k={ks}: N/m), when every such option agrees.
Label parameter_label(const Circuit& circuit, const SourceManager& sources, const Circuit::ParameterValue& parameter);
Label input_label(const Circuit& circuit, const SourceManager& sources, const Element& source);
Label output_label(const Circuit& circuit, const SourceManager& sources, const OutputColumn& column);
// A running .meas statistic: its signal's unit (the integral's for INTEG:
// m of a velocity, J of a power), and the card's comment or what it is.
Label measurement_label(const Circuit& circuit, const SourceManager& sources, const Measurement& measurement);

}  // namespace gravelsim::api::detail
