// The FMI 2.0 entry points of a gravelsim FMU. Every one is a no-throw
// shell: it forwards to FmuInstance and turns an exception into fmi2Error
// with the message on the importer's logger, so nothing unwinds into the
// importer's C frames. Model Exchange and the saved-state functions are
// exported too (importers look every function up) and refuse with a reason.
#include <cstring>
#include <string>

#include "fmi2Functions.h"
#include "fmu_instance.hpp"
#include "resource_uri.hpp"

namespace {

using gravelsim::fmi::FmuError;
using gravelsim::fmi::FmuInstance;
using gravelsim::fmi::FmuLogger;
using gravelsim::fmi::resource_path;

FmuInstance* instance(fmi2Component c) { return static_cast<FmuInstance*>(c); }

template <class Body>
fmi2Status guarded(fmi2Component c, const char* call, Body body) noexcept {
    if (c == nullptr) return fmi2Error;
    FmuInstance* fmu = instance(c);
    try {
        body(*fmu);
        return fmi2OK;
    } catch (const std::exception& e) {
        fmu->log(true, std::string(call) + ": " + e.what());
    } catch (...) {
        fmu->log(true, std::string(call) + ": unknown failure");
    }
    return fmi2Error;
}

fmi2Status refuse(fmi2Component c, const char* call, const char* why) noexcept {
    if (c == nullptr) return fmi2Error;
    try {
        instance(c)->log(true, std::string(call) + ": " + why);
    } catch (...) {
    }
    return fmi2Error;
}

constexpr const char* not_model_exchange = "this FMU is for Co-Simulation only (no Model Exchange interface)";
constexpr const char* no_saved_states =
    "saving and restoring the FMU state is not supported (canGetAndSetFMUstate is false)";

void log_without_instance(const fmi2CallbackFunctions* functions, fmi2String name, const std::string& message) {
    if (functions == nullptr || functions->logger == nullptr) return;
    functions->logger(functions->componentEnvironment, name != nullptr ? name : "", fmi2Error, "logStatusError", "%s",
                      message.c_str());
}

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[]) {
    return guarded(c, "fmi2SetDebugLogging", [&](FmuInstance& f) { f.set_logging(loggingOn != fmi2False); });
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions, fmi2Boolean,
                              fmi2Boolean loggingOn) {
    try {
        if (functions == nullptr) return nullptr;
        if (fmuType != fmi2CoSimulation) {
            log_without_instance(functions, instanceName, not_model_exchange);
            return nullptr;
        }
        if (fmuGUID == nullptr || fmuResourceLocation == nullptr) {
            log_without_instance(functions, instanceName, "fmi2Instantiate: no GUID or resource location given");
            return nullptr;
        }
        // The importer's logger with its own environment and this instance's name.
        FmuLogger logger = [callbacks = *functions, name = std::string(instanceName != nullptr ? instanceName : "")](
                               bool error, const std::string& message) {
            if (callbacks.logger == nullptr) return;
            callbacks.logger(callbacks.componentEnvironment, name.c_str(), error ? fmi2Error : fmi2Warning,
                             error ? "logStatusError" : "logStatusWarning", "%s", message.c_str());
        };
        return new FmuInstance(std::move(logger), loggingOn != fmi2False, fmuGUID, resource_path(fmuResourceLocation));
    } catch (const std::exception& e) {
        log_without_instance(functions, instanceName, std::string("fmi2Instantiate: ") + e.what());
    } catch (...) {
        log_without_instance(functions, instanceName, "fmi2Instantiate: unknown failure");
    }
    return nullptr;
}

void fmi2FreeInstance(fmi2Component c) { delete instance(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    return guarded(c, "fmi2SetupExperiment", [&](FmuInstance& f) {
        f.setup_experiment(toleranceDefined != fmi2False, tolerance, startTime, stopTimeDefined != fmi2False, stopTime);
    });
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    return guarded(c, "fmi2EnterInitializationMode", [](FmuInstance& f) { f.enter_initialization(); });
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    return guarded(c, "fmi2ExitInitializationMode", [](FmuInstance& f) { f.exit_initialization(); });
}
fmi2Status fmi2Terminate(fmi2Component c) {
    return guarded(c, "fmi2Terminate", [](FmuInstance& f) { f.terminate(); });
}
fmi2Status fmi2Reset(fmi2Component c) {
    return guarded(c, "fmi2Reset", [](FmuInstance& f) { f.reset(); });
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    return guarded(c, "fmi2GetReal", [&](FmuInstance& f) { f.get_real(vr, nvr, value); });
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    return guarded(c, "fmi2SetReal", [&](FmuInstance& f) { f.set_real(vr, nvr, value); });
}
// Every variable is Real: other types have none to get or set.
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2Integer[]) {
    return nvr == 0 ? fmi2OK : refuse(c, "fmi2GetInteger", "this FMU has no Integer variables");
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2Boolean[]) {
    return nvr == 0 ? fmi2OK : refuse(c, "fmi2GetBoolean", "this FMU has no Boolean variables");
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2String[]) {
    return nvr == 0 ? fmi2OK : refuse(c, "fmi2GetString", "this FMU has no String variables");
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Integer[]) {
    return nvr == 0 ? fmi2OK : refuse(c, "fmi2SetInteger", "this FMU has no Integer variables");
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Boolean[]) {
    return nvr == 0 ? fmi2OK : refuse(c, "fmi2SetBoolean", "this FMU has no Boolean variables");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2String[]) {
    return nvr == 0 ? fmi2OK : refuse(c, "fmi2SetString", "this FMU has no String variables");
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate*) { return refuse(c, "fmi2GetFMUstate", no_saved_states); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate) { return refuse(c, "fmi2SetFMUstate", no_saved_states); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate*) { return refuse(c, "fmi2FreeFMUstate", no_saved_states); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate, size_t*) {
    return refuse(c, "fmi2SerializedFMUstateSize", no_saved_states);
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate, fmi2Byte[], size_t) {
    return refuse(c, "fmi2SerializeFMUstate", no_saved_states);
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte[], size_t, fmi2FMUstate*) {
    return refuse(c, "fmi2DeSerializeFMUstate", no_saved_states);
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2ValueReference[],
                                        size_t, const fmi2Real[], fmi2Real[]) {
    return refuse(c, "fmi2GetDirectionalDerivative", "directional derivatives are not provided");
}

fmi2Status fmi2EnterEventMode(fmi2Component c) { return refuse(c, "fmi2EnterEventMode", not_model_exchange); }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo*) {
    return refuse(c, "fmi2NewDiscreteStates", not_model_exchange);
}
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    return refuse(c, "fmi2EnterContinuousTimeMode", not_model_exchange);
}
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean, fmi2Boolean*, fmi2Boolean*) {
    return refuse(c, "fmi2CompletedIntegratorStep", not_model_exchange);
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real) { return refuse(c, "fmi2SetTime", not_model_exchange); }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real[], size_t) {
    return refuse(c, "fmi2SetContinuousStates", not_model_exchange);
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real[], size_t) {
    return refuse(c, "fmi2GetDerivatives", not_model_exchange);
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real[], size_t) {
    return refuse(c, "fmi2GetEventIndicators", not_model_exchange);
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real[], size_t) {
    return refuse(c, "fmi2GetContinuousStates", not_model_exchange);
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real[], size_t) {
    return refuse(c, "fmi2GetNominalsOfContinuousStates", not_model_exchange);
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    return guarded(c, "fmi2SetRealInputDerivatives",
                   [&](FmuInstance& f) { f.set_input_derivatives(vr, nvr, order, value); });
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[]) {
    return refuse(c, "fmi2GetRealOutputDerivatives", "output derivatives are not provided (maxOutputDerivativeOrder 0)");
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean) {
    return guarded(c, "fmi2DoStep", [&](FmuInstance& f) { f.do_step(currentCommunicationPoint, communicationStepSize); });
}
fmi2Status fmi2CancelStep(fmi2Component c) {
    return refuse(c, "fmi2CancelStep", "steps are computed synchronously: there is none to cancel");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
    return refuse(c, "fmi2GetStatus", "steps are computed synchronously: there is no pending status");
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
    if (s != fmi2LastSuccessfulTime) return refuse(c, "fmi2GetRealStatus", "only fmi2LastSuccessfulTime is provided");
    return guarded(c, "fmi2GetRealStatus", [&](FmuInstance& f) { *value = f.time(); });
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
    return refuse(c, "fmi2GetIntegerStatus", "no integer status is provided");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind, fmi2Boolean*) {
    return refuse(c, "fmi2GetBooleanStatus", "no boolean status is provided");
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
    return refuse(c, "fmi2GetStringStatus", "no string status is provided");
}

}  // extern "C"
