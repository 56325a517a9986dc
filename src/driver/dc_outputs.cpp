// .dc's table and its .meas dc results, from the analysis (analysis/dc_sweep.hpp).
#include <algorithm>
#include <numeric>
#include <optional>

#include <fmt/format.h>

#include "analysis_outputs.hpp"
#include "gravelsim/analysis/dc_sweep.hpp"
#include "gravelsim/analysis/simulation_error.hpp"

namespace gravelsim {
namespace {

// The table's rows as the sweep runs; the solutions of the first inner
// sweep are kept for the measurements, which read them in ascending order
// of the swept value (a descending sweep is measured as ngspice measures
// it, over its abscissa, not over its order).
class DcTableSink final : public DcSink {
public:
    DcTableSink(TableWriter* writer, bool keep_first_sweep) : writer_(writer), keep_(keep_first_sweep) {}

    void row(std::span<const double> sweep, const SolutionView& s, const SourceContext& ctx,
             const MnaSystem& system) override {
        if (writer_ != nullptr) {
            values_.assign(sweep.begin() + 1, sweep.end());
            for (const auto& column : system.circuit().dc_outputs) values_.push_back(column.probe->value(s, ctx));
            writer_->write_row(sweep[0], values_);
        }
        if (!keep_) return;
        // The first inner sweep ends where its outer value changes.
        if (!first_outer_) first_outer_ = sweep.size() > 1 ? sweep[1] : 0.0;
        if (sweep.size() > 1 && sweep[1] != *first_outer_) {
            keep_ = false;
            return;
        }
        kept_.push_back({sweep[0], std::vector<double>(s.x.begin(), s.x.end()),
                         std::vector<SweptSource>(ctx.swept.begin(), ctx.swept.end())});
    }

    void measure(MeasurementRecorder& recorder) {
        std::stable_sort(kept_.begin(), kept_.end(), [](const Kept& a, const Kept& b) { return a.at < b.at; });
        for (const Kept& k : kept_) {
            SourceContext ctx{0.0, nullptr, true};
            ctx.swept = k.swept;
            recorder.row(SolutionView{k.at, k.x, {}, {}}, ctx);
        }
    }

private:
    struct Kept {
        double at;
        std::vector<double> x;
        std::vector<SweptSource> swept;
    };
    TableWriter* writer_;
    bool keep_;
    std::optional<double> first_outer_;
    std::vector<Kept> kept_;
    std::vector<double> values_;
};

// The networks of a TEMP or PARAM sweep, each elaborated at its point. The
// one before the newest stays alive: the sweep compares their unknowns.
class DcElaborations {
public:
    DcElaborations(const DcSpec& spec, const DcElaboration& elaborate_at, bool default_columns)
        : spec_(spec), elaborate_at_(elaborate_at), default_columns_(default_columns) {}

    const MnaSystem& at(std::span<const double> values) {
        DcPointSettings settings;
        for (std::size_t a = 0; a < spec_.axes.size(); ++a) {
            if (spec_.axes[a].kind == DcAxis::Kind::temperature) settings.temperature = values[a];
            if (spec_.axes[a].kind == DcAxis::Kind::parameter) settings.parameters.emplace_back(spec_.axes[a].source, values[a]);
        }
        Built next;
        next.circuit = elaborate_at_(settings);
        // The header was written from the first network's default columns; each network gets the same.
        if (default_columns_ && next.circuit->dc_outputs.empty()) next.circuit->add_every_signal_column(next.circuit->dc_outputs);
        next.system = std::make_unique<MnaSystem>(*next.circuit);
        previous_.system.reset();  // before the circuit it reads
        previous_ = std::move(current_);
        current_ = std::move(next);
        return *current_.system;
    }

private:
    struct Built {
        std::unique_ptr<Circuit> circuit;
        std::unique_ptr<MnaSystem> system;  // over *circuit, so declared after it (destroyed first)
    };
    const DcSpec& spec_;
    const DcElaboration& elaborate_at_;
    bool default_columns_;
    Built previous_, current_;
};

}  // namespace

std::vector<double> write_dc(const MnaSystem& system, TableWriter* writer, const RunReport& report,
                             const DcElaboration& elaborate_at) {
    // Circuit is owned by the caller; default probes are added here only for the table.
    auto& circuit = const_cast<Circuit&>(system.circuit());
    const DcSpec& spec = *circuit.analysis.dc;
    if (writer != nullptr) {
        if (circuit.dc_outputs.empty()) circuit.add_every_signal_column(circuit.dc_outputs);
        std::vector<std::string> header;
        for (const DcAxis& axis : spec.axes) header.push_back(axis.source);
        for (const auto& column : circuit.dc_outputs) header.push_back(column.header);
        writer->write_header(header);
    }
    DcTableSink sink(writer, !circuit.dc_measurements.empty());
    DcNetworkAt network_at;
    std::optional<DcElaborations> elaborations;
    if (spec.reelaborates() && elaborate_at) {
        elaborations.emplace(spec, elaborate_at, writer != nullptr);
        network_at = [&](std::span<const double> values) -> const MnaSystem& { return elaborations->at(values); };
    }
    run_dc(system, spec, sink, network_at);
    MeasurementRecorder measurements(circuit.dc_measurements);
    sink.measure(measurements);
    return reported_measurements(measurements, report);
}

}  // namespace gravelsim
