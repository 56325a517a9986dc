#include "delayed_sensitivity.hpp"

#include <algorithm>

namespace gravelsim {
namespace {

// The history of this element's channel, asked for as the line's.
class OwnChannel final : public DelayedSignals {
public:
    OwnChannel(const DelayedSignals& real, const Element& own) : real_(real), own_(own) {}
    [[nodiscard]] double value(const Element&, double t) const override { return real_.value(own_, t); }
    [[nodiscard]] double rate(const Element&, double t) const override { return real_.rate(own_, t); }

private:
    const DelayedSignals& real_;
    const Element& own_;
};

// A past of zeros: the line's source part alone.
class NoChannel final : public DelayedSignals {
public:
    [[nodiscard]] double value(const Element&, double) const override { return 0.0; }
    [[nodiscard]] double rate(const Element&, double) const override { return 0.0; }
};

}  // namespace

DelayedSensitivity::DelayedSensitivity(std::string name, const Element& line, const LinearSignal& sense, double delay,
                                       Unknown offset, std::size_t size)
    : Element(std::move(name), line.loc()), line_(line), delay_(delay), offset_(offset),
      with_(size), without_(size) {
    for (const auto& [u, c] : sense.terms) sense_.terms.emplace_back(u == ground ? ground : u + offset, c);
}

void DelayedSensitivity::add_sources(const SourceContext& ctx, SourceVector& b) const {
    // At the operating point there is no history: the delayed state is the
    // present one there, which the line's ac_entries(0) put on s_k's rows.
    if (ctx.history == nullptr) return;
    const OwnChannel own(*ctx.history, *this);
    const NoChannel none;
    std::fill(with_.begin(), with_.end(), 0.0);
    std::fill(without_.begin(), without_.end(), 0.0);
    SourceVector a(with_), z(without_);
    SourceContext c = ctx;
    c.history = &own;
    line_.add_sources(c, a);
    c.history = &none;
    line_.add_sources(c, z);
    for (std::size_t r = 0; r < with_.size(); ++r)
        if (const double d = with_[r] - without_[r]; d != 0.0) b.add(static_cast<Unknown>(r) + offset_, d);
}

}  // namespace gravelsim
