#include "gravelsim/analysis/stop_request.hpp"

#include <csignal>

#include <fmt/format.h>

namespace gravelsim {
namespace {

std::string describe(int signal, std::optional<double> reached) {
    std::string text = "interrupted by " + signal_name(signal);
    if (reached) text += fmt::format(" at t = {:.9g} s", *reached);
    return text;
}

}  // namespace

Interrupted::Interrupted(int signal, std::optional<double> reached)
    : std::runtime_error(describe(signal, reached)), signal_(signal), reached_(reached) {}

std::string signal_name(int signal) {
    switch (signal) {
        case SIGINT: return "SIGINT";
        case SIGTERM: return "SIGTERM";
        case SIGHUP: return "SIGHUP";
        default: return fmt::format("signal {}", signal);
    }
}

void throw_if_stopped(const StopRequest* stop, std::optional<double> reached) {
    if (stop != nullptr && stop->requested()) throw Interrupted(stop->signal(), reached);
}

void step_done(const StopRequest* stop, double reached) {
    if (stop == nullptr) return;
    stop->note_progress(reached);
    throw_if_stopped(stop, reached);
}

}  // namespace gravelsim
