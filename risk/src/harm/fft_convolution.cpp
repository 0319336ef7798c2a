#include "riskplan/risk/harm/fft_convolution.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>

#include <fftw3.h>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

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
                     format_exact(cell_m) + " m differ: resample the kernel to the layer cell");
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

namespace {

/// The kernel cells along one axis that reach a layer cell from some layer cell: [first, last)
/// of the K kernel cells with offset o on N layer cells (|o + a| < N).
struct AxisReach {
  long first = 0, last = 0;  // kernel indices; empty when first >= last
  bool empty() const { return first >= last; }
};

AxisReach axis_reach(long n, long o, long k) {
  AxisReach r;
  r.first = std::clamp(-n + 1 - o, 0L, k);
  r.last = std::clamp(n - o, 0L, k);
  return r;
}

/// Smallest circular size along one axis on which nothing wraps onto the layer (fft_size_for).
std::size_t axis_size(long n, long o, long k) {
  const AxisReach r = axis_reach(n, o, k);
  if (r.empty())
    return static_cast<std::size_t>(n);
  const long first = o + r.first, count = r.last - r.first;
  return static_cast<std::size_t>(std::max({n, n - first, n + first + count - 1}));
}

std::size_t even_friendly_size(std::size_t n) {
  std::size_t m = fft_friendly_size(n);
  while (m % 2 != 0)
    m = fft_friendly_size(m + 1);
  return m;
}

}  // namespace

FftSize fft_size_for(const GridGeometry& layer, const GridGeometry& kernel) {
  layer.validate();
  const KernelOffsets o = kernel_offsets(kernel, layer.cell_m);
  FftSize s;
  s.rows = fft_friendly_size(
      axis_size(static_cast<long>(layer.rows), o.first_row, static_cast<long>(kernel.rows)));
  s.cols = even_friendly_size(
      axis_size(static_cast<long>(layer.cols), o.first_col, static_cast<long>(kernel.cols)));
  return s;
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
    : layer_(layer) {
  layer.validate();
  kernel_offsets(kernel, layer.cell_m);
  padded_rows_ = fft_friendly_size(layer.rows + kernel.rows - 1);
  padded_cols_ = fft_friendly_size(layer.cols + kernel.cols - 1);
  plan();
}

FftCorrelator::FftCorrelator(const GridGeometry& layer, const FftSize& size) : layer_(layer) {
  layer.validate();
  if (size.rows < layer.rows || size.cols < layer.cols) {
    throw InputError("FFT correlation of " + layer.describe() + " on a " +
                     std::to_string(size.rows) + " x " + std::to_string(size.cols) +
                     " transform: smaller than the layer");
  }
  padded_rows_ = size.rows;
  padded_cols_ = size.cols;
  plan();
}

void FftCorrelator::plan() {
  constexpr std::size_t kMaxInt = 2147483647;
  if (padded_rows_ > kMaxInt || padded_cols_ > kMaxInt)
    throw InputError("FFT correlation of " + layer_.describe() + ": transform too large");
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
  const KernelOffsets offsets = kernel_offsets(kernel.geometry(), layer_.cell_m);
  const long kr = static_cast<long>(kernel.rows()), kc = static_cast<long>(kernel.cols());
  const FftSize need{axis_size(static_cast<long>(layer_.rows), offsets.first_row, kr),
                     axis_size(static_cast<long>(layer_.cols), offsets.first_col, kc)};
  if (need.rows > padded_rows_ || need.cols > padded_cols_) {
    throw InputError("FFT correlation planned on " + std::to_string(padded_rows_) + " x " +
                     std::to_string(padded_cols_) + " cells cannot hold the kernel " +
                     kernel.geometry().describe() + " (needs " + std::to_string(need.rows) + " x " +
                     std::to_string(need.cols) + ")");
  }
  require_finite_values(kernel, "kernel");
  const AxisReach rows = axis_reach(static_cast<long>(layer_.rows), offsets.first_row, kr);
  const AxisReach cols = axis_reach(static_cast<long>(layer_.cols), offsets.first_col, kc);
  // The flipped kernel F(b) = K(n - 1 - b) turns the correlation into a convolution; its cells
  // go to b mod P (the circular transform), the cells that reach no layer cell are left out.
  RealBuffer in = real_buffer(padded_rows_ * padded_cols_);
  const long pr = static_cast<long>(padded_rows_), pc = static_cast<long>(padded_cols_);
  for (long a = rows.first; a < rows.last; ++a) {
    const std::size_t r = static_cast<std::size_t>((kr - 1 - a) % pr);
    for (long b = cols.first; b < cols.last; ++b) {
      const std::size_t c = static_cast<std::size_t>((kc - 1 - b) % pc);
      in[r * padded_cols_ + c] += kernel(static_cast<std::size_t>(a), static_cast<std::size_t>(b));
    }
  }
  const std::size_t half = padded_rows_ * (padded_cols_ / 2 + 1);
  ComplexBuffer out = complex_buffer(half);
  fftw_execute_dft_r2c(plans_->forward, in.get(), out.get());
  Spectrum s;
  s.values.resize(half);
  std::memcpy(static_cast<void*>(s.values.data()), out.get(), sizeof(fftw_complex) * half);
  s.offsets = offsets;
  s.kernel_rows = kernel.rows();
  s.kernel_cols = kernel.cols();
  return s;
}

Grid<double> FftCorrelator::correlate(const Spectrum& layer, const Spectrum& kernel) const {
  const std::size_t half = padded_rows_ * (padded_cols_ / 2 + 1);
  if (layer.values.size() != half || kernel.values.size() != half)
    throw InputError("FFT correlation: spectra of another transform size");
  ComplexBuffer product = complex_buffer(half);
  const double scale = 1.0 / static_cast<double>(padded_rows_ * padded_cols_);
  for (std::size_t i = 0; i < half; ++i) {
    // The complex product written out: std::complex's operator* checks for infinities and NaNs
    // (C99 Annex G), which finite spectra never hold; the arithmetic is the same.
    const double ar = layer.values[i].real(), ai = layer.values[i].imag();
    const double br = kernel.values[i].real(), bi = kernel.values[i].imag();
    product[i][0] = (ar * br - ai * bi) * scale;
    product[i][1] = (ar * bi + ai * br) * scale;
  }
  RealBuffer full = real_buffer(padded_rows_ * padded_cols_, false);
  fftw_execute_dft_c2r(plans_->inverse, product.get(), full.get());
  // out(i) = sum_a K(a) L(i + o + a) is the circular convolution (L * F) at index
  // (i + o + n - 1) mod P. Rows and columns that no kernel cell reaches are exactly zero.
  Grid<double> out(layer_, 0.0);
  const long kr = static_cast<long>(kernel.kernel_rows), kc = static_cast<long>(kernel.kernel_cols);
  const long n_rows = static_cast<long>(layer_.rows), n_cols = static_cast<long>(layer_.cols);
  const AxisReach rows = axis_reach(n_rows, kernel.offsets.first_row, kr);
  const AxisReach cols = axis_reach(n_cols, kernel.offsets.first_col, kc);
  if (rows.empty() || cols.empty())
    return out;
  const long pr = static_cast<long>(padded_rows_), pc = static_cast<long>(padded_cols_);
  const long shift_r = kernel.offsets.first_row + kr - 1;
  const long shift_c = kernel.offsets.first_col + kc - 1;
  const auto wrap = [](long v, long p) { return static_cast<std::size_t>(((v % p) + p) % p); };
  for (long i = 0; i < n_rows; ++i) {
    // Row i reaches layer rows i + o + [first, last): none of them on the layer -> zero.
    if (i + kernel.offsets.first_row + rows.first > n_rows - 1 ||
        i + kernel.offsets.first_row + rows.last - 1 < 0)
      continue;
    const std::size_t m = wrap(i + shift_r, pr);
    for (long j = 0; j < n_cols; ++j) {
      if (j + kernel.offsets.first_col + cols.first > n_cols - 1 ||
          j + kernel.offsets.first_col + cols.last - 1 < 0)
        continue;
      out(static_cast<std::size_t>(i), static_cast<std::size_t>(j)) =
          full[m * padded_cols_ + wrap(j + shift_c, pc)];
    }
  }
  return out;
}

Grid<double> correlate_fft(const Grid<double>& layer, const Grid<double>& kernel) {
  const FftCorrelator correlator(layer.geometry(),
                                 fft_size_for(layer.geometry(), kernel.geometry()));
  return correlator.correlate(correlator.layer_spectrum(layer), correlator.kernel_spectrum(kernel));
}

}  // namespace riskplan
