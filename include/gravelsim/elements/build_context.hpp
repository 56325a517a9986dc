#pragma once
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "gravelsim/circuit/circuit.hpp"
#include "gravelsim/circuit/device_model.hpp"
#include "gravelsim/circuit/waveform.hpp"
#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/expr/expr.hpp"
#include "gravelsim/netlist/ast.hpp"
#include "gravelsim/road/road_profile.hpp"

namespace gravelsim {

// What an element builder may ask of the elaborator: names and values in the
// scope of the card being built (parameters resolved, subcircuit ports mapped).
class BuildContext {
public:
    virtual ~BuildContext() = default;
    virtual Unknown node(const netlist::Value& written) = 0;
    // Evaluates a value in the current parameter scope; reports problems.
    // With `spice_suffixes` false the value is a plain SI number (mechanical
    // cards): a trailing unit is accepted only if it is `si_unit` ("kg").
    virtual std::optional<double> evaluate(const netlist::Value& written, bool spice_suffixes = true,
                                           std::string_view si_unit = {}) = 0;
    // The top-level .param values (or the --param values replacing them) that
    // the last evaluate() read, in order: where that value came from.
    [[nodiscard]] virtual const std::vector<ParameterOrigin>& last_value_origins() const = 0;
    // The parameters visible to the card, for expressions the builder compiles itself.
    virtual expr::Binder& parameters() = 0;
    // A road profile defined by a .road card; reports an unknown name. On a
    // two-path road `side` ("left" or "right", as written on the card) picks
    // the path and must be given; on a one-path road it must not be (both
    // errors point at the card's items).
    virtual RoadProfilePtr road(const netlist::Value& name, const netlist::Item* side) = 0;
    // A .model of `type` ("d", "sw"); reports an unknown name or another
    // type, naming `element_kind` ("diode") in the message.
    virtual DeviceModelPtr model(const netlist::Value& name, std::string_view type, std::string_view element_kind) = 0;
    // Whether a .model of that name (any type) is visible here; reports nothing.
    [[nodiscard]] virtual bool has_model(std::string_view name) const = 0;
    // The flattened, lower-case name of a name written on the card ("x1.r1").
    [[nodiscard]] virtual std::string qualified(std::string_view local_name) const = 0;
    // A file named on the card, relative to the netlist that names it; the
    // circuit lists it among its data files (an FMU carries them along).
    virtual std::string file_path(const netlist::Value& written) = 0;
    virtual Circuit& circuit() = 0;
    virtual Diagnostics& diags() = 0;
    [[nodiscard]] virtual const TranTiming& timing() const = 0;
    // `.options seed=`, read before the elements (1 if not given).
    [[nodiscard]] virtual std::uint64_t noise_seed() const = 0;
    // The circuit's temperature and the models' default TNOM, in C:
    // `.options temp= tnom=` or `.temp T` (ngspice's 27 C by default).
    [[nodiscard]] virtual double circuit_temperature() const = 0;
    [[nodiscard]] virtual double nominal_temperature() const = 0;
    // The time function of independent source `qualified_name`: `written`,
    // or the external signal bound to that name (an FMU input), which then
    // takes written's value at t = 0 as its start value.
    virtual WaveformPtr external_or(const std::string& qualified_name, WaveformPtr written) = 0;
    // The product of the m= of the X instances the card stands in (1 at the
    // top level): ngspice 39 makes each R, C, L, G and F of such an instance
    // that many copies in parallel (the elaborator refuses the kinds it does
    // not scale).
    [[nodiscard]] virtual double multiplicity() const = 0;
};

// Walks the items of one element card: positional values in order, then
// named options (IC=...). Every complaint names the element and points at the item.
class CardReader {
public:
    CardReader(const netlist::ElementCard& card, BuildContext& ctx, std::size_t first_item = 0);

    [[nodiscard]] const std::string& name() const { return name_; }
    [[nodiscard]] SourceLoc loc() const { return card_.loc; }
    [[nodiscard]] BuildContext& context() { return ctx_; }

    [[nodiscard]] const netlist::Item* peek() const;
    const netlist::Item* next();
    // The next positional item must be a plain value; reports "<name>: missing <what>".
    const netlist::Value* next_value(std::string_view what);
    std::optional<Unknown> next_node(std::string_view what);
    std::optional<double> next_number(std::string_view what, bool spice_suffixes = true);
    // A mechanical value: plain SI, optionally followed by exactly `unit`.
    std::optional<double> next_si(std::string_view what, std::string_view unit);
    // True and consumed if the next item is the keyword (case-insensitive).
    bool accept_keyword(std::string_view keyword);

    // A named assignment anywhere after the positional items (IC=0); consumed.
    std::optional<double> option(std::string_view key, bool spice_suffixes = true);
    std::optional<double> option_si(std::string_view key, std::string_view unit);
    // A named numeric option into `into` where it is given; false only when
    // it is given and malformed (reported). Absent leaves `into` as it is.
    bool option_into(std::string_view key, double& into, bool spice_suffixes = true);
    bool option_into(std::string_view key, std::optional<double>& into, bool spice_suffixes = true);
    // A named option whose value is text (road=gravel); consumed.
    const netlist::Value* option_text(std::string_view key);
    [[nodiscard]] const netlist::Item* find_option(std::string_view key) const;
    // Reports every item not consumed; false if any. `known` names the
    // card's options, for "did you mean" on a misspelt one.
    bool finish(const std::vector<std::string>& known = {});

    void error(SourceLoc loc, const std::string& message);
    // An error about the value of option `key` (read with option_si), with a
    // note at each .param that value came from.
    void value_error(SourceLoc loc, std::string_view key, const std::string& message);

private:
    // A mechanical value read: noted for the model checks (Circuit::notes),
    // with the .param values it came from.
    void note_value(std::string_view key, std::string_view unit, double value, SourceLoc loc);

    const netlist::ElementCard& card_;
    BuildContext& ctx_;
    std::string name_;
    std::size_t position_;
    std::vector<bool> consumed_;
    std::vector<std::pair<std::string, std::vector<ParameterOrigin>>> origins_;  // by option key
};

using ElementBuilder = std::unique_ptr<Element> (*)(CardReader& reader);

// One kind of element: the SPICE letter ("r") or a gravelsim keyword ("mass").
struct ElementKind {
    std::string_view key;
    bool keyword;  // keyword kinds take their instance name from the next item
    std::string_view usage;
    std::string_view summary;
    ElementBuilder build;
};

// The single registration list of every element kind (src/elaborate/element_registry.cpp).
const std::vector<ElementKind>& element_kinds();
const ElementKind* find_element_kind(std::string_view first_token_lower);

}  // namespace gravelsim
