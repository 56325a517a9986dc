#include "unfinished_run.hpp"

#include <fmt/format.h>

namespace gravelsim {
namespace {

std::string where(const PlannedTable& table) {
    return table.path ? fmt::format("'{}'", table.path->string()) : std::string("standard output");
}

}  // namespace

std::string end_unfinished_run(std::vector<PlannedTable>& tables, bool keep_partial, std::optional<double> reached,
                               const std::string& reason) {
    if (!keep_partial) {
        bool on_stdout = false;
        for (auto& table : tables) {
            on_stdout = on_stdout || (table.writer && !table.path);
            table.writer.reset();  // removes the temporary file
        }
        return on_stdout ? "the rows on standard output are incomplete" : "no result file was written";
    }
    std::string kept;
    for (auto& table : tables) {
        if (!table.writer) continue;
        if (!table.complete) {
            // The time is the integrator's, written exactly; rows beyond the
            // last one present were never computed.
            table.writer->write_comment(reached ? fmt::format("stopped at t={} : {}", format_number(*reached), reason)
                                                : fmt::format("stopped: {}", reason));
            table.writer->commit_partial();
            kept += fmt::format("{}the partial {} results in {}", kept.empty() ? "" : "; ", table.kind, where(table));
        } else {
            table.writer->commit();
            kept += fmt::format("{}the complete {} results in {}", kept.empty() ? "" : "; ", table.kind, where(table));
        }
    }
    return kept.empty() ? "nothing had been computed yet" : "kept " + kept;
}

}  // namespace gravelsim
