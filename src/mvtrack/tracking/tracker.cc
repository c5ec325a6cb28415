#include "mvtrack/tracking/tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "mvtrack/tracking/gap_evidence.h"
#include "mvtrack/tracking/tracker_internal.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {
namespace tracker_internal {
namespace {
// A written point's floor is the one computed within this distance with the same cameras: the
// projection's Jacobians change by a part in a thousand over a millimetre at a metre's range.
constexpr double kFloorReuseM = 1e-3;
}  // namespace

Tracker::Tracker(const std::vector<Camera>& cameras, const SceneConfig& scene, const TrackerOptions& options,
                 const std::vector<Camera>& volume_cameras, uint64_t moving_cameras)
    : cameras_(cameras), options_(options), classes_(scene.TrackedClasses()),
      motion_(MakeMotionModels(options.motion, 1.0 / scene.fps)), measurement_(options.measurement, classes_),
      volume_(TrackingVolume::FromOptions(options.volume, scene, volume_cameras)), associator_(options.association),
      initiator_(options.initiation, classes_, scene.fps), duplicates_(options.duplicates, classes_, scene.fps),
      deleter_(options.ending, scene.fps), scorer_(options.hypotheses),
      statistics_(static_cast<int>(cameras.size()), options.motion.model != MotionKind::kRandomWalk, scene.fps),
      persistent_(options.uncertainty, static_cast<int>(cameras.size()), moving_cameras, scene.fps) {
  associator_.CheckRig(static_cast<int>(cameras.size()));
  choices_.wanted = scorer_.active();
  choices_.clutter_per_image = options.hypotheses.clutter_per_image;
}

// The frame loop: predict, associate and update, fix depths, end invalid tracks, start new
// ones, merge duplicates, end lost tracks.
void Tracker::ProcessFrame(int frame, std::vector<PixelObservation>* observations, int branch_run) {
  choices_.Begin(branch_run);
  measurement_.ScaleNoise(observations);
  const std::vector<PixelObservation>& obs = *observations;
  for (Track& t : alive_) {
    ImmPredict(motion_, &t.state);
    t.cameras_this_frame = 0;
    FilterStep step;
    step.frame = frame;
    t.steps.push_back(step);
  }
  used_.assign(obs.size(), 0);
  associator_.Associate({cameras_, measurement_, options_.initiation, volume_}, obs, &alive_, this, &used_, &choices_);
  scorer_.AddFrameTerms(cameras_, classes_, measurement_, alive_, &choices_.cost);
  for (char u : used_) detections_used_ += u;
  uint64_t working_cameras = 0;
  for (const PixelObservation& o : obs) working_cameras |= CameraBit(o.camera);
  for (Track& t : alive_) {
    measurement_.ApplyDepthModel(cameras_, &t);
    RecordStep(frame, &t);
    deleter_.ClockSingleCamera(cameras_, working_cameras, &t);
  }
  statistics_.AddFrame(frame, cameras_, working_cameras, obs, used_, alive_, deleter_);
  deleter_.EndInvalid(frame, volume_, &alive_);
  initiator_.Initiate(frame, cameras_, obs, used_, volume_, alive_, &seeds_);
  StartTracks(frame, seeds_);
  duplicates_.Merge(frame, &alive_);
  deleter_.EndLost(frame, &alive_);
  FinishEnded();
}

void Tracker::Update(const Camera& cam, const PixelInnovation& linearised, const PixelObservation& o, bool whole_box,
                     Track* t) {
  if (t->steps.back().num_cameras == 0) {
    for (int j = 0; j < t->state.num_models; ++j) t->mean_before_update[j] = t->state.models[j].mean;
    t->first_update_camera = o.camera;
  }
  const bool established = deleter_.Established(*t);
  if (established && whole_box && o.box_height_px > 0.0 && options_.measurement.box_height_log_sigma > 0.0)
    statistics_.AddBoxHeight(o.box_height_px,
                             measurement_.PredictedHeightPx(cam, t->class_index, t->state.CombinedPosition().mean));
  // At rest by the prediction (the resting model more probable): a persistent residual's sample.
  if (established && whole_box && t->state.num_models > 1 && t->state.probability(kRestModel) > 0.5)
    persistent_.Add(t->steps.back().frame, o.camera, o.pixel, o.sigma_px, &t->rest);
  else if (established && whole_box && options_.motion.model == MotionKind::kConstantVelocity)
    persistent_.AddInnovation(t->steps.back().frame, o.camera, o.pixel - linearised.predicted_px, &t->rest);
  if (measurement_.Update(cam, linearised, o, whole_box, established, &t->state)) ++box_heights_used_;
  ++t->steps.back().num_cameras;
  t->cameras_this_frame |= CameraBit(o.camera);
  deleter_.AfterUpdate(cam, t);
}

// The frame's filtered state, the model the smoother runs through, and the measurement counts.
void Tracker::RecordStep(int frame, Track* t) {
  FilterStep& step = t->steps.back();
  step.filtered = PackedGaussian6::Pack(t->state.Combined());
  step.model = MostProbableModel(t->state);
  step.start = PackedGaussian6::Pack(t->state.last_start[step.model]);
  step.cameras = t->cameras_this_frame;
  if (!t->rest.cameras.empty()) {
    if (t->rest.innovations) {
      t->rest.position_sum += t->state.CombinedPosition().mean;
      ++t->rest.positions;
      if (persistent_.Full(t->rest)) persistent_.EndStretch(cameras_, &t->rest);
    } else if (step.model == kRestModel && t->state.num_models > 1) {
      t->rest.position_in_world = t->state.CombinedPosition().mean;
    } else {
      persistent_.EndStretch(cameras_, &t->rest);
    }
  }
  if (step.num_cameras > 0) {
    t->last_measurement_frame = frame;
    ++t->num_measurements;
  }
  if (step.num_cameras > 1) {
    t->last_multi_camera_frame = frame;
    ++t->num_multi_camera_frames;
  }
}

// The cameras that fix each step's position: its own, or where none measured it (its birth,
// a frame it coasted) those of the nearest earlier step that has any, else the first later one.
void Tracker::MeasuringCameras(const ChunkedVector<FilterStep>& steps, std::vector<uint64_t>* measured_by) {
  measured_by->assign(steps.size(), 0);
  uint64_t last = 0;
  for (size_t k = 0; k < steps.size(); ++k) (*measured_by)[k] = last = steps[k].cameras ? steps[k].cameras : last;
  for (size_t k = steps.size(); k-- > 0;) last = (*measured_by)[k] = (*measured_by)[k] ? (*measured_by)[k] : last;
}

void Tracker::StartTracks(int frame, const std::vector<NewTrackSeed>& seeds) {
  const double s = options_.initiation.position_sigma_m;
  for (const NewTrackSeed& n : seeds) {
    Track t;
    if (scorer_.StepChunk() > 0) t.steps.SetChunkSize(scorer_.StepChunk());
    t.id = next_id_++;
    t.class_index = n.class_index;
    t.birth_frame = frame;
    t.last_measurement_frame = t.last_multi_camera_frame = frame;
    t.num_measurements = t.num_multi_camera_frames = 1;
    t.state = MakeInitialState(motion_, options_.motion, n.position_in_world, s * s * Eigen::Matrix3d::Identity());
    FilterStep step;
    step.frame = frame;
    step.num_cameras = n.num_rays;
    step.filtered = PackedGaussian6::Pack(t.state.Combined());
    t.steps.push_back(step);
    detections_used_ += n.num_rays;
    alive_.push_back(std::move(t));
    ++tracks_started_;
    scorer_.AddNewTrack(&choices_.cost);
  }
}

void Tracker::FinishEnded() {
  size_t keep = 0;
  for (size_t i = 0; i < alive_.size(); ++i) {
    if (alive_[i].ended()) {
      Finish(std::move(alive_[i]));
      continue;
    }
    if (keep != i) alive_[keep] = std::move(alive_[i]);
    ++keep;
  }
  alive_.resize(keep);
}

void Tracker::Finish(Track&& track) {
  if (!deleter_.LongEnough(track)) return;
  persistent_.EndStretch(cameras_, &track.rest);
  // Frames after the last measurement are extrapolation only, frames after an ended track's
  // good part are not trusted: neither is written. A rule that ends a track in a frame a
  // camera measured it ends its good part before that frame (outside_volume, uncertain,
  // behind_camera: the frame before; the duplicate merger: the frame before the two met),
  // where the track may have been coasting: the good part then ends at its last measurement
  // before (the first step, the birth, always has one).
  const int last = track.ended() ? std::min(track.keep_until_frame, track.last_measurement_frame)
                                 : track.last_measurement_frame;
  while (!track.steps.empty() && (track.steps.back().frame > last || track.steps.back().num_cameras == 0))
    track.steps.pop_back();
  if (track.steps.empty()) return;
  finished_.push_back(std::move(track));
}

void Tracker::FinishAll() {
  for (Track& t : alive_) Finish(std::move(t));
  alive_.clear();
}

void Tracker::LiveStates(std::vector<int>* ids, std::vector<Gaussian6>* states) const {
  ids->clear();
  states->clear();
  for (const Track& t : alive_) {
    if (t.ended()) continue;
    ids->push_back(t.id);
    states->push_back(t.state.Combined());
  }
}

TrackerResult Tracker::TakeResult() {
  std::sort(finished_.begin(), finished_.end(), [](const Track& a, const Track& b) { return a.id < b.id; });
  TrackerResult result;
  TrackerReport& report = result.report;
  Timer smoothing;
  report.persistent_error = persistent_.Estimate();
  const bool floor = persistent_.enabled() && report.persistent_error.estimated;
  std::vector<uint64_t> measured_by;
  for (Track& t : finished_) {
    Tracklet out;
    out.id = static_cast<int>(result.tracklets.size());
    out.class_name = classes_[t.class_index].name;
    out.points.resize(t.steps.size());
    if (floor) MeasuringCameras(t.steps, &measured_by);
    // The floor changes with the cameras and the position: a resting track's steps share one.
    uint64_t floor_cameras = 0;
    Eigen::Vector3d floor_at = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Matrix3d floor_m2 = Eigen::Matrix3d::Zero();
    const auto emit = [&](size_t k, const Gaussian6& g) {
      TrajectoryPoint& p = out.points[k];
      p.frame = t.steps[k].frame;
      p.position_in_world = g.mean.head<3>();
      Eigen::Matrix3d cov = g.cov.topLeftCorner<3, 3>();
      if (floor) {
        if (measured_by[k] != floor_cameras || (p.position_in_world - floor_at).squaredNorm() > kFloorReuseM * kFloorReuseM) {
          floor_cameras = measured_by[k];
          floor_at = p.position_in_world;
          floor_m2 = persistent_.FloorCovariance(cameras_, report.persistent_error.bias_px, floor_at, floor_cameras);
        }
        cov += floor_m2;
      }
      p.covariance_m2 = PositiveSemidefinite(cov);
      p.num_cameras = t.steps[k].num_cameras;
    };
    EmitTrackStates(options_.smoothing, motion_, t.steps, emit);
    t.steps.clear();
    result.tracklets.push_back(std::move(out));
  }
  report.seconds_smoothing = smoothing.ElapsedSeconds();
  finished_.clear();
  report.detections.invalid = initiator_.counts().invalid_rays;
  report.detections_used = detections_used_;
  report.detections_outside_volume = initiator_.counts().outside_volume;
  report.cut_boxes_used = associator_.cut_boxes_used();
  report.box_heights_used = box_heights_used_;
  report.tracks_started = tracks_started_;
  report.tracks_deleted_as_duplicates = duplicates_.counts().deleted;
  report.tracks_merged = duplicates_.counts().merged;
  const Deleter::Counts& ended = deleter_.counts();
  report.tracks_ended_missed = ended.missed;
  report.tracks_ended_single_camera = ended.single_camera;
  report.tracks_ended_outside_volume = ended.outside_volume;
  report.tracks_ended_uncertain = ended.uncertain;
  report.tracks_ended_behind_camera = ended.behind_camera;
  report.tracks_too_short = ended.too_short;
  report.noise = measurement_.NoiseSummary();
  report.noise_estimated = options_.measurement.estimate_noise;
  report.estimates = Estimates();
  return result;
}

SequenceEstimates Tracker::Estimates() const {
  std::vector<std::string> names;
  for (const Camera& c : cameras_) names.push_back(c.name());
  return statistics_.Estimates(names);
}

AccelerationNoiseEstimate Tracker::EstimateAccelerationNoise() const {
  MVTRACK_CHECK(options_.motion.model == MotionKind::kConstantVelocity);
  AccelerationNoiseEstimator estimator(motion_, motion_.models[0].blocks(0, 1));  // [1 dt; 0 1]
  for (const Track& t : finished_) estimator.AddTrack(t.steps);
  return estimator.Estimate();
}

}  // namespace tracker_internal

namespace {

// motion.acceleration_from_sequence. Fewer tracks than this say more about themselves than
// about the sequence.
constexpr int kMinAccelerationTracks = 3;
// From a drift to a thrown object: an estimate beyond is a failure, not an acceleration.
constexpr double kAccelerationRange[2] = {0.05, 20.0};
// The search stops when its next step would change the density by less than this share (well
// below the estimate's own uncertainty over a sequence's tracks), or after this many passes.
constexpr double kAccelerationTolerance = 0.01;
constexpr int kMaxAccelerationPasses = 8;

// What first passes that decide at once measure (hypotheses.from_sequence: the detection
// probability and clutter; the constant_velocity model's accelerations), and the options the
// tracking then uses.
struct FirstPasses {
  TrackerOptions scored;
  bool from_sequence = false;
  bool acceleration_measured = false;
  bool acceleration_used = false;
  int acceleration_passes = 0;
  AccelerationNoiseEstimate acceleration;
};

FirstPasses RunFirstPasses(const std::vector<Camera>& model_cameras, const std::vector<Camera>& stationary,
                           const SceneConfig& scene, const TrackerOptions& options, const DetectionSource& source) {
  FirstPasses out;
  out.scored = options;
  TrackerOptions& scored = out.scored;
  const bool measure_detection = options.hypotheses.count > 1 && options.hypotheses.from_sequence;
  // The accelerations are measured where first passes run anyway, and where they are used.
  const bool use_acceleration =
      options.motion.model == MotionKind::kConstantVelocity && options.motion.acceleration_from_sequence;
  const bool measure_acceleration =
      options.motion.model == MotionKind::kConstantVelocity && (use_acceleration || measure_detection);
  AccelerationSearch search(options.motion.move_acceleration_noise_m_per_s2, kAccelerationTolerance,
                            kMaxAccelerationPasses);
  if (!measure_detection && !measure_acceleration) return out;
  MVTRACK_LOG_INFO("track: first passes deciding at once measure what the sequence shows ({}{}{})",
                   measure_detection ? "detection probability and clutter: tracking.hypotheses.from_sequence" : "",
                   measure_detection && measure_acceleration ? "; " : "",
                   measure_acceleration ? "accelerations: tracking.motion.acceleration_from_sequence" : "");
  std::optional<SequenceEstimates> estimates;
  while (true) {
    TrackerOptions once = scored;
    once.hypotheses.count = 1;
    once.motion.move_acceleration_noise_m_per_s2 = search.next();
    const tracker_internal::Tracker pass(model_cameras, scene, once, stationary);
    DetectionCounts first_counts;
    const tracker_internal::HypothesesResult result =
        tracker_internal::TrackWithHypotheses(pass, source, once.hypotheses, &first_counts, nullptr);
    // Measured with the accelerations the tracking uses: the configured ones (the first
    // pass) unless the sequence's are (the last).
    if (!estimates || use_acceleration) estimates = result.tracker->Estimates();
    if (!measure_acceleration) break;
    result.tracker->FinishAll();
    const AccelerationNoiseEstimate step = result.tracker->EstimateAccelerationNoise();
    if (step.tracks < kMinAccelerationTracks) break;
    const double at = search.next();
    const bool again = search.Add(std::clamp(step.sigma_m_per_s2, kAccelerationRange[0], kAccelerationRange[1]));
    MVTRACK_LOG_INFO("track: pass {} with accelerations of {:.3f} m/s² estimates {:.3f} ({} tracks)", search.passes(),
                     at, step.sigma_m_per_s2, step.tracks);
    if (!again) {
      out.acceleration = WidenForMissingInformation(step, search.em_rate());
      out.acceleration_measured = true;
      break;
    }
  }
  if (use_acceleration && out.acceleration_measured)
    scored.motion.move_acceleration_noise_m_per_s2 = search.best();
  if (measure_detection)
    out.from_sequence = ScoreWithEstimates(*estimates, static_cast<int>(scene.TrackedClasses().size()), &scored.hypotheses);
  out.acceleration_used = use_acceleration && out.acceleration_measured;
  out.acceleration_passes = search.passes();
  return out;
}

}  // namespace

TrackerResult TrackObjects(const std::vector<Camera>& cameras, const std::vector<CameraDetections>& detections,
                           const SceneConfig& scene, const TrackerOptions& options, ProgressReporter* progress,
                           const std::vector<CameraPath>& moving) {
  options.Check();
  MVTRACK_CHECK_OPTION(scene.fps > 0.0, "scene fps must be > 0, got {}", scene.fps);
  Timer total;
  // The trackers share this list; the source moves the moving cameras in it frame by frame.
  std::vector<Camera> model_cameras = ModelledCameras(options.measurement, cameras);
  std::vector<Camera> stationary;
  uint64_t moving_bits = 0;
  for (size_t c = 0; c < model_cameras.size(); ++c) {
    if (std::none_of(moving.begin(), moving.end(), [&](const CameraPath& p) { return p.camera == static_cast<int>(c); }))
      stationary.push_back(model_cameras[c]);
    else
      moving_bits |= CameraBit(static_cast<int>(c));
  }
  // The source makes the observations with the model every tracker starts from (its noise
  // estimates are each tracker's own).
  const MeasurementModel measurement(options.measurement, scene.TrackedClasses());
  const DetectionSource source(&model_cameras, moving, detections, scene, options.input, measurement);
  const FirstPasses first = RunFirstPasses(model_cameras, stationary, scene, options, source);
  const TrackerOptions& scored = first.scored;
  const tracker_internal::Tracker initial(model_cameras, scene, scored, stationary, moving_bits);
  DetectionCounts counts;
  tracker_internal::HypothesesResult hypotheses =
      tracker_internal::TrackWithHypotheses(initial, source, scored.hypotheses, &counts, progress);
  if (progress) progress->Finish();
  hypotheses.tracker->FinishAll();
  TrackerResult result = hypotheses.tracker->TakeResult();
  TrackerReport& report = result.report;
  GapSightingRule sighting;
  sighting.gate_chi2 = scored.association.gate_chi2;
  sighting.persistent_px = report.persistent_error.estimated ? report.persistent_error.bias_px : 0.0;
  sighting.max_missing = scored.ending.max_cameras_missing_at_rest;
  const GapEvidence evidence =
      DetectionGapEvidence(source, &model_cameras, hypotheses.tracker->measurement(), scene, sighting);
  const TrackletLinkReport links =
      LinkTracklets(options.linking, scene.fps, &result.tracklets, evidence, scored.ending.max_missed_s);
  report.tracklets_linked = links.links;
  report.tracklets_linked_longer_gaps = links.links_longer_gaps;
  report.tracklet_gaps_filled = links.gaps_filled;
  for (const Tracklet& t : result.tracklets) ++report.tracklets_per_class[t.class_name];
  report.hypotheses = options.hypotheses.count;
  report.hypotheses_from_sequence = first.from_sequence;
  report.hypotheses_detection_probability = scored.hypotheses.detection_probability;
  report.hypotheses_clutter_per_image = scored.hypotheses.clutter_per_image;
  report.acceleration_measured = first.acceleration_measured;
  report.acceleration_from_sequence = first.acceleration_used;
  report.acceleration_noise_m_per_s2 = scored.motion.move_acceleration_noise_m_per_s2;
  report.acceleration_passes = first.acceleration_passes;
  report.acceleration = first.acceleration;
  report.hypothesis_branches = hypotheses.branches;
  report.hypotheses_merged = hypotheses.merged;
  report.hypothesis_cost = hypotheses.cost;
  report.greedy_cost = hypotheses.greedy_cost;
  // Rays that could not be formed were counted by the initiator; the rest by the source.
  report.detections.total = counts.total;
  report.detections.low_confidence = counts.low_confidence;
  report.detections.invalid += counts.invalid;
  report.detections.unknown_class = counts.unknown_class;
  report.detections.duplicate = counts.duplicate;
  report.detections.without_camera_pose = counts.without_camera_pose;
  report.unknown_classes = source.unknown_classes();
  report.image_size_warnings = source.image_size_warnings();
  report.num_frames = source.num_frames();
  report.num_cameras = static_cast<int>(cameras.size());
  report.seconds_total = total.ElapsedSeconds();
  return result;
}

}  // namespace mvtrack
