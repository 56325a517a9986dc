#pragma once
#include <span>
#include <string>
#include <vector>

namespace gravelsim {

// Where an analysis puts its table: a CSV file (CsvWriter) or memory
// (MemoryTable, for the Python package). The analyses write the same rows to
// either, so the numbers in memory are the ones the CSV holds.
class TableWriter {
public:
    virtual ~TableWriter() = default;
    virtual void write_header(const std::vector<std::string>& columns) = 0;
    virtual void write_row(double first, std::span<const double> values) = 0;
    // A row whose first field is text (".op" tables: quantity,value).
    virtual void write_labeled_row(const std::string& label, std::span<const double> values) = 0;
};

// A table kept in memory, row-major: row r is values[r * width .. (r + 1) * width).
class MemoryTable final : public TableWriter {
public:
    void write_header(const std::vector<std::string>& columns) override { columns_ = columns; }
    void write_row(double first, std::span<const double> values) override {
        values_.push_back(first);
        values_.insert(values_.end(), values.begin(), values.end());
    }
    void write_labeled_row(const std::string& label, std::span<const double> values) override {
        labels_.push_back(label);
        values_.insert(values_.end(), values.begin(), values.end());
    }

    [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
    // The first field of each labelled row (empty for a numeric table).
    [[nodiscard]] const std::vector<std::string>& labels() const { return labels_; }
    [[nodiscard]] const std::vector<double>& values() const { return values_; }
    [[nodiscard]] std::vector<double> take_values() { return std::move(values_); }

private:
    std::vector<std::string> columns_;
    std::vector<std::string> labels_;
    std::vector<double> values_;
};

}  // namespace gravelsim
