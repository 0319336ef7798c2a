#include "riskplan/risk/fft_convolution.hpp"

#include <cmath>
#include <cstring>
#include <mutex>
#include <string>

#include <fftw3.h>

#include "riskplan/core/error.hpp"

namespace riskplan {

namespace {

long whole_cells(double value, const char* what, const GridGeometry& kernel) {
  const double r = std::round(value);
  if (!(std::abs(value - r) <= 1e-6)) {
    throw InputError(std::string("kernel grid ") + kernel.describe() + ": its " + what +
                     " is not a whole number of cells from the event point");
  }
  return static_cast<long>(r);
}

void require_finite_values(const Grid<double>& grid, const char* what) {
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!std::isfinite(grid.values()[i])) {
      throw InputError(std::string(what) + " cell (" + std::to_string(i / grid.cols()) + ", " +
                       std::to_string(i % grid.cols()) + ") is not finite");
    }
  }
}

// FFTW keeps its planner state process-wide, so the lock that guards it has to be as well.
std::mutex& planner_mutex() {
  static std::mutex mutex;
  return mutex;
}

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
using RealBuffer = std::unique_ptr<double[], FftwFree>;
using ComplexBuffer = std::unique_ptr<fftw_complex[], FftwFree>;

/// An aligned buffer; zeroed only when it is a transform input (FFTW overwrites outputs).
RealBuffer real_buffer(std::size_t n, bool zero = true) {
  RealBuffer b(static_cast<double*>(fftw_malloc(sizeof(double) * n)));
  if (!b)
    throw Error("FFT: out of memory for " + std::to_string(n) + " values");
  if (zero)
    std::memset(b.get(), 0, sizeof(double) * n);
  return b;
}

ComplexBuffer complex_buffer(std::size_t n) {
  ComplexBuffer b(static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * n)));
  if (!b)
    throw Error("FFT: out of memory for " + std::to_string(n) + " values");
  return b;
}

}  // namespace

KernelOffsets kernel_offsets(const GridGeometry& kernel, double cell_m) {
  kernel.validate();
  if (!(std::abs(kernel.cell_m - cell_m) <= 1e-9 * cell_m)) {
    throw InputError("kernel grid " + kernel.describe() + " and layer cell of " +
                     std::to_string(cell_m) + " m differ: resample the kernel to the layer cell");
  }
  // Kernel row a is centred (north_m / cell - a - 1/2) cells north of the event point, i.e.
  // a + 1/2 - north_m / cell layer rows south of it; columns likewise eastwards.
  KernelOffsets o;
  o.first_row = whole_cells(0.5 - kernel.north_m / cell_m, "north edge", kernel);
  o.first_col = whole_cells(kernel.west_m / cell_m + 0.5, "west edge", kernel);
  return o;
}

Grid<double> correlate_direct(const Grid<double>& layer, const Grid<double>& kernel) {
  const KernelOffsets o = kernel_offsets(kernel.geometry(), layer.geometry().cell_m);
  require_finite_values(layer, "layer");
  require_finite_values(kernel, "kernel");
  Grid<double> out(layer.geometry(), 0.0);
  const long rows = static_cast<long>(layer.rows()), cols = static_cast<long>(layer.cols());
  for (long i = 0; i < rows; ++i) {
    for (long j = 0; j < cols; ++j) {
      double sum = 0.0;
      for (std::size_t a = 0; a < kernel.rows(); ++a) {
        const long r = i + o.first_row + static_cast<long>(a);
        if (r < 0 || r >= rows)
          continue;
        for (std::size_t b = 0; b < kernel.cols(); ++b) {
          const long c = j + o.first_col + static_cast<long>(b);
          if (c >= 0 && c < cols) {
            sum += kernel(a, b) * layer(static_cast<std::size_t>(r), static_cast<std::size_t>(c));
          }
        }
      }
      out(static_cast<std::size_t>(i), static_cast<std::size_t>(j)) = sum;
    }
  }
  return out;
}

std::size_t fft_friendly_size(std::size_t n) {
  for (std::size_t m = std::max<std::size_t>(n, 1);; ++m) {
    std::size_t r = m;
    for (std::size_t p : {2, 3, 5, 7}) {
      while (r % p == 0)
        r /= p;
    }
    if (r == 1)
      return m;
  }
}

struct FftCorrelator::Plans {
  fftw_plan forward = nullptr;
  fftw_plan inverse = nullptr;
  ~Plans() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    if (forward)
      fftw_destroy_plan(forward);
    if (inverse)
      fftw_destroy_plan(inverse);
  }
};

FftCorrelator::FftCorrelator(const GridGeometry& layer, const GridGeometry& kernel)
    : layer_(layer), kernel_rows_(kernel.rows), kernel_cols_(kernel.cols) {
  layer.validate();
  kernel_offsets(kernel, layer.cell_m);
  padded_rows_ = fft_friendly_size(layer.rows + kernel.rows - 1);
  padded_cols_ = fft_friendly_size(layer.cols + kernel.cols - 1);
  const std::size_t n = padded_rows_ * padded_cols_;
  const std::size_t half = padded_rows_ * (padded_cols_ / 2 + 1);
  RealBuffer real = real_buffer(n, false);
  ComplexBuffer spectrum = complex_buffer(half);
  plans_ = std::make_unique<Plans>();
  const int r = static_cast<int>(padded_rows_), c = static_cast<int>(padded_cols_);
  std::lock_guard<std::mutex> lock(planner_mutex());
  // FFTW_ESTIMATE does not touch the arrays while planning, and later executions pass their
  // own fftw_malloc'd (equally aligned) arrays through the new-array interface.
  plans_->forward = fftw_plan_dft_r2c_2d(r, c, real.get(), spectrum.get(), FFTW_ESTIMATE);
  plans_->inverse = fftw_plan_dft_c2r_2d(r, c, spectrum.get(), real.get(), FFTW_ESTIMATE);
  if (!plans_->forward || !plans_->inverse)
    throw Error("FFT: FFTW could not plan a " + std::to_string(r) + " x " + std::to_string(c) +
                " transform");
}

FftCorrelator::~FftCorrelator() = default;

FftCorrelator::Spectrum FftCorrelator::layer_spectrum(const Grid<double>& layer) const {
  if (!layer.geometry().same_as(layer_)) {
    throw InputError("FFT correlation planned for " + layer_.describe() + ", got a layer of " +
                     layer.geometry().describe());
  }
  require_finite_values(layer, "layer");
  RealBuffer in = real_buffer(padded_rows_ * padded_cols_);
  for (std::size_t i = 0; i < layer.rows(); ++i) {
    for (std::size_t j = 0; j < layer.cols(); ++j)
      in[i * padded_cols_ + j] = layer(i, j);
  }
  const std::size_t half = padded_rows_ * (padded_cols_ / 2 + 1);
  ComplexBuffer out = complex_buffer(half);
  fftw_execute_dft_r2c(plans_->forward, in.get(), out.get());
  Spectrum s;
  s.values.resize(half);
  std::memcpy(static_cast<void*>(s.values.data()), out.get(), sizeof(fftw_complex) * half);
  return s;
}

FftCorrelator::Spectrum FftCorrelator::kernel_spectrum(const Grid<double>& kernel) const {
  if (kernel.rows() != kernel_rows_ || kernel.cols() != kernel_cols_) {
    throw InputError("FFT correlation planned for kernels of " + std::to_string(kernel_rows_) +
                     " x " + std::to_string(kernel_cols_) + " cells, got " +
                     kernel.geometry().describe());
  }
  const KernelOffsets offsets = kernel_offsets(kernel.geometry(), layer_.cell_m);
  require_finite_values(kernel, "kernel");
  // The flipped kernel turns the correlation into a linear convolution.
  RealBuffer in = real_buffer(padded_rows_ * padded_cols_);
  for (std::size_t a = 0; a < kernel_rows_; ++a) {
    for (std::size_t b = 0; b < kernel_cols_; ++b) {
      in[(kernel_rows_ - 1 - a) * padded_cols_ + (kernel_cols_ - 1 - b)] = kernel(a, b);
    }
  }
  const std::size_t half = padded_rows_ * (padded_cols_ / 2 + 1);
  ComplexBuffer out = complex_buffer(half);
  fftw_execute_dft_r2c(plans_->forward, in.get(), out.get());
  Spectrum s;
  s.values.resize(half);
  std::memcpy(static_cast<void*>(s.values.data()), out.get(), sizeof(fftw_complex) * half);
  s.offsets = offsets;
  return s;
}

Grid<double> FftCorrelator::correlate(const Spectrum& layer, const Spectrum& kernel) const {
  const std::size_t half = padded_rows_ * (padded_cols_ / 2 + 1);
  if (layer.values.size() != half || kernel.values.size() != half)
    throw InputError("FFT correlation: spectra of another transform size");
  ComplexBuffer product = complex_buffer(half);
  const double scale = 1.0 / static_cast<double>(padded_rows_ * padded_cols_);
  for (std::size_t i = 0; i < half; ++i) {
    const std::complex<double> p = layer.values[i] * kernel.values[i] * scale;
    product[i][0] = p.real();
    product[i][1] = p.imag();
  }
  RealBuffer full = real_buffer(padded_rows_ * padded_cols_, false);
  fftw_execute_dft_c2r(plans_->inverse, product.get(), full.get());
  // With the flipped kernel F(b) = K(n - 1 - b), out(i) = sum_a K(a) L(i + o + a) is the full
  // convolution (L * F) at index i + o + n - 1; indices outside [0, rows + n - 1) have no
  // overlap and are exactly zero.
  Grid<double> out(layer_, 0.0);
  const long full_rows = static_cast<long>(layer_.rows + kernel_rows_ - 1);
  const long full_cols = static_cast<long>(layer_.cols + kernel_cols_ - 1);
  const long shift_r = kernel.offsets.first_row + static_cast<long>(kernel_rows_) - 1;
  const long shift_c = kernel.offsets.first_col + static_cast<long>(kernel_cols_) - 1;
  for (std::size_t i = 0; i < layer_.rows; ++i) {
    const long m = static_cast<long>(i) + shift_r;
    if (m < 0 || m >= full_rows)
      continue;
    for (std::size_t j = 0; j < layer_.cols; ++j) {
      const long n = static_cast<long>(j) + shift_c;
      if (n >= 0 && n < full_cols) {
        out(i, j) = full[static_cast<std::size_t>(m) * padded_cols_ + static_cast<std::size_t>(n)];
      }
    }
  }
  return out;
}

Grid<double> correlate_fft(const Grid<double>& layer, const Grid<double>& kernel) {
  const FftCorrelator correlator(layer.geometry(), kernel.geometry());
  return correlator.correlate(correlator.layer_spectrum(layer), correlator.kernel_spectrum(kernel));
}

}  // namespace riskplan
