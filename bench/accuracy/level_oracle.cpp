#include "level_oracle.h"

#include <algorithm>
#include <cmath>

namespace sandray::accuracy {

namespace {

// Each pixel's level for one lambda, with the totals it gives; lambda infinite: the least
// error, and the least time among equal errors.
LevelChoice chooseFor(double lambda, const std::vector<LevelCosts>& levels, const std::vector<std::vector<double>>& credited,
                      size_t first) {
  LevelChoice c;
  c.shareAtLevel.assign(levels.size(), 0);
  const size_t pixels = levels[first].seconds.size();
  for (size_t p = 0; p < pixels; ++p) {
    size_t best = first;
    double bestScore = 0;
    for (size_t l = first; l < levels.size(); ++l) {
      if (std::isinf(lambda)) {
        const double e = credited[l][p], b = credited[best][p];
        if (e < b || (e == b && levels[l].seconds[p] < levels[best].seconds[p])) best = l;
        continue;
      }
      const double score = levels[l].seconds[p] + lambda * credited[l][p];
      if (l == first || score < bestScore) best = l, bestScore = score;
    }
    c.seconds += levels[best].seconds[p];
    c.squaredError += credited[best][p];
    c.shareAtLevel[best] += 1.0 / double(pixels);
  }
  return c;
}

}  // namespace

LevelChoice cheapestLevels(const std::vector<LevelCosts>& levels, size_t first, double targetError) {
  if (first >= levels.size() || levels[first].seconds.empty()) return {};
  // What each level is credited with: no less than any finer level's error.
  std::vector<std::vector<double>> credited(levels.size());
  credited.back() = levels.back().squaredError;
  for (size_t l = levels.size() - 1; l-- > 0;) {
    credited[l] = levels[l].squaredError;
    for (size_t p = 0; p < credited[l].size(); ++p) credited[l][p] = std::max(credited[l][p], credited[l + 1][p]);
  }
  // The error falls as lambda grows: the least lambda that reaches the target, by bisection
  // of its logarithm around the scale where time and error weigh alike.
  double finestSeconds = 0;
  for (double s : levels.back().seconds) finestSeconds += s;
  const double scale = std::log(finestSeconds / std::max(targetError, 1e-30));
  double lo = std::clamp(scale - 60, -700.0, 700.0), hi = std::clamp(scale + 60, -700.0, 700.0);
  LevelChoice best = chooseFor(INFINITY, levels, credited, first);
  if (best.squaredError > targetError) return best;
  for (int step = 0; step < 100; ++step) {
    const double mid = 0.5 * (lo + hi);
    LevelChoice c = chooseFor(std::exp(mid), levels, credited, first);
    if (c.squaredError <= targetError)
      hi = mid, best = c;
    else
      lo = mid;
  }
  best.reached = true;
  return best;
}

}  // namespace sandray::accuracy
