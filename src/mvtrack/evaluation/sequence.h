#pragma once
// The evaluation's view of a trial: for every frame in the ground truth's range, the truth
// objects and track points present, each with its (merged) class. Metric code works on this
// and never on the file structs.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/io/ground_truth.h"
#include "mvtrack/io/trajectories.h"

namespace mvtrack {

// Maps a class name as written in a file to the tracked (merged) class, e.g.
// SceneConfig::MergedClassName: truth "salt" and a track "salt/sugar" then compare equal.
using ClassMergeFunction = std::function<std::string(const std::string&)>;

struct EvalItem {
  int id = 0;           // object id (truth) or tracklet id (tracks)
  int class_index = 0;  // index into EvalSequence::class_names
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  double speed_mps = 0.0;  // truth only: true speed from neighbouring truth frames
  // Tracks only: the point's position covariance as the trajectories give it [m²].
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Zero();
};

struct EvalFrame {
  int frame = 0;
  std::vector<EvalItem> truth;   // sorted by id
  std::vector<EvalItem> tracks;  // sorted by id
};

struct EvalSequence {
  std::vector<std::string> class_names;  // merged names, sorted
  std::vector<EvalFrame> frames;         // consecutive, first to last truth frame; empty if no truth
};

// Builds the sequence over the frames [first, last] truth frame. Track points outside that
// range are ignored. `fps` converts frame differences to seconds for the true speeds.
// Throws DataError for an object twice in one frame, a tracklet id used twice or a tracklet
// whose frames do not increase.
EvalSequence BuildEvalSequence(const std::vector<GroundTruthRow>& truth,
                               const std::vector<Tracklet>& tracklets,
                               const ClassMergeFunction& merge, double fps);

// The same frames with only the items of one class.
EvalSequence FilterClass(const EvalSequence& sequence, int class_index);

// Truth x tracks matrix of 3D distances (metres); +infinity for pairs of different classes,
// which never match.
Eigen::MatrixXd DistanceMatrix(const EvalFrame& frame);

// Dense indices 0..n-1 for the truth ids (`truth`) or the track ids seen in the sequence, in
// increasing id order: rows and columns of the per-id matrices of IDF1 and HOTA.
std::map<int, Eigen::Index> IndexIds(const EvalSequence& sequence, bool truth);

// Number of truth points and track points over all frames.
int CountTruthPoints(const EvalSequence& sequence);
int CountTrackPoints(const EvalSequence& sequence);

}  // namespace mvtrack
