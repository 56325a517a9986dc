#include "gravelsim/driver/sweep.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include <fmt/format.h>

#include "analysis_outputs.hpp"
#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/driver/driver.hpp"
#include "gravelsim/elaborate/elaborator.hpp"
#include "gravelsim/mna/topology_check.hpp"
#include "gravelsim/netlist/parser.hpp"
#include "run_checks.hpp"
#include "sweep_grid.hpp"
#include "sweep_ranks.hpp"
#include "sweep_summary.hpp"

namespace gravelsim {
namespace {

// |inner| for the default summary of a sweep without .meas.
class AbsoluteProbe final : public Probe {
public:
    explicit AbsoluteProbe(const Probe& inner) : inner_(inner) {}
    double value(const SolutionView& s, const SourceContext& ctx) const override { return std::abs(inner_.value(s, ctx)); }
    bool needs_rates() const override { return inner_.needs_rates(); }

private:
    const Probe& inner_;
};

// Without .meas, a sweep summarises the peak |value| of every .print column.
void add_default_measurements(Circuit& circuit) {
    if (!circuit.measurements.empty()) return;
    for (const auto& column : circuit.outputs) {
        Measurement m;
        m.name = "max_abs(" + column.header + ")";
        m.kind = Measurement::Kind::max;
        m.signal = std::make_unique<AbsoluteProbe>(*column.probe);
        circuit.measurements.push_back(std::move(m));
    }
}

struct PointResult {
    std::vector<double> values;  // the measurements
    std::string error;
    int exit_code = exit_success;
    bool ran = false;  // false: a stop request came before the point started
};

// Everything the points share, read-only while they run.
struct SweepInputs {
    const netlist::Netlist& parsed;
    const SourceManager& sources;
    const SweepGrid& grid;
    const SweepRequest& request;
};

// One grid point, start to finish, sharing nothing mutable with the others:
// its result depends on its parameter values alone, never on where or when it runs.
PointResult run_point(const SweepInputs& in, std::size_t point) {
    PointResult result;
    result.ran = true;
    Diagnostics diags;
    ElaborationOptions options;
    options.sources = &in.sources;
    const std::vector<double> values = in.grid.values_at(point);
    for (std::size_t a = 0; a < values.size(); ++a) {
        // The shortest round-trip text: the elaborator reads back exactly this double.
        options.overrides.push_back({in.grid.axes[a].name, netlist::Value{format_number(values[a]), in.grid.axes[a].loc}});
    }
    std::unique_ptr<Circuit> circuit = elaborate(in.parsed, options, diags);
    if (!diags.has_errors())
        check_topology(*circuit, circuit->analysis.tran && !circuit->analysis.tran->uic, diags);
    if (diags.has_errors()) {
        result.error = diags.render(in.sources);
        result.exit_code = exit_bad_input;
        return result;
    }
    add_default_measurements(*circuit);
    try {
        MnaSystem system(*circuit);
        RunReport quiet{nullptr, false};
        std::unique_ptr<CsvWriter> waveform;
        if (in.request.waveform_directory)
            waveform = std::make_unique<CsvWriter>(*in.request.waveform_directory / fmt::format("point_{:04}.csv", point + 1));
        // A point's results: the .meas tran, then the .meas psd (the summary's columns).
        if (circuit->analysis.tran)
            result.values = write_transient(*circuit, system, waveform.get(), quiet, in.request.stop);
        if (circuit->analysis.psd) {
            const std::vector<double> psd = write_psd(system, nullptr, quiet);
            result.values.insert(result.values.end(), psd.begin(), psd.end());
        }
        if (waveform) waveform->commit();
    } catch (const Interrupted& e) {
        // The unfinished waveform file goes with its writer.
        result.error = e.what();
        result.exit_code = 128 + e.signal();
    } catch (const std::exception& e) {
        result.error = e.what();
        result.exit_code = exit_simulation_failed;
    }
    return result;
}

// Runs `mine` (point numbers) on `jobs` threads, each taking the next point
// when it is free, so one slow point does not hold the others back.
std::vector<PointResult> run_points(const SweepInputs& in, const std::vector<std::size_t>& mine, unsigned jobs,
                                    std::FILE* messages, bool progress) {
    std::vector<PointResult> results(mine.size());
    std::atomic<std::size_t> next{0}, done{0};
    const StopRequest* stop = in.request.stop;
    auto stopped = [stop] { return stop != nullptr && stop->requested(); };
    auto worker = [&] {
        for (std::size_t k; !stopped() && (k = next.fetch_add(1)) < mine.size(); ++done)
            results[k] = run_point(in, mine[k]);
    };
    std::vector<std::thread> threads;
    for (unsigned j = 0; j < std::min<std::size_t>(jobs, mine.size()); ++j) threads.emplace_back(worker);
    const auto started = std::chrono::steady_clock::now();
    while (progress && done.load() < mine.size() && !stopped()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        const std::size_t d = done.load();
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        const double eta = d > 0 ? elapsed / static_cast<double>(d) * static_cast<double>(mine.size() - d) : 0.0;
        const int width = 30;
        const int filled = static_cast<int>(width * static_cast<double>(d) / static_cast<double>(mine.size()));
        std::fputs(fmt::format("\r[{}{}] {}/{} points, ETA {:.0f} s ", std::string(filled, '#'),
                               std::string(width - filled, ' '), d, mine.size(), eta).c_str(), messages);
    }
    for (auto& t : threads) t.join();
    if (progress) std::fputs("\n", messages);
    return results;
}

// A rank's results as bytes for SweepRanks::gather (doubles copied bit for bit).
void append_bytes(std::string& out, const void* data, std::size_t size) {
    out.append(static_cast<const char*>(data), size);
}

std::string serialize(const std::vector<std::size_t>& mine, const std::vector<PointResult>& results) {
    std::string out;
    for (std::size_t k = 0; k < mine.size(); ++k) {
        const PointResult& r = results[k];
        const std::uint64_t header[4] = {mine[k], static_cast<std::uint64_t>(r.exit_code), r.values.size(), r.error.size()};
        append_bytes(out, header, sizeof header);
        append_bytes(out, r.values.data(), r.values.size() * sizeof(double));
        out += r.error;
    }
    return out;
}

void deserialize(const std::string& bytes, std::vector<PointResult>& by_point) {
    std::size_t at = 0;
    while (at < bytes.size()) {
        std::uint64_t header[4];
        std::memcpy(header, bytes.data() + at, sizeof header);
        at += sizeof header;
        PointResult& r = by_point.at(header[0]);
        r.exit_code = static_cast<int>(header[1]);
        r.values.resize(header[2]);
        std::memcpy(r.values.data(), bytes.data() + at, header[2] * sizeof(double));
        at += header[2] * sizeof(double);
        r.error = bytes.substr(at, header[3]);
        at += header[3];
    }
}

// Reports failed points; the exit code of the sweep.
int report_failures(const SweepGrid& grid, const std::vector<std::size_t>& points, const std::vector<PointResult>& results,
                    std::FILE* messages) {
    std::size_t failed = 0;
    int code = exit_success;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const PointResult& r = results[k];
        if (r.exit_code == exit_success) continue;
        if (code != exit_bad_input) code = r.exit_code;
        if (failed++ >= 5) continue;
        std::string at;
        const auto values = grid.values_at(points[k]);
        for (std::size_t a = 0; a < values.size(); ++a) at += fmt::format(" {}={}", grid.axes[a].name, format_number(values[a]));
        std::string error = r.error;
        while (!error.empty() && error.back() == '\n') error.pop_back();
        std::fputs(fmt::format("gravelsim: error: point {} ({} ): {}\n", points[k] + 1, at, error).c_str(), messages);
    }
    if (failed > 0)
        std::fputs(fmt::format("gravelsim: {} of {} points failed; no summary written\n", failed, points.size()).c_str(),
                   messages);
    return code;
}

// A sweep stopped by a signal: the finished points' waveform files are
// complete and stay; the summary is not written (it would look complete).
int report_interrupted(const SweepRequest& request, const std::vector<PointResult>& results, std::FILE* messages) {
    std::size_t finished = 0;
    for (const PointResult& r : results) finished += r.ran && r.exit_code == exit_success ? 1 : 0;
    const int signal = request.stop->signal();
    std::string kept = request.waveform_directory && finished > 0
                           ? fmt::format("; the waveforms of the finished points are in {}",
                                         request.waveform_directory->string())
                           : "";
    std::fputs(fmt::format("gravelsim: interrupted by {} after {} of {} points; no summary written{}\n",
                           signal_name(signal), finished, results.size(), kept)
                   .c_str(),
               messages);
    return 128 + signal;
}

// The column names: the parameters, then the measurements.
std::vector<std::string> summary_header(const SweepGrid& grid, const Circuit& circuit) {
    std::vector<std::string> header;
    for (const auto& a : grid.axes) header.push_back(a.name);
    for (const auto& m : circuit.measurements) header.push_back(m.name);
    for (const auto& m : circuit.psd_measurements) header.push_back(m.name);
    return header;
}

int write_rows(const SweepRequest& request, const std::vector<std::string>& header, std::vector<SummaryRow> rows,
               std::size_t points, std::FILE* messages) {
    try {
        if (request.shard) write_partial_summary(request.output, header, rows, *request.shard, points);
        else write_summary(request.output, header, rows);
    } catch (const std::exception& e) {
        std::fputs(fmt::format("gravelsim: error: {}\n", e.what()).c_str(), messages);
        return exit_simulation_failed;
    }
    return exit_success;
}

// Messages of one rank only (nullptr: say nothing).
void say(std::FILE* messages, const std::string& text) {
    if (messages != nullptr && !text.empty()) std::fputs(text.c_str(), messages);
}

// Parse, elaborate once at the first values, build the grid. The per-point
// elaborations repeat this check, so any input error is reported here, once.
struct Prepared {
    SourceManager sources;
    netlist::Netlist parsed;
    std::optional<SweepGrid> grid;
    std::vector<std::string> header;
};

int prepare(const SweepRequest& request, Prepared& out, std::FILE* messages) {
    Diagnostics diags;
    std::string command_text;
    for (const auto& p : request.parameters) command_text += p + "\n";
    const std::uint32_t command_line = out.sources.add("<command line>", command_text);
    out.parsed = netlist::parse_file(request.netlist, out.sources, diags);
    if (diags.has_errors()) {
        say(messages, diags.render(out.sources));
        return exit_bad_input;
    }
    // Every --param at its first value, to read the .step cards and check the netlist.
    std::string error;
    auto provisional = make_grid({}, request.parameters, command_line, error);
    if (!provisional) {
        say(messages, fmt::format("gravelsim: error: {}\n", error));
        return exit_bad_input;
    }
    ElaborationOptions options;
    options.sources = &out.sources;
    for (const auto& a : provisional->axes)
        options.overrides.push_back({a.name, netlist::Value{format_number(a.values.front()), a.loc}});
    std::unique_ptr<Circuit> circuit = elaborate(out.parsed, options, diags);
    if (!diags.has_errors()) {
        const AnalysisSpec& spec = circuit->analysis;
        if (!spec.tran && !spec.psd) {
            diags.error(out.parsed.title_loc, "a sweep runs the .tran analysis and its .meas (or the .meas psd of a "
                                              ".psd); this netlist has neither .tran nor .psd");
        } else {
            check_runnable(*circuit, out.parsed.title_loc, false, diags);
            for (auto [given, kind, loc] : {std::tuple{spec.op, "op", spec.op_loc},
                                            std::tuple{spec.ac.has_value(), "ac", spec.ac ? spec.ac->loc : SourceLoc{}},
                                            std::tuple{spec.dc.has_value(), "dc", spec.dc ? spec.dc->loc : SourceLoc{}},
                                            std::tuple{spec.modes, "modes", spec.modes_loc}}) {
                if (given) diags.warning(loc, fmt::format("a sweep runs only the .tran and its .meas; '.{}' is not run", kind));
            }
            if (spec.tran && circuit->measurements.empty() && circuit->outputs.empty() &&
                circuit->psd_measurements.empty())
                diags.error(spec.tran->loc, "a sweep summarises each point by its .meas results (or by the peak of each "
                                            ".print tran column); this netlist has neither");
            if (!spec.tran && circuit->psd_measurements.empty())
                diags.error(spec.psd->loc, "a sweep summarises each point by its .meas results; this .psd has no "
                                           ".meas psd");
        }
    }
    if (!diags.has_errors()) {
        out.grid = make_grid(circuit->analysis.steps, request.parameters, command_line, error);
        if (!out.grid) {
            say(messages, diags.render(out.sources));
            say(messages, fmt::format("gravelsim: error: {}\n", error));
            return exit_bad_input;
        }
        if (out.grid->axes.empty())
            diags.error(out.parsed.title_loc, "nothing to sweep: add a .step card or give --param NAME=SPEC");
    }
    if (request.strict || (circuit && circuit->notes.strict)) diags.make_warnings_errors();
    say(messages, diags.render(out.sources));
    if (diags.has_errors()) return exit_bad_input;
    add_default_measurements(*circuit);
    out.header = summary_header(*out.grid, *circuit);
    return exit_success;
}

}  // namespace

int run_sweep(const SweepRequest& request, std::FILE* messages) {
    if (request.shard && (request.mpi || launched_as_mpi_ranks())) {
        std::fputs("gravelsim: error: --shard and MPI ranks both split the sweep; use one of them\n", messages);
        return exit_bad_input;
    }
    std::string mpi_error;
    std::unique_ptr<SweepRanks> ranks = join_sweep_ranks(request.mpi, mpi_error);
    if (!mpi_error.empty()) {
        std::fputs(fmt::format("gravelsim: error: {}\n", mpi_error).c_str(), messages);
        return exit_bad_input;
    }
    const bool root = ranks == nullptr || ranks->rank() == 0;
    // Input errors are the same on every rank: only rank 0 reports them.
    Prepared prepared;
    int code = prepare(request, prepared, root ? messages : nullptr);
    if (code != exit_success) return code;
    const SweepGrid& grid = *prepared.grid;
    const std::size_t points = grid.points();
    if (request.waveform_directory) {
        std::error_code error;
        std::filesystem::create_directories(*request.waveform_directory, error);
        if (error) {
            say(root ? messages : nullptr, fmt::format("gravelsim: error: cannot create '{}': {}\n",
                                                      request.waveform_directory->string(), error.message()));
            return exit_simulation_failed;
        }
    }

    // Shards and ranks take every N-th point: neighbouring points cost about
    // the same (a speed sweep gets slower with speed), so each part gets a fair share.
    std::size_t part = 0, parts = 1;
    if (request.shard) {
        part = request.shard->index - 1;
        parts = request.shard->count;
    } else if (ranks) {
        part = static_cast<std::size_t>(ranks->rank());
        parts = static_cast<std::size_t>(ranks->size());
    }
    std::vector<std::size_t> mine;
    for (std::size_t p = part; p < points; p += parts) mine.push_back(p);

    const SweepInputs inputs{prepared.parsed, prepared.sources, grid, request};
    // By default the cores of a machine are shared among the ranks it runs.
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const unsigned here = ranks ? static_cast<unsigned>(std::max(1, ranks->ranks_here())) : 1u;
    const unsigned jobs = request.jobs != 0 ? request.jobs : std::max(1u, cores / here);
    const bool progress = root && !request.quiet && ::isatty(::fileno(messages)) != 0;
    // From here on a stop request is honoured (a single process only: under
    // MPI the signal reaches every rank from the launcher, as before).
    if (request.stop != nullptr && ranks == nullptr) request.stop->set_listening(true);
    std::vector<PointResult> results = run_points(inputs, mine, jobs, messages, progress);
    if (request.stop != nullptr && ranks == nullptr) {
        request.stop->set_listening(false);
        if (request.stop->requested()) return report_interrupted(request, results, messages);
    }

    std::vector<std::size_t> reported = mine;
    if (ranks) {
        // Rank 0 collects every rank's points and carries on as a single process would.
        std::vector<std::string> gathered = ranks->gather(serialize(mine, results));
        if (root) {
            std::vector<PointResult> by_point(points);
            for (const auto& bytes : gathered) deserialize(bytes, by_point);
            results = std::move(by_point);
            reported.resize(points);
            for (std::size_t p = 0; p < points; ++p) reported[p] = p;
        }
    }
    if (root) {
        code = report_failures(grid, reported, results, messages);
        if (code == exit_success) {
            std::vector<SummaryRow> rows;
            rows.reserve(reported.size());
            for (std::size_t k = 0; k < reported.size(); ++k) {
                SummaryRow row{reported[k], grid.values_at(reported[k])};
                row.values.insert(row.values.end(), results[k].values.begin(), results[k].values.end());
                rows.push_back(std::move(row));
            }
            code = write_rows(request, prepared.header, std::move(rows), points, messages);
        }
    }
    if (ranks) code = ranks->broadcast(code);
    return code;
}

}  // namespace gravelsim
