#pragma once
// Correlation of a map layer with a kernel placed at every cell, by FFT (FFTW3). 001's
// expectations (eqs 7, 9, 10) at every event point are sums over the kernel's cells of kernel
// value x layer value at the point the kernel cell covers; because the kernel relative to the
// event point is the same everywhere, the whole map is one correlation. Zero padding to the full
// linear size keeps it a linear correlation: cells beyond the layer count as zero and nothing
// wraps around from the opposite border.

#include <complex>
#include <cstddef>
#include <memory>
#include <vector>

#include "riskplan/core/grid.hpp"

namespace riskplan {

/// Where a kernel grid's cells sit relative to the event point, in whole cells of the layer.
struct KernelOffsets {
  long first_row = 0;  ///< layer-row offset of kernel row 0 (south positive)
  long first_col = 0;  ///< layer-column offset of kernel column 0 (east positive)
};

/// Offsets of a kernel grid (geometry relative to the event point, as ImpactKernel's) on a layer
/// lattice of cell `cell_m`. Throws InputError naming both when the cell sizes differ by more
/// than 1e-9 relative or the kernel's cell centres are not whole cells from the event point.
KernelOffsets kernel_offsets(const GridGeometry& kernel, double cell_m);

/// The correlation out(c) = sum over kernel cells k of kernel(k) x layer(centre(c) + centre(k)),
/// layer values beyond its extent being zero, by direct summation: O(layer x kernel cells). The
/// reference for the FFT. Throws InputError as kernel_offsets, or for a non-finite value.
Grid<double> correlate_direct(const Grid<double>& layer, const Grid<double>& kernel);

/// The same correlation by FFT: O(P log P) with P the transform size of fft_size_for (a
/// circular correlation large enough that nothing wraps onto the layer). Round-off is absolute,
/// about 1e-15 x max|layer| x sum|kernel|. Throws as correlate_direct.
Grid<double> correlate_fft(const Grid<double>& layer, const Grid<double>& kernel);

/// Transform size (rows, columns) of an FFT correlation.
struct FftSize {
  std::size_t rows = 0;
  std::size_t cols = 0;
};

/// The smallest circular transform, per axis a product of 2, 3, 5, 7 (and even along the
/// columns, the halved axis of the real-to-complex transform), on which the correlation of a
/// layer of `layer` geometry with a kernel of `kernel` geometry (its position relative to the
/// event point included) equals the linear one on every layer cell. Along an axis of N layer
/// cells, a kernel of K cells whose first cell is o cells from the event point reaches layer
/// indices o .. o + N + K - 2; a circular size P >= max(N - o, N + o + K - 1, N) sends every index
/// outside [0, N) to the zero padding [N, P) or keeps it there, so nothing wraps onto the layer.
/// That is N + (K - 1) / 2 for a centred kernel instead of the N + K - 1 of a full linear
/// convolution. Kernel cells that reach no layer cell from any layer cell (|o + a| >= N) are
/// left out first. Throws InputError as kernel_offsets.
FftSize fft_size_for(const GridGeometry& layer, const GridGeometry& kernel);

/// Reusable FFT correlation of several layers of one geometry with several kernels: spectra are
/// computed once each, and each correlation is one product and one inverse transform. A kernel
/// of any shape and position whose fft_size_for fits the planned size can be used, so the layer
/// spectra serve kernels of several events. Plans are made under a process-wide lock (FFTW's
/// planner is not thread-safe); after construction every method is const and thread-safe.
class FftCorrelator {
 public:
  /// The spectrum of a zero-padded layer or (flipped) kernel.
  struct Spectrum {
    std::vector<std::complex<double>> values;
    KernelOffsets offsets;                         ///< kernels only
    std::size_t kernel_rows = 0, kernel_cols = 0;  ///< kernels only
  };

  /// Plans for layers of `layer` geometry and kernels of `kernel`'s shape at any position (same
  /// cell size): the linear size, layer + kernel - 1 per axis, rounded up to fast sizes. Throws
  /// InputError as kernel_offsets.
  FftCorrelator(const GridGeometry& layer, const GridGeometry& kernel);
  /// Plans for layers of `layer` geometry on a circular transform of `size` (e.g. the largest
  /// fft_size_for of the kernels to be used). Throws InputError for a size smaller than the
  /// layer or beyond FFTW's int sizes.
  FftCorrelator(const GridGeometry& layer, const FftSize& size);
  ~FftCorrelator();
  FftCorrelator(const FftCorrelator&) = delete;
  FftCorrelator& operator=(const FftCorrelator&) = delete;

  /// Spectrum of a layer of the planned geometry. Throws InputError for another geometry or a
  /// non-finite value.
  Spectrum layer_spectrum(const Grid<double>& layer) const;
  /// Spectrum of a kernel (same cell size) whose fft_size_for fits the planned size. Throws
  /// InputError as kernel_offsets, for a kernel that does not fit or a non-finite value.
  Spectrum kernel_spectrum(const Grid<double>& kernel) const;
  /// The correlation of a layer with a kernel from their spectra, on the layer's geometry.
  Grid<double> correlate(const Spectrum& layer, const Spectrum& kernel) const;

  /// Padded transform size (rows, columns).
  std::size_t padded_rows() const { return padded_rows_; }
  std::size_t padded_cols() const { return padded_cols_; }

 private:
  struct Plans;
  void plan();
  GridGeometry layer_;
  std::size_t padded_rows_ = 0, padded_cols_ = 0;
  std::unique_ptr<Plans> plans_;
};

/// Smallest n' >= n whose prime factors are 2, 3, 5 and 7 (fast FFT sizes).
std::size_t fft_friendly_size(std::size_t n);

}  // namespace riskplan
