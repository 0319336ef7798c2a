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

/// The same correlation by FFT: O(P log P) with P the padded size (layer + kernel - 1 per side,
/// rounded up to a product of 2, 3, 5, 7). Round-off is absolute, about 1e-15 x max|layer| x
/// sum|kernel|. Throws as correlate_direct.
Grid<double> correlate_fft(const Grid<double>& layer, const Grid<double>& kernel);

/// Reusable FFT correlation of several layers with several kernels of one layer shape and one
/// kernel shape: spectra are computed once each, and each correlation is one product and one
/// inverse transform. Plans are made under a process-wide lock (FFTW's planner is not
/// thread-safe); after construction every method is const and thread-safe.
class FftCorrelator {
 public:
  /// The spectrum of a zero-padded layer or (flipped) kernel.
  struct Spectrum {
    std::vector<std::complex<double>> values;
    KernelOffsets offsets;  ///< kernels only
  };

  /// Plans for layers of `layer` geometry and kernels of `kernel`'s shape (same cell size).
  /// Throws InputError as kernel_offsets.
  FftCorrelator(const GridGeometry& layer, const GridGeometry& kernel);
  ~FftCorrelator();
  FftCorrelator(const FftCorrelator&) = delete;
  FftCorrelator& operator=(const FftCorrelator&) = delete;

  /// Spectrum of a layer of the planned geometry. Throws InputError for another geometry or a
  /// non-finite value.
  Spectrum layer_spectrum(const Grid<double>& layer) const;
  /// Spectrum of a kernel of the planned shape (its position may differ). Throws InputError as
  /// kernel_offsets, for another shape or a non-finite value.
  Spectrum kernel_spectrum(const Grid<double>& kernel) const;
  /// The correlation of a layer with a kernel from their spectra, on the layer's geometry.
  Grid<double> correlate(const Spectrum& layer, const Spectrum& kernel) const;

  /// Padded transform size (rows, columns).
  std::size_t padded_rows() const { return padded_rows_; }
  std::size_t padded_cols() const { return padded_cols_; }

 private:
  struct Plans;
  GridGeometry layer_;
  std::size_t kernel_rows_, kernel_cols_;
  std::size_t padded_rows_, padded_cols_;
  std::unique_ptr<Plans> plans_;
};

/// Smallest n' >= n whose prime factors are 2, 3, 5 and 7 (fast FFT sizes).
std::size_t fft_friendly_size(std::size_t n);

}  // namespace riskplan
