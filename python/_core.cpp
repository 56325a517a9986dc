// gravelsim._core: the Python binding of the library's in-memory front end
// (gravelsim/driver/loaded_netlist.hpp) and of the ISO 2631 evaluation. The
// pure-Python layer (python/gravelsim) turns these results into numpy and
// pandas objects; nothing here parses, integrates or formats.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <exception>
#include <mutex>
#include <thread>

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/analysis/stop_request.hpp"
#include "gravelsim/comfort/iso2631.hpp"
#include "gravelsim/comfort/total_value.hpp"
#include "gravelsim/driver/loaded_netlist.hpp"
#include "gravelsim/driver/sensitivities.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using gravelsim::api::LoadedNetlist;
using gravelsim::api::Override;
using gravelsim::api::RunOptions;
using gravelsim::api::RunResult;
using gravelsim::api::Table;

// The Python exception types the translator raises; they live as long as the module.
struct ErrorTypes {
    nb::object netlist_error;
    nb::object simulation_error;
};

// A row-major table as a 2-D float64 array that owns the vector it views:
// no copy on the way to numpy.
nb::object to_python(Table&& table) {
    const std::size_t shape[2] = {table.rows(), table.width()};
    auto* values = new std::vector<double>(std::move(table.values));
    nb::capsule owner(values, [](void* p) noexcept { delete static_cast<std::vector<double>*>(p); });
    nb::ndarray<nb::numpy, double, nb::ndim<2>> array(values->data(), 2, shape, owner);
    nb::dict out;
    out["columns"] = table.columns;
    out["labels"] = table.labels;
    out["values"] = array;
    return out;
}

nb::object optional_table(std::optional<Table>& table) {
    if (!table) return nb::none();
    return to_python(std::move(*table));
}

nb::dict to_python(RunResult&& r) {
    nb::dict out;
    out["op"] = optional_table(r.op);
    out["tran"] = optional_table(r.tran);
    out["ac"] = optional_table(r.ac);
    out["psd"] = optional_table(r.psd);
    out["modes"] = optional_table(r.modes);
    out["dc"] = optional_table(r.dc);
    nb::list meas;
    for (const auto& m : r.measurements) meas.append(nb::make_tuple(m.name, m.value));
    out["meas"] = meas;
    out["warnings"] = r.warnings;
    return out;
}

nb::dict to_python(gravelsim::api::SensitivityResult&& r) {
    nb::dict out;
    out["parameters"] = r.parameters;
    out["values"] = r.values;
    nb::list meas;
    for (std::size_t m = 0; m < r.measurements.size(); ++m)
        meas.append(nb::make_tuple(r.measurements[m].name, r.measurements[m].value, r.gradients[m]));
    out["meas"] = meas;
    out["waveforms"] = optional_table(r.waveforms);
    out["op"] = optional_table(r.op);
    out["ac"] = optional_table(r.ac);
    out["warnings"] = r.warnings;
    return out;
}

std::vector<Override> overrides_of(const std::vector<std::pair<std::string, std::string>>& given) {
    std::vector<Override> out;
    for (const auto& [name, value] : given) out.push_back({name, value});
    return out;
}

// Runs the netlist on a worker thread without the GIL, so that other Python
// threads run (two simulations at once on two cores), while this thread
// wakes every 20 ms to let Python see a Ctrl-C: the run is then asked to stop
// at its next integrator step, and KeyboardInterrupt propagates. Every
// 0.25 s, and once at the end, `progress(reached, tstop, steps)` is called
// (with the GIL) if given; an exception from it stops the run and propagates.
RunResult run_releasing_gil(const LoadedNetlist& netlist, RunOptions options, nb::object progress) {
    gravelsim::StopRequest channel;
    options.stop = &channel;
    std::optional<RunResult> result;
    std::exception_ptr failure;
    std::optional<nb::python_error> callback_error;
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false, interrupted = false;
    auto report = [&] {
        try {
            progress(channel.reached(), channel.tstop(), channel.steps());
        } catch (nb::python_error& e) {
            callback_error.emplace(std::move(e));
            channel.request(SIGINT);
        }
    };
    {
        nb::gil_scoped_release unlocked;
        std::thread worker([&] {
            try {
                result = netlist.run(options);
            } catch (...) {
                failure = std::current_exception();
            }
            std::lock_guard lock(mutex);
            done = true;
            finished.notify_one();
        });
        auto last_report = std::chrono::steady_clock::now();
        std::unique_lock lock(mutex);
        while (!finished.wait_for(lock, std::chrono::milliseconds(20), [&] { return done; })) {
            if (interrupted || callback_error) continue;
            lock.unlock();
            {
                nb::gil_scoped_acquire locked;
                // Only the main thread sees signals; elsewhere this returns 0.
                if (PyErr_CheckSignals() != 0) {
                    interrupted = true;
                    channel.request(SIGINT);
                } else if (!progress.is_none() &&
                           std::chrono::steady_clock::now() - last_report >= std::chrono::milliseconds(250)) {
                    last_report = std::chrono::steady_clock::now();
                    report();
                }
            }
            lock.lock();
        }
        lock.unlock();
        worker.join();
    }
    if (interrupted) throw nb::python_error();  // the KeyboardInterrupt PyErr_CheckSignals left set
    if (callback_error) throw std::move(*callback_error);
    if (failure) std::rethrow_exception(failure);
    if (!progress.is_none()) {
        report();
        if (callback_error) throw std::move(*callback_error);
    }
    return std::move(*result);
}

void translate(const std::exception_ptr& p, void* payload) {
    const auto& types = *static_cast<const ErrorTypes*>(payload);
    try {
        std::rethrow_exception(p);
    } catch (const gravelsim::api::NetlistError& e) {
        nb::list diagnostics;
        for (const auto& d : e.diagnostics()) diagnostics.append(nb::cast(d));
        nb::object error = types.netlist_error(e.what());
        error.attr("diagnostics") = diagnostics;
        PyErr_SetObject(types.netlist_error.ptr(), error.ptr());
    } catch (const gravelsim::SimulationError& e) {
        nb::object error = types.simulation_error(e.what());
        error.attr("time") = e.reached() ? nb::cast(*e.reached()) : nb::none();
        error.attr("reason") = e.reason();
        PyErr_SetObject(types.simulation_error.ptr(), error.ptr());
    } catch (const gravelsim::comfort::SignalError& e) {
        PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const gravelsim::Interrupted& e) {
        PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
}

nb::dict comfort_measures(nb::ndarray<const double, nb::ndim<1>, nb::c_contig> time,
                          nb::ndarray<const double, nb::ndim<1>, nb::c_contig> acceleration, const std::string& weighting,
                          std::optional<double> from) {
    auto w = gravelsim::comfort::parse_weighting(weighting);
    if (!w) throw nb::value_error(("unknown weighting '" + weighting + "'; one of wk, wd, we, wc, wf").c_str());
    if (time.shape(0) != acceleration.shape(0)) throw nb::value_error("time and values differ in length");
    const std::span<const double> t(time.data(), time.shape(0)), a(acceleration.data(), acceleration.shape(0));
    gravelsim::comfort::Evaluation e;
    {
        nb::gil_scoped_release unlocked;
        e = gravelsim::comfort::evaluate(t, a, *w, "signal", from);
    }
    const auto& m = e.measures;
    nb::dict out;
    out["aw"] = m.aw;
    out["vdv"] = m.vdv;
    out["mtvv"] = m.mtvv;
    out["crest"] = m.crest;
    out["band"] = gravelsim::comfort::comfort_band_applies(*w) ? nb::cast(gravelsim::comfort::comfort_band(m.aw)) : nb::none();
    out["sample_rate"] = e.sample_rate;
    out["samples"] = e.samples;
    return out;
}

using Samples = nb::ndarray<const double, nb::ndim<1>, nb::c_contig>;

std::span<const double> span_of(const Samples& a) { return {a.data(), a.shape(0)}; }

std::string one_of(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

// ISO 2631-1 vibration total value of one measuring point: `axes` pairs an
// axis name (x, y, z, rx, ry, rz) with its samples at `time`.
nb::dict comfort_total_value(Samples time, const std::vector<std::pair<std::string, Samples>>& axes,
                             const std::string& point_name, const std::string& purpose_name,
                             std::optional<double> from) {
    namespace c = gravelsim::comfort;
    const auto point = c::parse_point(point_name);
    if (!point) throw nb::value_error(("unknown point '" + point_name + "'; one of " + one_of(c::point_names())).c_str());
    const auto purpose = c::parse_purpose(purpose_name);
    if (!purpose)
        throw nb::value_error(("unknown purpose '" + purpose_name + "'; one of " + one_of(c::purpose_names())).c_str());
    std::vector<c::AxisSignal> signals;
    for (const auto& [axis_name, values] : axes) {
        const auto axis = c::parse_axis(axis_name);
        if (!axis) throw nb::value_error(("unknown axis '" + axis_name + "'; one of " + one_of(c::axis_names())).c_str());
        if (values.shape(0) != time.shape(0))
            throw nb::value_error(("axis " + axis_name + ": time and values differ in length").c_str());
        signals.push_back({*axis, span_of(values), axis_name});
    }
    c::PointEvaluation e;
    {
        nb::gil_scoped_release unlocked;
        e = c::evaluate_point(span_of(time), signals, *point, *purpose, from);
    }
    nb::list parts;
    for (const c::AxisValue& a : e.axes) {
        nb::dict d;
        d["axis"] = std::string(c::name(a.axis));
        d["weighting"] = std::string(c::name(a.weighting));
        d["k"] = a.k;
        d["aw"] = a.aw;
        parts.append(d);
    }
    nb::dict out;
    out["total"] = e.total;
    out["axes"] = parts;
    out["band"] = *purpose == c::Purpose::comfort ? nb::cast(c::comfort_band(e.total)) : nb::none();
    return out;
}

nb::dict comfort_seat(Samples time, Samples surface, Samples base, const std::string& weighting,
                      std::optional<double> from) {
    namespace c = gravelsim::comfort;
    auto w = c::parse_weighting(weighting);
    if (!w) throw nb::value_error(("unknown weighting '" + weighting + "'; one of wk, wd, we, wc, wf").c_str());
    if (surface.shape(0) != time.shape(0) || base.shape(0) != time.shape(0))
        throw nb::value_error("time, surface and base differ in length");
    c::SeatEvaluation e;
    {
        nb::gil_scoped_release unlocked;
        e = c::evaluate_seat(span_of(time), span_of(surface), span_of(base), *w, from);
    }
    nb::dict out;
    out["seat"] = e.seat;
    out["surface_aw"] = e.surface_aw;
    out["base_aw"] = e.base_aw;
    return out;
}

}  // namespace

NB_MODULE(_core, m) {
    m.doc() = "gravelsim's compiled core; use the gravelsim package, not this module";

    nb::class_<gravelsim::api::Diagnostic>(m, "Diagnostic", "One problem found in the input, with its place.")
        .def_ro("file", &gravelsim::api::Diagnostic::file)
        .def_ro("line", &gravelsim::api::Diagnostic::line)
        .def_ro("column", &gravelsim::api::Diagnostic::column)
        .def_ro("severity", &gravelsim::api::Diagnostic::severity)
        .def_ro("message", &gravelsim::api::Diagnostic::message)
        .def("__repr__", [](const gravelsim::api::Diagnostic& d) {
            const std::string where = d.line == 0 ? std::string()
                                                  : d.file + ":" + std::to_string(d.line) + ":" +
                                                        std::to_string(d.column) + ": ";
            return where + d.severity + ": " + d.message;
        });

    auto* types = new ErrorTypes{
        nb::steal(PyErr_NewExceptionWithDoc("gravelsim.NetlistError",
                                            "Bad input: .diagnostics lists every problem (file, line, column, "
                                            "severity, message); str() is the compiler-style text.",
                                            PyExc_ValueError, nullptr)),
        nb::steal(PyErr_NewExceptionWithDoc("gravelsim.SimulationError",
                                            "An analysis failed: .time is how far it got (or None), .reason why.",
                                            PyExc_RuntimeError, nullptr))};
    m.attr("NetlistError") = types->netlist_error;
    m.attr("SimulationError") = types->simulation_error;
    // The types outlive every translation: the capsule frees them with the module.
    m.attr("_error_types") = nb::capsule(types, [](void* p) noexcept { delete static_cast<ErrorTypes*>(p); });
    nb::register_exception_translator(translate, types);

    nb::class_<LoadedNetlist>(m, "Netlist")
        .def_prop_ro("name", &LoadedNetlist::name)
        .def_prop_ro("parameters", &LoadedNetlist::parameter_names)
        .def_prop_ro("warnings", &LoadedNetlist::warnings)
        .def(
            "run",
            [](const LoadedNetlist& n, const std::vector<std::pair<std::string, std::string>>& params,
               std::optional<double> tstop, const std::vector<std::pair<std::string, double>>& solver_options,
               nb::object progress) {
                RunOptions options;
                options.parameters = overrides_of(params);
                options.tstop = tstop;
                options.solver_options = solver_options;
                return to_python(run_releasing_gil(n, options, std::move(progress)));
            },
            "params"_a, "tstop"_a = nb::none(), "options"_a = std::vector<std::pair<std::string, double>>{},
            "progress"_a = nb::none())
        .def(
            "sensitivities",
            [](const LoadedNetlist& n, const std::vector<std::string>& wrt,
               const std::vector<std::pair<std::string, std::string>>& params,
               const std::vector<std::pair<std::string, double>>& solver_options, bool waveforms) {
                gravelsim::api::SensitivityOptions options;
                options.wrt = wrt;
                options.run.parameters = overrides_of(params);
                options.run.solver_options = solver_options;
                options.waveforms = waveforms;
                gravelsim::api::SensitivityResult result;
                {
                    nb::gil_scoped_release unlocked;
                    result = gravelsim::api::sensitivities(n, options);
                }
                return to_python(std::move(result));
            },
            "wrt"_a, "params"_a, "options"_a, "waveforms"_a);

    m.def(
        "load",
        [](const std::filesystem::path& path, const std::vector<std::pair<std::string, std::string>>& params,
           bool strict) { return LoadedNetlist::from_file(path, overrides_of(params), strict); },
        "path"_a, "params"_a, "strict"_a = false);
    m.def(
        "loads",
        [](const std::string& text, const std::string& name,
           const std::vector<std::pair<std::string, std::string>>& params,
           bool strict) { return LoadedNetlist::from_text(text, name, overrides_of(params), strict); },
        "text"_a, "name"_a, "params"_a, "strict"_a = false);
    m.def("comfort", &comfort_measures, "time"_a, "values"_a, "weighting"_a, "start"_a = nb::none());
    m.def("total_value", &comfort_total_value, "time"_a, "axes"_a, "point"_a, "purpose"_a, "start"_a = nb::none());
    m.def("seat", &comfort_seat, "time"_a, "surface"_a, "base"_a, "weighting"_a, "start"_a = nb::none());
    m.def(
        "overall_total_value",
        [](const std::vector<double>& points) { return gravelsim::comfort::overall_total_value(points); }, "points"_a);
    m.attr("__version__") = GRAVELSIM_VERSION;
}
