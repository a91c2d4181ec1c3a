// src/montecarlo/monte_carlo_vcm.cpp — see include/vcm/montecarlo/monte_carlo_vcm.h.
//
// Steps: (1) the kd-tree; (2) chunks of steps: in parallel, step i draws p and x from
// CounterRandom(seed, i), counts k and finds p′ (Fig. 3 steps 2a–2c) into slot i of the chunk;
// then the chunk is added to C and M in step order; (3) Fig. 3 step 3 and the constant;
// (4) copies share their site's matrix.
#include "vcm/montecarlo/monte_carlo_vcm.h"

#include "common/parallel.h"
#include "common/validate.h"
#include "common/copy_groups.h"
#include "montecarlo/random_nd.h"
#include "vcm/montecarlo/kd_tree_nd.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

constexpr std::int64_t kChunkSteps = 1 << 16;

// One step's result: the owner p′, the weight 1/k and x − p′ (stored in a separate array).
struct StepRecord {
  Eigen::Index owner = 0;
  double weight = 0.0;
};

void validate_nd(const PointsNd& points, double offset_radius) {
  if (points.rows() < 1) throw std::invalid_argument("points: 0 given, at least 1 is needed");
  if (points.cols() < 2)
    throw std::invalid_argument("points: dimension " + std::to_string(points.cols()) + ", at least 2 is needed");
  if (!points.allFinite()) throw std::invalid_argument("points: a coordinate is not finite");
  detail::validate_positive(offset_radius, "offset_radius");
}

}  // namespace

MonteCarloVcm monte_carlo_vcm(const PointsNd& points, double offset_radius, const MonteCarloVcmOptions& options) {
  validate_nd(points, offset_radius);
  if (options.sample_count < 0)
    throw std::invalid_argument("sample_count must be >= 0, got " + std::to_string(options.sample_count));
  detail::check_threads(options.threads);
  const int dimension = static_cast<int>(points.cols());
  const auto point_count = static_cast<std::size_t>(points.rows());
  const std::int64_t step_count =
      options.sample_count > 0 ? options.sample_count : 1000 * static_cast<std::int64_t>(point_count);

  // (1)
  const KdTreeNd tree(points);

  std::vector<Eigen::MatrixXd> sums(point_count, Eigen::MatrixXd::Zero(dimension, dimension));
  double total_weight = 0.0;
  std::vector<StepRecord> records(static_cast<std::size_t>(std::min(step_count, kChunkSteps)));
  std::vector<double> offsets(records.size() * static_cast<std::size_t>(dimension));

  // (2)
  for (std::int64_t chunk_begin = 0; chunk_begin < step_count; chunk_begin += kChunkSteps) {
    const auto chunk_size = static_cast<std::size_t>(std::min(kChunkSteps, step_count - chunk_begin));
    ProgressCallback chunk_progress = nullptr;
    if (options.progress)
      chunk_progress = [&](std::size_t done, std::size_t) {
        options.progress(static_cast<std::size_t>(chunk_begin) + done, static_cast<std::size_t>(step_count));
      };
    detail::for_each_index(chunk_size, options.threads, chunk_progress, [&](std::size_t slot) {
      detail::CounterRandom random(options.seed, static_cast<std::uint64_t>(chunk_begin) + slot);
      double* x = offsets.data() + slot * static_cast<std::size_t>(dimension);
      // Fig. 3 step 2a: a random p ∈ C and a uniform x ∈ B(p,R).
      const auto p = static_cast<Eigen::Index>(random.below(point_count));
      detail::random_in_ball(random, dimension, offset_radius, x);
      for (int k = 0; k < dimension; ++k) x[k] += points(p, k);
      // Step 2b: k = |C ∩ B(x,R)| (≥ 1 in exact arithmetic: p itself; guarded against rounding).
      const std::size_t count = std::max<std::size_t>(1, tree.count_within_radius(x, offset_radius));
      // Step 2c: the nearest sample p′ of x receives (1/k)(x−p′)(x−p′)ᵀ.
      const Neighbor owner = tree.nearest(x);
      for (int k = 0; k < dimension; ++k) x[k] -= points(owner.index, k);
      records[slot] = StepRecord{owner.index, 1.0 / static_cast<double>(count)};
    });
    for (std::size_t slot = 0; slot < chunk_size; ++slot) {  // in step order: thread-count independent
      const StepRecord& record = records[slot];
      const double* y = offsets.data() + slot * static_cast<std::size_t>(dimension);
      Eigen::MatrixXd& sum = sums[static_cast<std::size_t>(record.owner)];
      for (int a = 0; a < dimension; ++a)
        for (int b = a; b < dimension; ++b) sum(a, b) += record.weight * y[a] * y[b];
      total_weight += record.weight;
    }
  }

  // (3) Fig. 3 step 3, C(p)/M, and V(p) = C(p)·#P·ω_d R^d / N (docs/method.md).
  const double ball_volume = detail::unit_ball_volume(dimension) * std::pow(offset_radius, dimension);
  const double to_vcm = static_cast<double>(point_count) * ball_volume / static_cast<double>(step_count);
  MonteCarloVcm result;
  result.total_weight = total_weight;
  result.offset_volume = total_weight * to_vcm;
  result.vcm.resize(point_count);
  result.paper_output.resize(point_count);
  // (4) The nearest-sample query hands a site's whole cell to one of its copies: gather each
  // site's sum on its smallest row, then every copy gets 1/k of it.
  const detail::CopyGroups groups = detail::copy_groups(points);
  if (groups.has_copies)
    for (std::size_t i = 0; i < point_count; ++i) {
      const auto site = static_cast<std::size_t>(groups.site_of[i]);
      if (site != i) sums[site] += sums[i];
    }
  for (std::size_t i = 0; i < point_count; ++i) {
    Eigen::MatrixXd sum = sums[static_cast<std::size_t>(groups.site_of[i])] / groups.copy_count[i];
    sum.triangularView<Eigen::StrictlyLower>() = sum.transpose().triangularView<Eigen::StrictlyLower>();
    result.vcm[i] = sum * to_vcm;
    result.paper_output[i] = total_weight > 0.0 ? Eigen::MatrixXd(sum / total_weight) : sum;
  }
  return result;
}

}  // namespace vcm
