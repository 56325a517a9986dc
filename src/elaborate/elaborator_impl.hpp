#pragma once
// Internal to the elaborator: the expansion state shared by its source files.
#include <unordered_map>
#include <unordered_set>

#include "gravelsim/elements/build_context.hpp"
#include "gravelsim/elaborate/elaborator.hpp"
#include "gravelsim/elaborate/param_scope.hpp"

namespace gravelsim {

// One level of subcircuit expansion (the top level included).
struct Frame {
    std::string prefix;  // "" at the top, "x1." inside instance x1, "x1.x2." deeper
    ParamScope* params = nullptr;
    std::unordered_map<std::string, Unknown> ports;  // pin name -> the caller's unknown
    std::vector<const netlist::Scope*> definitions;  // innermost first, for subcircuit lookup
    // .model cards of the subcircuit being expanded (its parameters in scope), before the outer ones.
    std::unordered_map<std::string, DeviceModelPtr> models;
    const Frame* parent = nullptr;
    double multiplicity = 1.0;  // m= of this instance times its parent's
};

class Elaborator final : public BuildContext {
public:
    Elaborator(const ElaborationOptions& options, Diagnostics& diags);
    std::unique_ptr<Circuit> run(const netlist::Netlist& netlist);
    // `scope` (the netlist's top level) gives up each element card's items once built.
    void release_after_building(netlist::Scope& scope) { releasable_ = &scope; }

    // A node of the current frame (a port, or prefix + name) if it exists; creates nothing.
    [[nodiscard]] std::optional<Unknown> find_node_here(const std::string& lower_name) const;
    Unknown node(const netlist::Value& written) override;
    std::optional<double> evaluate(const netlist::Value& written, bool spice_suffixes = true,
                                   std::string_view si_unit = {}) override;
    [[nodiscard]] const std::vector<ParameterOrigin>& last_value_origins() const override { return last_origins_; }
    expr::Binder& parameters() override { return *frame_->params; }
    RoadProfilePtr road(const netlist::Value& name, const netlist::Item* side) override;
    DeviceModelPtr model(const netlist::Value& name, std::string_view type, std::string_view element_kind) override;
    [[nodiscard]] bool has_model(std::string_view name) const override;
    [[nodiscard]] std::string qualified(std::string_view local_name) const override;
    std::string file_path(const netlist::Value& written) override;
    Circuit& circuit() override { return *circuit_; }
    Diagnostics& diags() override { return diags_; }
    [[nodiscard]] const TranTiming& timing() const override { return timing_; }
    [[nodiscard]] std::uint64_t noise_seed() const override { return noise_seed_; }
    [[nodiscard]] double circuit_temperature() const override { return temperature_; }
    [[nodiscard]] double nominal_temperature() const override { return nominal_temperature_; }
    [[nodiscard]] double multiplicity() const override { return frame_->multiplicity; }
    WaveformPtr external_or(const std::string& qualified_name, WaveformPtr written) override;

private:
    void read_parameters(const netlist::Scope& scope, ParamScope& params, bool top_level);
    // .func name(a, b) {body} (or name(a, b)={body}), into the scope's functions.
    void read_functions(const netlist::Scope& scope, ParamScope& params);
    void report_unused_parameters();
    // The .subckt definitions of the netlist's own file, used or not (Circuit::notes).
    void note_subcircuits(const netlist::Netlist& netlist);
    // An FMU input naming no independent source would be silently unconnected.
    void report_unbound_inputs();
    // A .meas of an analysis the netlist does not run would be dropped without a word.
    void report_unrun_measurements();
    void expand(const netlist::Scope& scope);
    void build_element(const netlist::ElementCard& card);
    void expand_instance(const netlist::ElementCard& card);
    // An instance's M= (parallel copies, ngspice's multiplicity) when the
    // definition has no parameter of that name: positive and finite, on a
    // top-level instance (`nested`: the card stands inside a subcircuit), or
    // nullopt (reported). 1 where the card gives none.
    std::optional<double> instance_multiplicity(const netlist::Item* m_item, bool nested);
    // Inside an instance with m != 1, whether an element of `kind` may be
    // built (the builder scales it, or ngspice does not scale it either: then
    // said where ngspice users might expect copies); refusals are reported.
    bool accepts_multiplicity(const ElementKind& kind, const netlist::ElementCard& card);
    const netlist::SubcktDef* find_subckt(const std::string& lower_name) const;
    std::vector<std::string> visible_subckt_names() const;

    // Analysis and output cards (analysis_cards.cpp, print_card.cpp).
    void read_timing(const netlist::Scope& top);
    void read_steps(const netlist::Scope& top);
    void read_step(const netlist::DotCard& card);
    void define_stepped_parameters(const netlist::Scope& top);
    void read_analysis_cards(const netlist::Scope& top);
    void read_tran(const netlist::DotCard& card);
    void read_ac(const netlist::DotCard& card);
    // .dc and its axes (dc_card.cpp).
    void read_dc(const netlist::DotCard& card);
    std::optional<DcAxis> read_dc_axis(const netlist::DotCard& card, std::size_t first);
    std::optional<AcSpec> read_frequency_grid(const netlist::DotCard& card, const char* usage, const char* what);
    // .psd, .print psd, .meas psd and their inputs' checks (psd_cards.cpp).
    void read_psd(const netlist::DotCard& card);
    void read_print_psd(const netlist::DotCard& card);
    void read_measure_psd(const netlist::DotCard& card);
    AcProbePtr read_psd_signal(const netlist::Item& item);
    AcProbePtr read_psd_expression(const netlist::Value& text);
    void check_psd_inputs();
    void read_print_ac(const netlist::DotCard& card);
    bool skip_xyce_print_option(const netlist::Item& item);
    bool skip_xyce_device_parameter(const netlist::Item& item);
    void read_measure(const netlist::DotCard& card);
    // WEIGHTING=name of a .meas (tran or psd): the weighting, or nullopt
    // after an error at the value (with the names it could have been).
    std::optional<comfort::Weighting> read_weighting(const netlist::Value& value);
    // `.meas tran NAME VTV axis=signal ... [POINT=] [PURPOSE=] [FROM=] [TO=] [TD=]`
    // from items[k] on (measure_total_card.cpp); false after an error, reported.
    bool read_total_value_measure(const std::vector<netlist::Item>& items, std::size_t k,
                                  const netlist::Item& function_item, Measurement& m);
    // The signals of .meas (print_card.cpp): a transient probe call, a
    // {expression} over probes, an AC probe call; null after an error.
    ProbePtr read_tran_signal(const std::string& function, SourceLoc name_loc, const std::vector<netlist::Value>& args);
    ProbePtr read_tran_expression(const netlist::Value& text);
    AcProbePtr read_ac_signal(const std::string& function, SourceLoc name_loc, SourceLoc loc,
                              const std::vector<netlist::Value>& args);
    void read_options(const netlist::DotCard& card);
    void read_seed(const netlist::DotCard& card);
    void define_function(const netlist::Item& head, const netlist::Value& body, ParamScope& params);
    void read_temperature_card(const netlist::DotCard& card);
    void check_output_rows();
    void check_ac_rows();
    void read_initial_conditions(const netlist::DotCard& card);
    void read_print(const netlist::DotCard& card);
    void read_roads(const netlist::Scope& top);
    // .model cards (model_card.cpp).
    void read_models(const netlist::Scope& scope);
    // Into `into` (the top level's models_ or a subcircuit frame's), values evaluated in `params`.
    void read_model(const netlist::DotCard& card, std::unordered_map<std::string, DeviceModelPtr>& into,
                    ParamScope& params);
    bool check_model(const DeviceModel& model, const netlist::DotCard& card);
    void read_road(const netlist::DotCard& card);

    const ElaborationOptions& options_;
    Diagnostics& diags_;
    std::unique_ptr<Circuit> circuit_;
    ParamScope globals_;
    TranTiming timing_;
    std::uint64_t noise_seed_ = 1;
    double temperature_ = 27.0;
    double nominal_temperature_ = 27.0;
    Frame* frame_ = nullptr;
    std::vector<const netlist::SubcktDef*> active_;  // instance stack, for recursion detection
    std::vector<bool> override_used_;
    netlist::Scope* releasable_ = nullptr;
    bool element_limit_reported_ = false;
    std::size_t instance_count_ = 0;
    std::unordered_set<std::string> overridden_;  // top-level parameters a --param replaced
    bool has_mechanical_ = false;
    std::optional<double> wavelength_;
    std::vector<std::string> stepped_names_;  // every .step's NAME, its values valid or not
    std::unordered_map<std::string, RoadPaths> roads_;  // right is null on a one-path road
    std::unordered_map<std::string, std::size_t> road_definitions_;  // name -> its entry in notes.definitions
    std::unordered_set<const netlist::SubcktDef*> used_subckts_;
    std::vector<ParameterOrigin> last_origins_;  // of the last evaluate()
    std::unordered_map<std::string, DeviceModelPtr> models_;
    // Lower-cased subcircuit names of each scope searched so far (find_subckt).
    mutable std::unordered_map<const netlist::Scope*, std::unordered_map<std::string, const netlist::SubcktDef*>>
        subckt_index_;
};

}  // namespace gravelsim
