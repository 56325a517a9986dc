#include "gravelsim/circuit/external_signal.hpp"

namespace gravelsim {
namespace {

class ExternalWaveform final : public Waveform {
public:
    explicit ExternalWaveform(ExternalSignalPtr signal) : signal_(std::move(signal)) {}
    double value(double t) const override { return signal_->value(t); }
    double derivative(double) const override { return signal_->slope(); }
    double higher_derivative(double, int) const override { return 0.0; }
    std::string describe() const override { return "an input set by the FMU's importer"; }

private:
    ExternalSignalPtr signal_;
};

}  // namespace

WaveformPtr make_external_waveform(ExternalSignalPtr signal) {
    return std::make_shared<ExternalWaveform>(std::move(signal));
}

}  // namespace gravelsim
