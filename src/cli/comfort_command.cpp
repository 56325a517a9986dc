// `gravelsim comfort`: ISO 2631-1 weighted RMS, VDV, MTVV, crest factor and
// comfort reaction of one column of a CSV table (such as `gravelsim run`'s);
// with --axis the vibration total values, with --base the SEAT value
// (comfort_totals.cpp).
#include "comfort_command.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "gravelsim/comfort/iso2631.hpp"
#include "gravelsim/comfort/signal_table.hpp"
#include "gravelsim/driver/driver.hpp"
#include "gravelsim/output/csv_writer.hpp"
#include "gravelsim/util/suggest.hpp"
#include "comfort_totals.hpp"
#include "sampling_warning.hpp"

namespace gravelsim {
namespace {

struct ComfortOptions {
    std::string file;
    std::string column;
    std::string time_column = "time";
    std::string weighting = "wk";
    std::optional<double> from;
    std::vector<std::string> axes;     // --axis [POINT.]AXIS=COLUMN
    std::string purpose = "comfort";   // --purpose, with --axis
    std::optional<std::string> base;   // --base COLUMN: SEAT of --column over it
};

// A problem with the input: reported on stderr, exit code 2.
class BadInput : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Numbers in messages: six significant digits.
std::string show(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

std::string list_of(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
    return out;
}

std::size_t column_index(const comfort::SignalTable& table, const std::string& wanted, const char* option) {
    if (auto index = table.find(wanted)) return *index;
    throw BadInput(std::string(option) + ": no column '" + wanted + "'" + did_you_mean(wanted, table.names()) +
                   "; the columns are " + list_of(table.names()));
}

std::string evaluate(const ComfortOptions& options, bool weighting_given, bool purpose_given) {
    if (!options.axes.empty()) {
        if (!options.column.empty() || options.base)
            throw BadInput("--axis names every signal itself: give either --axis ... or --column, not both");
        if (weighting_given)
            throw BadInput("--weighting does not apply with --axis: each axis takes the standard's weighting");
        const auto table = comfort::SignalTable::read(options.file);
        const std::size_t time_index = column_index(table, options.time_column, "--time-column");
        return comfort_axes_report(table, time_index, options.axes, options.purpose, options.from);
    }
    if (purpose_given) throw BadInput("--purpose applies only with --axis");
    if (options.column.empty()) throw BadInput("give --column NAME (one signal) or --axis AXIS=NAME ... (several)");
    auto weighting = comfort::parse_weighting(options.weighting);
    if (!weighting)
        throw BadInput("--weighting: unknown weighting '" + options.weighting + "'" +
                       did_you_mean(options.weighting, comfort::weighting_names()) + "; one of " +
                       list_of(comfort::weighting_names()));
    const auto table = comfort::SignalTable::read(options.file);
    const std::size_t time_index = column_index(table, options.time_column, "--time-column");
    const std::size_t signal_index = column_index(table, options.column, "--column");
    if (options.base)
        return comfort_seat_report(table, time_index, signal_index, column_index(table, *options.base, "--base"),
                                   *weighting, options.from);
    const std::string& signal = table.names()[signal_index];
    const auto time = table.column(time_index);
    const auto values = table.column(signal_index);
    const comfort::Evaluation e = comfort::evaluate(time, values, *weighting, signal, options.from);
    const comfort::Measures& m = e.measures;
    warn_if_undersampled(signal, e.sample_rate, *weighting);
    if (std::isnan(m.mtvv))
        std::fputs(("gravelsim comfort: warning: the record is " + show(m.duration) +
                    " s long, shorter than the 1 s integration time of the running RMS: mtvv is nan\n")
                       .c_str(),
                   stderr);
    const std::string band = comfort::comfort_band_applies(*weighting) ? comfort::comfort_band(m.aw) : "n/a";
    return "signal,weighting,aw,vdv,mtvv,crest,band\n" + csv_field(signal) + "," +
           std::string(comfort::name(*weighting)) + "," + format_number(m.aw) + "," + format_number(m.vdv) + "," +
           format_number(m.mtvv) + "," + format_number(m.crest) + "," + band + "\n";
}

}  // namespace

CLI::App* add_comfort_command(CLI::App& app, int& exit_code) {
    auto options = std::make_shared<ComfortOptions>();
    auto* command = app.add_subcommand(
        "comfort", "ISO 2631-1 comfort evaluation of one CSV column: weighted RMS a_w, VDV, MTVV, crest factor, band");
    command->add_option("file", options->file, "CSV table with a header line (such as gravelsim run's output)")
        ->required();
    command->add_option("--column", options->column, "The acceleration column to evaluate (m/s^2 or rad/s^2)");
    command->add_option("--axis", options->axes,
                        "[POINT.]AXIS=COLUMN, repeatable: the vibration total value of the axes x, y, z, rx, ry, rz "
                        "at the points seat (default), back, feet");
    command->add_option("--purpose", options->purpose, "With --axis: comfort (default) or health factors k")
        ->capture_default_str();
    command->add_option("--base", options->base,
                        "The seat base (floor) column: print SEAT = 100 % a_w(--column) / a_w(--base)");
    auto* weighting_option = command->add_option("--weighting", options->weighting,
                        "Frequency weighting: wk (vertical), wd (horizontal), we (rotational), wc (seat back), "
                        "wf (motion sickness)")
        ->capture_default_str();
    command->add_option("--time-column", options->time_column, "The column of sample times (s)")
        ->capture_default_str();
    command->add_option("--from", options->from,
                        "Evaluate the samples at t >= FROM only (s); the filters still run over the whole record");
    auto* purpose_option = command->get_option("--purpose");
    command->callback([options, &exit_code, weighting_option, purpose_option] {
        try {
            const std::string out = evaluate(*options, weighting_option->count() > 0, purpose_option->count() > 0);
            std::fputs(out.c_str(), stdout);
            exit_code = std::fflush(stdout) == 0 ? exit_success : exit_simulation_failed;
        } catch (const std::exception& e) {
            std::fputs(("gravelsim comfort: error: " + std::string(e.what()) + "\n").c_str(), stderr);
            exit_code = exit_bad_input;
        }
    });
    return command;
}

}  // namespace gravelsim
