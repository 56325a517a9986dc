#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gravelsim/circuit/ac_probe.hpp"
#include "gravelsim/circuit/analysis_spec.hpp"
#include "gravelsim/circuit/measurement.hpp"
#include "gravelsim/circuit/netlist_notes.hpp"
#include "gravelsim/circuit/element.hpp"
#include "gravelsim/circuit/probe.hpp"
#include "gravelsim/circuit/road_spectrum.hpp"
#include "gravelsim/util/name_index.hpp"

namespace gravelsim {

// The elaborated, flat network: unknowns, elements and what to compute.
// Unknowns are numbered as they are created (nodes and branch currents
// interleaved); MNA needs no particular order.
class Circuit {
public:
    // The node's unknown, created on first use; "0" and "gnd" are ground.
    Unknown node(std::string_view lower_name);
    [[nodiscard]] std::optional<Unknown> find_node(std::string_view lower_name) const;
    // A branch-current unknown named like its probe ("i(v1)").
    Unknown add_branch(std::string label);

    [[nodiscard]] std::size_t unknown_count() const { return unknown_names_.size(); }
    [[nodiscard]] const std::string& unknown_name(Unknown u) const { return unknown_names_.at(static_cast<std::size_t>(u)); }
    [[nodiscard]] bool is_node(Unknown u) const { return is_node_.at(static_cast<std::size_t>(u)); }
    [[nodiscard]] std::vector<std::string> node_names() const;

    // Returns false (and keeps the first) if the name is taken.
    bool add_element(std::unique_ptr<Element> element);
    [[nodiscard]] const Element* find_element(std::string_view lower_name) const;
    [[nodiscard]] const std::vector<std::unique_ptr<Element>>& elements() const { return elements_; }
    [[nodiscard]] std::vector<std::unique_ptr<Element>>& elements() { return elements_; }
    [[nodiscard]] std::vector<std::string> element_names() const;

    AnalysisSpec analysis;
    // The top-level .param values as elaborated (overrides applied), in
    // order; `derived` where the netlist's value is an expression rather
    // than a number (an FMU declares those as calculated parameters).
    struct ParameterValue {
        std::string name;
        double value;
        bool derived;
        SourceLoc loc{};  // its name on the .param card: an FMU's description is the comment there
    };
    std::vector<ParameterValue> parameters;
    // Files the cards read (curve tables, CSV roads), as opened.
    std::vector<std::string> data_files;
    std::vector<OutputColumn> outputs;  // .print tran columns, in order
    // Appends every node voltage, then every branch current, as columns:
    // the table without any .print tran, and `.print tran all`'s.
    void add_every_signal_output();
    // The same columns appended to another table (.print dc all, .dc without .print dc).
    void add_every_signal_column(std::vector<OutputColumn>& into) const;
    // Signals whose running integral the integrator carries along (x(node),
    // e(element)); IntegralProbe q reads the integral of integrands[q].
    std::vector<ProbePtr> integrands;
    std::vector<OutputColumn> dc_outputs;    // .print dc columns, in order
    std::vector<Measurement> dc_measurements;  // .meas dc, in order (abscissa: the inner sweep)
    std::vector<AcOutputColumn> ac_outputs;  // .print ac columns, in order
    std::vector<Measurement> measurements;   // .meas tran, in order
    std::vector<Measurement> ac_measurements;  // .meas ac, in order
    std::vector<AcOutputColumn> psd_outputs;          // .print psd columns, in order
    std::vector<PsdMeasurement> psd_measurements;     // .meas psd, in order
    // The spectra of the iso8608 roads by lower-case name (.psd's inputs);
    // a road of another type has none.
    std::map<std::string, RoadSpectrum> road_spectra;
    NetlistNotes notes;  // for the model checks

    // Unknowns from this index on are solved with the others but left out
    // of the integrator's error test: the sensitivities appended by
    // SensitivityNetwork, whose steps the network's own accuracy sets
    // (IDAS's errconS = false, its default).
    std::size_t error_tested_unknowns = static_cast<std::size_t>(-1);

    static bool is_ground_name(std::string_view lower_name);

private:
    // The name a node's unknown label "v(name)" carries.
    [[nodiscard]] std::string_view node_name_of(std::uint32_t unknown) const {
        std::string_view label = unknown_names_[unknown];
        return label.substr(2, label.size() - 3);
    }
    [[nodiscard]] std::string_view element_name_of(std::uint32_t index) const { return elements_[index]->name(); }

    NameIndex nodes_;  // node name -> its unknown
    std::vector<std::string> unknown_names_;
    std::vector<bool> is_node_;
    std::vector<std::unique_ptr<Element>> elements_;
    NameIndex element_index_;  // element name -> index into elements_
};

}  // namespace gravelsim
