// `gravelsim comfort --axis ...` (ISO 2631-1 vibration total values) and
// `--base` (SEAT): thin formatting over comfort::evaluate_point and
// comfort::evaluate_seat.
#include "comfort_totals.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gravelsim/comfort/total_value.hpp"
#include "gravelsim/output/csv_writer.hpp"
#include "gravelsim/util/suggest.hpp"
#include "sampling_warning.hpp"

namespace gravelsim {
namespace {

std::string list_of(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
    return out;
}

struct AxisSpec {
    comfort::MeasuringPoint point;
    comfort::Axis axis;
    std::size_t column;
};

// "[POINT.]AXIS=COLUMN"; the column name is everything after the first '='.
AxisSpec parse_spec(const comfort::SignalTable& table, const std::string& spec) {
    const auto equals = spec.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == spec.size())
        throw std::runtime_error("--axis '" + spec + "': expected [POINT.]AXIS=COLUMN, such as z=azc or back.x=abx");
    const std::string key = spec.substr(0, equals);
    const std::string column = spec.substr(equals + 1);
    const auto dot = key.find('.');
    const std::string point_word = dot == std::string::npos ? "seat" : key.substr(0, dot);
    const std::string axis_word = dot == std::string::npos ? key : key.substr(dot + 1);
    const auto point = comfort::parse_point(point_word);
    if (!point)
        throw std::runtime_error("--axis '" + spec + "': unknown measuring point '" + point_word + "'" +
                                 did_you_mean(point_word, comfort::point_names()) + "; one of " +
                                 list_of(comfort::point_names()));
    const auto axis = comfort::parse_axis(axis_word);
    if (!axis)
        throw std::runtime_error("--axis '" + spec + "': unknown axis '" + axis_word + "'" +
                                 did_you_mean(axis_word, comfort::axis_names()) + "; one of " +
                                 list_of(comfort::axis_names()));
    const auto index = table.find(column);
    if (!index)
        throw std::runtime_error("--axis '" + spec + "': no column '" + column + "'" +
                                 did_you_mean(column, table.names()) + "; the columns are " + list_of(table.names()));
    return {*point, *axis, *index};
}

std::string band_of(double value, comfort::Purpose purpose) {
    return purpose == comfort::Purpose::comfort ? comfort::comfort_band(value) : "n/a";
}

}  // namespace

std::string comfort_axes_report(const comfort::SignalTable& table, std::size_t time_column,
                                const std::vector<std::string>& specs, const std::string& purpose_word,
                                std::optional<double> from) {
    const auto purpose = comfort::parse_purpose(purpose_word);
    if (!purpose)
        throw std::runtime_error("--purpose: unknown purpose '" + purpose_word + "'" +
                                 did_you_mean(purpose_word, comfort::purpose_names()) + "; one of " +
                                 list_of(comfort::purpose_names()));
    std::vector<AxisSpec> parsed;
    for (const auto& spec : specs) parsed.push_back(parse_spec(table, spec));
    // The points in the order they are first named.
    std::vector<comfort::MeasuringPoint> points;
    for (const auto& s : parsed)
        if (std::find(points.begin(), points.end(), s.point) == points.end()) points.push_back(s.point);

    const auto time = table.column(time_column);
    std::string out = "point,axis,signal,weighting,k,aw,k_aw,band\n";
    std::vector<double> totals;
    for (comfort::MeasuringPoint point : points) {
        std::vector<comfort::AxisSignal> signals;
        for (const auto& s : parsed)
            if (s.point == point) signals.push_back({s.axis, table.column(s.column), table.names()[s.column]});
        const comfort::PointEvaluation e = comfort::evaluate_point(time, signals, point, *purpose, from);
        const std::string p(comfort::name(point));
        for (std::size_t i = 0; i < e.axes.size(); ++i) {
            const comfort::AxisValue& a = e.axes[i];
            // Evaluated, so sampled fast enough for its weighting: this only reads the rate.
            warn_if_undersampled(signals[i].name, comfort::check_sampling(time, a.weighting, signals[i].name), a.weighting);
            out += p + "," + std::string(comfort::name(a.axis)) + "," + csv_field(signals[i].name) + "," +
                   std::string(comfort::name(a.weighting)) + "," + format_number(a.k) + "," + format_number(a.aw) +
                   "," + format_number(a.scaled()) + ",\n";
        }
        out += p + ",total,,,,," + format_number(e.total) + "," + band_of(e.total, *purpose) + "\n";
        totals.push_back(e.total);
    }
    const double overall = comfort::overall_total_value(totals);
    out += "overall,total,,,,," + format_number(overall) + "," + band_of(overall, *purpose) + "\n";
    return out;
}

std::string comfort_seat_report(const comfort::SignalTable& table, std::size_t time_column, std::size_t surface,
                                std::size_t base, comfort::Weighting w, std::optional<double> from) {
    const std::string& surface_name = table.names()[surface];
    const std::string& base_name = table.names()[base];
    const comfort::SeatEvaluation e = comfort::evaluate_seat(table.column(time_column), table.column(surface),
                                                             table.column(base), w, from, surface_name, base_name);
    const double rate = comfort::check_sampling(table.column(time_column), w, surface_name);
    warn_if_undersampled(surface_name, rate, w);
    warn_if_undersampled(base_name, rate, w);
    if (!(e.base_aw > 0))
        throw std::runtime_error("--base '" + base_name + "': its weighted acceleration is 0, so SEAT has no value");
    return "surface,base,weighting,aw_surface,aw_base,seat\n" + csv_field(surface_name) + "," + csv_field(base_name) +
           "," + std::string(comfort::name(w)) + "," + format_number(e.surface_aw) + "," + format_number(e.base_aw) +
           "," + format_number(e.seat) + "\n";
}

}  // namespace gravelsim
