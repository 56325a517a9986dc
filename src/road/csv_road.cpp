#include "gravelsim/road/road_profile.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace gravelsim {
namespace {

class CsvRoad final : public RoadProfile {
public:
    CsvRoad(std::string source, std::vector<double> distances, std::vector<double> heights)
        : source_(std::move(source)), distances_(std::move(distances)), heights_(std::move(heights)) {}

    [[nodiscard]] double height(double s) const override {
        if (s <= distances_.front()) return heights_.front();
        if (s >= distances_.back()) return heights_.back();
        const std::size_t i = segment(s);
        const double fraction = (s - distances_[i]) / (distances_[i + 1] - distances_[i]);
        return heights_[i] + fraction * (heights_[i + 1] - heights_[i]);
    }

    // At a sample point this is the slope of the segment ahead, the one a
    // vehicle moving forward is about to drive on.
    [[nodiscard]] double slope(double s) const override {
        if (s < distances_.front() || s >= distances_.back()) return 0.0;
        const std::size_t i = segment(s);
        return (heights_[i + 1] - heights_[i]) / (distances_[i + 1] - distances_[i]);
    }

    // Straight segments between the samples.
    [[nodiscard]] double higher_derivative(double, int) const override { return 0.0; }

    // Every sample is a kink, the end points included (the slope drops to 0 there).
    [[nodiscard]] std::vector<double> corners(double s0, double s1) const override {
        auto first = std::lower_bound(distances_.begin(), distances_.end(), s0);
        auto last = std::upper_bound(first, distances_.end(), s1);
        return {first, last};
    }

    [[nodiscard]] std::string describe() const override {
        std::ostringstream out;
        out.precision(15);
        out << "measured road '" << source_ << "' (" << distances_.size() << " points over " << distances_.front()
            << ".." << distances_.back() << " m)";
        return out.str();
    }

private:
    // Index i of the segment [d_i, d_i+1) holding s, for s inside the samples.
    [[nodiscard]] std::size_t segment(double s) const {
        auto after = std::upper_bound(distances_.begin(), distances_.end(), s);
        return static_cast<std::size_t>(after - distances_.begin()) - 1;
    }

    std::string source_;
    std::vector<double> distances_;  // m, strictly increasing
    std::vector<double> heights_;    // m
};

std::string_view trim(std::string_view text) {
    constexpr std::string_view blanks = " \t\r\n\v\f";
    const auto begin = text.find_first_not_of(blanks);
    if (begin == std::string_view::npos) return {};
    return text.substr(begin, text.find_last_not_of(blanks) - begin + 1);
}

// The whole field must be one finite number; "1.5m" or "nan" is a typo, not data.
std::optional<double> parse_number(std::string_view field) {
    if (!field.empty() && field.front() == '+') field.remove_prefix(1);  // from_chars rejects a leading '+'
    double value = 0.0;
    const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (error != std::errc{} || end != field.data() + field.size() || !std::isfinite(value)) return std::nullopt;
    return value;
}

class CsvRoadReader {
public:
    explicit CsvRoadReader(const std::filesystem::path& file) : file_(file), name_(file.string()) {}

    RoadProfilePtr read() {
        // A directory opens fine on POSIX and then reads as an empty file.
        std::error_code ignored;
        const auto type = std::filesystem::status(file_, ignored).type();
        if (type == std::filesystem::file_type::directory)
            throw std::runtime_error("cannot open road profile '" + name_ + "': it is a directory");
        // A device or a pipe (/dev/zero, /dev/stdin) would never end, or never come.
        if (type != std::filesystem::file_type::regular && type != std::filesystem::file_type::not_found)
            throw std::runtime_error("cannot open road profile '" + name_ + "': not a regular file");
        std::ifstream in(file_);
        if (!in) throw std::runtime_error("cannot open road profile '" + name_ + "': " + std::strerror(errno));
        std::string line;
        bool seen_content = false;
        while (std::getline(in, line)) {
            ++line_number_;
            // '#' starts a comment, on a line of its own or after a row.
            const std::string_view text = trim(std::string_view(line).substr(0, line.find('#')));
            if (text.empty()) continue;
            const bool first = !seen_content;
            seen_content = true;
            add_row(text, first);
        }
        if (in.bad()) throw error("read failed: " + std::string(std::strerror(errno)));
        if (distances_.size() < 2) {
            std::ostringstream out;
            out << "a road profile needs at least 2 points (distance,height), found " << distances_.size();
            throw error(out.str());
        }
        return std::make_shared<CsvRoad>(name_, std::move(distances_), std::move(heights_));
    }

private:
    void add_row(std::string_view text, bool first_content_line) {
        const auto comma = text.find(',');
        const std::string_view distance_field = trim(text.substr(0, comma));
        const std::string_view height_field =
            comma == std::string_view::npos ? std::string_view{} : trim(text.substr(comma + 1));
        const auto distance = parse_number(distance_field);
        const auto height = parse_number(height_field);
        // Only a first line without any number reads as a header; a partly
        // numeric line is a damaged data row and must not vanish silently.
        if (first_content_line && !distance && !height) return;

        if (comma == std::string_view::npos)
            throw error("expected 'distance,height', found '" + std::string(text) + "'");
        if (height_field.find(',') != std::string_view::npos)
            throw error("expected 2 columns 'distance,height', found more in '" + std::string(text) + "'");
        if (distance_field.empty()) throw error("missing distance");
        if (!distance) throw error("distance '" + std::string(distance_field) + "' is not a finite number");
        if (height_field.empty()) throw error("missing height");
        if (!height) throw error("height '" + std::string(height_field) + "' is not a finite number");
        if (!distances_.empty() && *distance <= distances_.back()) {
            std::ostringstream out;
            out.precision(15);
            out << "distance " << *distance << " does not increase (previous point at " << distances_.back()
                << " m, line " << previous_line_ << ")";
            throw error(out.str());
        }
        distances_.push_back(*distance);
        heights_.push_back(*height);
        previous_line_ = line_number_;
    }

    [[nodiscard]] std::runtime_error error(const std::string& reason) const {
        return std::runtime_error(name_ + ":" + std::to_string(std::max<std::size_t>(line_number_, 1)) + ": " + reason);
    }

    std::filesystem::path file_;
    std::string name_;
    std::size_t line_number_ = 0;
    std::size_t previous_line_ = 0;
    std::vector<double> distances_;
    std::vector<double> heights_;
};

}  // namespace

RoadProfilePtr make_csv_road(const std::filesystem::path& file) { return CsvRoadReader(file).read(); }

}  // namespace gravelsim
