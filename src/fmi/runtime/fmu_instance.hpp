#pragma once
// One instance of a gravelsim FMU (Co-Simulation, FMI 2.0 or 3.0): its
// netlist, the values the importer set, and the co-simulation once
// initialised. The C entry points (fmi2_functions.cpp, fmi3_functions.cpp)
// only translate to and from these calls; every method throws FmuError with
// the message the importer's logger gets.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gravelsim/driver/cosimulation.hpp"
#include "gravelsim/driver/fmu_manifest.hpp"

namespace gravelsim::fmi {

class FmuError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The importer's logger: (is an error, message).
using FmuLogger = std::function<void(bool, const std::string&)>;

class FmuInstance {
public:
    // Throws FmuError for a wrong GUID (FMI 3: instantiation token), a
    // missing or unreadable resource, or a netlist the runtime rejects.
    FmuInstance(FmuLogger logger, bool logging, const std::string& guid, const std::filesystem::path& resources);

    void setup_experiment(bool tolerance_defined, double tolerance, double start, bool stop_defined, double stop);
    void enter_initialization();
    void exit_initialization();
    void terminate();
    void reset();
    void get_real(const std::uint32_t vr[], std::size_t n, double values[]);
    void set_real(const std::uint32_t vr[], std::size_t n, const double values[]);
    void set_input_derivatives(const std::uint32_t vr[], std::size_t n, const std::int32_t order[],
                               const double values[]);
    void do_step(double current, double h);
    // Throws unless initialised and stepping (FMI 3.0's step mode).
    void require_stepping() const { require(phase_ == Phase::stepping); }
    [[nodiscard]] double time() const;

    void set_logging(bool on) { logging_ = on; }
    // To the importer's logger: errors always, warnings when logging is on.
    void log(bool error, const std::string& message) const;
    // FMI 3.0 declares the independent variable, time, at this value reference.
    [[nodiscard]] std::uint32_t time_reference() const { return static_cast<std::uint32_t>(variables_.size()); }
    // An error leaves the instance unusable until fmi2Reset, as FMI 2.0 asks.
    void mark_failed() { phase_ = Phase::failed; }

private:
    enum class Phase { instantiated, initialization, stepping, terminated, failed };
    const api::FmuVariable& variable(std::uint32_t vr) const;
    void require(bool allowed) const;
    void start();
    void set_tunable(std::size_t index, double value);

    FmuLogger logger_;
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
