// K: mutual inductance between inductors, as SPICE's
//
//   Kname L1 L2 [L3 ...] k
//
// couples every pair of the named inductors with M = k sqrt(L_i L_j):
// each branch row v(a) - v(b) - L di/dt gains -M di_other/dt. |k| <= 1,
// and the inductance matrix of all coupled inductors together (every K
// card's pairs) must be positive definite, or the network has no state
// equation for their currents.
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "builders.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {
namespace {

struct Coupled {
    std::string name;  // the inductor's flattened name
    SourceLoc loc;     // where the K card names it
    Unknown branch = ground;
    double inductance = 0.0;
    std::optional<double> initial_current;  // its IC= (under UIC)
};

class MutualInductance final : public Element {
public:
    MutualInductance(std::string name, SourceLoc loc, std::vector<Coupled> inductors, double k, SourceLoc k_loc)
        : Element(std::move(name), loc), inductors_(std::move(inductors)), k_(k), k_loc_(k_loc) {}

    const char* kind() const override { return "mutual inductance"; }
    bool has_through_current() const override { return false; }
    std::optional<double> current(const SolutionView&, const SourceContext&) const override { return std::nullopt; }
    std::pair<Unknown, Unknown> terminals() const override { return {ground, ground}; }
    void describe_topology(TopologyGraph&) const override {}

    void resolve(const Circuit& circuit, Diagnostics& diags) override {
        bool ok = true;
        for (Coupled& c : inductors_) {
            const Element* e = circuit.find_element(c.name);
            if (e == nullptr || std::string_view(e->kind()) != "inductor" || !e->branch()) {
                std::vector<std::string> inductors;
                for (const auto& other : circuit.elements())
                    if (std::string_view(other->kind()) == "inductor") inductors.push_back(other->name());
                diags.error(c.loc, e == nullptr ? fmt::format("{}: unknown inductor '{}'{}", name(), c.name,
                                                              did_you_mean(c.name, inductors))
                                                : fmt::format("{}: '{}' is a {}, not an inductor", name(), c.name,
                                                              e->kind()));
                ok = false;
                continue;
            }
            c.branch = *e->branch();
            // Its inductance, read from its own stamp (the branch row's -L).
            Stamper s;
            e->stamp(s);
            for (const auto& entry : s.c_entries())
                if (entry.row == c.branch && entry.col == c.branch) c.inductance = -entry.value;
            // Its IC= likewise, from the flux it adds to a zero start (-L ic).
            const auto rows = static_cast<std::size_t>(c.branch) + 1;
            std::vector<double> zero(rows, 0.0), flux(rows, 0.0);
            e->add_initial_charge(zero, flux);
            if (flux.back() != 0.0 && c.inductance != 0.0) c.initial_current = -flux.back() / c.inductance;
        }
        resolved_ = ok;
        if (last_in(circuit)) check_positive_definite(circuit, diags);
    }

    void stamp(Stamper& s) const override {
        if (!resolved_) return;
        for (std::size_t i = 0; i < inductors_.size(); ++i) {
            for (std::size_t j = 0; j < inductors_.size(); ++j) {
                if (i == j) continue;
                s.add_c(inductors_[i].branch, inductors_[j].branch, -mutual(i, j));
            }
        }
    }

    // Under UIC the coupled inductors start at their IC= currents (ngspice's
    // states), so each flux is L i + sum of M i over its partners: the
    // partners' part of it is added here, each inductor adds its own.
    void add_initial_charge(std::span<const double> x0, std::span<double> charge) const override {
        if (!resolved_) return;
        for (std::size_t i = 0; i < inductors_.size(); ++i) {
            for (std::size_t j = 0; j < inductors_.size(); ++j) {
                const auto& partner = inductors_[j];
                if (i == j || !partner.initial_current) continue;
                const auto column = static_cast<std::size_t>(partner.branch);
                charge[static_cast<std::size_t>(inductors_[i].branch)] -=
                    mutual(i, j) * (*partner.initial_current - x0[column]);
            }
        }
    }

private:
    [[nodiscard]] double mutual(std::size_t i, std::size_t j) const {
        return k_ * std::sqrt(std::abs(inductors_[i].inductance * inductors_[j].inductance));
    }

    // The check runs once, in the last K card to be resolved (elements are
    // resolved in order), when every card's couplings are known: the first
    // card had checked the matrix before the later ones had read theirs.
    bool last_in(const Circuit& circuit) const {
        const Element* last = nullptr;
        for (const auto& e : circuit.elements())
            if (dynamic_cast<const MutualInductance*>(e.get()) != nullptr) last = e.get();
        return last == this;
    }

    // Every K card's couplings at once: a set of inductors whose matrix is
    // not positive definite (k = 1 pairs, or three couplings that cannot all
    // hold) has no state equation for their currents.
    void check_positive_definite(const Circuit& circuit, Diagnostics& diags) const {
        std::vector<Unknown> branches;
        std::vector<double> self;
        auto index_of = [&](const Coupled& c) {
            for (std::size_t i = 0; i < branches.size(); ++i)
                if (branches[i] == c.branch) return i;
            branches.push_back(c.branch);
            self.push_back(c.inductance);
            return branches.size() - 1;
        };
        std::vector<std::tuple<std::size_t, std::size_t, double>> pairs;
        for (const auto& e : circuit.elements()) {
            const auto* k = dynamic_cast<const MutualInductance*>(e.get());
            if (k == nullptr || !k->resolved_) continue;
            for (std::size_t i = 0; i < k->inductors_.size(); ++i)
                for (std::size_t j = i + 1; j < k->inductors_.size(); ++j)
                    pairs.emplace_back(index_of(k->inductors_[i]), index_of(k->inductors_[j]), k->mutual(i, j));
        }
        const auto n = static_cast<Eigen::Index>(branches.size());
        if (n == 0) return;  // no card resolved: each has said why
        Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
        for (Eigen::Index i = 0; i < n; ++i) l(i, i) = self[static_cast<std::size_t>(i)];
        for (const auto& [i, j, m] : pairs) {
            l(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) += m;
            l(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) += m;
        }
        // Relative to the largest inductance, so that k = 1 (singular to rounding) is caught.
        const double scale = l.diagonal().cwiseAbs().maxCoeff();
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(l / scale);
        if (eigen.info() == Eigen::Success && eigen.eigenvalues().minCoeff() > 1e-9) return;
        diags.error(loc(), fmt::format("{}: the inductance matrix of the coupled inductors is not positive definite "
                                       "(its smallest eigenvalue is {:.3g} of the largest inductance): with |k| = 1, "
                                       "or couplings that cannot all hold, their currents have no state equation",
                                       name(), eigen.info() == Eigen::Success ? eigen.eigenvalues().minCoeff() : 0.0));
    }

    std::vector<Coupled> inductors_;
    double k_;
    SourceLoc k_loc_;
    bool resolved_ = false;
};

}  // namespace

std::unique_ptr<Element> build_mutual_inductance(CardReader& reader) {
    // Inductor names up to the last item, the coupling coefficient.
    std::vector<const netlist::Value*> words;
    while (const netlist::Item* item = reader.peek()) {
        if (item->kind != netlist::Item::Kind::value) break;
        words.push_back(&item->value);
        reader.next();
    }
    bool clean = reader.finish();
    if (words.size() < 3) {
        reader.error(reader.loc(), fmt::format("{}: K takes two or more inductors and a coupling coefficient: "
                                               "Kname L1 L2 k",
                                               reader.name()));
        return nullptr;
    }
    const netlist::Value& k_text = *words.back();
    words.pop_back();
    auto k = reader.context().evaluate(k_text);
    if (!k || !clean) return nullptr;
    if (!(std::abs(*k) <= 1.0)) {
        reader.error(k_text.loc, fmt::format("{}: the coupling coefficient must be within [-1, 1], got {}",
                                             reader.name(), *k));
        return nullptr;
    }
    std::vector<Coupled> inductors;
    for (const netlist::Value* w : words) {
        Coupled c;
        c.name = reader.context().qualified(to_lower(w->text));
        c.loc = w->loc;
        for (const Coupled& other : inductors) {
            if (other.name == c.name) {
                reader.error(w->loc, fmt::format("{}: '{}' is named twice", reader.name(), w->text));
                return nullptr;
            }
        }
        inductors.push_back(std::move(c));
    }
    return std::make_unique<MutualInductance>(reader.context().qualified(reader.name()), reader.loc(),
                                              std::move(inductors), *k, k_text.loc);
}

}  // namespace gravelsim::elements
