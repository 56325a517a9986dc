#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gravelsim/expr/expr.hpp"

namespace gravelsim::expr {

// A binder whose parameters and user functions are another binder's (a
// card's parameter scope); what it adds — probes, run-time variables — is
// the deriving binder's own.
class ForwardingBinder : public Binder {
public:
    explicit ForwardingBinder(const Binder& names) : names_(names) {}
    std::optional<double> parameter(std::string_view name) const override { return names_.parameter(name); }
    std::vector<std::string> parameter_names() const override { return names_.parameter_names(); }
    const UserFunction* user_function(std::string_view name) const override { return names_.user_function(name); }

private:
    const Binder& names_;
};

}  // namespace gravelsim::expr
