#pragma once
// Internal to the driver: `gravelsim run`'s progress line on a terminal.
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "gravelsim/analysis/stop_request.hpp"

namespace gravelsim {

// Once a run has taken a second, rewrites one line of `terminal` every
// 0.25 s with the simulated time, the steps and an estimate of the time
// left (from the channel's progress reports), and erases it when the run
// ends. Disabled, it does nothing (no thread).
class ProgressLine {
public:
    ProgressLine(const StopRequest& channel, std::FILE* terminal, bool enabled);
    ~ProgressLine();
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

private:
    void watch();

    const StopRequest& channel_;
    std::FILE* terminal_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool finished_ = false;
    bool shown_ = false;
    std::thread thread_;
};

}  // namespace gravelsim
