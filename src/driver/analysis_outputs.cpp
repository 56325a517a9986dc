#include "analysis_outputs.hpp"

#include <cmath>

#include <fmt/format.h>

#include "gravelsim/analysis/ac.hpp"
#include "gravelsim/analysis/modes.hpp"
#include "gravelsim/analysis/operating_point.hpp"
#include "gravelsim/analysis/ride_summary.hpp"
#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/analysis/transient.hpp"
#include "gravelsim/output/pipelined_writer.hpp"

namespace gravelsim {
namespace {

class CsvSink final : public TransientSink {
public:
    CsvSink(const Circuit& circuit, PipelinedCsvWriter* writer, MeasurementRecorder& measurements)
        : circuit_(circuit), writer_(writer), measurements_(measurements), values_(circuit.outputs.size()) {}
    void row(const SolutionView& s, const SourceContext& ctx) override {
        measurements_.row(s, ctx);
        if (writer_ == nullptr) return;
        for (std::size_t i = 0; i < values_.size(); ++i) values_[i] = circuit_.outputs[i].probe->value(s, ctx);
        writer_->push(s.t, values_);
    }
    bool needs_rates() const override {
        if (measurements_.needs_rates()) return true;
        if (writer_ == nullptr) return false;
        for (const auto& column : circuit_.outputs)
            if (column.probe->needs_rates()) return true;
        return false;
    }
    std::optional<ReadSet> reads(std::size_t unknowns) const override {
        ReadSet reads(unknowns);
        if (!measurements_.add_reads(reads)) return std::nullopt;
        if (writer_ != nullptr)
            for (const auto& column : circuit_.outputs)
                if (!column.probe->add_reads(reads)) return std::nullopt;
        return reads;
    }

private:
    const Circuit& circuit_;
    PipelinedCsvWriter* writer_;
    MeasurementRecorder& measurements_;
    std::vector<double> values_;
};

// Without .print tran, every node voltage and branch current is written.
class AcCsvSink final : public AcSink {
public:
    AcCsvSink(const Circuit& circuit, std::optional<double> wavelength, TableWriter& writer,
              AcMeasurementRecorder& measurements)
        : circuit_(circuit), wavelength_(wavelength), writer_(writer), measurements_(measurements) {}
    void row(double f, std::span<const std::complex<double>> x) override {
        measurements_.row(f, x);
        values_.clear();
        if (wavelength_) values_.push_back(f * *wavelength_);
        const double omega = 2.0 * 3.14159265358979323846 * f;
        for (const auto& column : circuit_.ac_outputs) values_.push_back(column.probe->value(omega, x));
        writer_.write_row(f, values_);
    }

private:
    const Circuit& circuit_;
    std::optional<double> wavelength_;
    TableWriter& writer_;
    AcMeasurementRecorder& measurements_;
    std::vector<double> values_;
};

void warn(const RunReport& report, const std::string& warning) {
    if (report.warnings != nullptr) report.warnings->push_back(warning);
    else if (report.messages != nullptr)
        std::fputs(fmt::format("gravelsim: warning: {}\n", warning).c_str(), report.messages);
}

// Failed measurements name their card; the run goes on, as in ngspice.
std::vector<double> reported(const MeasurementRecorder::Outcomes& outcomes, const RunReport& report) {
    for (const auto& failure : outcomes.failures) {
        const std::string text = fmt::format("{}; its result is nan (failed)", failure);
        if (report.warnings != nullptr) report.warnings->push_back(text);
        else if (report.messages != nullptr) std::fputs((text + "\n").c_str(), report.messages);
    }
    return outcomes.values;
}

std::string node_name(const Circuit& circuit, Unknown u) {
    const std::string& label = circuit.unknown_name(u);
    return label.substr(2, label.size() - 3);
}

}  // namespace

void write_operating_point(const MnaSystem& system, TableWriter& writer, const RunReport& report) {
    const Circuit& circuit = system.circuit();
    HeldOperatingPoint op = solve_held_operating_point(system, circuit.analysis.initial_conditions, 0.0);
    for (const auto& w : op.warnings) warn(report, w);
    std::vector<double> x = std::move(op.x);
    writer.write_header({"quantity", "value"});
    SolutionView view{0.0, x, {}, {}};
    SourceContext ctx{0.0, nullptr};
    for (std::size_t u = 0; u < circuit.unknown_count(); ++u) {
        auto unknown = static_cast<Unknown>(u);
        if (circuit.is_node(unknown)) writer.write_labeled_row(circuit.unknown_name(unknown), std::span<const double>(&x[u], 1));
    }
    for (const auto& e : circuit.elements()) {
        if (auto i = e->current(view, ctx)) {
            double value = *i;
            writer.write_labeled_row("i(" + e->name() + ")", std::span<const double>(&value, 1));
        }
    }
}

std::vector<double> write_transient(Circuit& circuit, const MnaSystem& system, TableWriter* writer,
                                    const RunReport& report, const StopRequest* stop) {
    MeasurementRecorder measurements(circuit.measurements);
    std::optional<PipelinedCsvWriter> pipeline;
    if (writer != nullptr) {
        if (circuit.outputs.empty()) circuit.add_every_signal_output();
        std::vector<std::string> header{"time"};
        for (const auto& column : circuit.outputs) header.push_back(column.header);
        writer->write_header(header);
        pipeline.emplace(*writer, circuit.outputs.size());
    }
    CsvSink sink(circuit, pipeline ? &*pipeline : nullptr, measurements);
    TransientStats stats;
    try {
        stats = run_transient(system, circuit.analysis, sink, stop);
    } catch (...) {
        // The rows computed before a failure or an interruption reach the
        // writer, so that --keep-partial can keep them; without it the writer
        // drops them with its temporary file.
        if (pipeline) pipeline->finish();
        throw;
    }
    if (pipeline) pipeline->finish();
    for (const auto& warning : stats.warnings) warn(report, warning);
    if (report.messages != nullptr && report.print_stats)
        for (const auto& note : stats.notes) std::fputs(fmt::format("gravelsim: {}\n", note).c_str(), report.messages);
    if (report.print_stats) {
        std::fputs(fmt::format("gravelsim: {} unknowns, {} solver, {} steps, {} residuals, {} Jacobians, {} error-test "
                               "failures, {} rows\n",
                               system.size(), stats.linear_solver, stats.steps, stats.residual_evaluations,
                               stats.jacobian_evaluations, stats.error_test_failures, stats.rows)
                       .c_str(),
                   report.messages);
    }
    return reported_measurements(measurements, report);
}

void write_measurements(const Circuit& circuit, const std::vector<double>& tran_results,
                        const std::vector<double>& ac_results, const std::vector<double>& psd_results,
                        TableWriter* writer, const RunReport& report, const std::vector<double>& dc_results) {
    if (writer != nullptr) writer->write_header({"name", "value"});
    auto write = [&](const auto& measurements, const std::vector<double>& results) {
        for (std::size_t i = 0; i < results.size() && i < measurements.size(); ++i) {
            const std::string& name = measurements[i].name;
            const std::string value = std::isnan(results[i]) ? "failed" : format_number(results[i]);
            if (report.messages != nullptr) std::fputs(fmt::format("{} = {}\n", name, value).c_str(), report.messages);
            if (writer != nullptr) writer->write_labeled_row(name, std::span<const double>(&results[i], 1));
        }
    };
    write(circuit.measurements, tran_results);
    write(circuit.ac_measurements, ac_results);
    write(circuit.psd_measurements, psd_results);
    write(circuit.dc_measurements, dc_results);
}

std::vector<double> reported_measurements(const MeasurementRecorder& recorder, const RunReport& report) {
    try {
        return reported(recorder.outcomes(), report);
    } catch (const comfort::SignalError& e) {
        throw SimulationError(e.what());
    }
}

void add_default_ac_outputs(Circuit& circuit) {
    if (!circuit.ac_outputs.empty()) return;
    for (std::size_t u = 0; u < circuit.unknown_count(); ++u) {
        auto unknown = static_cast<Unknown>(u);
        if (!circuit.is_node(unknown)) continue;
        circuit.ac_outputs.push_back({"vm(" + node_name(circuit, unknown) + ")",
                                      make_node_ac_probe(AcQuantity::voltage, AcPart::magnitude, unknown, ground)});
    }
}

std::vector<double> write_ac(const MnaSystem& system, TableWriter& writer, const RunReport& report) {
    // Circuit is owned by the caller; default probes are added here only for the table.
    auto& circuit = const_cast<Circuit&>(system.circuit());
    add_default_ac_outputs(circuit);
    const AcSpec& spec = *circuit.analysis.ac;
    std::vector<std::string> header{"frequency"};
    if (spec.wavelength) header.push_back("speed");
    for (const auto& column : circuit.ac_outputs) header.push_back(column.header);
    writer.write_header(header);
    AcMeasurementRecorder measurements(circuit.ac_measurements);
    AcCsvSink sink(circuit, spec.wavelength, writer, measurements);
    run_ac(system, spec, sink);
    return reported(measurements.outcomes(), report);
}

void write_modes(const MnaSystem& system, TableWriter& writer, const RunReport& report) {
    const Circuit& circuit = system.circuit();
    std::vector<Mode> modes = compute_modes(system);
    std::vector<std::string> header{"mode", "natural_hz", "damped_hz", "damping_ratio"};
    std::vector<Unknown> nodes;
    for (std::size_t u = 0; u < circuit.unknown_count(); ++u) {
        if (circuit.is_node(static_cast<Unknown>(u))) {
            nodes.push_back(static_cast<Unknown>(u));
            header.push_back("shape " + circuit.unknown_name(static_cast<Unknown>(u)));
        }
    }
    writer.write_header(header);
    std::vector<double> values;
    for (std::size_t k = 0; k < modes.size(); ++k) {
        const Mode& m = modes[k];
        values = {m.natural_hz, m.damped_hz, m.damping_ratio};
        for (Unknown u : nodes) values.push_back(m.shape[static_cast<std::size_t>(u)]);
        writer.write_row(static_cast<double>(k + 1), values);
        if (report.messages == nullptr) continue;  // the table alone (the library's in-memory front end)
        std::string shape;
        for (Unknown u : nodes)
            shape += fmt::format("{}{} {:+.3f}", shape.empty() ? "" : ", ", node_name(circuit, u), m.shape[static_cast<std::size_t>(u)]);
        std::fputs(fmt::format("gravelsim: mode {}: {:.6g} Hz, damping ratio {:.4g}{}; shape {}\n", k + 1,
                               m.natural_hz, m.damping_ratio, m.label.empty() ? "" : " (" + m.label + ")", shape)
                       .c_str(),
                   report.messages);
    }
    if (report.messages == nullptr) return;
    for (const BodyRide& ride : ride_summary(system, modes))
        for (const std::string& line : describe_ride(ride, circuit, modes))
            std::fputs(fmt::format("gravelsim: {}\n", line).c_str(), report.messages);
}

}  // namespace gravelsim
