#include "support/measure.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "gravelsim/analysis/ac.hpp"
#include "gravelsim/analysis/transient.hpp"
#include "gravelsim/circuit/measurement.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "support/simulate.hpp"

namespace gravelsim::test_support {
namespace {

class TranRecorderSink final : public TransientSink {
public:
    explicit TranRecorderSink(MeasurementRecorder& recorder) : recorder_(recorder) {}
    void row(const SolutionView& s, const SourceContext& ctx) override { recorder_.row(s, ctx); }
    bool needs_rates() const override { return recorder_.needs_rates(); }
    std::optional<ReadSet> reads(std::size_t unknowns) const override {
        ReadSet reads(unknowns);
        if (!recorder_.add_reads(reads)) return std::nullopt;
        return reads;
    }

private:
    MeasurementRecorder& recorder_;
};

class AcRecorderSink final : public AcSink {
public:
    explicit AcRecorderSink(AcMeasurementRecorder& recorder) : recorder_(recorder) {}
    void row(double f, std::span<const std::complex<double>> x) override { recorder_.row(f, x); }

private:
    AcMeasurementRecorder& recorder_;
};

void collect(const std::vector<Measurement>& measurements, const MeasurementRecorder::Outcomes& outcomes,
             Measured& out) {
    for (std::size_t i = 0; i < measurements.size(); ++i) out.values[measurements[i].name] = outcomes.values[i];
    out.failures.insert(out.failures.end(), outcomes.failures.begin(), outcomes.failures.end());
}

}  // namespace

double Measured::at(const std::string& name) const {
    auto it = values.find(name);
    if (it == values.end()) throw std::out_of_range("no measurement '" + name + "'");
    return it->second;
}

Measured measure(const std::string& netlist, const std::vector<std::string>& params) {
    auto e = elaborate_text(netlist, params);
    Measured out;
    if (e->diags.has_errors()) {
        ADD_FAILURE() << "netlist has errors:\n" << e->messages();
        return out;
    }
    Circuit& circuit = *e->circuit;
    MnaSystem system(circuit);
    if (circuit.analysis.tran) {
        MeasurementRecorder recorder(circuit.measurements);
        TranRecorderSink sink(recorder);
        run_transient(system, circuit.analysis, sink);
        collect(circuit.measurements, recorder.outcomes(), out);
    }
    if (circuit.analysis.ac) {
        AcMeasurementRecorder recorder(circuit.ac_measurements);
        AcRecorderSink sink(recorder);
        run_ac(system, *circuit.analysis.ac, sink);
        collect(circuit.ac_measurements, recorder.outcomes(), out);
    }
    return out;
}

}  // namespace gravelsim::test_support
