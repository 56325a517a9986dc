#include "library_errors.hpp"

#include <cstdio>
#include <stdexcept>

#include "gravelsim/analysis/stop_request.hpp"
#include "gravelsim/driver/driver.hpp"
#include "gravelsim/driver/loaded_netlist.hpp"

namespace gravelsim {

int reporting_library_errors(const char* command, const std::function<int()>& body) {
    try {
        return body();
    } catch (const api::NetlistError& e) {
        std::fputs(e.what(), stderr);
        return exit_bad_input;
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "gravelsim: error: %s\n", e.what());
        return exit_bad_input;
    } catch (const Interrupted&) {
        std::fputs("gravelsim: interrupted; nothing written\n", stderr);
        return exit_simulation_failed;
    } catch (const std::runtime_error& e) {  // SimulationError among them
        std::fprintf(stderr, "gravelsim: %s: %s\n", command, e.what());
        return exit_simulation_failed;
    }
}

}  // namespace gravelsim
