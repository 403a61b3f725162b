// Statistics of a time series of samples: mean and its standard error when the
// samples are correlated. The integrated autocorrelation time
//   tau = 1 + 2 sum_{k>=1} rho_k,
// summed until the first rho_k <= 0 (Geyer's initial positive sequence, simplified
// to single lags) or k = n/2, inflates the variance of the mean: se^2 = var tau / n
// (Sokal, "Monte Carlo methods in statistical mechanics", 1997, Sec. 3).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace dca::core {

struct MeanError {
  double mean = 0, std_error = 0, stddev = 0, tau = 1;
  std::size_t n = 0;
};

inline MeanError mean_error_autocorrelated(const std::vector<double>& x) {
  MeanError r;
  r.n = x.size();
  if (x.empty()) {
    r.mean = r.std_error = r.stddev = std::nan("");
    return r;
  }
  for (double v : x) r.mean += v;
  r.mean /= static_cast<double>(x.size());
  const std::size_t n = x.size();
  double c0 = 0;
  for (double v : x) c0 += (v - r.mean) * (v - r.mean);
  c0 /= static_cast<double>(n);
  r.stddev = n > 1 ? std::sqrt(c0 * n / (n - 1)) : 0.0;
  if (n < 2 || c0 == 0) {
    r.std_error = n < 2 ? std::nan("") : 0.0;
    return r;
  }
  double tau = 1;
  for (std::size_t k = 1; k < n / 2; ++k) {
    double ck = 0;
    for (std::size_t i = 0; i + k < n; ++i) ck += (x[i] - r.mean) * (x[i + k] - r.mean);
    const double rho = ck / (static_cast<double>(n) * c0);
    if (rho <= 0) break;
    tau += 2 * rho;
  }
  r.tau = tau;
  r.std_error = std::sqrt(r.stddev * r.stddev * tau / static_cast<double>(n));
  return r;
}

}  // namespace dca::core
