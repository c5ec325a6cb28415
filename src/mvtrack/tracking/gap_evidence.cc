#include "mvtrack/tracking/gap_evidence.h"

#include <algorithm>
#include <bit>
#include <limits>
#include <optional>

#include "mvtrack/tracking/track.h"

namespace mvtrack {

GapEvidence DetectionGapEvidence(const DetectionSource& source, std::vector<Camera>* cameras,
                                 const MeasurementModel& measurement, const SceneConfig& scene,
                                 const GapSightingRule& rule) {
  return [&source, cameras, &measurement, &scene, rule](std::vector<RestingGap>* gaps) {
    std::vector<int> class_index;
    int first = std::numeric_limits<int>::max(), last = std::numeric_limits<int>::min();
    for (const RestingGap& gap : *gaps) {
      class_index.push_back(scene.TrackedClassIndex(gap.class_name));
      first = std::min(first, gap.begin);
      last = std::max(last, gap.end);
    }
    const double persistent_px2 = rule.persistent_px * rule.persistent_px;
    std::vector<PixelObservation> obs;
    DetectionCounts ignored;
    for (int f = first; f < last; ++f) {
      if (std::none_of(gaps->begin(), gaps->end(), [f](const RestingGap& g) { return g.begin <= f && f < g.end; }))
        continue;
      source.Frame(f, &obs, &ignored);
      measurement.ScaleNoise(&obs);
      uint64_t working = 0;
      for (const PixelObservation& o : obs) working |= CameraBit(o.camera);
      for (size_t g = 0; g < gaps->size(); ++g) {
        RestingGap& gap = (*gaps)[g];
        if (f < gap.begin || f >= gap.end) continue;
        uint64_t seen_by = 0;
        for (const PixelObservation& o : obs) {
          if (o.class_index != class_index[g]) continue;
          const std::optional<Eigen::Vector2d> px =
              (*cameras)[static_cast<size_t>(o.camera)].ProjectWorld(gap.position_in_world);
          if (px && (o.pixel - *px).squaredNorm() <= rule.gate_chi2 * (o.sigma_px * o.sigma_px + persistent_px2))
            seen_by |= CameraBit(o.camera);
        }
        const uint64_t missing = CamerasInView(*cameras, gap.position_in_world, working & ~seen_by);
        gap.seen[static_cast<size_t>(f - gap.begin)] =
            seen_by != 0 && (rule.max_missing < 0 || std::popcount(missing) <= rule.max_missing);
      }
    }
  };
}

}  // namespace mvtrack
