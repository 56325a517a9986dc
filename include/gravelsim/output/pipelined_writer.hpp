#pragma once
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "gravelsim/output/csv_writer.hpp"

namespace gravelsim {

// Formats and writes rows on a second thread while the integrator keeps
// stepping: number formatting costs about as much as integrating a small
// network, so overlapping the two nearly halves the wall time. Rows travel in
// chunks, in order, so the file is byte-identical to a direct write.
class PipelinedCsvWriter {
public:
    PipelinedCsvWriter(TableWriter& writer, std::size_t values_per_row);
    ~PipelinedCsvWriter();
    PipelinedCsvWriter(const PipelinedCsvWriter&) = delete;
    PipelinedCsvWriter& operator=(const PipelinedCsvWriter&) = delete;

    void push(double first, std::span<const double> values);
    // Waits until every row is written; rethrows a write error from the thread.
    void finish();

private:
    void hand_over();
    void drain();

    TableWriter& writer_;
    std::size_t row_width_;
    std::size_t chunk_rows_;
    std::vector<double> filling_;
    std::mutex mutex_;
    std::condition_variable wake_writer_;
    std::condition_variable wake_producer_;
    std::deque<std::vector<double>> full_;
    std::vector<std::vector<double>> spare_;
    bool closing_ = false;
    std::exception_ptr failure_;
    std::thread thread_;
};

}  // namespace gravelsim
