#pragma once
#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>

namespace gravelsim {

// A request from another thread that a running analysis stop at its next
// integrator step. The library never installs signal handlers: the CLI's
// signal watcher thread turns SIGINT/SIGTERM into a request (src/cli).
class StopRequest {
public:
    // `signal` is the signal's number (or any nonzero code for another cause).
    void request(int signal) noexcept { signal_.store(signal, std::memory_order_relaxed); }
    [[nodiscard]] bool requested() const noexcept { return signal() != 0; }
    [[nodiscard]] int signal() const noexcept { return signal_.load(std::memory_order_relaxed); }

    // Whether the run has reached the part that honours a request (the
    // transient and its output). Before that (reading the netlist) and on
    // paths that never poll (a .step sweep), the watcher lets the signal
    // end the process as if there were no watcher.
    void set_listening(bool on) noexcept { listening_.store(on); }
    [[nodiscard]] bool listening() const noexcept { return listening_.load(); }

    // The other direction of the channel: the running transient reports how
    // far it has integrated at every step, a watcher (the CLI's progress line,
    // a Python progress callback) reads it. Relaxed atomics: a step costs two
    // stores, and a reader only needs a recent value.
    void note_span(double tstop) const noexcept { tstop_.store(tstop, std::memory_order_relaxed); }
    void note_progress(double reached) const noexcept {
        reached_.store(reached, std::memory_order_relaxed);
        steps_.fetch_add(1, std::memory_order_relaxed);
    }
    [[nodiscard]] double reached() const noexcept { return reached_.load(std::memory_order_relaxed); }
    [[nodiscard]] double tstop() const noexcept { return tstop_.load(std::memory_order_relaxed); }
    [[nodiscard]] long steps() const noexcept { return steps_.load(std::memory_order_relaxed); }

private:
    std::atomic<int> signal_{0};
    std::atomic<bool> listening_{false};
    mutable std::atomic<double> reached_{0.0};
    mutable std::atomic<double> tstop_{0.0};
    mutable std::atomic<long> steps_{0};
};

// Thrown when an analysis honoured a StopRequest: not a failure of the
// simulation, so it is kept apart from SimulationError.
class Interrupted : public std::runtime_error {
public:
    // `reached`: how far the transient had integrated, if it had started.
    Interrupted(int signal, std::optional<double> reached);
    [[nodiscard]] int signal() const noexcept { return signal_; }
    [[nodiscard]] std::optional<double> reached() const noexcept { return reached_; }

private:
    int signal_;
    std::optional<double> reached_;
};

// "SIGINT", "SIGTERM", ... or "signal N".
std::string signal_name(int signal);

// Throws Interrupted if `stop` is set and has been requested.
void throw_if_stopped(const StopRequest* stop, std::optional<double> reached = std::nullopt);
// A transient's step: reports `reached` on `stop` (if any), then throw_if_stopped.
void step_done(const StopRequest* stop, double reached);

}  // namespace gravelsim
