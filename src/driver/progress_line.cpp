#include "progress_line.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

namespace gravelsim {

ProgressLine::ProgressLine(const StopRequest& channel, std::FILE* terminal, bool enabled)
    : channel_(channel), terminal_(terminal) {
    if (enabled) thread_ = std::thread([this] { watch(); });
}

ProgressLine::~ProgressLine() {
    if (!thread_.joinable()) return;
    {
        std::lock_guard lock(mutex_);
        finished_ = true;
    }
    wake_.notify_one();
    thread_.join();
    if (shown_) {
        std::fputs("\r\033[K", terminal_);  // the results' own lines follow on a clean line
        std::fflush(terminal_);
    }
}

namespace {

std::string duration(double seconds) {
    if (seconds < 60) return fmt::format("{:.0f} s", std::ceil(seconds));
    return fmt::format("{:.0f} min {:02.0f} s", std::floor(seconds / 60), std::fmod(std::ceil(seconds), 60.0));
}

}  // namespace

void ProgressLine::watch() {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    std::unique_lock lock(mutex_);
    for (;;) {
        if (wake_.wait_for(lock, std::chrono::milliseconds(250), [this] { return finished_; })) return;
        const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
        const double reached = channel_.reached(), tstop = channel_.tstop();
        if (elapsed < 1.0 || !(tstop > 0)) continue;
        const double done = std::min(1.0, std::max(0.0, reached / tstop));
        std::string left = done > 0 ? ", about " + duration(elapsed * (1 - done) / done) + " left" : "";
        std::fputs(fmt::format("\r\033[Kgravelsim: t = {:.4g} s of {:.4g} s ({:.0f} %), {} steps{}", reached, tstop,
                               100 * done, channel_.steps(), left)
                       .c_str(),
                   terminal_);
        std::fflush(terminal_);
        shown_ = true;
    }
}

}  // namespace gravelsim
