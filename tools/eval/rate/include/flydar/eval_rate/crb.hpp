#pragma once
// Cramér-Rao bounds on the frequency of a sinusoid in white Gaussian noise, for N samples at
// rate fs over a window (N = window * fs), amplitude A, per-axis noise sigma:
//   one real axis:   var(f) >= 12 fs^2 / ((2 pi)^2 eta N (N^2 - 1)),  eta = A^2 / (2 sigma^2)
//   two axes (I/Q):  half of that (the complex sinusoid carries twice the information).
// Rife and Boorstyn, "Single-tone parameter estimation from discrete-time observations", IEEE
// Trans. Inf. Theory 20(5), 1974; Kay, "Fundamentals of Statistical Signal Processing:
// Estimation Theory", 1993, example 3.14.
// Example (DESIGN.md): A 0.45, sigma 0.01, 100 Hz, 1 s: 1.73 mHz one axis, 1.23 mHz two.
namespace flydar::eval {

double crb_frequency_std_hz(double amplitude, double sigma, double sample_hz, double window_s, int axes);

}  // namespace flydar::eval
