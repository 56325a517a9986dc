#include "gravelsim/driver/driver.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/analysis/stop_request.hpp"
#include "gravelsim/analysis/transient.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/driver/sweep.hpp"
#include "gravelsim/elaborate/elaborator.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "gravelsim/netlist/parser.hpp"
#include "gravelsim/output/csv_writer.hpp"
#include "analysis_outputs.hpp"
#include "dc_elaboration.hpp"
#include "progress_line.hpp"
#include "run_checks.hpp"
#include "unfinished_run.hpp"


namespace gravelsim {
namespace {

// -o BASE with several analyses: BASE.tran.csv, BASE.ac.csv, ... (a
// trailing .csv on BASE is dropped so -o run.csv gives run.tran.csv).
std::filesystem::path output_path_for(const std::filesystem::path& base, const char* kind) {
    std::string stem = base.string();
    if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".csv") == 0) stem.resize(stem.size() - 4);
    return stem + "." + kind + ".csv";
}

bool has_step_card(const netlist::Netlist& parsed) {
    for (const auto& statement : parsed.top.statements) {
        const auto* card = std::get_if<netlist::DotCard>(&statement);
        if (card != nullptr && card->command == "step") return true;
    }
    return false;
}

void report(const Diagnostics& diags, const SourceManager& sources, std::FILE* messages) {
    std::string text = diags.render(sources);
    if (!text.empty()) std::fputs(text.c_str(), messages);
}

int report_bad_input(const Diagnostics& diags, const SourceManager& sources, const std::filesystem::path& netlist,
                     std::FILE* messages) {
    report(diags, sources, messages);
    std::fputs(fmt::format("gravelsim: {} error{} in {}\n", diags.error_count(), diags.error_count() == 1 ? "" : "s",
                           netlist.string()).c_str(), messages);
    return exit_bad_input;
}

}  // namespace

int run_netlist(const RunRequest& request, std::FILE* messages) {
    SourceManager sources;
    Diagnostics diags;
    auto overrides = read_overrides(request.parameters, "<command line>", sources, diags);
    if (!overrides) {
        report(diags, sources, messages);
        return exit_bad_input;
    }
    netlist::Netlist parsed = netlist::parse_file(request.netlist, sources, diags);
    // A text with syntax errors has no tree to elaborate (see parser.hpp).
    if (diags.has_errors()) return report_bad_input(diags, sources, request.netlist, messages);
    if (!request.check_only && has_step_card(parsed)) {
        // As in LTspice, a netlist with .step runs every step: the sweep driver takes over.
        SweepRequest sweep{request.netlist, request.parameters, request.output, request.waveform_directory,
                           request.jobs, request.quiet, std::nullopt, false, request.stop, request.strict};
        return run_sweep(sweep, messages);
    }
    // A .dc TEMP or PARAM sweep elaborates the tree again at each point, so keeps it.
    const bool reelaborated = dc_reelaborates(parsed);
    const DcElaboration dc_at = reelaborated ? dc_elaboration(parsed, *overrides, sources, request.strict) : nullptr;
    ElaborationOptions options;
    options.overrides = std::move(*overrides);
    options.sources = &sources;
    std::unique_ptr<Circuit> circuit =
        reelaborated ? elaborate(parsed, options, diags) : elaborate_consuming(parsed, options, diags);
    if (circuit) check_runnable(*circuit, parsed.title_loc, request.strict, diags);
    if (diags.has_errors()) return report_bad_input(diags, sources, request.netlist, messages);
    report(diags, sources, messages);
    if (request.check_only) {
        double points = 1;
        for (const auto& step : circuit->analysis.steps) points *= static_cast<double>(step.values.size());
        std::string sweep = circuit->analysis.steps.empty() ? "" : fmt::format(", .step sweep of {:g} points", points);
        std::fputs(fmt::format("{}: ok: {} elements, {} unknowns{}\n", request.netlist.string(),
                               circuit->elements().size(), circuit->unknown_count(), sweep).c_str(), messages);
        return exit_success;
    }
    // Every analysis the netlist asks for, in a fixed order; each gets its own table.
    std::vector<PlannedTable> planned;
    const AnalysisSpec& spec = circuit->analysis;
    if (spec.op) planned.push_back({"op", {}, nullptr});
    if (spec.dc) planned.push_back({"dc", {}, nullptr});
    if (spec.tran) planned.push_back({"tran", {}, nullptr});
    if (spec.ac) planned.push_back({"ac", {}, nullptr});
    if (spec.psd) planned.push_back({"psd", {}, nullptr});
    if (spec.modes) planned.push_back({"modes", {}, nullptr});
    if (planned.size() > 1 && !request.output) {
        std::string kinds;
        for (const auto& p : planned) kinds += fmt::format("{}.{}", kinds.empty() ? "" : ", ", p.kind);
        std::fputs(fmt::format("gravelsim: error: the netlist runs several analyses ({}); give -o BASE to write "
                               "BASE.<analysis>.csv for each\n",
                               kinds)
                       .c_str(),
                   messages);
        return exit_bad_input;
    }
    std::unique_ptr<CsvWriter> measurement_table;
    // A run that cannot finish keeps its partial results only on request.
    auto end_run = [&](std::optional<double> reached, const std::string& reason) -> std::string {
        try {
            return end_unfinished_run(planned, request.keep_partial, reached, reason);
        } catch (const std::exception& e) {
            return fmt::format("the partial results could not be kept: {}", e.what());
        }
    };
    // From here on a stop request is honoured: files may exist to clean up.
    if (request.stop != nullptr) request.stop->set_listening(true);
    std::vector<double> tran_measured, ac_measured, psd_measured, dc_measured;  // .meas results, NaN where one failed
    try {
        throw_if_stopped(request.stop);
        MnaSystem system(*circuit);
        RunReport run_report{messages, request.print_stats};
        for (auto& p : planned) {
            p.path = request.output;
            if (planned.size() > 1) p.path = output_path_for(*request.output, p.kind);
            p.writer = std::make_unique<CsvWriter>(p.path);
            std::string kind = p.kind;
            if (kind == "op") write_operating_point(system, *p.writer, run_report);
            else if (kind == "dc") dc_measured = write_dc(system, p.writer.get(), run_report, dc_at);
            else if (kind == "tran") {
                // The progress line reads the run's reports on its stop channel (the CLI's, or one of its own).
                StopRequest own_channel;
                const StopRequest& channel = request.stop != nullptr ? *request.stop : own_channel;
                ProgressLine progress(channel, messages, !request.quiet && ::isatty(::fileno(messages)) != 0);
                tran_measured = write_transient(*circuit, system, p.writer.get(), run_report, &channel);
            }
            else if (kind == "ac") ac_measured = write_ac(system, *p.writer, run_report);
            else if (kind == "psd") psd_measured = write_psd(system, p.writer.get(), run_report);
            else write_modes(system, *p.writer, run_report);
            p.complete = true;
            throw_if_stopped(request.stop);
        }
        if (!tran_measured.empty() || !ac_measured.empty() || !psd_measured.empty() || !dc_measured.empty()) {
            // With -o the measurements also get a table of their own, BASE.meas.csv.
            if (request.output) measurement_table = std::make_unique<CsvWriter>(output_path_for(*request.output, "meas"));
            write_measurements(*circuit, tran_measured, ac_measured, psd_measured, measurement_table.get(),
                               run_report, dc_measured);
        }
        // Only when every analysis succeeded does any result appear under its name.
        for (auto& p : planned) p.writer->commit();
        if (measurement_table) measurement_table->commit();
    } catch (const Interrupted& e) {
        measurement_table.reset();
        std::fputs(fmt::format("gravelsim: {}; {}\n", e.what(),
                               end_run(e.reached(), "interrupted by " + signal_name(e.signal())))
                       .c_str(),
                   messages);
        return 128 + e.signal();
    } catch (const SimulationError& e) {
        measurement_table.reset();
        std::fputs(fmt::format("gravelsim: error: {}\n", e.what()).c_str(), messages);
        std::string outcome = end_run(e.reached(), e.reason());
        if (request.keep_partial) std::fputs(fmt::format("gravelsim: {}\n", outcome).c_str(), messages);
        return exit_simulation_failed;
    } catch (const std::exception& e) {
        std::fputs(fmt::format("gravelsim: error: {}\n", e.what()).c_str(), messages);
        return exit_simulation_failed;
    }
    return exit_success;
}

}  // namespace gravelsim
