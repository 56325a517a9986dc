// {expression} in .print psd and .meas psd: a linear combination of the
// probes v() x() a() i(), such as {x(body)-x(wheel)} for the suspension
// travel or {1e5*x(road,wheel)} for a tyre force. A PSD is a property of a
// linear response, so the expression must be linear in its probes: its
// coefficients are read off its gradient, and a term that is not linear (a
// product of probes, abs(), a constant offset) is refused where it is written.
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "elaborator_impl.hpp"
#include "gravelsim/expr/forwarding_binder.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim {
namespace {

// Binds each probe call to the AC probe of the quantity whose PSD it stands for.
class PsdProbeBinder final : public expr::ForwardingBinder {
public:
    using MakeProbe = std::function<AcProbePtr(const netlist::Item&)>;
    PsdProbeBinder(const ParamScope& params, MakeProbe make) : ForwardingBinder(params), make_(std::move(make)) {}
    bool is_probe(std::string_view name) const override {
        const std::string n = to_lower(name);
        return n == "v" || n == "x" || n == "a" || n == "i";
    }
    std::optional<std::size_t> bind_probe(const expr::Node& call, Diagnostics&) override {
        netlist::Item item;
        item.kind = netlist::Item::Kind::call;
        item.name = call.text;
        item.name_loc = call.loc;
        item.loc = call.loc;
        for (const auto& child : call.children)
            item.args.push_back(netlist::Value{child->raw.empty() ? child->text : child->raw, child->loc, false});
        AcProbePtr probe = make_(item);
        if (!probe) return std::nullopt;
        probes_.push_back(std::move(probe));
        return probes_.size() - 1;
    }
    std::vector<AcProbePtr> take_probes() { return std::move(probes_); }

private:
    MakeProbe make_;
    std::vector<AcProbePtr> probes_;
};

}  // namespace

AcProbePtr Elaborator::read_psd_expression(const netlist::Value& text) {
    expr::NodePtr tree = expr::parse(text.text, text.loc, diags_);
    if (!tree) return nullptr;
    PsdProbeBinder binder(globals_, [this](const netlist::Item& item) { return read_psd_signal(item); });
    auto program = expr::compile(*tree, binder, diags_);
    if (!program) return nullptr;
    std::vector<AcProbePtr> probes = binder.take_probes();
    const std::size_t n = probes.size();
    if (n == 0) {
        diags_.error(text.loc, fmt::format("{{{}}} reads no probe; a PSD is of v(), x(), a() or i() or a linear "
                                           "combination of them",
                                           text.text));
        return nullptr;
    }
    // The gradient at the origin gives the gains; the value there and the
    // gradient at two other points show whether the expression is linear.
    std::vector<double> origin(n, 0.0), gains(n, 0.0), other(n, 0.0);
    const double offset = program->evaluate_with_gradient(origin, gains);
    std::mt19937_64 draw(20261225);
    std::uniform_real_distribution<double> spread(-1.0, 1.0);
    bool linear = std::isfinite(offset);
    for (int trial = 0; trial < 2 && linear; ++trial) {
        std::vector<double> point(n);
        for (double& p : point) p = spread(draw);
        double predicted = offset;
        for (std::size_t k = 0; k < n; ++k) predicted += gains[k] * point[k];
        const double value = program->evaluate_with_gradient(point, other);
        double scale = std::abs(offset);
        for (std::size_t k = 0; k < n; ++k) {
            scale += std::abs(gains[k] * point[k]);
            if (!(std::abs(other[k] - gains[k]) <= 1e-9 * (std::abs(gains[k]) + 1e-300))) linear = false;
        }
        if (!(std::abs(value - predicted) <= 1e-9 * scale)) linear = false;
    }
    if (!linear) {
        diags_.error(text.loc, fmt::format("{{{}}} is not a linear combination of its probes; .psd is a linear "
                                           "analysis, so its expressions may only add probes times constants",
                                           text.text));
        return nullptr;
    }
    if (offset != 0.0) {
        diags_.error(text.loc, fmt::format("{{{}}} adds the constant {}; a PSD is of the random part of a signal, "
                                           "so leave the constant out",
                                           text.text, offset));
        return nullptr;
    }
    return make_linear_combination_ac_probe(std::move(probes), std::move(gains));
}

}  // namespace gravelsim
