#include "gravelsim/output/pipelined_writer.hpp"

#include <algorithm>

namespace gravelsim {
namespace {
// Enough rows per chunk to make the hand-over cost negligible, few enough
// that the writer starts early; at most this many chunks wait in the queue.
constexpr std::size_t target_chunk_values = 1 << 15;
constexpr std::size_t max_queued_chunks = 8;
}  // namespace

PipelinedCsvWriter::PipelinedCsvWriter(TableWriter& writer, std::size_t values_per_row)
    : writer_(writer), row_width_(values_per_row + 1),
      chunk_rows_(std::max<std::size_t>(1, target_chunk_values / (values_per_row + 1))) {
    filling_.reserve(chunk_rows_ * row_width_);
    thread_ = std::thread([this] { drain(); });
}

PipelinedCsvWriter::~PipelinedCsvWriter() {
    {
        std::lock_guard lock(mutex_);
        closing_ = true;
    }
    wake_writer_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void PipelinedCsvWriter::push(double first, std::span<const double> values) {
    filling_.push_back(first);
    filling_.insert(filling_.end(), values.begin(), values.end());
    if (filling_.size() >= chunk_rows_ * row_width_) hand_over();
}

void PipelinedCsvWriter::hand_over() {
    std::unique_lock lock(mutex_);
    wake_producer_.wait(lock, [this] { return full_.size() < max_queued_chunks || failure_; });
    if (failure_) std::rethrow_exception(failure_);
    full_.push_back(std::move(filling_));
    if (!spare_.empty()) {
        filling_ = std::move(spare_.back());
        spare_.pop_back();
    } else {
        filling_ = {};
        filling_.reserve(chunk_rows_ * row_width_);
    }
    filling_.clear();
    lock.unlock();
    wake_writer_.notify_one();
}

void PipelinedCsvWriter::finish() {
    if (!filling_.empty()) hand_over();
    {
        std::lock_guard lock(mutex_);
        closing_ = true;
    }
    wake_writer_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (failure_) std::rethrow_exception(failure_);
}

void PipelinedCsvWriter::drain() {
    for (;;) {
        std::vector<double> chunk;
        {
            std::unique_lock lock(mutex_);
            wake_writer_.wait(lock, [this] { return !full_.empty() || closing_; });
            if (full_.empty()) return;
            chunk = std::move(full_.front());
            full_.pop_front();
        }
        wake_producer_.notify_one();
        try {
            const std::span<const double> rows(chunk);
            for (std::size_t at = 0; at + row_width_ <= rows.size(); at += row_width_) {
                writer_.write_row(rows[at], rows.subspan(at + 1, row_width_ - 1));
            }
        } catch (...) {
            std::lock_guard lock(mutex_);
            failure_ = std::current_exception();
            wake_producer_.notify_all();
            return;
        }
        std::lock_guard lock(mutex_);
        spare_.push_back(std::move(chunk));
    }
}

}  // namespace gravelsim
