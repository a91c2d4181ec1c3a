// bench/bench_jet_fitting.cpp — principal directions by CGAL's jet fitting, for the comparisons of
// the paper's §6.2 (Fig. 10: oversampled band; Fig. 11: cylinder between two planes with noise).
//
// Reads a ground-truth cloud of `vcm sample` (x y z and true_* columns; .ply or .csv), and for every
// K of --k fits, at each point, a jet of degree --degree (2) to its K nearest neighbours (the point
// included) with CGAL::Monge_via_jet_fitting (Monge form of degree 2; Eigen's SVD when
// CGAL_EIGEN3_ENABLED), as in CGAL's Jet_fitting_3 examples and the paper's comparison. d1 is the
// Monge principal direction of larger |curvature|, d2 the other. Deviations are those of
// `vcm evaluate` (docs/ground_truth.md): unoriented angles atan2(|a × b|, |a · b|) on the rows where
// the truth is defined, restricted by --keep-fraction to the fraction of rows with the largest
// boundary_distance (§6.1), and by --regular-only to the rows with band = 0.
//
// Output: one line per K on stdout,
//   k=K points=N kept=M d1_count=.. d1_mean=.. d1_median=.. d2_count=.. d2_mean=.. normal_mean=.. seconds=..
// and with --output FILE.csv (only for the last K) one row per point:
//   x,y,z,nx,ny,nz,k1,k2,d1x,d1y,d1z,d2x,d2y,d2z
// Exit codes: 0 ok, 1 usage, 2 unreadable input.
#include "vcm/io/read_point_cloud.h"

#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>
#include <CLI/CLI.hpp>
#include <boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Monge = CGAL::Monge_via_jet_fitting<Kernel>;
using PointMap = CGAL::Pointer_property_map<Point>::type;
using Traits = CGAL::Search_traits_adapter<std::size_t, PointMap, CGAL::Search_traits_3<Kernel>>;
using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
using Tree = Search::Tree;
using Splitter = Search::Splitter;
using Distance = Search::Distance;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct Column {
  const Eigen::MatrixXd* values = nullptr;
  Eigen::Index index = -1;
  [[nodiscard]] double operator()(Eigen::Index row) const {
    return index < 0 ? kNan : (*values)(row, index);
  }
  [[nodiscard]] bool present() const { return index >= 0; }
};

Column column(const vcm::PointCloud& cloud, const std::string& name) {
  Column c;
  c.values = &cloud.extra_values;
  for (std::size_t i = 0; i < cloud.extra_names.size(); ++i)
    if (cloud.extra_names[i] == name) c.index = static_cast<Eigen::Index>(i);
  return c;
}

/// Unoriented angle between a and b in degrees, NaN when either is not a finite non-zero vector.
double angle_degrees(const Vector& a, const Vector& b) {
  const double c = std::abs(a * b);
  const double s = std::sqrt(CGAL::cross_product(a, b).squared_length());
  if (!std::isfinite(c) || !std::isfinite(s) || (c == 0 && s == 0)) return kNan;
  return std::atan2(s, c) * 180.0 / M_PI;
}

struct Summary {
  std::size_t count = 0;
  double mean = kNan;
  double median = kNan;
};

Summary summarize(std::vector<double> values) {
  Summary s;
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
               values.end());
  s.count = values.size();
  if (values.empty()) return s;
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  s.median = values.size() % 2 ? values[m] : 0.5 * (values[m - 1] + values[m]);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Principal directions by CGAL's Monge jet fitting against vcm sample's ground truth"};
  std::string input;
  std::vector<int> ks;
  int degree = 2;
  double keep_fraction = 1.0;
  bool regular_only = false;
  std::string output;
  app.add_option("ground_truth", input, "Output of vcm sample (.ply or .csv)")->required();
  app.add_option("--k", ks, "Neighbourhood sizes (nearest neighbours, the point included)")
      ->required()->delimiter(',')->check(CLI::Range(6, 1000000));
  app.add_option("--degree", degree, "Degree of the fitted jet (Monge form of degree 2)")
      ->check(CLI::Range(2, 4))->capture_default_str();
  app.add_option("--keep-fraction", keep_fraction,
                 "Evaluate on the fraction of rows farthest from the open border (§6.1: 0.9)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  app.add_flag("--regular-only", regular_only, "Evaluate on the rows with band = 0 only");
  app.add_option("-o,--output", output, "Per-point CSV of the last K");
  CLI11_PARSE(app, argc, argv);

  vcm::PointCloud cloud;
  try {
    cloud = vcm::read_point_cloud(input);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_jet_fitting: %s\n", e.what());
    return 2;
  }
  const Eigen::Index n = cloud.positions.rows();
  const Column tn[3] = {column(cloud, "true_nx"), column(cloud, "true_ny"), column(cloud, "true_nz")};
  const Column td1[3] = {column(cloud, "true_d1x"), column(cloud, "true_d1y"), column(cloud, "true_d1z")};
  const Column td2[3] = {column(cloud, "true_d2x"), column(cloud, "true_d2y"), column(cloud, "true_d2z")};
  const Column border = column(cloud, "boundary_distance");
  const Column band = column(cloud, "band");
  if (!td1[0].present() || !tn[0].present()) {
    std::fprintf(stderr, "bench_jet_fitting: %s: no true_n*/true_d1* columns (not a vcm sample output)\n",
                 input.c_str());
    return 2;
  }

  // Rows evaluated: band filter, then the keep_fraction with the largest boundary_distance
  // (ties kept in row order, as vcm evaluate).
  std::vector<Eigen::Index> candidates;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!regular_only || !band.present() || band(i) == 0) candidates.push_back(i);
  std::vector<char> kept(static_cast<std::size_t>(n), 0);
  {
    std::stable_sort(candidates.begin(), candidates.end(), [&](Eigen::Index a, Eigen::Index b) {
      const double da = border.present() ? border(a) : 0.0;
      const double db = border.present() ? border(b) : 0.0;
      return da > db;
    });
    const auto keep = static_cast<std::size_t>(
        std::llround(keep_fraction * static_cast<double>(candidates.size())));
    for (std::size_t j = 0; j < keep && j < candidates.size(); ++j)
      kept[static_cast<std::size_t>(candidates[j])] = 1;
  }
  const auto kept_count = static_cast<std::size_t>(std::count(kept.begin(), kept.end(), 1));

  std::vector<Point> points;
  points.reserve(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    points.emplace_back(cloud.positions(i, 0), cloud.positions(i, 1), cloud.positions(i, 2));
  const PointMap point_map(points.data());
  Tree tree(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(points.size()),
            Splitter(), Traits(point_map));
  const Distance distance(point_map);

  for (std::size_t ki = 0; ki < ks.size(); ++ki) {
    const auto k = static_cast<unsigned>(ks[ki]);
    const auto start = std::chrono::steady_clock::now();
    std::vector<double> dev1, dev2, devn;
    std::vector<std::array<double, 11>> rows;
    const bool write = !output.empty() && ki + 1 == ks.size();
    if (write) rows.resize(points.size());
    std::vector<Point> neighbours;
    for (std::size_t i = 0; i < points.size(); ++i) {
      neighbours.clear();
      Search search(tree, points[i], k, 0, true, distance);
      for (const auto& hit : search) neighbours.push_back(points[hit.first]);
      Monge::Monge_form form;
      bool ok = neighbours.size() >= static_cast<std::size_t>((degree + 1) * (degree + 2) / 2);
      if (ok) {
        try {
          Monge fitter;
          form = fitter(neighbours.begin(), neighbours.end(), static_cast<std::size_t>(degree), 2);
        } catch (const std::exception&) {
          ok = false;
        }
      }
      Vector nrm(kNan, kNan, kNan), d1(kNan, kNan, kNan), d2(kNan, kNan, kNan);
      double k1 = kNan, k2 = kNan;
      if (ok) {
        const double c_max = form.principal_curvatures(0), c_min = form.principal_curvatures(1);
        nrm = form.normal_direction();
        Vector dmax = form.maximal_principal_direction(), dmin = form.minimal_principal_direction();
        if (std::abs(c_max) >= std::abs(c_min)) {
          k1 = std::abs(c_max), k2 = std::abs(c_min), d1 = dmax, d2 = dmin;
        } else {
          k1 = std::abs(c_min), k2 = std::abs(c_max), d1 = dmin, d2 = dmax;
        }
      }
      const auto row = static_cast<Eigen::Index>(i);
      if (kept[i]) {
        const Vector t1(td1[0](row), td1[1](row), td1[2](row));
        const Vector t2(td2[0](row), td2[1](row), td2[2](row));
        const Vector t0(tn[0](row), tn[1](row), tn[2](row));
        dev1.push_back(angle_degrees(d1, t1));
        dev2.push_back(angle_degrees(d2, t2));
        devn.push_back(angle_degrees(nrm, t0));
      }
      if (write)
        rows[i] = {nrm.x(), nrm.y(), nrm.z(), k1, k2, d1.x(), d1.y(), d1.z(), d2.x(), d2.y(), d2.z()};
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Summary s1 = summarize(dev1), s2 = summarize(dev2), sn = summarize(devn);
    std::printf("k=%u points=%lld kept=%zu d1_count=%zu d1_mean=%.6g d1_median=%.6g d2_count=%zu d2_mean=%.6g "
                "normal_mean=%.6g seconds=%.2f\n",
                k, static_cast<long long>(n), kept_count, s1.count, s1.mean, s1.median, s2.count, s2.mean,
                sn.mean, seconds);
    std::fflush(stdout);
    if (write) {
      std::ofstream out(output);
      if (!out) {
        std::fprintf(stderr, "bench_jet_fitting: cannot write %s\n", output.c_str());
        return 3;
      }
      out.precision(9);
      out << "x,y,z,nx,ny,nz,k1,k2,d1x,d1y,d1z,d2x,d2y,d2z\n";
      for (std::size_t i = 0; i < points.size(); ++i) {
        out << points[i].x() << ',' << points[i].y() << ',' << points[i].z();
        for (double v : rows[i]) out << ',' << v;
        out << '\n';
      }
    }
  }
  return 0;
}
