#pragma once
// Internal to the library front ends (driver, api): each analysis run into its own table.
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gravelsim/analysis/stop_request.hpp"
#include "gravelsim/circuit/circuit.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "gravelsim/output/csv_writer.hpp"

namespace gravelsim {

struct RunReport {
    std::FILE* messages;
    bool print_stats;
    // Where given, warnings (and failed measurements) are collected here, one
    // message each, instead of printed: the library's in-memory front end.
    std::vector<std::string>* warnings = nullptr;
};

// Each throws SimulationError when its analysis fails.
void write_operating_point(const MnaSystem& system, TableWriter& writer, const RunReport& report);
// Returns the .meas tran results, in the order of Circuit::measurements (NaN
// for one that failed, reported on report.messages). With no writer the
// waveforms are not written (a sweep point keeps only its measurements).
// If the run fails or `stop` interrupts it, every row computed so far has
// reached the writer before the exception leaves.
std::vector<double> write_transient(Circuit& circuit, const MnaSystem& system, TableWriter* writer,
                                    const RunReport& report, const StopRequest* stop = nullptr);
// Prints "name = value" (or "name = failed") for the .meas tran results,
// then the .meas ac, the .meas psd and the .meas dc ones, and writes them
// as rows of `writer` when given.
void write_measurements(const Circuit& circuit, const std::vector<double>& tran_results,
                        const std::vector<double>& ac_results, const std::vector<double>& psd_results,
                        TableWriter* writer, const RunReport& report, const std::vector<double>& dc_results = {});
// What one point of a .dc TEMP or PARAM sweep sets when the front end
// elaborates its netlist again: the circuit temperature, the parameters.
struct DcPointSettings {
    std::optional<double> temperature;
    std::vector<std::pair<std::string, double>> parameters;  // lower-case names
};
// The netlist elaborated at one such point (throws on bad input).
using DcElaboration = std::function<std::unique_ptr<Circuit>(const DcPointSettings&)>;
// The .dc table (dc_outputs.cpp; without .print dc every node voltage and
// branch current; without a writer none) and the .meas dc results, in the
// order of Circuit::dc_measurements, over the first inner sweep. A TEMP or
// PARAM axis elaborates through `elaborate_at` at each of its values.
std::vector<double> write_dc(const MnaSystem& system, TableWriter* writer, const RunReport& report,
                             const DcElaboration& elaborate_at = {});
// The outcomes of a run's recorder, each failure reported (as ngspice
// reports "... failed"): the values, NaN where one failed.
std::vector<double> reported_measurements(const MeasurementRecorder& recorder, const RunReport& report);
// Without .print ac, the magnitude of every node voltage: vm(node) columns.
void add_default_ac_outputs(Circuit& circuit);
// Returns the .meas ac results, in the order of Circuit::ac_measurements.
std::vector<double> write_ac(const MnaSystem& system, TableWriter& writer, const RunReport& report);
// The .psd table on its grid (psd_outputs.cpp; without a writer none: a
// sweep point), and the .meas psd results in the order of
// Circuit::psd_measurements.
std::vector<double> write_psd(const MnaSystem& system, TableWriter* writer, const RunReport& report);
// The .meas psd results alone, each integral to `relative_tolerance`
// (the sensitivities' differences need it far below write_psd's 1e-8).
std::vector<double> measure_psd(const MnaSystem& system, double relative_tolerance);
void write_modes(const MnaSystem& system, TableWriter& writer, const RunReport& report);

}  // namespace gravelsim
