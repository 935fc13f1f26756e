// The report's map figures: the skyplot and top-view SVG writers on hand-placed
// inputs (positions checked against the drawing's own geometry), and
// write_figures on a hand-made dataset and run folder (anchoring of the run's
// antenna-relative offsets on the truth, epoch choice, bad input).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <unistd.h>
#include <vector>

#include "ports/report/eval_figures.hpp"
#include "ports/report/svg_skyplot.hpp"
#include "ports/report/svg_top_view.hpp"

namespace skyray::ports {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Pt {
  double x, y;
};

/// Centres of the circles of a class ("sat", "reflector") in document order.
std::vector<Pt> circles(const std::string& svg, const std::string& cls) {
  std::vector<Pt> out;
  const std::regex re("<circle class=\"" + cls + "\" cx=\"([-0-9.]+)\" cy=\"([-0-9.]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back({std::stod((*it)[1]), std::stod((*it)[2])});
  return out;
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void put(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

TEST(SvgSkyplot, SatellitesSitAtTheirAzimuthAndElevation) {
  SkyplotPanel p;
  p.sats = {{"G01", 0.0, 90.0, "LOS", -1},              // zenith: the centre
            {"G02", 90.0, 0.0, "NLOS_CORRECTED", 1},    // east horizon
            {"G03", 180.0, 45.0, "NLOS_DEWEIGHTED", 0}, // south, half way
            {"G04", 0.0, 30.0, "BELOW_MASK", -1},       // not classified: not drawn
            {"G05", NAN, 30.0, "LOS", -1},              // no angle: not drawn
            {"G06", 10.0, 95.0, "LOS", -1}};            // impossible elevation: not drawn
  const std::string svg = svg_skyplot("t", {p});
  const std::vector<Pt> c = circles(svg, "sat");
  ASSERT_EQ(c.size(), 3u);
  const double radius = c[1].x - c[0].x;  // east horizon minus the centre
  ASSERT_GT(radius, 50.0);
  EXPECT_NEAR(c[1].y, c[0].y, 0.1);        // east: same height as the centre
  EXPECT_NEAR(c[2].x, c[0].x, 0.1);        // south: straight below it
  EXPECT_NEAR(c[2].y - c[0].y, 0.5 * radius, 0.2);
  // Only the truth-NLOS satellite is ringed (legend ring aside).
  EXPECT_EQ(count(svg, "class=\"sat\"") , 3);
  EXPECT_EQ(count(svg, "stroke=\"black\" stroke-width=\"2.5\""), 2);
  EXPECT_NE(svg.find(">G02<"), std::string::npos);
  EXPECT_EQ(svg.find(">G04<"), std::string::npos);
}

TEST(SvgTopView, EqualScaleNorthUpAndMergedCells) {
  TopViewTrack truth;
  truth.name = "truth";
  truth.line = true;
  truth.east_m = {0.0, 100.0};
  truth.north_m = {0.0, 0.0};
  std::vector<TopViewReflector> refl = {{10.0, 20.0, 10.0, 0.0, false, true},   // 20 m north of the antenna
                                        {30.0, 0.0, 10.0, 0.0, true, false}};  // 20 m east of it
  // Three cells in one row: two of one shade (merged into one rectangle), one of another.
  std::vector<TopViewCell> cells = {{50.0, 40.0, 1.0}, {52.0, 40.0, 2.0}, {54.0, 40.0, 25.0}, {NAN, 0.0, 1.0}};
  TopViewSpec spec;
  spec.cell_m = 2.0;
  const std::string svg = svg_top_view(spec, cells, {truth}, refl);
  const std::vector<Pt> r = circles(svg, "reflector");
  ASSERT_EQ(r.size(), 2u);
  const double north_px = r[0].y, east_px = r[1].x;
  // From the antenna (10, 0): 20 m north is up, 20 m east is right, both the same length.
  const double ant_x = r[0].x, ant_y = r[1].y;
  EXPECT_LT(north_px, ant_y);
  EXPECT_GT(east_px, ant_x);
  EXPECT_NEAR(ant_y - north_px, east_px - ant_x, 0.2);
  // One path per shade: the lowest holds one merged rectangle, the highest one.
  EXPECT_EQ(count(svg, "<path class=\"cells\""), 2);
  const std::smatch low = [&] {
    std::smatch m;
    std::regex_search(svg, m, std::regex("fill=\"#e4e4e4\" d=\"([^\"]*)\""));
    return m;
  }();
  ASSERT_EQ(low.size(), 2u);
  EXPECT_EQ(count(low[1].str(), "M"), 1);
  EXPECT_NE(svg.find("<path class=\"cells\" fill=\"#555555\""), std::string::npos);
  EXPECT_NE(svg.find("fill=\"white\" stroke=\"#9467bd\""), std::string::npos);  // the refused correction is hollow
}

class FigureFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = "/tmp/skyray_eval_fig_" + std::to_string(getpid());
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_ + "/run");
    std::filesystem::create_directories(root_ + "/rep");
    put(root_ + "/dataset.yaml",
        "format: skyray-dataset/1\nname: hand\ngnss: {obs: o.rnx, nav: [n.rnx]}\ntruth: truth.csv\nnlos_truth: nlos.csv\n");
    // The antenna drives 100 m north in 10 s (latitude step from the WGS84 meridian radius).
    const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f), s = std::sin(22.3 * kPi / 180.0);
    const double m_per_deg = a * (1.0 - e2) / std::pow(1.0 - e2 * s * s, 1.5) * kPi / 180.0;
    std::string truth = "t,lat_deg,lon_deg,height_m\n";
    for (int i = 0; i <= 10; ++i) {
      char b[96];
      std::snprintf(b, sizeof b, "%d.0,%.12f,114.17,10.0\n", 100 + i, 22.3 + 10.0 * i / m_per_deg);
      truth += b;
    }
    put(root_ + "/truth.csv", truth);
    put(root_ + "/nlos.csv", "t,sat,los,delay_m\n100.0,G01,1,0\n100.0,G02,0,12.0\n105.0,G02,0,12.0\n");
    put(root_ + "/run/sats.csv",
        "t,sat,az_deg,el_deg,cn0_dbhz,class,delay_m,weight\n"
        "100.000,G01,0,60,45,LOS,,0.1\n100.000,G02,90,30,35,NLOS_DEWEIGHTED,,0.01\n"
        "105.000,G01,0,60,45,LOS,,0.1\n105.000,G02,90,30,35,NLOS_CORRECTED,12.1,0.1\n"
        "105.000,G03,200,5,30,BELOW_MASK,,0\n"
        "110.000,G01,0,60,45,LOS,,0.1\n");
    // At t = 105 the antenna is 50 m north of the start: the reflector 20 m east of it.
    put(root_ + "/run/reflectors.csv",
        "t,sat,east_m,north_m,up_m,delay_m,class,wall\n105.000,G02,20.00,0.00,5.00,12.100,NLOS_CORRECTED,seen\n");
    put(root_ + "/run/map_top.csv", "t,east_m,north_m,top_m\n100.000,20.5,0.5,12.0\n105.000,20.5,-49.5,12.0\n");
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  bool run(const FigureOptions& o, FigureSummary* s, std::string* err) {
    return write_figures(root_, root_ + "/run", root_ + "/rep", o, s, err);
  }
  std::string root_;
};

TEST_F(FigureFiles, OffsetsAreAnchoredOnTheTruthOfTheirEpoch) {
  FigureSummary s;
  std::string err;
  ASSERT_TRUE(run(FigureOptions(), &s, &err)) << err;
  EXPECT_TRUE(s.skyplot);
  EXPECT_TRUE(s.top_view);
  EXPECT_EQ(s.reflectors, 1);
  EXPECT_EQ(s.map_cells, 2);
  const std::string top = slurp(root_ + "/rep/topview.svg");
  // The truth polyline's points: its 6th (t = 105, 50 m north) is where the
  // reflector's antenna line starts; the reflector lies 20 m east of it at the
  // scale of the drive (100 m of northing between the first and last point).
  const std::smatch m = [&] {
    std::smatch r;
    std::regex_search(top, r, std::regex("<polyline fill=\"none\" stroke=\"black\"[^>]*points=\"([^\"]*)\""));
    return r;
  }();
  ASSERT_EQ(m.size(), 2u);
  std::vector<Pt> line;
  std::istringstream ps(m[1].str());
  std::string tok;
  while (ps >> tok) line.push_back({std::stod(tok.substr(0, tok.find(','))), std::stod(tok.substr(tok.find(',') + 1))});
  ASSERT_EQ(line.size(), 11u);
  const double px_per_m = (line[0].y - line[10].y) / 100.0;
  ASSERT_GT(px_per_m, 0.0);  // north is up
  const std::vector<Pt> r = circles(top, "reflector");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].y, line[5].y, 0.2);
  EXPECT_NEAR(r[0].x - line[5].x, 20.0 * px_per_m, 0.2);
  // Skyplot: epochs chosen automatically: the corrected one, the de-weighted
  // one, and those at a third and two thirds (105 again, 110 is nearest to 106.7).
  ASSERT_EQ(s.skyplot_t_s.size(), 3u);
  EXPECT_DOUBLE_EQ(s.skyplot_t_s[0], 100.0);
  EXPECT_DOUBLE_EQ(s.skyplot_t_s[1], 105.0);
  EXPECT_DOUBLE_EQ(s.skyplot_t_s[2], 110.0);
  const std::string sky = slurp(root_ + "/rep/skyplot.svg");
  EXPECT_EQ(count(sky, "class=\"sat\""), 2 + 2 + 1);  // below-mask G03 is not drawn
}

TEST_F(FigureFiles, ChosenEpochsAndTheirErrors) {
  FigureOptions o;
  o.skyplot_t_s = {105.2};
  FigureSummary s;
  std::string err;
  ASSERT_TRUE(run(o, &s, &err)) << err;
  ASSERT_EQ(s.skyplot_t_s.size(), 1u);
  EXPECT_DOUBLE_EQ(s.skyplot_t_s[0], 105.0);
  o.skyplot_t_s = {103.0};
  EXPECT_FALSE(run(o, &s, &err));
  EXPECT_NE(err.find("--skyplot-t 103.000: no epoch"), std::string::npos) << err;
}

TEST_F(FigureFiles, OlderRunsWithoutMapFilesStillGetATopView) {
  std::filesystem::remove(root_ + "/run/map_top.csv");
  std::filesystem::remove(root_ + "/run/reflectors.csv");
  FigureSummary s;
  std::string err;
  ASSERT_TRUE(run(FigureOptions(), &s, &err)) << err;
  EXPECT_TRUE(s.top_view);
  EXPECT_EQ(s.reflectors, 0);
  EXPECT_EQ(s.map_cells, 0);
}

TEST_F(FigureFiles, MalformedRowsNameTheFileLineAndField) {
  FigureSummary s;
  std::string err;
  put(root_ + "/run/reflectors.csv", "t,sat,east_m,north_m,up_m,delay_m,class,wall\n105.0,G02,nan,0,5,12,NLOS_CORRECTED,seen\n");
  EXPECT_FALSE(run(FigureOptions(), &s, &err));
  EXPECT_NE(err.find("reflectors.csv:2: field 'east_m'"), std::string::npos) << err;
  put(root_ + "/run/reflectors.csv", "t,sat,east_m,north_m,up_m,delay_m,class,wall\n105.0,G02,1,0,5,12,NLOS_CORRECTED,roof\n");
  EXPECT_FALSE(run(FigureOptions(), &s, &err));
  EXPECT_NE(err.find("reflectors.csv:2: field 'wall'"), std::string::npos) << err;
  put(root_ + "/run/reflectors.csv", "t,sat,east_m\n");
  EXPECT_FALSE(run(FigureOptions(), &s, &err));
  EXPECT_NE(err.find("reflectors.csv:1: expected header"), std::string::npos) << err;
  put(root_ + "/run/reflectors.csv", "");
  EXPECT_FALSE(run(FigureOptions(), &s, &err));
  EXPECT_NE(err.find("reflectors.csv: empty file"), std::string::npos) << err;
  std::filesystem::remove(root_ + "/run/reflectors.csv");
  put(root_ + "/run/map_top.csv", "t,east_m,north_m,top_m\n100.0,1,2\n");
  EXPECT_FALSE(run(FigureOptions(), &s, &err));
  EXPECT_NE(err.find("map_top.csv:2: expected 4 columns"), std::string::npos) << err;
  put(root_ + "/run/map_top.csv", "t,east_m,north_m,top_m\n");
  put(root_ + "/run/sats.csv", "t,sat,az_deg,el_deg,cn0_dbhz,class,delay_m,weight\n100.0,X99,0,60,45,LOS,,0.1\n");
  EXPECT_FALSE(run(FigureOptions(), &s, &err));
  EXPECT_NE(err.find("sats.csv:2: field 'sat'"), std::string::npos) << err;
}

}  // namespace
}  // namespace skyray::ports
