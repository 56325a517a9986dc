// The FMI 3.0 entry points of a gravelsim FMU (Co-Simulation), as
// fmi2_functions.cpp for FMI 2.0: no-throw shells over FmuInstance, every
// exception an fmi3Error with the reason on the importer's logger. Every
// function of the standard is exported; those not provided refuse with why.
#include <string>

#include "fmi3Functions.h"
#include "fmu_instance.hpp"

namespace {

using gravelsim::fmi::FmuInstance;
using gravelsim::fmi::FmuLogger;

FmuInstance* instance_of(fmi3Instance instance) { return static_cast<FmuInstance*>(instance); }

template <class Body>
fmi3Status guarded(fmi3Instance instance, const char* call, Body body) noexcept {
    if (instance == nullptr) return fmi3Error;
    FmuInstance* fmu = instance_of(instance);
    try {
        body(*fmu);
        return fmi3OK;
    } catch (const std::exception& e) {
        fmu->log(true, std::string(call) + ": " + e.what());
    } catch (...) {
        fmu->log(true, std::string(call) + ": unknown failure");
    }
    return fmi3Error;
}

fmi3Status refuse(fmi3Instance instance, const char* call, const char* why) noexcept {
    if (instance == nullptr) return fmi3Error;
    try {
        instance_of(instance)->log(true, std::string(call) + ": " + why);
    } catch (...) {
    }
    return fmi3Error;
}

constexpr const char* not_model_exchange = "this FMU is for Co-Simulation only (no Model Exchange interface)";
constexpr const char* no_scheduled_execution = "this FMU is for Co-Simulation only (no Scheduled Execution)";
constexpr const char* no_saved_states =
    "saving and restoring the FMU state is not supported (canGetAndSetFMUState is false)";
constexpr const char* only_float64 = "this FMU has Float64 variables only";
constexpr const char* no_partial_derivatives = "partial derivatives are not provided";
constexpr const char* no_clocks = "this FMU has no clocks and no structural parameters";
constexpr const char* no_event_mode = "this FMU has no event mode (hasEventMode is false)";
constexpr const char* no_dependencies = "variable dependencies are not provided";
constexpr const char* no_output_derivatives = "output derivatives are not provided (maxOutputDerivativeOrder 0)";

void log_without_instance(fmi3InstanceEnvironment environment, fmi3LogMessageCallback log, const std::string& message) {
    if (log != nullptr) log(environment, fmi3Error, "logStatusError", message.c_str());
}

}  // namespace

extern "C" {

const char* fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t, const fmi3String[]) {
    return guarded(instance, "fmi3SetDebugLogging", [&](FmuInstance& f) { f.set_logging(loggingOn); });
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    log_without_instance(instanceEnvironment, logMessage, not_model_exchange);
    return nullptr;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String, fmi3String instantiationToken, fmi3String resourcePath,
                                         fmi3Boolean, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                         fmi3Boolean, const fmi3ValueReference[], size_t,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback) {
    try {
        if (eventModeUsed) {
            log_without_instance(instanceEnvironment, logMessage, std::string("fmi3InstantiateCoSimulation: ") + no_event_mode);
            return nullptr;
        }
        if (instantiationToken == nullptr || resourcePath == nullptr) {
            log_without_instance(instanceEnvironment, logMessage,
                                 "fmi3InstantiateCoSimulation: no instantiation token or resource path given");
            return nullptr;
        }
        FmuLogger logger = [instanceEnvironment, logMessage](bool error, const std::string& message) {
            if (logMessage == nullptr) return;
            logMessage(instanceEnvironment, error ? fmi3Error : fmi3Warning, error ? "logStatusError" : "logStatusWarning",
                       message.c_str());
        };
        return new FmuInstance(std::move(logger), loggingOn, instantiationToken, resourcePath);
    } catch (const std::exception& e) {
        log_without_instance(instanceEnvironment, logMessage, std::string("fmi3InstantiateCoSimulation: ") + e.what());
    } catch (...) {
        log_without_instance(instanceEnvironment, logMessage, "fmi3InstantiateCoSimulation: unknown failure");
    }
    return nullptr;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback,
                                               fmi3LockPreemptionCallback, fmi3UnlockPreemptionCallback) {
    log_without_instance(instanceEnvironment, logMessage, no_scheduled_execution);
    return nullptr;
}

void fmi3FreeInstance(fmi3Instance instance) { delete instance_of(instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    return guarded(instance, "fmi3EnterInitializationMode", [&](FmuInstance& f) {
        f.setup_experiment(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
        f.enter_initialization();
    });
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    return guarded(instance, "fmi3ExitInitializationMode", [](FmuInstance& f) { f.exit_initialization(); });
}
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    // Without event mode the instance is in step mode once initialised.
    return guarded(instance, "fmi3EnterStepMode", [](FmuInstance& f) { f.require_stepping(); });
}
fmi3Status fmi3Terminate(fmi3Instance instance) {
    return guarded(instance, "fmi3Terminate", [](FmuInstance& f) { f.terminate(); });
}
fmi3Status fmi3Reset(fmi3Instance instance) {
    return guarded(instance, "fmi3Reset", [](FmuInstance& f) { f.reset(); });
}

// Every variable is a scalar Float64: one value per value reference.
fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Float64 values[], size_t nValues) {
    return guarded(instance, "fmi3GetFloat64", [&](FmuInstance& f) {
        if (nValues != nValueReferences) throw gravelsim::fmi::FmuError("every variable is a scalar: give one value each");
        f.get_real(valueReferences, nValueReferences, values);
    });
}
fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Float64 values[], size_t nValues) {
    return guarded(instance, "fmi3SetFloat64", [&](FmuInstance& f) {
        if (nValues != nValueReferences) throw gravelsim::fmi::FmuError("every variable is a scalar: give one value each");
        f.set_real(valueReferences, nValueReferences, values);
    });
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean, fmi3Boolean* eventHandlingNeeded, fmi3Boolean* terminateSimulation,
                      fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime) {
    const fmi3Status status = guarded(instance, "fmi3DoStep", [&](FmuInstance& f) {
        f.do_step(currentCommunicationPoint, communicationStepSize);
    });
    if (eventHandlingNeeded != nullptr) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation != nullptr) *terminateSimulation = fmi3False;
    if (earlyReturn != nullptr) *earlyReturn = fmi3False;
    if (lastSuccessfulTime != nullptr && instance != nullptr) *lastSuccessfulTime = instance_of(instance)->time();
    return status;
}

// ------------------------------------------------------------------ not provided

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    return refuse(instance, "fmi3EnterEventMode", no_event_mode);
}

fmi3Status fmi3GetFloat32(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3Float32 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetFloat32", only_float64);
}

fmi3Status fmi3GetInt8(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3Int8 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetInt8", only_float64);
}

fmi3Status fmi3GetUInt8(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3UInt8 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetUInt8", only_float64);
}

fmi3Status fmi3GetInt16(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3Int16 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetInt16", only_float64);
}

fmi3Status fmi3GetUInt16(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3UInt16 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetUInt16", only_float64);
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3Int32 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetInt32", only_float64);
}

fmi3Status fmi3GetUInt32(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3UInt32 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetUInt32", only_float64);
}

fmi3Status fmi3GetInt64(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3Int64 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetInt64", only_float64);
}

fmi3Status fmi3GetUInt64(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3UInt64 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetUInt64", only_float64);
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3Boolean /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetBoolean", only_float64);
}

fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, fmi3String /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetString", only_float64);
}

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, size_t /*valueSizes*/[], fmi3Binary /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3GetBinary", only_float64);
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, fmi3Clock /*values*/[]) {
    return refuse(instance, "fmi3GetClock", no_clocks);
}

fmi3Status fmi3SetFloat32(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3Float32 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetFloat32", only_float64);
}

fmi3Status fmi3SetInt8(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3Int8 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetInt8", only_float64);
}

fmi3Status fmi3SetUInt8(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3UInt8 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetUInt8", only_float64);
}

fmi3Status fmi3SetInt16(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3Int16 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetInt16", only_float64);
}

fmi3Status fmi3SetUInt16(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3UInt16 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetUInt16", only_float64);
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3Int32 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetInt32", only_float64);
}

fmi3Status fmi3SetUInt32(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3UInt32 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetUInt32", only_float64);
}

fmi3Status fmi3SetInt64(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3Int64 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetInt64", only_float64);
}

fmi3Status fmi3SetUInt64(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3UInt64 /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetUInt64", only_float64);
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3Boolean /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetBoolean", only_float64);
}

fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const fmi3String /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetString", only_float64);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t nValueReferences, const size_t /*valueSizes*/[], const fmi3Binary /*values*/[], size_t /*nValues*/) {
    return nValueReferences == 0 ? fmi3OK : refuse(instance, "fmi3SetBinary", only_float64);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, const fmi3Clock /*values*/[]) {
    return refuse(instance, "fmi3SetClock", no_clocks);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference /*valueReference*/, size_t* /*nDependencies*/) {
    return refuse(instance, "fmi3GetNumberOfVariableDependencies", no_dependencies);
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference /*dependent*/, size_t /*elementIndicesOfDependent*/[], fmi3ValueReference /*independents*/[], size_t /*elementIndicesOfIndependents*/[], fmi3DependencyKind /*dependencyKinds*/[], size_t /*nDependencies*/) {
    return refuse(instance, "fmi3GetVariableDependencies", no_dependencies);
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState* /*FMUState*/) {
    return refuse(instance, "fmi3GetFMUState", no_saved_states);
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState /*FMUState*/) {
    return refuse(instance, "fmi3SetFMUState", no_saved_states);
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState* /*FMUState*/) {
    return refuse(instance, "fmi3FreeFMUState", no_saved_states);
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState /*FMUState*/, size_t* /*size*/) {
    return refuse(instance, "fmi3SerializedFMUStateSize", no_saved_states);
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState /*FMUState*/, fmi3Byte /*serializedState*/[], size_t /*size*/) {
    return refuse(instance, "fmi3SerializeFMUState", no_saved_states);
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte /*serializedState*/[], size_t /*size*/, fmi3FMUState* /*FMUState*/) {
    return refuse(instance, "fmi3DeserializeFMUState", no_saved_states);
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference /*unknowns*/[], size_t /*nUnknowns*/, const fmi3ValueReference /*knowns*/[], size_t /*nKnowns*/, const fmi3Float64 /*seed*/[], size_t /*nSeed*/, fmi3Float64 /*sensitivity*/[], size_t /*nSensitivity*/) {
    return refuse(instance, "fmi3GetDirectionalDerivative", no_partial_derivatives);
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference /*unknowns*/[], size_t /*nUnknowns*/, const fmi3ValueReference /*knowns*/[], size_t /*nKnowns*/, const fmi3Float64 /*seed*/[], size_t /*nSeed*/, fmi3Float64 /*sensitivity*/[], size_t /*nSensitivity*/) {
    return refuse(instance, "fmi3GetAdjointDerivative", no_partial_derivatives);
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    return refuse(instance, "fmi3EnterConfigurationMode", no_clocks);
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    return refuse(instance, "fmi3ExitConfigurationMode", no_clocks);
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, fmi3Float64 /*intervals*/[], fmi3IntervalQualifier /*qualifiers*/[]) {
    return refuse(instance, "fmi3GetIntervalDecimal", no_clocks);
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, fmi3UInt64 /*counters*/[], fmi3UInt64 /*resolutions*/[], fmi3IntervalQualifier /*qualifiers*/[]) {
    return refuse(instance, "fmi3GetIntervalFraction", no_clocks);
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, fmi3Float64 /*shifts*/[]) {
    return refuse(instance, "fmi3GetShiftDecimal", no_clocks);
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, fmi3UInt64 /*counters*/[], fmi3UInt64 /*resolutions*/[]) {
    return refuse(instance, "fmi3GetShiftFraction", no_clocks);
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, const fmi3Float64 /*intervals*/[]) {
    return refuse(instance, "fmi3SetIntervalDecimal", no_clocks);
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, const fmi3UInt64 /*counters*/[], const fmi3UInt64 /*resolutions*/[]) {
    return refuse(instance, "fmi3SetIntervalFraction", no_clocks);
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, const fmi3Float64 /*shifts*/[]) {
    return refuse(instance, "fmi3SetShiftDecimal", no_clocks);
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, const fmi3UInt64 /*counters*/[], const fmi3UInt64 /*resolutions*/[]) {
    return refuse(instance, "fmi3SetShiftFraction", no_clocks);
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    return refuse(instance, "fmi3EvaluateDiscreteStates", no_event_mode);
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean* /*discreteStatesNeedUpdate*/, fmi3Boolean* /*terminateSimulation*/, fmi3Boolean* /*nominalsOfContinuousStatesChanged*/, fmi3Boolean* /*valuesOfContinuousStatesChanged*/, fmi3Boolean* /*nextEventTimeDefined*/, fmi3Float64* /*nextEventTime*/) {
    return refuse(instance, "fmi3UpdateDiscreteStates", no_event_mode);
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    return refuse(instance, "fmi3EnterContinuousTimeMode", not_model_exchange);
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean /*noSetFMUStatePriorToCurrentPoint*/, fmi3Boolean* /*enterEventMode*/, fmi3Boolean* /*terminateSimulation*/) {
    return refuse(instance, "fmi3CompletedIntegratorStep", not_model_exchange);
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 /*time*/) {
    return refuse(instance, "fmi3SetTime", not_model_exchange);
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 /*continuousStates*/[], size_t /*nContinuousStates*/) {
    return refuse(instance, "fmi3SetContinuousStates", not_model_exchange);
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 /*derivatives*/[], size_t /*nContinuousStates*/) {
    return refuse(instance, "fmi3GetContinuousStateDerivatives", not_model_exchange);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 /*eventIndicators*/[], size_t /*nEventIndicators*/) {
    return refuse(instance, "fmi3GetEventIndicators", not_model_exchange);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 /*continuousStates*/[], size_t /*nContinuousStates*/) {
    return refuse(instance, "fmi3GetContinuousStates", not_model_exchange);
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 /*nominals*/[], size_t /*nContinuousStates*/) {
    return refuse(instance, "fmi3GetNominalsOfContinuousStates", not_model_exchange);
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t* /*nEventIndicators*/) {
    return refuse(instance, "fmi3GetNumberOfEventIndicators", not_model_exchange);
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t* /*nContinuousStates*/) {
    return refuse(instance, "fmi3GetNumberOfContinuousStates", not_model_exchange);
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference /*valueReferences*/[], size_t /*nValueReferences*/, const fmi3Int32 /*orders*/[], fmi3Float64 /*values*/[], size_t /*nValues*/) {
    return refuse(instance, "fmi3GetOutputDerivatives", no_output_derivatives);
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference /*clockReference*/, fmi3Float64 /*activationTime*/) {
    return refuse(instance, "fmi3ActivateModelPartition", no_scheduled_execution);
}

}  // extern "C"
