#include "model_graph.hpp"

#include <algorithm>
#include <numeric>
#include <optional>

#include "gravelsim/util/suggest.hpp"

namespace gravelsim::checks {
namespace {

std::size_t find(std::vector<std::size_t>& parent, std::size_t s) {
    while (parent[s] != s) {
        parent[s] = parent[parent[s]];
        s = parent[s];
    }
    return s;
}

}  // namespace

// Hears one element at a time (start() to finish()): its terminals go into
// the node counts, and whatever it ties together into one group.
class ModelGraph::Recorder final : public TopologyGraph {
public:
    explicit Recorder(ModelGraph& graph) : graph_(graph) {}

    void start(std::uint32_t element) {
        element_ = element;
        linked_.clear();
        inertia_.clear();
        terminals_.clear();
    }

    void dc_path(Unknown a, Unknown b, const Element&) override { link(a, b); }
    void voltage_constraint(Unknown a, Unknown b, const Element&) override { link(a, b); }
    void inductive(Unknown a, Unknown b, const Element&) override { link(a, b); }
    void capacitive(Unknown a, Unknown b, const Element&) override {
        // A capacitance to ground is inertia (a mass against the inertial
        // frame): it stores at its node but holds nothing there.
        if (a != ground && b != ground) {
            link(a, b);
            return;
        }
        const Unknown node = a == ground ? b : a;
        terminal(ground);
        terminal(node);
        if (node != ground) inertia_.push_back(graph_.slot(node));
    }
    void touches(Unknown n, const Element&) override {
        terminal(n);
        linked_.push_back(graph_.slot(n));
    }
    void reads(Unknown n, const Element&, SourceLoc, Unknown) override { read(n); }
    void senses(Unknown n, const Element&) override { read(n); }
    void source(Unknown a, Unknown b, const Element&) override { graph_.sources_.push_back({element_, a, b}); }
    void mechanical(const MechanicalPart& part, const Element&) override {
        graph_.part_index_[element_] = static_cast<std::int32_t>(graph_.parts_.size());
        graph_.parts_.push_back({element_, part});
    }

    // Whatever the element holds together is one group; so are the points
    // of one body.
    void finish() {
        for (auto* together : {&linked_, &inertia_})
            for (std::size_t s : *together) unite(graph_.parent_, (*together)[0], s);
        if (terminals_.empty()) return;
        auto& t = graph_.terminals_[element_];
        t.first = terminals_[0];
        t.several = std::any_of(terminals_.begin(), terminals_.end(), [&](std::size_t s) { return s != t.first; });
        // The vehicle: what the element joins apart from the ground.
        std::optional<std::size_t> anchor;
        for (std::size_t s : terminals_) {
            if (s == graph_.ground_slot_) continue;
            if (!anchor) anchor = s;
            unite(graph_.vehicle_parent_, *anchor, s);
        }
    }

private:
    void link(Unknown a, Unknown b) {
        terminal(a);
        terminal(b);
        linked_.push_back(graph_.slot(a));
        linked_.push_back(graph_.slot(b));
    }
    void terminal(Unknown n) {
        const std::size_t s = graph_.slot(n);
        terminals_.push_back(s);
        auto& here = graph_.at_node_[s];
        if (here.count != 0 && here.last == element_) return;
        if (here.count == 0) here.first = element_;
        here.last = element_;
        ++here.count;
    }
    void read(Unknown n) { graph_.read_[graph_.slot(n)] = 1; }
    static void unite(std::vector<std::size_t>& parent, std::size_t a, std::size_t b) {
        a = find(parent, a);
        b = find(parent, b);
        if (a != b) parent[a] = b;
    }

    ModelGraph& graph_;
    std::uint32_t element_ = 0;
    std::vector<std::size_t> linked_, inertia_, terminals_;
};

ModelGraph::ModelGraph(const Circuit& circuit)
    : circuit_(circuit), ground_slot_(circuit.unknown_count()), at_node_(circuit.unknown_count() + 1),
      read_(circuit.unknown_count() + 1, 0), terminals_(circuit.elements().size()), parent_(circuit.unknown_count() + 1),
      vehicle_parent_(circuit.unknown_count() + 1), part_index_(circuit.elements().size(), -1) {
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
    std::iota(vehicle_parent_.begin(), vehicle_parent_.end(), std::size_t{0});
    Recorder recorder(*this);
    for (std::uint32_t e = 0; e < circuit.elements().size(); ++e) {
        recorder.start(e);
        circuit.elements()[e]->describe_topology(recorder);
        recorder.finish();
    }
    for (Unknown u : circuit.notes.probed_nodes) read_[slot(u)] = 1;
    // A body's heave, pitch and roll are its own coordinates, which it alone
    // touches by construction: measuring points, never open ends.
    for (Unknown u : circuit.notes.coordinate_nodes) read_[slot(u)] = 1;
    const AnalysisSpec& spec = circuit.analysis;
    writes_every_node_ = spec.op || spec.modes || (spec.tran && circuit.outputs.empty()) ||
                         (spec.ac && circuit.ac_outputs.empty()) || (spec.psd && circuit.psd_outputs.empty()) ||
                        (spec.dc && circuit.dc_outputs.empty());
    for (std::size_t s = 0; s < ground_slot_; ++s)
        if (is_user_node(s)) user_names_.push_back(node_name(s));
}

bool ModelGraph::is_user_node(std::size_t s) const {
    if (s >= ground_slot_ || !circuit_.is_node(static_cast<Unknown>(s))) return false;
    return circuit_.unknown_name(static_cast<Unknown>(s)).find('#') == std::string::npos;
}

std::string ModelGraph::node_name(std::size_t s) const {
    if (s == ground_slot_) return "0";
    const std::string& label = circuit_.unknown_name(static_cast<Unknown>(s));  // v(name)
    return label.substr(2, label.size() - 3);
}

SourceLoc ModelGraph::node_loc(std::size_t s, SourceLoc fallback) const {
    const auto& written = circuit_.notes.node_written;
    return s < written.size() && written[s].valid() ? written[s] : fallback;
}

std::size_t ModelGraph::group(std::size_t s) const { return find(parent_, s); }
std::size_t ModelGraph::vehicle(std::size_t s) const { return find(vehicle_parent_, s); }

const MechanicalPart* ModelGraph::part_of(std::uint32_t element) const {
    const std::int32_t i = part_index_[element];
    return i < 0 ? nullptr : &parts_[static_cast<std::size_t>(i)].part;
}

std::string ModelGraph::did_you_mean_node(std::size_t slot) const {
    const std::string name = node_name(slot);
    std::vector<std::string> others;
    others.reserve(user_names_.size());
    for (const auto& n : user_names_)
        if (n != name) others.push_back(n);
    return did_you_mean(name, others);
}

std::string ModelGraph::describe(std::uint32_t e) const {
    return std::string(element(e).kind()) + " '" + element(e).name() + "'";
}

}  // namespace gravelsim::checks
