#include "riskplan/plot/figure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/plot/map_plot.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::plot {
namespace {

using test::make_geometry;

constexpr Rgb kTrack{0, 200, 0};

Rgb pixel_at(const Image& image, const Vec2& px) {
  return image.at(static_cast<int>(std::floor(px.x())), static_cast<int>(std::floor(px.y())));
}

// A 4 x 4 raster of 10 m cells holding 0..15, row-major.
Grid<double> ramp() {
  Grid<double> g(make_geometry(4, 4, 10.0, 40.0, 0.0));
  for (std::size_t i = 0; i < g.size(); ++i)
    g.values()[i] = static_cast<double>(i);
  return g;
}

TEST(MapFigure, RasterCellsHaveThePaletteColourOfTheirValue) {
  const Grid<double> g = ramp();
  MapFigure fig(g.geometry(), 200);
  ColourScale scale;
  scale.min = 0.0;
  scale.max = 15.0;
  fig.add_raster(g, scale);
  const Image image = fig.render();
  const MapLayout m = fig.layout();
  EXPECT_EQ(image.width(), m.width);
  for (std::size_t r = 0; r < 4; ++r)
    for (std::size_t c = 0; c < 4; ++c) {
      // The scale bar covers part of the bottom row; the north arrow sits in the panel beside
      // the colour bar, so the top right cell shows its colour too.
      if (r == 3)
        continue;
      const Vec2 px = m.to_pixel(g.geometry().cell_center({r, c}), g.geometry());
      EXPECT_EQ(pixel_at(image, px), heat_colour(g(r, c) / 15.0)) << r << "," << c;
    }
}

// The arrow goes right of the map whenever there is a panel (colour bar or legend) and fits in
// the image; without one it stays inside the map's top right corner.
TEST(MapFigure, TheNorthArrowHidesNoMapDataWhenThereIsAPanel) {
  const Grid<double> g = ramp();
  MapFigure with_bar(g.geometry(), 200);
  with_bar.add_raster(g, ColourScale{});
  const MapLayout m = with_bar.layout();
  constexpr int kDisc = 19;  // the disc's radius, centred 12 px below the anchor
  EXPECT_GT(m.north_arrow_x - kDisc, m.map_left + m.map_width);
  EXPECT_LE(m.north_arrow_x + kDisc, m.width);
  EXPECT_GT(m.north_arrow_y - 4, m.colour_bar_top + m.colour_bar_height);
  EXPECT_LE(m.north_arrow_y + 12 + kDisc, m.height);
  const Image image = with_bar.render();
  EXPECT_EQ(image.at(m.north_arrow_x, m.north_arrow_y + 4), (Rgb{0, 0, 0}));  // the arrow
  const MapFigure bare(g.geometry(), 200);
  const MapLayout b = bare.layout();
  EXPECT_LT(b.north_arrow_x + kDisc, b.map_left + b.map_width + 1);
  EXPECT_GT(b.north_arrow_x - kDisc, b.map_left);
  EXPECT_GT(b.north_arrow_y + 12 - kDisc, b.map_top);
}

TEST(MapFigure, NegativeCellsGetTheirOwnColourAndALegendEntry) {
  Grid<double> g = ramp();
  g(1, 1) = -1.0;
  MapFigure fig(g.geometry(), 200);
  const Rgb blocked{70, 70, 200};
  fig.add_raster(g, ColourScale{}, "no-fly or obstacle", blocked);
  const Image image = fig.render();
  const MapLayout m = fig.layout();
  EXPECT_EQ(pixel_at(image, m.to_pixel(g.geometry().cell_center({1, 1}), g.geometry())), blocked);
  int in_panel = 0;  // the legend swatch, right of the map
  for (int y = 0; y < image.height(); ++y)
    for (int x = m.map_left + m.map_width + 1; x < image.width(); ++x)
      in_panel += image.at(x, y) == blocked;
  EXPECT_GT(in_panel, 100);  // a 24 x 12 swatch less its outline
}

TEST(MapFigure, ColourBarEndsShowTheMinimumAndMaximumColours) {
  for (bool log : {false, true}) {
    Grid<double> g = ramp();
    for (double& v : g.values())
      v = 1e-8 * std::pow(10.0, v / 5.0);
    MapFigure fig(g.geometry(), 200);
    ColourScale scale;
    scale.log10 = log;
    scale.label = "per h";
    fig.add_raster(g, scale);
    const Image image = fig.render();
    const MapLayout m = fig.layout();
    ASSERT_TRUE(m.has_colour_bar);
    const int x = m.colour_bar_left + m.colour_bar_width / 2;
    EXPECT_EQ(image.at(x, m.colour_bar_top), heat_colour(1.0)) << "log " << log;
    EXPECT_EQ(image.at(x, m.colour_bar_top + m.colour_bar_height - 1), heat_colour(0.0))
        << "log " << log;
  }
}

TEST(MapFigure, ScaleBarLengthMatchesItsLabel) {
  for (double side_m : {250.0, 1000.0, 3700.0, 12345.0}) {
    const GridGeometry geo = make_geometry(10, 10, side_m / 10.0);
    MapFigure fig(geo, 500);
    const MapLayout m = fig.layout();
    const Image image = fig.render();
    int run = 0;
    while (image.at(m.scale_bar_left + run, m.scale_bar_top + 1) == Rgb{0, 0, 0})
      ++run;
    const std::string& label = m.scale_bar_label;
    const double number = std::stod(label);
    const double metres = label.ends_with(" km") ? 1000.0 * number : number;
    ASSERT_TRUE(label.ends_with(" m") || label.ends_with(" km")) << label;
    // Rounding the bar to whole pixels moves its end by at most half a pixel.
    EXPECT_NEAR(run, metres / m.metres_per_pixel, 1.0) << label << " over " << side_m << " m";
    // A round length: 1, 2 or 5 times a power of ten, and at most a fifth of the map.
    const double mantissa = metres / std::pow(10.0, std::floor(std::log10(metres)));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                std::abs(mantissa - 5) < 1e-9)
        << label;
    EXPECT_LE(metres, side_m / 5.0 + 1e-9);
    EXPECT_GT(metres, side_m / 5.0 / 2.5 - 1e-9);  // the next round length would be too long
  }
}

TEST(MapFigure, TrackGoingNorthDrawsUpwardAndEastDrawsRight) {
  const GridGeometry geo = make_geometry(100, 100, 10.0, 500.0, -500.0);
  MapFigure fig(geo, 400);
  const std::vector<Vec2> north{{-300.0, -200.0}, {300.0, -200.0}};
  const std::vector<Vec2> east{{-100.0, -100.0}, {-100.0, 300.0}};
  fig.add_track(north, kTrack, 3);
  fig.add_track(east, {0, 0, 220}, 3);
  const Image image = fig.render();
  const MapLayout m = fig.layout();
  // Rows holding the north track in its column: from the north end (top) to the south end.
  const Vec2 s = m.to_pixel(north[0], geo), n = m.to_pixel(north[1], geo);
  const int col = static_cast<int>(s.x());
  int top = image.height(), bottom = -1;
  for (int y = 0; y < image.height(); ++y)
    if (image.at(col, y) == kTrack) {
      top = std::min(top, y);
      bottom = std::max(bottom, y);
    }
  EXPECT_LT(n.y(), s.y());
  // The line is 3 px thick: its ends reach 1.5 px beyond the end points.
  EXPECT_NEAR(top, n.y(), 2.0);
  EXPECT_NEAR(bottom, s.y(), 2.0);
  const Vec2 w = m.to_pixel(east[0], geo), e = m.to_pixel(east[1], geo);
  EXPECT_GT(e.x(), w.x());
  EXPECT_EQ(pixel_at(image, e - Vec2(1.0, 0.0)), (Rgb{0, 0, 220}));
  EXPECT_NEAR(w.y(), e.y(), 1e-9);
}

TEST(MapFigure, MaskIsHatchedAndOutlinedAndNothingOutsideIsTouched) {
  Grid<double> mask(make_geometry(10, 10, 10.0, 100.0, 0.0), 0.0);
  for (std::size_t r = 2; r < 6; ++r)
    for (std::size_t c = 2; c < 6; ++c)
      mask(r, c) = 1.0;
  MapFigure fig(mask.geometry(), 200);
  const Rgb red{220, 0, 0};
  fig.add_mask(mask, red, "no-fly");
  const Image image = fig.render();
  const MapLayout m = fig.layout();
  // Antialiased lines: count strongly red pixels (hatch lines) and pale ones (the light fill
  // between them) inside; outside, more than 2 px from the mask's edge, nothing is red at all.
  int lines = 0, pale = 0, outside = 0;
  const double cell_px = 10.0 / m.metres_per_pixel;
  for (int y = m.map_top; y < m.map_top + m.map_height; ++y)
    for (int x = m.map_left; x < m.map_left + m.map_width; ++x) {
      const double u = (x - m.map_left + 0.5) / cell_px, v = (y - m.map_top + 0.5) / cell_px;
      const double margin = 2.0 / cell_px;
      const Rgb c = image.at(x, y);
      const bool reddish = c.r > c.g + 20;
      if (u > 2 + margin && u < 6 - margin && v > 2 + margin && v < 6 - margin) {
        lines += c.r > c.g + 120;
        pale += !(c.r > c.g + 120) && reddish;
      } else if (u < 2 - margin || u > 6 + margin || v < 2 - margin || v > 6 + margin) {
        // The scale bar and north arrow corners are black and white only.
        outside += reddish;
      }
    }
  EXPECT_GT(lines, 0);
  EXPECT_GT(pale, lines);  // lines 8 px apart: most of the area is the light fill
  EXPECT_EQ(outside, 0);
}

TEST(MapFigure, MaskRegionsAreNamedAndAnEmptyMaskIsLeftOut) {
  Grid<double> mask(make_geometry(20, 20, 10.0, 200.0, 0.0), 0.0);
  for (std::size_t r = 2; r < 5; ++r)
    for (std::size_t c = 2; c < 5; ++c)
      mask(r, c) = 1.0;  // 9 cells
  for (std::size_t r = 10; r < 16; ++r)
    for (std::size_t c = 10; c < 16; ++c)
      mask(r, c) = 1.0;  // 36 cells: the larger region comes first
  mask(0, 19) = 1.0;     // one cell: too small to name
  MapFigure fig(mask.geometry(), 200);
  fig.add_mask(mask, {0, 0, 200}, "no-fly zone", "no-fly");
  const MapLayout with = fig.layout();
  fig.add_mask(Grid<double>(mask.geometry(), 0.0), {0, 0, 0}, "obstacle", "obstacle");
  // The empty mask adds no legend row, so the layout does not change.
  EXPECT_EQ(fig.layout().height, with.height);
  const Image image = fig.render();
  // The large region's label sits over its centre: dark text pixels there.
  const Vec2 centre = with.to_pixel({200.0 - 130.0, 130.0}, mask.geometry());
  int dark = 0;
  for (int dy = -6; dy <= 6; ++dy)
    for (int dx = -30; dx <= 30; ++dx) {
      const Rgb c = image.at(static_cast<int>(centre.x()) + dx, static_cast<int>(centre.y()) + dy);
      dark += c.b > 100 && c.r < 80 && c.g < 80;
    }
  EXPECT_GT(dark, 20);
}

TEST(MapFigure, PolygonBlendsWithItsOpacity) {
  const GridGeometry geo = make_geometry(10, 10, 10.0, 100.0, 0.0);
  MapFigure fig(geo, 200);
  const std::vector<Vec2> square{{30.0, 30.0}, {70.0, 30.0}, {70.0, 70.0}, {30.0, 70.0}};
  fig.add_polygon(square, {0, 0, 0}, 0.5);
  const Image image = fig.render();
  const Rgb mid = pixel_at(image, fig.layout().to_pixel({50.0, 50.0}, geo));
  // Half of white (255) is 127.5; Cairo's 8-bit compositing rounds it either way.
  EXPECT_NEAR(mid.r, 127.5, 0.5);
  EXPECT_EQ(mid.r, mid.g);
  EXPECT_EQ(mid.g, mid.b);
}

TEST(MapFigure, MarkerIsDrawnAtItsPoint) {
  const GridGeometry geo = make_geometry(10, 10, 10.0, 100.0, 0.0);
  MapFigure fig(geo, 200);
  const Rgb green{0, 160, 0};
  fig.add_marker({40.0, 60.0}, green, "start");
  const Image image = fig.render();
  EXPECT_EQ(pixel_at(image, fig.layout().to_pixel({40.0, 60.0}, geo)), green);
}

TEST(MapFigure, BadInputThrowsInputError) {
  const GridGeometry geo = make_geometry(4, 4, 10.0);
  EXPECT_THROW(MapFigure(geo, 10), InputError);
  EXPECT_THROW(MapFigure(GridGeometry{}, 200), InputError);
  MapFigure fig(geo, 200);
  Grid<double> nan(geo, 0.0);
  nan(2, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fig.add_raster(nan, ColourScale{}), InputError);
  EXPECT_THROW(fig.add_mask(nan, {}, "m"), InputError);
  ColourScale bad_log;
  bad_log.log10 = true;
  bad_log.min = 0.0;
  bad_log.max = 1.0;
  EXPECT_THROW(fig.add_raster(Grid<double>(geo, 1.0), bad_log), InputError);
  const std::vector<Vec2> two{{0, 0}, {1, 1}};
  EXPECT_THROW(fig.add_polygon(two, {}, 0.5), InputError);
  const std::vector<Vec2> tri{{0, 0}, {1, 1}, {0, 1}};
  EXPECT_THROW(fig.add_polygon(tri, {}, 1.5), InputError);
  EXPECT_THROW(fig.add_track(std::vector<Vec2>{{0, 0}}, {}), InputError);
  EXPECT_THROW(fig.add_track(two, {}, 0), InputError);
  EXPECT_THROW(fig.add_marker({std::nan(""), 0.0}, {}, "x"), InputError);
}

TEST(ResolvedScale, LogScaleMapsDecadesEvenly) {
  ColourScale s;
  s.log10 = true;
  s.min = 1e-8;
  s.max = 1e-4;
  const ResolvedScale r(s, {});
  for (int k = 0; k < 4; ++k) {
    const double a = *r.position(std::pow(10.0, -8 + k)), b = *r.position(std::pow(10.0, -7 + k));
    EXPECT_NEAR(b - a, 0.25, 1e-12);  // four decades share the bar; only rounding differs
  }
  EXPECT_FALSE(r.position(0.0));
  EXPECT_EQ(r.colour(0.0), s.zero_colour);
  const std::vector<double> ticks = r.ticks();
  ASSERT_EQ(ticks.size(), 5u);
  for (std::size_t i = 0; i < ticks.size(); ++i)
    EXPECT_NEAR(std::log10(ticks[i]), -8.0 + static_cast<double>(i), 1e-12);
}

TEST(ResolvedScale, RangeComesFromTheDataWhenNotGiven) {
  const std::vector<double> values{-1.0, 0.0, 3.0, 7.0, std::numeric_limits<double>::infinity()};
  const ResolvedScale linear(ColourScale{}, values);
  EXPECT_EQ(linear.min(), 0.0);  // the -1 of blocked cells and the inf are not data
  EXPECT_EQ(linear.max(), 7.0);
  ColourScale log;
  log.log10 = true;
  const ResolvedScale l(log, values);
  EXPECT_EQ(l.min(), 3.0);
  EXPECT_EQ(l.max(), 7.0);
  const ResolvedScale single(ColourScale{}, std::vector<double>{4.0});
  EXPECT_EQ(single.max(), 8.0);  // widened as documented, not an empty range
}

TEST(FigureText, TickAndLengthLabels) {
  EXPECT_EQ(format_tick(1e-6), "1e-6");
  EXPECT_EQ(format_tick(2.5e-7), "2.5e-7");
  EXPECT_EQ(format_tick(150.0), "150");
  EXPECT_EQ(format_tick(0.25), "0.25");
  EXPECT_EQ(format_tick(0.0), "0");
  EXPECT_EQ(format_tick(3e6), "3e6");
  EXPECT_EQ(round_scale_length_m(740.0), 500.0);
  EXPECT_EQ(round_scale_length_m(1999.0), 1000.0);
  EXPECT_EQ(round_scale_length_m(2000.0), 2000.0);
  EXPECT_EQ(format_length(500.0), "500 m");
  EXPECT_EQ(format_length(2000.0), "2 km");
  EXPECT_THROW(round_scale_length_m(0.0), InputError);
}

TEST(MapFigure, RiskTrackPiecesTakeTheColourOfTheirValueOnTheirOwnBar) {
  const GridGeometry geo = make_geometry(20, 40, 10.0, 200.0, 0.0);
  MapFigure fig(geo, 400);
  fig.add_raster(Grid<double>(geo, 0.0), ColourScale{});
  ColourScale scale;
  scale.palette = ColourScale::Palette::viridis;
  scale.min = 0.0;
  scale.max = 1.0;
  scale.label = "track";
  scale.marks.push_back({0.5, "TLS"});
  // Two pieces going east along the middle row: value 0 then 1.
  fig.add_risk_track({{{100.0, 20.0}, {100.0, 190.0}}, {{100.0, 190.0}, {100.0, 380.0}}},
                     {0.0, 1.0}, scale, "A", 6);
  const MapLayout m = fig.layout();
  ASSERT_TRUE(m.has_colour_bar);
  ASSERT_TRUE(m.has_track_bar);
  EXPECT_GT(m.track_bar_top, m.colour_bar_top + m.colour_bar_height);
  EXPECT_GT(m.legend_top, m.track_bar_top + m.track_bar_height);
  const Image image = fig.render();
  EXPECT_EQ(pixel_at(image, m.to_pixel({100.0, 100.0}, geo)), viridis_colour(0.0));
  EXPECT_EQ(pixel_at(image, m.to_pixel({100.0, 300.0}, geo)), viridis_colour(1.0));
  // The track bar's top row holds the maximum colour.
  EXPECT_EQ(image.at(m.track_bar_left + 9, m.track_bar_top), viridis_colour(1.0));
}

TEST(MapFigure, ScaleForGoesLogWhenTheValuesSpanMoreThanTwoDecades) {
  EXPECT_FALSE(scale_for(std::vector<double>{1.0, 50.0, 0.0}, "x").log10);
  EXPECT_TRUE(scale_for(std::vector<double>{1e-9, 1e-5}, "x").log10);
  EXPECT_FALSE(scale_for(std::vector<double>{}, "x").log10);
  // The range is fixed from the values given, not from whatever a layer holds later.
  const ColourScale s = scale_for(std::vector<double>{2.0, 6.0}, "x");
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 6.0);
  EXPECT_EQ(ResolvedScale(s, std::vector<double>{3.0, 4.0}).max(), 6.0);
}

TEST(Figures, FormatComesFromTheRequestOrTheExtension) {
  EXPECT_EQ(format_for("a.svg"), Format::svg);
  EXPECT_EQ(format_for("a.PDF"), Format::pdf);
  EXPECT_EQ(format_for("a.png"), Format::png);
  EXPECT_EQ(format_for("a"), Format::png);
  EXPECT_EQ(format_for("a.png", Format::pdf), Format::pdf);
  EXPECT_EQ(parse_format("svg"), Format::svg);
  EXPECT_THROW(parse_format("gif"), InputError);
}

TEST(Figures, SavedSvgAndPdfAreThoseFormatsAndPngMatchesRender) {
  test::TempDir dir;
  MapFigure map(make_geometry(10, 10, 10.0), 200);
  map.add_raster(Grid<double>(make_geometry(10, 10, 10.0), 1.0), ColourScale{});
  map.set_title("goal λ ḣ");  // descenders and non-ASCII: a real font draws them
  map.save(dir / "m.svg", Format::svg);
  map.save(dir / "m.pdf", Format::pdf);
  map.save(dir / "m.png", Format::png);
  EXPECT_NE(test::read_text(dir / "m.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(test::read_text(dir / "m.pdf").rfind("%PDF", 0), 0u);
  EXPECT_EQ(read_png(dir / "m.png").bytes(), map.render().bytes());
  EXPECT_THROW(map.save(dir / "missing" / "m.svg", Format::svg), FileError);
}

TEST(Figures, RenderedImagesWriteAsPngAndReadBackWithTheSameSize) {
  test::TempDir dir;
  MapFigure map(make_geometry(30, 50, 20.0), 300);
  map.set_title("Risk map");
  ColourScale scale;
  scale.log10 = true;
  scale.label = "per h";
  Grid<double> g(make_geometry(30, 50, 20.0), 1e-7);
  g(3, 4) = 0.0;
  map.add_raster(g, scale, "blocked");
  map.add_track(std::vector<Vec2>{{-100.0, 100.0}, {-500.0, 900.0}}, kTrack, 2, "route");
  LineChart line;
  line.title = "Risk against altitude";
  line.x_label = "altitude m";
  line.y_label = "fatalities per h";
  line.series.push_back({"dla", {30, 60, 90}, {1e-7, 2e-7, 3e-7}, std::nullopt});
  BarChart bars;
  bars.labels = {"0", "1"};
  bars.values = {1e-7, 3e-7};
  const std::vector<std::pair<std::string, Image>> images{
      {"map.png", map.render()}, {"line.png", line.render(640, 400)}, {"bar.png", bars.render()}};
  for (const auto& [name, image] : images) {
    write_png(image, dir / name);
    const Image back = read_png(dir / name);
    EXPECT_EQ(back.width(), image.width()) << name;
    EXPECT_EQ(back.height(), image.height()) << name;
    EXPECT_EQ(back.bytes(), image.bytes()) << name;
  }
  EXPECT_EQ(images[1].second.width(), 640);
}

}  // namespace
}  // namespace riskplan::plot
