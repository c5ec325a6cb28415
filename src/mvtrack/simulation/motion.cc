#include "mvtrack/simulation/motion.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "mvtrack/simulation/random.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr int kArcTableSize = 257;
constexpr double kPairMaxDistanceM = 0.6;   // two objects picked up together lie this close
constexpr double kStandClearanceM = 0.1;    // person's body keeps this gap to a surface edge
constexpr double kPathOutwardM = 0.15;      // carry paths leave a surface towards the aisle
constexpr double kEndMarginS = 0.5;         // a carry ends at least this long before the trial

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double WrapAngle(double a) {
  while (a > M_PI) a -= 2.0 * M_PI;
  while (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

// Offset from the object to the body axis: the person faces the counter at pick-up, turns to
// walk with the object in front, and faces the table at put-down.
Eigen::Vector2d BodyOffset(const Carry& carry, double u) {
  const Eigen::Vector3d& s = carry.path.control_points()[0];
  const Eigen::Vector3d& e = carry.path.control_points()[3];
  const Eigen::Vector2d off0 = carry.stand_start_xy - s.head<2>();
  const Eigen::Vector2d off2 = carry.stand_end_xy - e.head<2>();
  Eigen::Vector2d heading = (carry.path.At(0.55) - carry.path.At(0.45)).head<2>();
  if (heading.norm() < 1e-9) heading = -off0;
  const Eigen::Vector2d off1 = -heading.normalized() * std::min(off0.norm(), off2.norm());
  const Eigen::Vector2d& a = u < 0.5 ? off0 : off1;
  const Eigen::Vector2d& b = u < 0.5 ? off1 : off2;
  const double w = SmoothStep(u < 0.5 ? 2.0 * u : 2.0 * u - 1.0);
  const double angle_a = std::atan2(a.y(), a.x());
  const double angle = angle_a + w * WrapAngle(std::atan2(b.y(), b.x()) - angle_a);
  const double radius = (1.0 - w) * a.norm() + w * b.norm();
  return radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

struct PersonMove {
  double start_s = 0.0;
  double end_s = 0.0;
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
};

struct StackTop {
  int object_index = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct Target {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int stack_on = -1;  // index into the stack tops, -1 when put on the table itself
};

class Planner {
 public:
  Planner(const SimulatedScene& scene, const SimulationOptions& options)
      : scene_(scene), options_(options), rng_(static_cast<uint64_t>(options.seed), "motion") {
    for (const SimulatedObject& o : scene.objects)
      if (o.starts_on_end_surface) table_occupied_.emplace_back(o.start_in_world.head<2>(), o.FootprintRadius());
  }

  void Plan(MotionPlan* plan, std::vector<PersonMove>* moves, Eigen::Vector2d* person_start);

 private:
  // Chooses where `object` goes and reserves its footprint (ReleaseTarget undoes it).
  std::optional<Target> ChooseTarget(int object);
  void ReleaseTarget(const Target& target);
  void CommitTarget(int object, const Target& target);
  Carry MakeCarry(int object, const Target& target);

  const SimulatedScene& scene_;
  const SimulationOptions& options_;
  Rng rng_;
  std::vector<std::pair<Eigen::Vector2d, double>> table_occupied_;
  std::vector<StackTop> stack_tops_;  // objects on the table, the top of each pile
};

std::optional<Target> Planner::ChooseTarget(int object) {
  const SimulatedObject& o = scene_.objects[static_cast<size_t>(object)];
  std::vector<int> same_class;
  for (size_t k = 0; k < stack_tops_.size(); ++k)
    if (scene_.objects[static_cast<size_t>(stack_tops_[k].object_index)].class_name == o.class_name)
      same_class.push_back(static_cast<int>(k));
  const bool stackable = std::find(options_.stackable_classes.begin(), options_.stackable_classes.end(),
                                   o.class_name) != options_.stackable_classes.end();
  // Both draws every time, so the stream does not depend on which branch is taken.
  const bool stack = rng_.Bernoulli(options_.stack_probability);
  const double step = rng_.Uniform(options_.stack_height_min_m, options_.stack_height_max_m);
  if (stackable && stack && !same_class.empty()) {
    Target t;
    t.stack_on = same_class[static_cast<size_t>(rng_.UniformInt(0, static_cast<int>(same_class.size()) - 1))];
    t.position = stack_tops_[static_cast<size_t>(t.stack_on)].position + Eigen::Vector3d(0.0, 0.0, step);
    return t;
  }
  Eigen::Vector2d xy;
  if (!PlaceOnSurface(scene_.end_surface, o.FootprintRadius(), options_.placement_gap_m, table_occupied_, rng_, &xy))
    return std::nullopt;
  table_occupied_.emplace_back(xy, o.FootprintRadius());
  Target t;
  t.position = Eigen::Vector3d(xy.x(), xy.y(), scene_.end_surface.z_m + 0.5 * o.size_m.z());
  return t;
}

void Planner::ReleaseTarget(const Target& target) {
  if (target.stack_on < 0) table_occupied_.pop_back();
}

void Planner::CommitTarget(int object, const Target& target) {
  if (target.stack_on >= 0)
    stack_tops_[static_cast<size_t>(target.stack_on)] = {object, target.position};
  else
    stack_tops_.push_back({object, target.position});
}

Carry Planner::MakeCarry(int object, const Target& target_choice) {
  const SimulatedObject& o = scene_.objects[static_cast<size_t>(object)];
  const Eigen::Vector3d& s = o.start_in_world;
  const Eigen::Vector3d& target = target_choice.position;
  const double standoff = options_.person_radius_m + kStandClearanceM;
  Carry c;
  c.object_index = object;
  c.stacked = target_choice.stack_on >= 0;
  c.stand_start_xy = scene_.start_surface.StandPoint(s.head<2>(), standoff);
  c.stand_end_xy = scene_.end_surface.StandPoint(target.head<2>(), standoff);
  // Control heights chosen so the curve's midpoint is at hand height.
  const double zc = (8.0 * options_.hand_height_m - s.z() - target.z()) / 6.0;
  const Eigen::Vector2d d = (target - s).head<2>();
  const Eigen::Vector2d perp = d.norm() > 1e-9 ? Eigen::Vector2d(-d.y(), d.x()).normalized() : Eigen::Vector2d::UnitX();
  const Eigen::Vector2d bulge = perp * rng_.Uniform(-options_.carry_curvature_m, options_.carry_curvature_m);
  const Eigen::Vector2d p1 = s.head<2>() + scene_.start_surface.aisle_normal * kPathOutwardM + bulge;
  const Eigen::Vector2d p2 = target.head<2>() + scene_.end_surface.aisle_normal * kPathOutwardM + bulge;
  c.path = BezierPath({s, Eigen::Vector3d(p1.x(), p1.y(), zc), Eigen::Vector3d(p2.x(), p2.y(), zc), target});
  return c;
}

void Planner::Plan(MotionPlan* plan, std::vector<PersonMove>* moves, Eigen::Vector2d* person_start) {
  const int n = static_cast<int>(scene_.objects.size());
  std::vector<int> remaining(static_cast<size_t>(n));
  std::iota(remaining.begin(), remaining.end(), 0);
  std::erase_if(remaining, [&](int i) { return scene_.objects[static_cast<size_t>(i)].starts_on_end_surface; });
  for (size_t i = remaining.size(); i > 1; --i)
    std::swap(remaining[i - 1], remaining[static_cast<size_t>(rng_.UniformInt(0, static_cast<int>(i) - 1))]);
  const double standoff = options_.person_radius_m + kStandClearanceM;
  Eigen::Vector2d person = 0.5 * (scene_.start_surface.StandPoint(scene_.start_surface.Centre(), standoff) +
                                  scene_.end_surface.StandPoint(scene_.end_surface.Centre(), standoff));
  *person_start = person;
  double t = rng_.Uniform(options_.idle_pause_min_s, options_.idle_pause_max_s);
  const double a = options_.carry_acceleration_m_s2;
  while (!remaining.empty()) {
    const int first = remaining.front();
    const auto target_first = ChooseTarget(first);
    if (!target_first) {  // the table is full: this object stays on the counter
      remaining.erase(remaining.begin());
      continue;
    }
    Carry lead = MakeCarry(first, *target_first);
    const double speed = rng_.Uniform(options_.carry_speed_min_m_s, options_.carry_speed_max_m_s);
    lead.profile = SpeedProfile::Make(lead.path.length_m(), speed, a);
    const double walk_s = (lead.stand_start_xy - person).norm() / options_.walk_speed_m_s;
    const double pickup_s = rng_.Uniform(options_.pickup_pause_min_s, options_.pickup_pause_max_s);
    const double place_s = rng_.Uniform(options_.place_pause_min_s, options_.place_pause_max_s);
    const double idle_s = rng_.Uniform(options_.idle_pause_min_s, options_.idle_pause_max_s);
    const bool want_pair = rng_.Bernoulli(options_.two_object_probability);
    lead.start_s = t + walk_s + pickup_s;
    if (lead.end_s() > options_.duration_s - kEndMarginS) break;
    remaining.erase(remaining.begin());

    std::optional<Carry> second;
    std::optional<Target> target_second;
    int best = -1;
    if (want_pair) {
      double best_d = kPairMaxDistanceM;
      for (const int j : remaining) {
        const double dist = (scene_.objects[static_cast<size_t>(j)].start_in_world -
                             scene_.objects[static_cast<size_t>(first)].start_in_world).head<2>().norm();
        if (dist < best_d) {
          best_d = dist;
          best = j;
        }
      }
      if (best >= 0) target_second = ChooseTarget(best);
    }
    if (target_second) {
      Carry c = MakeCarry(best, *target_second);
      // The same duration as the lead: solve L/v + v/a = T for the smaller root v.
      const double total = lead.profile.duration_s, length = c.path.length_m();
      const double disc = a * a * total * total - 4.0 * a * length;
      const double v = disc >= 0.0 ? 0.5 * (a * total - std::sqrt(disc)) : -1.0;
      const bool same_pile = target_first->stack_on >= 0 && target_first->stack_on == target_second->stack_on;
      if (!same_pile && v >= options_.carry_speed_min_m_s && v <= options_.carry_speed_max_m_s) {
        c.profile = SpeedProfile::Make(length, v, a);
        c.profile.duration_s = total;  // equal up to rounding; keep both ends aligned
        c.start_s = lead.start_s;
        c.leads = false;
        second = c;
      } else {
        ReleaseTarget(*target_second);
      }
    }
    moves->push_back({t, t + walk_s, person, lead.stand_start_xy});
    plan->carries.push_back(lead);
    CommitTarget(first, *target_first);
    if (second) {
      plan->carries.push_back(*second);
      CommitTarget(best, *target_second);
      remaining.erase(std::find(remaining.begin(), remaining.end(), best));
    }
    person = lead.stand_end_xy;
    t = lead.end_s() + place_s + idle_s;
  }
}

}  // namespace

SpeedProfile SpeedProfile::Make(double length_m, double cruise_speed_m_s, double accel_m_s2) {
  MVTRACK_CHECK(length_m >= 0.0 && cruise_speed_m_s > 0.0 && accel_m_s2 > 0.0);
  SpeedProfile p;
  p.length_m = length_m;
  p.accel_m_s2 = accel_m_s2;
  double v = cruise_speed_m_s;
  if (v * v / accel_m_s2 > length_m) v = std::sqrt(accel_m_s2 * length_m);  // never reaches cruise
  p.cruise_speed_m_s = v;
  p.accel_time_s = v / accel_m_s2;
  p.duration_s = v > 0.0 ? 2.0 * p.accel_time_s + (length_m - v * v / accel_m_s2) / v : 0.0;
  return p;
}

double SpeedProfile::Distance(double t_s) const {
  if (t_s <= 0.0) return 0.0;
  if (t_s >= duration_s) return length_m;
  const double d_acc = 0.5 * accel_m_s2 * accel_time_s * accel_time_s;
  if (t_s < accel_time_s) return 0.5 * accel_m_s2 * t_s * t_s;
  const double left = duration_s - t_s;
  if (left < accel_time_s) return length_m - 0.5 * accel_m_s2 * left * left;
  return d_acc + cruise_speed_m_s * (t_s - accel_time_s);
}

double SpeedProfile::Speed(double t_s) const {
  if (t_s <= 0.0 || t_s >= duration_s) return 0.0;
  if (t_s < accel_time_s) return accel_m_s2 * t_s;
  if (duration_s - t_s < accel_time_s) return accel_m_s2 * (duration_s - t_s);
  return cruise_speed_m_s;
}

BezierPath::BezierPath(const std::array<Eigen::Vector3d, 4>& control_points) : p_(control_points) {
  cumulative_m_.resize(kArcTableSize, 0.0);
  Eigen::Vector3d prev = At(0.0);
  for (int i = 1; i < kArcTableSize; ++i) {
    const Eigen::Vector3d cur = At(static_cast<double>(i) / (kArcTableSize - 1));
    cumulative_m_[static_cast<size_t>(i)] = cumulative_m_[static_cast<size_t>(i - 1)] + (cur - prev).norm();
    prev = cur;
  }
}

Eigen::Vector3d BezierPath::At(double u) const {
  const double v = 1.0 - u;
  return v * v * v * p_[0] + 3.0 * v * v * u * p_[1] + 3.0 * v * u * u * p_[2] + u * u * u * p_[3];
}

Eigen::Vector3d BezierPath::AtDistance(double s_m) const {
  if (cumulative_m_.empty() || s_m <= 0.0) return p_[0];
  if (s_m >= length_m()) return p_[3];
  const auto it = std::upper_bound(cumulative_m_.begin(), cumulative_m_.end(), s_m);
  const auto i = static_cast<size_t>(it - cumulative_m_.begin());  // cumulative_m_[i-1] <= s < [i]
  const double seg = cumulative_m_[i] - cumulative_m_[i - 1];
  const double w = seg > 0.0 ? (s_m - cumulative_m_[i - 1]) / seg : 0.0;
  return At((static_cast<double>(i - 1) + w) / (kArcTableSize - 1));
}

MotionPlan PlanMotion(const SimulatedScene& scene, const SimulationOptions& options, int num_frames, double fps) {
  MVTRACK_CHECK(num_frames >= 0 && fps > 0.0);
  MotionPlan plan;
  plan.num_frames = num_frames;
  plan.num_objects = static_cast<int>(scene.objects.size());
  plan.fps = fps;
  std::vector<PersonMove> moves;
  Eigen::Vector2d person_start;
  Planner(scene, options).Plan(&plan, &moves, &person_start);

  const auto n = static_cast<size_t>(plan.num_objects);
  plan.object_positions.resize(static_cast<size_t>(num_frames) * n);
  plan.person_xy.resize(static_cast<size_t>(num_frames));
  std::vector<const Carry*> carry_of(n, nullptr);
  for (const Carry& c : plan.carries) carry_of[static_cast<size_t>(c.object_index)] = &c;
  size_t move = 0;
  Eigen::Vector2d person = person_start;
  const Carry* last_active = nullptr;
  for (int f = 0; f < num_frames; ++f) {
    const double t = f / fps;
    for (size_t i = 0; i < n; ++i) {
      const Carry* c = carry_of[i];
      plan.object_positions[static_cast<size_t>(f) * n + i] =
          c == nullptr ? scene.objects[i].start_in_world : c->path.AtDistance(c->profile.Distance(t - c->start_s));
    }
    while (move < moves.size() && moves[move].end_s < t) person = moves[move++].to;
    const Carry* active = nullptr;
    for (const Carry& c : plan.carries)
      if (c.leads && t >= c.start_s && t <= c.end_s()) active = &c;
    if (active != nullptr) {
      const double s = active->profile.Distance(t - active->start_s);
      const double u = active->path.length_m() > 0.0 ? s / active->path.length_m() : 1.0;
      person = active->path.AtDistance(s).head<2>() + BodyOffset(*active, u);
      // The body turns beside the surfaces, never into them.
      person = scene.start_surface.PushOut(person, options.person_radius_m);
      person = scene.end_surface.PushOut(person, options.person_radius_m);
      last_active = active;
    } else {
      if (last_active != nullptr) person = last_active->stand_end_xy;  // put down, stands still
      last_active = nullptr;
      if (move < moves.size() && t >= moves[move].start_s) {
        const PersonMove& m = moves[move];
        const double w = m.end_s > m.start_s ? SmoothStep((t - m.start_s) / (m.end_s - m.start_s)) : 1.0;
        person = (1.0 - w) * m.from + w * m.to;
      }
    }
    plan.person_xy[static_cast<size_t>(f)] = person;
  }
  return plan;
}

}  // namespace mvtrack
