// .tran, .options, .ic, .step and the cards gravelsim recognises but does not run.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "elaborator_impl.hpp"
#include "gravelsim/netlist/parser.hpp"
#include "gravelsim/output/csv_writer.hpp"
#include "gravelsim/util/suggest.hpp"
#include "option_value.hpp"
#include "value_eval.hpp"

namespace gravelsim {
namespace {

// ngspice cards that change nothing gravelsim computes.

bool is_ignored_card(const std::string& command) { return netlist::is_unread_card(command); }

bool is_known_card(const std::string& command) {
    static const char* known[] = {"param", "func", "tran", "options", "option", "opt", "ic", "nodeset", "print", "op", "road", "ac", "psd", "modes", "meas", "measure", "step", "model", "temp", "dc"};
    for (const char* c : known)
        if (command == c) return true;
    return is_ignored_card(command);
}

std::vector<std::string> known_card_names() {
    return {"param", "func", "tran", "ac", "dc", "psd", "op", "modes", "meas", "step", "options", "ic", "nodeset", "print", "road", "model", "subckt", "ends", "include", "end", "control", "endc"};
}

}  // namespace

void Elaborator::read_timing(const netlist::Scope& top) {
    for (const auto& statement : top.statements) {
        const auto* card = std::get_if<netlist::DotCard>(&statement);
        if (card != nullptr && card->command == "tran") read_tran(*card);
        if (card != nullptr && (card->command == "options" || card->command == "option" || card->command == "opt"))
            read_seed(*card);
        if (card != nullptr && card->command == "temp") read_temperature_card(*card);
    }
    if (options_.temperature) temperature_ = *options_.temperature;
    if (circuit_->analysis.tran) timing_ = TranTiming{circuit_->analysis.tran->tstep, circuit_->analysis.tran->tstop};
}

// .step cards come first: a stepped parameter may be defined by its .step
// alone (as in LTspice), and .param expressions may use it.
void Elaborator::read_steps(const netlist::Scope& top) {
    for (const auto& statement : top.statements) {
        const auto* card = std::get_if<netlist::DotCard>(&statement);
        if (card != nullptr && card->command == "step") read_step(*card);
    }
}

void Elaborator::read_step(const netlist::DotCard& card) {
    const char* usage = "expected .step [lin|dec|oct] param NAME START STOP STEP or .step param NAME list V1 V2 ...";
    enum class Kind { lin, dec, oct, list } kind = Kind::lin;
    bool kind_given = false;
    auto word = [&](std::size_t i) -> std::string {
        const auto& item = card.items[i];
        return item.kind == netlist::Item::Kind::value && !item.value.braced ? to_lower(item.value.text) : std::string{};
    };
    auto take_kind = [&](const std::string& w) {
        if (kind_given) return false;
        if (w == "lin") kind = Kind::lin;
        else if (w == "dec") kind = Kind::dec;
        else if (w == "oct") kind = Kind::oct;
        else if (w == "list") kind = Kind::list;
        else return false;
        kind_given = true;
        return true;
    };
    std::size_t i = 0;
    if (i < card.items.size() && take_kind(word(i)) && kind != Kind::list) ++i;
    if (i >= card.items.size() || word(i) != "param") {
        SourceLoc at = i < card.items.size() ? card.items[i].loc : card.loc;
        diags_.error(at, fmt::format("{}; gravelsim steps parameters only (write a source's or element's value as "
                                     "{{NAME}} and step NAME)", usage));
        return;
    }
    ++i;
    if (i >= card.items.size() || word(i).empty()) {
        diags_.error(i < card.items.size() ? card.items[i].loc : card.loc, usage);
        return;
    }
    StepAxis axis;
    axis.loc = card.loc;
    axis.name_loc = card.items[i].loc;
    axis.name = word(i++);
    stepped_names_.push_back(axis.name);
    for (const auto& other : circuit_->analysis.steps) {
        if (other.name != axis.name) continue;
        diags_.error(axis.name_loc, fmt::format("parameter '{}' is already stepped", axis.name));
        diags_.note(other.name_loc, "by this .step");
        return;
    }
    if (i < card.items.size() && take_kind(word(i))) ++i;
    // The values are numbers or constant expressions: they are read before any .param.
    ParamScope constants;
    std::vector<double> numbers;
    std::vector<SourceLoc> locs;
    for (; i < card.items.size(); ++i) {
        const auto& item = card.items[i];
        if (item.kind != netlist::Item::Kind::value) {
            diags_.error(item.loc, usage);
            return;
        }
        auto v = evaluate_value(item.value, constants, diags_);
        if (!v) {
            diags_.note(item.loc, ".step values are numbers or constant expressions; they are read before .param");
            return;
        }
        numbers.push_back(*v);
        locs.push_back(item.loc);
    }
    constexpr double max_values = 1e7;
    if (kind == Kind::list) {
        if (numbers.empty()) {
            diags_.error(card.loc, "a .step list needs at least one value");
            return;
        }
        axis.values = std::move(numbers);
    } else {
        if (numbers.size() != 3) {
            diags_.error(numbers.size() > 3 ? locs[3] : card.loc, usage);
            return;
        }
        const double start = numbers[0], stop = numbers[1], increment = numbers[2];
        if (kind == Kind::lin) {
            if (increment == 0) {
                diags_.error(locs[2], "the step of a .step is zero");
                return;
            }
            const double count = std::floor((stop - start) / increment + 1e-9);
            if (count < 0) {
                diags_.error(locs[2], fmt::format("STEP {} moves away from STOP {} (START is {})", format_number(increment),
                                                  format_number(stop), format_number(start)));
                return;
            }
            if (count >= max_values) {
                diags_.error(locs[2], fmt::format("this .step has more than {:g} values", max_values));
                return;
            }
            for (double k = 0; k <= count; ++k) axis.values.push_back(start + k * increment);
        } else {
            if (start <= 0 || stop < start) {
                diags_.error(locs[0], fmt::format("a .step {} needs 0 < START <= STOP", kind == Kind::dec ? "dec" : "oct"));
                return;
            }
            if (increment < 1 || increment != std::floor(increment) || increment > max_values) {
                diags_.error(locs[2], "the points per decade or octave must be a whole number of at least 1");
                return;
            }
            const double base = kind == Kind::dec ? 10.0 : 2.0;
            const double count = std::floor(std::log(stop / start) / std::log(base) * increment + 1e-9);
            if (count >= max_values) {
                diags_.error(locs[2], fmt::format("this .step has more than {:g} values", max_values));
                return;
            }
            for (double k = 0; k <= count; ++k) axis.values.push_back(start * std::pow(base, k / increment));
        }
    }
    circuit_->analysis.steps.push_back(std::move(axis));
}

// A stepped parameter no .param defines is defined here, at its first value
// or at the value a --param (one sweep point) gives it.
// A .step whose values were in error still defines its name (at 1, a value
// no element refuses), so that its uses add no errors to the one that matters.
void Elaborator::define_stepped_parameters(const netlist::Scope& top) {
    const auto& steps = circuit_->analysis.steps;
    for (const auto& name : stepped_names_) {
        bool defined = false;
        for (const auto& statement : top.statements) {
            const auto* card = std::get_if<netlist::DotCard>(&statement);
            if (card == nullptr || card->command != "param") continue;
            for (const auto& item : card->items)
                if (item.kind == netlist::Item::Kind::assignment && iequals(item.name, name)) defined = true;
        }
        if (defined) continue;
        auto axis = std::find_if(steps.begin(), steps.end(), [&](const StepAxis& a) { return a.name == name; });
        if (axis == steps.end()) {
            globals_.set(name, 1.0);
            (void)globals_.parameter(name);  // counted as used: its .step already has an error
            continue;
        }
        std::optional<double> value = axis->values.front();
        for (std::size_t o = 0; o < options_.overrides.size(); ++o) {
            if (to_lower(options_.overrides[o].name) != name) continue;
            override_used_[o] = true;
            value = evaluate_value(options_.overrides[o].value, globals_, diags_);
        }
        if (value) globals_.set(name, *value, axis->name_loc);
    }
}

void Elaborator::read_tran(const netlist::DotCard& card) {
    if (circuit_->analysis.tran) {
        diags_.error(card.loc, "a second .tran card; only one transient analysis per netlist");
        diags_.note(circuit_->analysis.tran->loc, "the first .tran is here");
        return;
    }
    TranSpec tran;
    tran.loc = card.loc;
    std::vector<double> numbers;
    bool ok = true;
    for (const auto& item : card.items) {
        if (item.kind == netlist::Item::Kind::value && !item.value.braced && iequals(item.value.text, "uic")) {
            tran.uic = true;
            continue;
        }
        if (item.kind != netlist::Item::Kind::value) {
            diags_.error(item.loc, "unexpected item on .tran (expected .tran TSTEP TSTOP [TSTART [TMAX]] [UIC])");
            ok = false;
            continue;
        }
        if (numbers.size() == 4) {
            diags_.error(item.loc, "too many values on .tran (expected .tran TSTEP TSTOP [TSTART [TMAX]] [UIC])");
            ok = false;
            continue;
        }
        auto v = evaluate_value(item.value, globals_, diags_);
        if (!v) {
            ok = false;
            continue;
        }
        numbers.push_back(*v);
        SourceLoc loc = item.value.loc;
        switch (numbers.size()) {
            case 1:
                if (*v <= 0) { diags_.error(loc, "TSTEP must be positive"); ok = false; }
                break;
            case 2:
                if (*v <= 0) { diags_.error(loc, "TSTOP must be positive"); ok = false; }
                break;
            case 3:
                if (*v < 0 || *v >= numbers[1]) {
                    diags_.error(loc, fmt::format("TSTART must lie in [0, TSTOP) = [0, {})", numbers[1]));
                    ok = false;
                }
                break;
            default:
                if (*v <= 0) { diags_.error(loc, "TMAX must be positive"); ok = false; }
        }
    }
    if (ok && numbers.size() < 2) {
        diags_.error(card.loc, ".tran needs TSTEP and TSTOP (.tran TSTEP TSTOP [TSTART [TMAX]] [UIC])");
        ok = false;
    }
    if (!ok) return;
    tran.tstep = numbers[0];
    tran.tstop = numbers[1];
    if (numbers.size() > 2) tran.tstart = numbers[2];
    if (numbers.size() > 3) tran.tmax = numbers[3];
    if (tran.tstep > tran.tstop - tran.tstart) {
        diags_.error(card.items[0].loc, fmt::format("TSTEP {} is longer than the simulated span {}", tran.tstep,
                                                    tran.tstop - tran.tstart));
        return;
    }
    circuit_->analysis.tran = tran;
}

void Elaborator::read_analysis_cards(const netlist::Scope& top) {
    for (const auto& statement : top.statements) {
        const auto* card = std::get_if<netlist::DotCard>(&statement);
        if (card == nullptr) continue;
        const std::string& c = card->command;
        if (c == "options" || c == "option" || c == "opt") read_options(*card);
        else if (c == "ic" || c == "nodeset") read_initial_conditions(*card);
        else if (c == "print") read_print(*card);
        else if (c == "op") {
            circuit_->analysis.op = true;
            circuit_->analysis.op_loc = card->loc;
        } else if (c == "modes") {
            circuit_->analysis.modes = true;
            circuit_->analysis.modes_loc = card->loc;
        } else if (c == "ac") read_ac(*card);
        else if (c == "psd") read_psd(*card);
        else if (c == "meas" || c == "measure") read_measure(*card);
        else if (c == "step") continue;  // read before the parameters (read_steps)
        else if (c == "dc") read_dc(*card);
        else if (is_ignored_card(c)) diags_.warning(card->loc, fmt::format("'.{}' is not used by gravelsim; ignored", c));
        else if (!is_known_card(c)) {
            diags_.error(card->loc, fmt::format("unknown control card '.{}'{}", c, did_you_mean(c, known_card_names())));
        }
    }
}

void Elaborator::read_ac(const netlist::DotCard& card) {
    if (circuit_->analysis.ac) {
        diags_.error(card.loc, "a second .ac card; only one AC analysis per netlist");
        return;
    }
    if (auto grid = read_frequency_grid(card, ".ac dec|oct|lin N FSTART FSTOP", "AC")) circuit_->analysis.ac = grid;
}

// The ngspice sweep of .ac, which .psd shares: `what` names the analysis in messages.
std::optional<AcSpec> Elaborator::read_frequency_grid(const netlist::DotCard& card, const char* usage,
                                                      const char* what) {
    if (card.items.size() != 4 || card.items[0].kind != netlist::Item::Kind::value) {
        diags_.error(card.loc, fmt::format("expected {}", usage));
        return std::nullopt;
    }
    AcSpec ac;
    ac.loc = card.loc;
    std::string sweep = to_lower(card.items[0].value.text);
    if (sweep == "dec") ac.sweep = AcSpec::Sweep::dec;
    else if (sweep == "oct") ac.sweep = AcSpec::Sweep::oct;
    else if (sweep == "lin") ac.sweep = AcSpec::Sweep::lin;
    else {
        diags_.error(card.items[0].loc, fmt::format("unknown {} sweep '{}'{}; expected {}", what,
                                                    card.items[0].value.text,
                                                    did_you_mean(sweep, {"dec", "oct", "lin"}), usage));
        return std::nullopt;
    }
    std::optional<double> values[3];
    for (int i = 0; i < 3; ++i) {
        const auto& item = card.items[static_cast<std::size_t>(i) + 1];
        if (item.kind != netlist::Item::Kind::value) {
            diags_.error(item.loc, fmt::format("expected {}", usage));
            return std::nullopt;
        }
        values[i] = evaluate_value(item.value, globals_, diags_);
        if (!values[i]) return std::nullopt;
    }
    if (*values[0] < 1 || *values[0] != std::floor(*values[0])) {
        diags_.error(card.items[1].loc, fmt::format("the number of {} points must be a whole number of at least 1", what));
        return std::nullopt;
    }
    if (*values[1] <= 0 || *values[2] < *values[1]) {
        diags_.error(card.items[2].loc, fmt::format("{} frequencies need 0 < FSTART <= FSTOP", what));
        return std::nullopt;
    }
    ac.points = static_cast<long>(*values[0]);
    ac.fstart = *values[1];
    ac.fstop = *values[2];
    return ac;
}

// `.temp T`: ngspice runs once per temperature listed; gravelsim at the first.
void Elaborator::read_temperature_card(const netlist::DotCard& card) {
    if (card.items.empty() || card.items[0].kind != netlist::Item::Kind::value) {
        diags_.error(card.loc, "expected .temp T (the circuit temperature in C)");
        return;
    }
    if (auto v = evaluate_value(card.items[0].value, globals_, diags_)) temperature_ = *v;
    if (card.items.size() > 1)
        diags_.warning(card.items[1].loc, "gravelsim runs at the first temperature of .temp; the others are ignored");
}

// The noise sources' seed and the temperatures come before the elements that use them.
void Elaborator::read_seed(const netlist::DotCard& card) {
    for (const auto& item : card.items) {
        if (item.kind == netlist::Item::Kind::assignment && (iequals(item.name, "temp") || iequals(item.name, "tnom"))) {
            if (auto v = evaluate_value(option_number_text(item.value, to_lower(item.name), diags_), globals_, diags_))
                (iequals(item.name, "temp") ? temperature_ : nominal_temperature_) = *v;
            continue;
        }
        if (item.kind != netlist::Item::Kind::assignment || to_lower(item.name) != "seed") continue;
        auto v = evaluate_value(item.value, globals_, diags_);
        if (!v) continue;
        if (*v < 0 || *v != std::floor(*v) || *v > 9007199254740992.0) {
            diags_.error(item.value.loc, "option 'seed' must be a whole number from 0 to 2^53");
            continue;
        }
        noise_seed_ = static_cast<std::uint64_t>(*v);
    }
}

void Elaborator::read_options(const netlist::DotCard& card) {
    SolverOptions& o = circuit_->analysis.options;
    for (const auto& item : card.items) {
        if (item.kind != netlist::Item::Kind::assignment) {
            if (item.kind == netlist::Item::Kind::value && iequals(item.value.text, "strict") && !item.value.braced)
                circuit_->notes.strict = item.loc;  // every warning an error (the run's --strict)
            else if (item.kind == netlist::Item::Kind::value)
                diags_.warning(item.loc, fmt::format("option '{}' is not used by gravelsim; ignored", item.value.text));
            continue;
        }
        std::string key = to_lower(item.name);
        if (key == "strict") {
            auto v = evaluate_value(item.value, globals_, diags_);
            if (v && *v != 0) circuit_->notes.strict = item.loc;
            else if (v) circuit_->notes.strict.reset();
            continue;
        }
        if (key == "solver") {
            std::string v = to_lower(item.value.text);
            if (v == "dense") o.solver = SolverChoice::dense;
            else if (v == "klu") o.solver = SolverChoice::klu;
            else if (v == "auto") o.solver = SolverChoice::automatic;
            else diags_.error(item.value.loc, fmt::format("solver must be dense, klu or auto, not '{}'", item.value.text));
            continue;
        }
        if (key == "integrator") {
            std::string v = to_lower(item.value.text);
            if (v == "modal") o.integrator = IntegratorChoice::modal;
            else if (v == "bdf") o.integrator = IntegratorChoice::bdf;
            else if (v == "auto") o.integrator = IntegratorChoice::automatic;
            else diags_.error(item.value.loc, fmt::format("integrator must be modal, bdf or auto, not '{}'", item.value.text));
            continue;
        }
        if (key == "seed" || key == "temp" || key == "tnom") continue;  // read_seed, before the elements
        if (key == "wavelength") {
            auto v = evaluate_value(item.value, globals_, diags_, false, "m");
            if (v && *v > 0) wavelength_ = *v;
            else if (v) diags_.error(item.value.loc, "wavelength must be positive");
            continue;
        }
        if (!is_solver_option(key)) {
            diags_.warning(item.name_loc, fmt::format("option '{}' is not used by gravelsim; ignored", item.name));
            continue;
        }
        auto v = evaluate_value(option_number_text(item.value, key, diags_), globals_, diags_);
        if (!v) continue;
        if (std::string problem = set_solver_option(o, key, *v); !problem.empty()) diags_.error(item.value.loc, problem);
    }
    if (o.reltol >= 1.0) diags_.error(card.loc, "reltol must be below 1");
}

// The .tran grid is counted before anything is allocated for it: a TSTEP a
// million times too small would otherwise fill the disk, or the memory.
void Elaborator::check_output_rows() {
    check_ac_rows();
    if (!circuit_->analysis.tran) return;
    const TranSpec& tran = *circuit_->analysis.tran;
    const std::size_t limit = circuit_->analysis.options.max_rows;
    // The same count as output_grid(), in doubles so that no value can overflow.
    const double steps = std::floor((tran.tstop - tran.tstart) / tran.tstep + 1e-9);
    const double last = std::min(tran.tstart + steps * tran.tstep, tran.tstop);
    const double rows = steps + 1 + (tran.tstop - last > 1e-9 * tran.tstep ? 1 : 0);
    if (rows <= static_cast<double>(limit)) return;
    const std::string count = !std::isfinite(rows) ? std::string("more than 1e+308")
                              : rows < 1e15        ? fmt::format("{:.0f}", rows)
                                                   : fmt::format("{:.3g}", rows);
    diags_.error(tran.loc, fmt::format(".tran {:g} {:g} gives {} output rows, more than the limit of {}; raise it "
                                       "with .options maxrows=N",
                                       tran.tstep, tran.tstop, count, limit));
}

// The .ac sweep is counted the same way (ac_frequencies' count, in doubles):
// `.ac dec 1e9 1 1meg` would otherwise run for days.
void Elaborator::check_ac_rows() {
    for (const auto* grid : {&circuit_->analysis.ac, &circuit_->analysis.psd}) {
        if (!*grid) continue;
        const AcSpec& ac = **grid;
        const char* card = grid == &circuit_->analysis.ac ? ".ac" : ".psd";
        const auto points = static_cast<double>(ac.points);
        const double span = ac.fstop / ac.fstart;
        double rows = points;
        if (ac.sweep == AcSpec::Sweep::dec) rows = std::max(1.0, std::floor(std::log10(span) * points) + 1);
        else if (ac.sweep == AcSpec::Sweep::oct) rows = std::floor(std::log2(span) * points) + 1;
        const std::size_t limit = circuit_->analysis.options.max_rows;
        if (rows <= static_cast<double>(limit)) continue;
        diags_.error(ac.loc, fmt::format("{} gives {:.0f} frequencies, more than the limit of {}; raise it with "
                                         ".options maxrows=N",
                                         card, rows, limit));
    }
}

// At the top level or inside a subcircuit instance (after its expansion):
// nodes are the frame's, values are evaluated with its parameters. A later
// card for the same node replaces the earlier one, so the top level's win
// over a subcircuit's, as in ngspice.
void Elaborator::read_initial_conditions(const netlist::DotCard& card) {
    const std::string command = "." + card.command;
    auto& into = card.command == "nodeset" ? circuit_->analysis.nodesets : circuit_->analysis.initial_conditions;
    for (const auto& item : card.items) {
        if (item.kind != netlist::Item::Kind::assignment || !item.key_is_call || !iequals(item.name, "v") ||
            item.args.size() != 1) {
            diags_.error(item.loc, fmt::format("expected v(node)=value on a {} card", command));
            continue;
        }
        std::string name = to_lower(item.args[0].text);
        auto node = find_node_here(name);
        if (!node) {
            const std::string& prefix = frame_->prefix;
            const std::string where =
                prefix.empty() ? std::string() : fmt::format(" in instance {}", prefix.substr(0, prefix.size() - 1));
            diags_.error(item.args[0].loc, fmt::format("{} names unknown node '{}'{}{}", command, item.args[0].text,
                                                       where, did_you_mean(prefix + name, circuit_->node_names())));
            continue;
        }
        if (*node == ground) {
            diags_.error(item.args[0].loc, fmt::format("{} cannot set the ground node", command));
            continue;
        }
        auto v = evaluate_value(item.value, *frame_->params, diags_);
        if (!v) continue;
        auto same = std::find_if(into.begin(), into.end(), [&](const NodeInitialCondition& c) { return c.node == *node; });
        if (same != into.end()) *same = {*node, *v, item.loc};
        else into.push_back({*node, *v, item.loc});
    }
}

}  // namespace gravelsim
