#include "riskplan/risk/harm/fft_convolution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

Grid<double> random_grid(const GridGeometry& g, std::uint64_t seed) {
  Grid<double> grid(g, 0.0);
  Rng rng(seed);
  for (double& v : grid.values())
    v = rng.uniform(0.0, 1.0);
  return grid;
}

/// A kernel of rows x cols cells of `cell` whose first cell is (first_row, first_col) cells from
/// the event point (rows south, columns east).
GridGeometry kernel_geometry(std::size_t rows, std::size_t cols, double cell, long first_row,
                             long first_col) {
  return test::make_geometry(rows, cols, cell, (0.5 - static_cast<double>(first_row)) * cell,
                             (static_cast<double>(first_col) - 0.5) * cell);
}

double max_abs(const Grid<double>& g) {
  double m = 0.0;
  for (double v : g.values())
    m = std::max(m, std::abs(v));
  return m;
}

TEST(FftConvolutionTest, KernelOffsetsAreWholeCellsFromTheEventPoint) {
  const KernelOffsets o = kernel_offsets(kernel_geometry(5, 7, 10.0, -2, -3), 10.0);
  EXPECT_EQ(o.first_row, -2);
  EXPECT_EQ(o.first_col, -3);
  // Half a cell off the lattice, or another cell size, is refused.
  EXPECT_THROW(kernel_offsets(test::make_geometry(5, 5, 10.0, 20.0, -20.0), 10.0), InputError);
  EXPECT_THROW(kernel_offsets(kernel_geometry(5, 5, 10.0, -2, -2), 5.0), InputError);
}

TEST(FftConvolutionTest, FftEqualsDirectSumForAnOffCentreKernel) {
  const Grid<double> layer = random_grid(test::make_geometry(23, 31, 10.0, 300.0, -100.0), 3);
  // Kernel wholly south-east of the event point (as wind would push it), larger than half the
  // layer so that any wrap-around would be visible.
  const Grid<double> kernel = random_grid(kernel_geometry(15, 19, 10.0, 4, 6), 4);
  const Grid<double> direct = correlate_direct(layer, kernel);
  const Grid<double> fft = correlate_fft(layer, kernel);
  // FFT round-off is absolute: about 1e-15 x max|layer| x sum|kernel| (~285 here); 1e-12 of
  // the largest value leaves a wide margin and is far below any wrap-around term (~0.25).
  const double tol = 1e-12 * max_abs(direct);
  for (std::size_t i = 0; i < direct.size(); ++i)
    ASSERT_NEAR(fft.values()[i], direct.values()[i], tol) << "cell " << i;
}

TEST(FftConvolutionTest, BorderCellsSeeZerosBeyondTheLayerNotTheOppositeBorder) {
  // A layer that is 1 only in its first column and a kernel that looks one cell west: a cell's
  // sum is the layer value west of it, 0 for the western column (off the layer), 1 for the
  // second column, and 0 elsewhere. Wrap-around would put the first column's ones under the
  // eastern border instead.
  const GridGeometry g = test::make_geometry(6, 9, 5.0);
  Grid<double> layer(g, 0.0);
  for (std::size_t r = 0; r < g.rows; ++r)
    layer(r, 0) = 1.0;
  const Grid<double> kernel(kernel_geometry(1, 1, 5.0, 0, -1), 1.0);
  const Grid<double> out = correlate_fft(layer, kernel);
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      // Round-off of exact 0/1 sums: 1e-12 is far below the 1 a wrong cell would show.
      EXPECT_NEAR(out(r, c), c == 1 ? 1.0 : 0.0, 1e-12) << r << ", " << c;
    }
  }
}

TEST(FftConvolutionTest, KernelReachingBeyondTheWholeLayerGivesItsOverlapOnly) {
  const Grid<double> layer = random_grid(test::make_geometry(4, 5, 1.0), 7);
  const Grid<double> kernel = random_grid(kernel_geometry(11, 13, 1.0, -5, -6), 8);
  const Grid<double> direct = correlate_direct(layer, kernel);
  const Grid<double> fft = correlate_fft(layer, kernel);
  for (std::size_t i = 0; i < direct.size(); ++i) {
    // Relative 1e-12: the sums are of order 10 and FFT round-off is ~1e-15 of that.
    EXPECT_NEAR(fft.values()[i], direct.values()[i], 1e-12 * max_abs(direct));
  }
  // A kernel that never overlaps the layer gives exact zeros.
  const Grid<double> far(kernel_geometry(3, 3, 1.0, 10, 0), 1.0);
  const Grid<double> none = correlate_fft(layer, far);
  for (double v : none.values())
    EXPECT_EQ(v, 0.0);
}

TEST(FftConvolutionTest, CorrelatorReusesSpectraAcrossThreads) {
  const GridGeometry g = test::make_geometry(40, 30, 2.0);
  const Grid<double> a = random_grid(g, 11), b = random_grid(g, 12);
  const Grid<double> k1 = random_grid(kernel_geometry(7, 5, 2.0, -3, -2), 13);
  const Grid<double> k2 = random_grid(kernel_geometry(7, 5, 2.0, 0, 1), 14);
  const FftCorrelator correlator(g, k1.geometry());
  EXPECT_GE(correlator.padded_rows(), 46u);
  EXPECT_GE(correlator.padded_cols(), 34u);
  const auto sa = correlator.layer_spectrum(a), sb = correlator.layer_spectrum(b);
  const auto s1 = correlator.kernel_spectrum(k1), s2 = correlator.kernel_spectrum(k2);
  std::vector<Grid<double>> out(4);
  std::vector<std::thread> threads;
  const std::vector<std::pair<const FftCorrelator::Spectrum*, const FftCorrelator::Spectrum*>> jobs{
      {&sa, &s1}, {&sa, &s2}, {&sb, &s1}, {&sb, &s2}};
  for (std::size_t i = 0; i < jobs.size(); ++i)
    threads.emplace_back(
        [&, i] { out[i] = correlator.correlate(*jobs[i].first, *jobs[i].second); });
  for (auto& t : threads)
    t.join();
  const std::vector<Grid<double>> expected{correlate_direct(a, k1), correlate_direct(a, k2),
                                           correlate_direct(b, k1), correlate_direct(b, k2)};
  for (std::size_t j = 0; j < 4; ++j) {
    for (std::size_t i = 0; i < g.size(); ++i) {
      // Same round-off argument as above (sums ~9, error ~1e-14).
      ASSERT_NEAR(out[j].values()[i], expected[j].values()[i], 1e-12 * max_abs(expected[j]));
    }
  }
  // A kernel too large for the planned transform is refused; a smaller one is accepted.
  EXPECT_THROW(correlator.kernel_spectrum(Grid<double>(kernel_geometry(61, 5, 2.0, -30, 0), 1.0)),
               InputError);
  EXPECT_NO_THROW(correlator.kernel_spectrum(Grid<double>(kernel_geometry(3, 3, 2.0, 0, 0), 1.0)));
  EXPECT_THROW(correlator.layer_spectrum(Grid<double>(test::make_geometry(5, 5, 2.0), 1.0)),
               InputError);
}

TEST(FftConvolutionTest, CircularSizeIsHalfTheKernelBeyondTheLayerForACentredKernel) {
  const GridGeometry g = test::make_geometry(40, 30, 1.0);
  // Centred 11 x 11 kernel: 40 + 5 rows (45, a product of 3 and 5), 30 + 5 columns rounded up to
  // an even fast size (36).
  const FftSize centred = fft_size_for(g, kernel_geometry(11, 11, 1.0, -5, -5));
  EXPECT_EQ(centred.rows, 45u);
  EXPECT_EQ(centred.cols, 36u);
  // A kernel wholly east of the event point needs its whole reach: 30 + 3 + 7 - 1 = 39 -> 40.
  EXPECT_EQ(fft_size_for(g, kernel_geometry(1, 7, 1.0, 0, 3)).cols, 40u);
  // A kernel much larger than the layer needs at most 2N - 1 per axis (its far cells are left
  // out): 79 rows -> 80, 59 columns -> 60.
  const FftSize huge = fft_size_for(g, kernel_geometry(301, 301, 1.0, -150, -150));
  EXPECT_EQ(huge.rows, 80u);
  EXPECT_EQ(huge.cols, 60u);
}

TEST(FftConvolutionTest, CircularCorrelationEqualsDirectSumForManyKernelPositions) {
  const Grid<double> layer = random_grid(test::make_geometry(13, 17, 1.0), 21);
  std::uint64_t seed = 30;
  for (long first_row : {-40L, -12L, -6L, -3L, 0L, 5L, 12L}) {
    for (long first_col : {-40L, -16L, -4L, 0L, 9L, 16L}) {
      for (std::size_t rows : {1u, 7u, 30u}) {
        const Grid<double> kernel =
            random_grid(kernel_geometry(rows, 9, 1.0, first_row, first_col), ++seed);
        const Grid<double> direct = correlate_direct(layer, kernel);
        const Grid<double> fft = correlate_fft(layer, kernel);
        for (std::size_t i = 0; i < direct.size(); ++i) {
          // Sums of up to 270 terms in [0, 1]: FFT round-off ~1e-15 x 270; 1e-12 x (1 + max)
          // is far below the ~0.1 a wrapped term would add.
          ASSERT_NEAR(fft.values()[i], direct.values()[i], 1e-12 * (1.0 + max_abs(direct)))
              << first_row << " " << first_col << " " << rows << " cell " << i;
        }
      }
    }
  }
}

TEST(FftConvolutionTest, FriendlySizesHaveOnlySmallPrimeFactors) {
  EXPECT_EQ(fft_friendly_size(1), 1u);
  EXPECT_EQ(fft_friendly_size(11), 12u);
  EXPECT_EQ(fft_friendly_size(97), 98u);
  EXPECT_EQ(fft_friendly_size(1031), 1050u);
}

TEST(FftConvolutionTest, NonFiniteValuesAreRefused) {
  Grid<double> layer(test::make_geometry(3, 3, 1.0), 1.0);
  layer(1, 1) = std::nan("");
  const Grid<double> kernel(kernel_geometry(1, 1, 1.0, 0, 0), 1.0);
  EXPECT_THROW(correlate_fft(layer, kernel), InputError);
  EXPECT_THROW(correlate_direct(layer, kernel), InputError);
}

}  // namespace
}  // namespace riskplan
