#include "support/dc_table.hpp"

#include <gtest/gtest.h>

#include "gravelsim/analysis/dc_sweep.hpp"
#include "gravelsim/driver/loaded_netlist.hpp"
#include "gravelsim/mna/mna_system.hpp"

namespace gravelsim::test_support {
namespace {

class TableDcSink final : public DcSink {
public:
    explicit TableDcSink(Table& table) : table_(table) {}
    void row(std::span<const double> sweep, const SolutionView& x, const SourceContext& ctx,
             const MnaSystem& system) override {
        std::vector<double> r(sweep.begin(), sweep.end());
        for (const auto& column : system.circuit().dc_outputs) r.push_back(column.probe->value(x, ctx));
        table_.rows.push_back(std::move(r));
    }

private:
    Table& table_;
};

// A TEMP or PARAM axis elaborates the netlist at each of its values, which
// the library's front end does: the table as it returns it.
Table front_end_dc_table(const std::string& netlist) {
    const api::RunResult result = api::LoadedNetlist::from_text(netlist, "dc.cir").run();
    Table table;
    if (!result.dc) {
        ADD_FAILURE() << "the run has no .dc table";
        return table;
    }
    table.columns = result.dc->columns;
    const std::size_t width = result.dc->width();
    for (std::size_t r = 0; r < result.dc->rows(); ++r)
        table.rows.emplace_back(result.dc->values.begin() + static_cast<std::ptrdiff_t>(r * width),
                                result.dc->values.begin() + static_cast<std::ptrdiff_t>((r + 1) * width));
    return table;
}

}  // namespace

Table dc_table(const std::string& netlist) {
    auto e = elaborate_text(netlist);
    Table table;
    if (e->diags.has_errors()) {
        ADD_FAILURE() << "netlist has errors:\n" << e->messages();
        return table;
    }
    if (!e->circuit->analysis.dc) {
        ADD_FAILURE() << "the netlist has no .dc card";
        return table;
    }
    if (e->circuit->analysis.dc->reelaborates()) return front_end_dc_table(netlist);
    for (const auto& axis : e->circuit->analysis.dc->axes) table.columns.push_back(axis.source);
    for (const auto& c : e->circuit->dc_outputs) table.columns.push_back(c.header);
    MnaSystem system(*e->circuit);
    TableDcSink sink(table);
    run_dc(system, *e->circuit->analysis.dc, sink);
    return table;
}

}  // namespace gravelsim::test_support
