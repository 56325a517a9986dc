#pragma once
// Internal to the command line's run: a .dc TEMP or PARAM sweep elaborates
// the netlist again at each of its values (DcElaboration, analysis_outputs.hpp).
#include <vector>

#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/elaborate/elaborator.hpp"
#include "gravelsim/netlist/ast.hpp"
#include "analysis_outputs.hpp"

namespace gravelsim {

// Whether the netlist's .dc sweeps TEMP or a PARAM: its syntax tree must
// then outlive the first elaboration (elaborate, not elaborate_consuming).
bool dc_reelaborates(const netlist::Netlist& parsed);

// The netlist elaborated as the run elaborated it (`given`: its --param
// overrides), with one point's temperature and parameters over it. Bad
// input at a point (a value an element refuses) throws SimulationError with
// the rendered diagnostics. `parsed` and `sources` must outlive the result.
DcElaboration dc_elaboration(const netlist::Netlist& parsed, std::vector<ParameterOverride> given,
                             const SourceManager& sources, bool strict);

}  // namespace gravelsim
