#pragma once
// One instance of a gravelsim FMU (FMI 2.0 Co-Simulation): its netlist, the
// values the importer set, and the co-simulation once initialised. The C
// entry points (fmi2_functions.cpp) only translate to and from these calls;
// every method throws FmuError with the message the importer's logger gets.
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fmi2Functions.h"
#include "gravelsim/driver/cosimulation.hpp"
#include "gravelsim/driver/fmu_manifest.hpp"

namespace gravelsim::fmi {

class FmuError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class FmuInstance {
public:
    // Throws FmuError for a wrong GUID, a missing or unreadable resource, or a netlist the runtime rejects.
    FmuInstance(std::string name, const fmi2CallbackFunctions& callbacks, bool logging, const std::string& guid,
                const std::filesystem::path& resources);

    void setup_experiment(bool tolerance_defined, double tolerance, double start, bool stop_defined, double stop);
    void enter_initialization();
    void exit_initialization();
    void terminate();
    void reset();
    void get_real(const fmi2ValueReference vr[], std::size_t n, fmi2Real values[]);
    void set_real(const fmi2ValueReference vr[], std::size_t n, const fmi2Real values[]);
    void set_input_derivatives(const fmi2ValueReference vr[], std::size_t n, const fmi2Integer order[],
                               const fmi2Real values[]);
    void do_step(double current, double h);
    [[nodiscard]] double time() const;

    void set_logging(bool on) { logging_ = on; }
    // To the importer's logger: errors always, warnings when logging is on.
    void log(fmi2Status status, const std::string& message) const;
    // An error leaves the instance unusable until fmi2Reset, as FMI 2.0 asks.
    void mark_failed() { phase_ = Phase::failed; }

private:
    enum class Phase { instantiated, initialization, stepping, terminated, failed };
    const api::FmuVariable& variable(fmi2ValueReference vr) const;
    void require(bool allowed, const char* call) const;
    void start();

    std::string name_;
    fmi2CallbackFunctions callbacks_;
    bool logging_;
    std::filesystem::path resources_;
    api::FmuManifest manifest_;
    std::optional<api::LoadedNetlist> netlist_;
    api::CoSimulationInterface interface_;
    std::vector<api::FmuVariable> variables_;
    Phase phase_ = Phase::instantiated;
    // What the importer set before initialising: parameters and input starts.
    std::vector<std::optional<double>> parameter_values_;
    std::vector<std::optional<double>> input_values_;
    std::vector<std::optional<double>> input_slopes_;  // given in initialization mode, for the first step
    std::optional<double> tolerance_;
    std::optional<double> stop_time_;
    std::unique_ptr<api::CoSimulation> run_;
};

}  // namespace gravelsim::fmi
