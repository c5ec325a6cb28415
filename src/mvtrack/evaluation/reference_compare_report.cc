// Text, CSV and YAML forms of a CompareReport.

#include <cmath>
#include <ostream>

#include <fmt/format.h>

#include "mvtrack/evaluation/reference_compare.h"

namespace mvtrack {
namespace {

std::string Cm(double m) { return std::isfinite(m) ? fmt::format("{:.2f}", 100.0 * m) : "-"; }
std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : ""; }
std::string YamlNum(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : ".nan"; }
std::string Vec(const Eigen::Vector3d& v) { return fmt::format("[{}, {}, {}]", YamlNum(v.x()), YamlNum(v.y()), YamlNum(v.z())); }
std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
std::string CsvText(const std::string& s) {
  return s.find_first_of(",\"\n") == std::string::npos ? s : Quoted(s);
}
std::string Ids(const std::vector<int>& ids) {
  std::string s;
  for (const int id : ids) {
    if (!s.empty()) s += ' ';
    s += std::to_string(id);
  }
  return s;
}

}  // namespace

std::string CompareReport::ToText() const {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out, "reference: {} ({}{})\n", reference_source, reference_format,
                 reference_rate_hz > 0.0 ? fmt::format(", {:g} Hz", reference_rate_hz) : "");
  fmt::format_to(out, "time offset t_ref - t_trial: {:.4f} s ± {} (from {} samples){}\n", time_offset_s,
                 std::isfinite(time_offset_sigma_s) ? fmt::format("{:.4f} s", time_offset_sigma_s)
                                                     : std::string("inf: undetermined, no compared body moved"),
                 num_time_samples,
                 time_offset_at_window_edge ? "  WARNING: at the edge of the search window, widen compare.time_offset_search_s" : "");
  fmt::format_to(out, "{:<16} {:<12} {:>22} {:>8} {:>8} {:>8} {:>8} {:>6} {:>6} {:>6} {:>8}\n", "body", "class",
                 "offset [cm] (±σ max)", "RMSE0", "RMSE", "rest", "carried", "ref%", "trk%", "both%", "final");
  for (const auto& bc : bodies) {
    const double sigma = bc.offset_sigma_m.maxCoeff();
    fmt::format_to(out, "{:<16} {:<12} {:>22} {:>8} {:>8} {:>8} {:>8} {:>6.1f} {:>6.1f} {:>6.1f} {:>8}\n", bc.body,
                   bc.class_name,
                   fmt::format("{:+.1f} {:+.1f} {:+.1f} ±{:.2f}", 100 * bc.offset_m.x(), 100 * bc.offset_m.y(),
                               100 * bc.offset_m.z(), 100 * sigma),
                   Cm(bc.before.rmse_m), Cm(bc.after.rmse_m), bc.after_resting.count ? Cm(bc.after_resting.rmse_m) : "-",
                   bc.after_carried.count ? Cm(bc.after_carried.rmse_m) : "-",
                   100 * bc.reference_share, 100 * bc.tracker_share, 100 * bc.both_share, Cm(bc.final_difference_m));
  }
  fmt::format_to(out, "(RMSE0: before removing the offset, RMSE: after; rest/carried: after, by reference speed; "
                      "shares of the compared span; final: reference vs tracker final position; lengths in cm)\n");
  for (const auto& bc : bodies) {
    fmt::format_to(out, "{}: bias before [{:+.2f}, {:+.2f}, {:+.2f}] cm, after [{:+.2f}, {:+.2f}, {:+.2f}] cm; tracklets {}\n",
                   bc.body, 100 * bc.before.bias_m.x(), 100 * bc.before.bias_m.y(), 100 * bc.before.bias_m.z(),
                   100 * bc.after.bias_m.x(), 100 * bc.after.bias_m.y(), 100 * bc.after.bias_m.z(), Ids(bc.tracklet_ids));
    if (bc.has_measured)
      fmt::format_to(out, "{}: measured final position {:.3f} {:.3f} {:.3f} m: reference {} cm away ({}), tracker {} cm ({})\n",
                     bc.body, bc.measured_in_world.x(), bc.measured_in_world.y(), bc.measured_in_world.z(),
                     Cm(bc.measured_vs_reference_m), bc.measured_vs_reference_m <= measured_tolerance_m ? "agrees" : "DISAGREES",
                     Cm(bc.measured_vs_tracker_m), bc.measured_vs_tracker_m <= measured_tolerance_m ? "agrees" : "DISAGREES");
  }
  for (const auto& u : unmatched_bodies) fmt::format_to(out, "not compared: {}\n", u);
  return fmt::to_string(b);
}

void CompareReport::WriteCsv(std::ostream& os) const {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out,
                 "body,class,tracklets,time_offset_s,time_offset_sigma_s,offset_x_m,offset_y_m,offset_z_m,"
                 "offset_sigma_x_m,offset_sigma_y_m,offset_sigma_z_m,rmse_before_m,bias_before_x_m,bias_before_y_m,"
                 "bias_before_z_m,rmse_after_m,bias_after_x_m,bias_after_y_m,bias_after_z_m,rmse_resting_m,"
                 "rmse_carried_m,num_samples,span_s,reference_share,tracker_share,both_share,final_difference_m,"
                 "measured_vs_reference_m,measured_vs_tracker_m\n");
  for (const auto& bc : bodies) {
    fmt::format_to(out, "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                   CsvText(bc.body), CsvText(bc.class_name), Ids(bc.tracklet_ids), Num(time_offset_s),
                   Num(time_offset_sigma_s), Num(bc.offset_m.x()), Num(bc.offset_m.y()), Num(bc.offset_m.z()),
                   Num(bc.offset_sigma_m.x()), Num(bc.offset_sigma_m.y()), Num(bc.offset_sigma_m.z()),
                   Num(bc.before.rmse_m), Num(bc.before.bias_m.x()), Num(bc.before.bias_m.y()), Num(bc.before.bias_m.z()),
                   Num(bc.after.rmse_m), Num(bc.after.bias_m.x()), Num(bc.after.bias_m.y()), Num(bc.after.bias_m.z()),
                   bc.after_resting.count ? Num(bc.after_resting.rmse_m) : "",
                   bc.after_carried.count ? Num(bc.after_carried.rmse_m) : "", bc.after.count, Num(bc.span_s),
                   Num(bc.reference_share), Num(bc.tracker_share), Num(bc.both_share), Num(bc.final_difference_m),
                   bc.has_measured ? Num(bc.measured_vs_reference_m) : "", bc.has_measured ? Num(bc.measured_vs_tracker_m) : "");
  }
  os.write(b.data(), static_cast<std::streamsize>(b.size()));
}

void CompareReport::WriteSamplesCsv(std::ostream& os) const {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out, "body,t_s,tracker_x_m,tracker_y_m,tracker_z_m,reference_x_m,reference_y_m,reference_z_m,error_m,carried\n");
  for (const auto& bc : bodies) {
    const std::string name = CsvText(bc.body);
    for (const auto& s : bc.samples) {
      const Eigen::Vector3d& t = s.tracker_in_world;
      const Eigen::Vector3d& r = s.reference_in_world;
      const double e = (t.allFinite() && r.allFinite()) ? (r - t).norm() : std::nan("");
      fmt::format_to(out, "{},{:.4f},{},{},{},{},{},{},{},{}\n", name, s.t_s, Num(t.x()), Num(t.y()), Num(t.z()), Num(r.x()),
                     Num(r.y()), Num(r.z()), Num(e), s.carried ? 1 : 0);
    }
  }
  os.write(b.data(), static_cast<std::streamsize>(b.size()));
}

void CompareReport::WriteYaml(std::ostream& os) const {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out, "reference: {}\nreference_format: {}\nreference_rate_hz: {}\n", Quoted(reference_source),
                 reference_format, YamlNum(reference_rate_hz));
  fmt::format_to(out, "time_offset_s: {}\ntime_offset_sigma_s: {}\ntime_offset_at_window_edge: {}\nnum_time_samples: {}\n",
                 YamlNum(time_offset_s), YamlNum(time_offset_sigma_s), time_offset_at_window_edge ? "true" : "false",
                 num_time_samples);
  fmt::format_to(out, "bodies:\n");
  auto stats = [&](const char* key, const ErrorStats& s) {
    fmt::format_to(out, "    {}: {{count: {}, rmse_m: {}, bias_m: {}}}\n", key, s.count, YamlNum(s.count ? s.rmse_m : NAN),
                   Vec(s.bias_m));
  };
  for (const auto& bc : bodies) {
    fmt::format_to(out, "  - body: {}\n    class: {}\n    tracklets: [{}]\n", Quoted(bc.body), Quoted(bc.class_name),
                   [&] {
                     std::string s;
                     for (const int id : bc.tracklet_ids) {
                       if (!s.empty()) s += ", ";
                       s += std::to_string(id);
                     }
                     return s;
                   }());
    fmt::format_to(out, "    offset_m: {}\n    offset_sigma_m: {}\n", Vec(bc.offset_m), Vec(bc.offset_sigma_m));
    stats("before", bc.before);
    stats("after", bc.after);
    stats("after_resting", bc.after_resting);
    stats("after_carried", bc.after_carried);
    fmt::format_to(out, "    span_s: {}\n    reference_share: {}\n    tracker_share: {}\n    both_share: {}\n",
                   YamlNum(bc.span_s), YamlNum(bc.reference_share), YamlNum(bc.tracker_share), YamlNum(bc.both_share));
    fmt::format_to(out, "    final_reference_in_world_m: {}\n    final_tracker_in_world_m: {}\n    final_difference_m: {}\n",
                   Vec(bc.final_reference_in_world), Vec(bc.final_tracker_in_world), YamlNum(bc.final_difference_m));
    if (bc.has_measured)
      fmt::format_to(out, "    measured_in_world_m: {}\n    measured_vs_reference_m: {}\n    measured_vs_tracker_m: {}\n",
                     Vec(bc.measured_in_world), YamlNum(bc.measured_vs_reference_m), YamlNum(bc.measured_vs_tracker_m));
  }
  fmt::format_to(out, "not_compared:{}\n", unmatched_bodies.empty() ? " []" : "");
  for (const auto& u : unmatched_bodies) fmt::format_to(out, "  - {}\n", Quoted(u));
  os.write(b.data(), static_cast<std::streamsize>(b.size()));
}

}  // namespace mvtrack
