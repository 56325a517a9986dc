// Mechanical components in SI units, mapped onto their electrical analogues
// (mobility analogy: velocity = voltage, force = current). This file is the
// one place where the mapping lives; docs/netlist.md has the table.
//
//   mass NAME node m=kg [g=m/s^2]       -> capacitor m from node to ground (and a
//                                          constant current m*g out of the node: its weight)
//   spring NAME a b k=N/m [x0=m|f0=N]   -> inductor 1/k, IC current k*x0 (or f0)
//   damper NAME a b b=N*s/m             -> conductance b
//   inerter NAME a b m=kg               -> capacitor m between a and b
//   force NAME on against F|SIN(..)     -> current source pushing `on`, reacting on `against`
//   velocity NAME node ref v|SIN(..)    -> voltage source v(node) - v(ref)
//   displacement NAME node ref y|SIN(..)|road=R speed=v [offset=m] [side=left|right] [patch=m]
//                                       -> voltage source dy/dt (a road pushing through the next spring)
//   roadforce NAME node ref road=R speed=v k=N/m [offset=m] [side=left|right] [patch=m]
//                                       -> current source k*y(t): the study's Norton form
// side= picks a path of a two-path road; patch= averages the road over a
// tyre's contact length (src/road/enveloped_road.cpp).
// and, each in a file of its own:
//   body NAME front rear m= af= ar= ... -> three capacitors on the axle nodes (body.cpp)
//   body NAME n1 ... nk m= ... at=(...) -> capacitors on heave, pitch, roll and one
//                                          constraint row per point (plane_body.cpp)
//   antiroll NAME lw lc rw rc k= lever= -> inductor lever^2/k on the difference of the
//                                          two suspension deflections (anti_roll_bar.cpp)
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "builders.hpp"
#include "gravelsim/road/road_waveform.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {
namespace {

const std::vector<std::string>& no_options() {
    static const std::vector<std::string> none;
    return none;
}

std::optional<double> required_option(CardReader& reader, std::string_view key, std::string_view unit,
                                      std::string_view usage) {
    if (reader.find_option(key) == nullptr) {
        reader.error(reader.loc(), fmt::format("{}: missing {}= ({})", reader.name(), key, usage));
        return std::nullopt;
    }
    return reader.option_si(key, unit);
}

// `key` names the option the value came from, so that a value from a
// .param is traced back to it.
bool positive(CardReader& reader, std::string_view key, double value, std::string_view what) {
    if (value > 0) return true;
    reader.value_error(reader.loc(), key, fmt::format("{}: {} must be positive, got {}", reader.name(), what, value));
    return false;
}


// A road sampled at this axle: road=NAME speed=m/s [offset=m] [side=] [patch=]; nullopt (no
// road given) vs nullptr (given but wrong) are kept apart by `given`.
struct RoadSample {
    bool given = false;
    WaveformPtr waveform;
    RoadSampling sampling;  // the .road's name (lower-case), speed, offset, frequency
};

RoadSample read_road_sample(CardReader& reader) {
    RoadSample sample;
    const netlist::Value* road = reader.option_text("road");
    if (road == nullptr) {
        for (const char* key : {"speed", "offset", "side", "patch"}) {
            if (reader.find_option(key) == nullptr) continue;
            reader.error(reader.find_option(key)->name_loc,
                         fmt::format("{}: '{}=' only applies with road=NAME", reader.name(), key));
            (void)reader.option_text(key);  // reported: not again as an unexpected parameter
        }
        return sample;
    }
    sample.given = true;
    const netlist::Item* side = reader.find_option("side");
    if (side != nullptr) (void)reader.option_text("side");  // read here, not again as an unexpected parameter
    RoadProfilePtr profile = reader.context().road(*road, side);
    if (reader.find_option("speed") == nullptr) {
        reader.error(road->loc, fmt::format("{}: a road needs the vehicle's speed=m/s", reader.name()));
        return sample;
    }
    auto speed = reader.option_si("speed", "m/s");
    auto offset = reader.option_si("offset", "m");
    const bool patch_given = reader.find_option("patch") != nullptr;
    auto patch = reader.option_si("patch", "m");
    if (!profile || !speed || (patch_given && !patch)) return sample;
    if (!positive(reader, "speed", *speed, "speed")) return sample;
    // patch=0 is a point contact, so a sweep can include the tyre without enveloping.
    if (patch && !(*patch >= 0.0)) {
        reader.value_error(reader.find_option("patch")->value.loc, "patch",
                           fmt::format("{}: contact patch must not be negative, got {}", reader.name(), *patch));
        return sample;
    }
    if (patch && *patch == 0.0) patch.reset();
    const double wavelength = profile->shortest_wavelength();
    const double repeats_after = profile->repeats_after();
    if (patch) profile = make_enveloped_road(std::move(profile), *patch);
    sample.waveform = make_road_waveform(std::move(profile), *speed, offset.value_or(0.0));
    sample.sampling = RoadSampling{.road = to_lower(road->text),
                                   .speed = *speed,
                                   .offset = offset.value_or(0.0),
                                   .frequency = wavelength > 0 ? *speed / wavelength : 0.0,
                                   .side = side != nullptr ? to_lower(side->value.text) : std::string(),
                                   .patch = patch.value_or(0.0),
                                   .repeats_after = repeats_after};
    return sample;
}

std::optional<std::pair<Unknown, Unknown>> read_two_nodes(CardReader& reader, const char* first, const char* second) {
    auto a = reader.next_node(first);
    auto b = reader.next_node(second);
    if (!a || !b) return std::nullopt;
    return std::pair{*a, *b};
}

// A card with curve= takes no linear coefficient beside it.
bool only_the_curve(CardReader& reader, const char* key, const char* what) {
    const netlist::Item* given = reader.find_option(key);
    if (given == nullptr) return true;
    reader.error(given->name_loc, fmt::format("{}: give the {} {}= or a curve=, not both", reader.name(), what, key));
    return false;
}

}  // namespace

MechanicalPart mechanical_part(MechanicalPart::Kind kind, Unknown a, Unknown b, double value) {
    MechanicalPart part;
    part.kind = kind;
    part.a = a;
    part.b = b;
    part.value = value;
    return part;
}

std::unique_ptr<Element> build_mass(CardReader& reader) {
    auto node = reader.next_node("node");
    auto m = required_option(reader, "m", "kg", "mass NAME node m=kg");
    auto g = reader.option_si("g", "m/s^2");
    bool clean = reader.finish({"m", "g"});
    if (!node || !m || !clean || !positive(reader, "m", *m, "mass m")) return nullptr;
    if (g) {
        if (!std::isfinite(*m * *g)) {
            reader.error(reader.loc(), fmt::format("{}: the weight m*g overflows", reader.name()));
            return nullptr;
        }
        return make_weighted_mass(reader.context().qualified(reader.name()), reader.loc(), *node, *m, *g);
    }
    return make_capacitor(reader.context().qualified(reader.name()), reader.loc(), *node, ground, *m, std::nullopt,
                          "mass", MechanicalPart::Kind::mass);
}

std::unique_ptr<Element> build_spring(CardReader& reader) {
    auto nodes = read_two_nodes(reader, "first node", "second node");
    if (reader.find_option("curve") != nullptr) {
        if (!nodes || !only_the_curve(reader, "k", "stiffness")) return nullptr;
        return build_tabulated_spring(reader, nodes->first, nodes->second);
    }
    auto k = required_option(reader, "k", "N/m", "spring NAME a b k=N/m [x0=m | f0=N]");
    auto x0 = reader.option_si("x0", "m");
    auto f0 = reader.option_si("f0", "N");
    bool clean = reader.finish({"k", "x0", "f0"});
    if (!nodes || !k || !clean || !positive(reader, "k", *k, "stiffness k")) return nullptr;
    if (x0 && f0) {
        reader.error(reader.loc(), fmt::format("{}: give the initial deflection x0= or the preload f0=, not both", reader.name()));
        return nullptr;
    }
    if (!std::isfinite(1.0 / *k)) {
        reader.error(reader.loc(), fmt::format("{}: stiffness k {} is too small: its compliance 1/k overflows",
                                               reader.name(), *k));
        return nullptr;
    }
    // The spring force is the inductor current: k times the deflection.
    std::optional<double> ic = f0 ? f0 : (x0 ? std::optional<double>(*k * *x0) : std::nullopt);
    if (ic && !std::isfinite(*ic)) {
        reader.error(reader.loc(), fmt::format("{}: the preload k*x0 overflows", reader.name()));
        return nullptr;
    }
    std::string name = reader.context().qualified(reader.name());
    Unknown branch = reader.context().circuit().add_branch("i(" + name + ")");
    return make_inductor(std::move(name), reader.loc(), nodes->first, nodes->second, branch, 1.0 / *k, ic, "spring",
                         MechanicalPart::Kind::spring);
}

std::unique_ptr<Element> build_damper(CardReader& reader) {
    auto nodes = read_two_nodes(reader, "first node", "second node");
    if (reader.find_option("curve") != nullptr) {
        if (!nodes || !only_the_curve(reader, "b", "damping")) return nullptr;
        return build_tabulated_damper(reader, nodes->first, nodes->second);
    }
    auto b = required_option(reader, "b", "N*s/m|Ns/m", "damper NAME a b b=N*s/m");
    bool clean = reader.finish({"b"});
    if (!nodes || !b || !clean) return nullptr;
    if (*b < 0) {
        reader.value_error(reader.loc(), "b", fmt::format("{}: damping b must not be negative, got {}", reader.name(), *b));
        return nullptr;
    }
    return make_conductance(reader.context().qualified(reader.name()), reader.loc(), nodes->first, nodes->second, *b,
                            "damper", MechanicalPart::Kind::damper);
}

std::unique_ptr<Element> build_inerter(CardReader& reader) {
    auto nodes = read_two_nodes(reader, "first node", "second node");
    auto m = required_option(reader, "m", "kg", "inerter NAME a b m=kg");
    bool clean = reader.finish({"m"});
    if (!nodes || !m || !clean || !positive(reader, "m", *m, "inertance m")) return nullptr;
    return make_capacitor(reader.context().qualified(reader.name()), reader.loc(), nodes->first, nodes->second, *m,
                          std::nullopt, "inerter", MechanicalPart::Kind::inerter);
}

std::unique_ptr<Element> build_force(CardReader& reader) {
    auto nodes = read_two_nodes(reader, "node the force pushes", "node it reacts on");
    if (reader.find_option("f") != nullptr) {
        // F={expr}: a law of the network's velocities, forces and time (semi-active control).
        const netlist::Value* law = reader.option_text("f");
        bool clean = reader.finish({"f"});
        if (!nodes || law == nullptr || !clean) return nullptr;
        return make_behavioural_force(reader, nodes->first, nodes->second, *law);
    }
    auto spec = read_source_spec(reader, false);
    bool clean = reader.finish(no_options());
    if (!nodes || !spec || !clean) return nullptr;
    // Current from `against` through the source into `on`: a positive force pushes `on` up.
    return make_current_source(reader.context().qualified(reader.name()), reader.loc(), nodes->second, nodes->first,
                               std::move(*spec), "force source",
                               SourcePart{mechanical_part(MechanicalPart::Kind::force, nodes->first, nodes->second), {}});
}

std::unique_ptr<Element> build_velocity(CardReader& reader) {
    auto nodes = read_two_nodes(reader, "node", "reference node");
    auto spec = read_source_spec(reader, false);
    bool clean = reader.finish(no_options());
    if (!nodes || !spec || !clean) return nullptr;
    std::string name = reader.context().qualified(reader.name());
    Unknown branch = reader.context().circuit().add_branch("i(" + name + ")");
    return make_voltage_source(std::move(name), reader.loc(), nodes->first, nodes->second, branch, std::move(*spec),
                               "velocity source",
                               SourcePart{mechanical_part(MechanicalPart::Kind::velocity, nodes->first, nodes->second), {}});
}

std::unique_ptr<Element> build_displacement(CardReader& reader) {
    auto nodes = read_two_nodes(reader, "node", "reference node");
    RoadSample road = read_road_sample(reader);
    std::optional<SourceSpec> spec;
    if (!road.given) spec = read_source_spec(reader, false);
    // AC mag [phase] on a displacement source is a displacement amplitude, so
    // transmissibility reads directly off xm(node) in .ac.
    bool clean = reader.finish({"road", "speed", "offset", "side", "patch"});
    if (!nodes || !clean) return nullptr;
    // Without a road the spec's function is already the input, if it is one.
    WaveformPtr height = road.given ? reader.context().external_or(reader.context().qualified(reader.name()), road.waveform)
                                    : (spec ? spec->transient : nullptr);
    if (!height) return nullptr;
    // A sharp jump in height needs an infinite velocity: refuse it rather
    // than lose it (a roadforce, which pushes k*y, can follow it).
    const TranTiming& timing = reader.context().timing();
    for (double t : height->breakpoints(0.0, timing.tstop > 0 ? timing.tstop : 0.0)) {
        // A kink moves the height by its slopes over the probe's width; a
        // jump by far more (a ramp starting from zero is no jump).
        const double h = 1e-9 * std::max(1.0, std::abs(t));
        const double moved = std::abs(height->value(t + h) - height->value(t - h));
        const double by_slopes = 2.0 * h * (std::abs(height->derivative(t - h)) + std::abs(height->derivative(t + h)));
        if (moved > by_slopes + 1e-6 * std::max(1e-9, std::abs(height->value(t + h)))) {
            reader.error(reader.loc(), fmt::format("{}: the displacement jumps at t = {} s, which would need an "
                                                   "infinite velocity; give the step a ramp (.road ... ramp=m), or "
                                                   "use a roadforce",
                                                   reader.name(), t));
            return nullptr;
        }
    }
    SourceSpec velocity;
    velocity.transient = make_derivative_waveform(height);
    if (spec) {
        velocity.ac_magnitude = spec->ac_magnitude;
        velocity.ac_phase_degrees = spec->ac_phase_degrees;
    }
    velocity.drives_displacement = true;
    std::string name = reader.context().qualified(reader.name());
    Unknown branch = reader.context().circuit().add_branch("i(" + name + ")");
    SourcePart input{mechanical_part(MechanicalPart::Kind::displacement, nodes->first, nodes->second), {}};
    if (road.given) input.road = std::move(road.sampling);
    return make_voltage_source(std::move(name), reader.loc(), nodes->first, nodes->second, branch, std::move(velocity),
                               "displacement source", std::move(input));
}

std::unique_ptr<Element> build_road_force(CardReader& reader) {
    auto nodes = read_two_nodes(reader, "node the road pushes", "node it reacts on");
    RoadSample road = read_road_sample(reader);
    auto k = required_option(reader, "k", "N/m",
                             "roadforce NAME node ref road=R speed=m/s k=N/m [offset=m] [side=left|right] [patch=m]");
    bool clean = reader.finish({"road", "speed", "offset", "k", "side", "patch"});
    if (!road.given) {
        reader.error(reader.loc(), fmt::format("{}: missing road=NAME", reader.name()));
        return nullptr;
    }
    if (!nodes || !k || !clean || !road.waveform) return nullptr;
    if (!positive(reader, "k", *k, "stiffness k")) return nullptr;
    SourceSpec spec;
    // An input replaces the road height under this wheel; the force stays k y.
    spec.transient = make_scaled_waveform(
        reader.context().external_or(reader.context().qualified(reader.name()), road.waveform), *k);
    SourcePart input{mechanical_part(MechanicalPart::Kind::road_force, nodes->first, nodes->second, *k),
                     std::move(road.sampling)};
    return make_current_source(reader.context().qualified(reader.name()), reader.loc(), nodes->second, nodes->first,
                               std::move(spec), "road force", std::move(input));
}

}  // namespace gravelsim::elements
