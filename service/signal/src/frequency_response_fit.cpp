#include "isa/signal/frequency_response_fit.hpp"

#include <cmath>
#include <utility>

namespace isa::signal {
namespace {

constexpr int kN = FrequencyResponseFit::kRegressors;
using Matrix = std::array<std::array<double, kN>, kN>;
using Vector = std::array<double, kN>;

struct Phasor {
  double re, im;  // a (sin) and b (cos) of a sin(w t) + b cos(w t)
};

// Solves normal x = rhs for two right-hand sides at once by Gaussian elimination with partial
// pivoting, on copies (fixed size, no allocation). False if the matrix is singular.
bool solve(Matrix normal, Vector& first, Vector& second) {
  for (int col = 0; col < kN; ++col) {
    int pivot = col;
    for (int row = col + 1; row < kN; ++row) {
      if (std::abs(normal[row][col]) > std::abs(normal[pivot][col])) pivot = row;
    }
    if (!(std::abs(normal[pivot][col]) > 0.0)) return false;
    std::swap(normal[col], normal[pivot]);
    std::swap(first[col], first[pivot]);
    std::swap(second[col], second[pivot]);
    for (int row = col + 1; row < kN; ++row) {
      const double factor = normal[row][col] / normal[col][col];
      for (int k = col; k < kN; ++k) normal[row][k] -= factor * normal[col][k];
      first[row] -= factor * first[col];
      second[row] -= factor * second[col];
    }
  }
  for (int row = kN - 1; row >= 0; --row) {
    for (int k = row + 1; k < kN; ++k) {
      first[row] -= normal[row][k] * first[k];
      second[row] -= normal[row][k] * second[k];
    }
    first[row] /= normal[row][row];
    second[row] /= normal[row][row];
  }
  return true;
}

}  // namespace

void FrequencyResponseFit::reset(double omega_rad_s, double offset_m) {
  *this = FrequencyResponseFit{};
  omega_ = omega_rad_s;
  offset_m_ = offset_m;
}

void FrequencyResponseFit::add(double t_s, double demand_m, double measured_m) {
  if (samples_ == 0) t0_s_ = t_s;
  const Vector r{std::sin(omega_ * t_s), std::cos(omega_ * t_s), 1.0, t_s - t0_s_};
  const double d = demand_m - offset_m_;
  const double y = measured_m - offset_m_;
  ++samples_;
  for (int i = 0; i < kN; ++i) {
    for (int j = i; j < kN; ++j) normal_[i][j] += r[i] * r[j];
    demand_[i] += r[i] * d;
    measured_[i] += r[i] * y;
  }
}

FrequencyResponseFit::Result FrequencyResponseFit::result() const {
  if (samples_ <= kN) return {};
  Matrix symmetric = normal_;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < i; ++j) symmetric[i][j] = normal_[j][i];
  }
  Vector demand = demand_, measured = measured_;
  if (!solve(symmetric, demand, measured)) return {};
  const Phasor d{demand[0], demand[1]}, y{measured[0], measured[1]};
  const double demand_sq = d.re * d.re + d.im * d.im;
  if (!(demand_sq > 0.0)) return {};
  // H = measured / demand = measured * conj(demand) / |demand|^2.
  const double re = (y.re * d.re + y.im * d.im) / demand_sq;
  const double im = (y.im * d.re - y.re * d.im) / demand_sq;
  return {std::hypot(re, im), std::atan2(im, re), true};
}

}  // namespace isa::signal
