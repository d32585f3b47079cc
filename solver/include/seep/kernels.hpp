// SPH smoothing kernels with support radius 2h and exact normalisation in 1D, 2D and 3D.
#pragma once

#include "seep/scene_choices.hpp" // KernelType

#include <numbers>
#include <stdexcept>
#include <string>

namespace seep {

/// W(r, h) and dW/dr for one kernel; the kind is chosen at run time (a scene value).
template <int Dim> class Kernel {
public:
  Kernel(KernelType type, double h) : type_(type), h_(h), sigma_(normalisation(type, h)) {}

  double h() const { return h_; }
  double support() const { return 2.0 * h_; }
  KernelType type() const { return type_; }

  double value(double r) const { return sigma_ * shape(r / h_); }

  /// dW/dr (<= 0); the gradient is (x_i - x_j)/r * dW/dr.
  double derivative(double r) const { return sigma_ / h_ * shape_derivative(r / h_); }

  /// W and dW/dr at another smoothing length (pairs with h_ij = (h_i + h_j)/2).
  double value(double r, double h) const { return sigma_ * scale(h) * shape(r / h); }
  double derivative(double r, double h) const {
    return sigma_ * scale(h) / h * shape_derivative(r / h);
  }

private:
  // (h_ / h)^Dim: the normalisation at h relative to that at h_.
  double scale(double h) const {
    const double f = h_ / h;
    if constexpr (Dim == 1)
      return f;
    else if constexpr (Dim == 2)
      return f * f;
    else
      return f * f * f;
  }

  double shape(double q) const {
    if (q >= 2.0) return 0.0;
    if (type_ == KernelType::cubic_spline) {
      // Monaghan & Lattanzio (1985) cubic B-spline.
      if (q < 1.0) return 1.0 - 1.5 * q * q + 0.75 * q * q * q;
      const double t = 2.0 - q;
      return 0.25 * t * t * t;
    }
    const double t = 1.0 - 0.5 * q; // Wendland (1995) C2
    if constexpr (Dim == 1)
      return t * t * t * (1.5 * q + 1.0);
    else
      return t * t * t * t * (2.0 * q + 1.0);
  }

  double shape_derivative(double q) const {
    if (q >= 2.0) return 0.0;
    if (type_ == KernelType::cubic_spline) {
      if (q < 1.0) return -3.0 * q + 2.25 * q * q;
      const double t = 2.0 - q;
      return -0.75 * t * t;
    }
    const double t = 1.0 - 0.5 * q;
    if constexpr (Dim == 1)
      return -3.0 * q * t * t;
    else
      return -5.0 * q * t * t * t;
  }

  static double normalisation(KernelType type, double h) {
    constexpr double pi = std::numbers::pi;
    if (type == KernelType::cubic_spline) {
      if constexpr (Dim == 1)
        return 2.0 / (3.0 * h);
      else if constexpr (Dim == 2)
        return 10.0 / (7.0 * pi * h * h);
      else
        return 1.0 / (pi * h * h * h);
    }
    if constexpr (Dim == 1)
      return 5.0 / (8.0 * h);
    else if constexpr (Dim == 2)
      return 7.0 / (4.0 * pi * h * h);
    else
      return 21.0 / (16.0 * pi * h * h * h);
  }

  KernelType type_;
  double h_;
  double sigma_;
};

} // namespace seep
