#include "support/simulate.hpp"
#include "support/elaborate_named.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gravelsim/analysis/transient.hpp"
#include "gravelsim/checks/model_checks.hpp"
#include "gravelsim/elaborate/elaborator.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "gravelsim/mna/topology_check.hpp"
#include "gravelsim/netlist/parser.hpp"

namespace gravelsim::test_support {

std::size_t Table::column(const std::string& name) const {
    auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw std::out_of_range("no column '" + name + "'");
    return static_cast<std::size_t>(it - columns.begin());
}

std::vector<double> Table::values(const std::string& name) const {
    std::size_t c = column(name);
    std::vector<double> out;
    out.reserve(rows.size());
    for (const auto& r : rows) out.push_back(r[c]);
    return out;
}

std::unique_ptr<Elaborated> elaborate_text(const std::string& netlist, const std::vector<std::string>& params) {
    return elaborate_named("test.cir", netlist, params);
}

std::unique_ptr<Elaborated> elaborate_named(const std::string& name, const std::string& netlist,
                                            const std::vector<std::string>& params) {
    auto e = std::make_unique<Elaborated>();
    netlist::Netlist parsed = netlist::parse_text(name, netlist, e->sources, e->diags);
    ElaborationOptions options;
    options.sources = &e->sources;
    std::uint32_t file = e->sources.add("<command line>", "");
    for (const auto& p : params) {
        auto eq = p.find('=');
        options.overrides.push_back({p.substr(0, eq), netlist::Value{p.substr(eq + 1), SourceLoc{file, 1, 1, 1}}});
    }
    e->circuit = elaborate(parsed, options, e->diags);
    if (!e->diags.has_errors()) {
        const AnalysisSpec& spec = e->circuit->analysis;
        const bool needs_op = (spec.tran && !spec.tran->uic) || spec.op || spec.dc;
        const std::size_t before = e->diags.warning_count();
        const ModelCheckOutcome outcome = run_model_checks(*e->circuit, needs_op, e->diags);
        e->model_check_warnings = e->diags.warning_count() - before;
        check_topology(*e->circuit, needs_op, e->diags, outcome.floating_nodes);
    }
    return e;
}

namespace {
class TableSink final : public TransientSink {
public:
    TableSink(const Circuit& circuit, Table& table) : circuit_(circuit), table_(table) {}
    void row(const SolutionView& s, const SourceContext& ctx) override {
        std::vector<double> r{s.t};
        for (const auto& column : circuit_.outputs) r.push_back(column.probe->value(s, ctx));
        table_.rows.push_back(std::move(r));
    }
    // As the CLI's sink: the modal integrator then runs where the CLI's would.
    std::optional<ReadSet> reads(std::size_t unknowns) const override {
        ReadSet reads(unknowns);
        for (const auto& column : circuit_.outputs)
            if (!column.probe->add_reads(reads)) return std::nullopt;
        return reads;
    }

private:
    const Circuit& circuit_;
    Table& table_;
};
}  // namespace

Table simulate(const std::string& netlist, const std::vector<std::string>& params) {
    auto e = elaborate_text(netlist, params);
    Table table;
    if (e->diags.has_errors()) {
        ADD_FAILURE() << "netlist has errors:\n" << e->messages();
        return table;
    }
    // The tests' own netlists are correct ones: the model checks must have
    // nothing to say about them (their warnings are the point only of tests
    // that elaborate, never of those that simulate).
    if (e->model_check_warnings != 0) ADD_FAILURE() << "the model checks warn about the netlist:\n" << e->messages();
    table.columns.push_back("time");
    for (const auto& c : e->circuit->outputs) table.columns.push_back(c.header);
    MnaSystem system(*e->circuit);
    TableSink sink(*e->circuit, table);
    const TransientStats stats = run_transient(system, e->circuit->analysis, sink);
    table.notes = stats.notes;
    table.steps = stats.steps;
    return table;
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
    return worst;
}

double peak_abs(const std::vector<double>& a) {
    double peak = 0;
    for (double v : a) peak = std::max(peak, std::abs(v));
    return peak;
}

}  // namespace gravelsim::test_support
