// EvaluationReport::ToText and ToJson.

#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "mvtrack/evaluation/evaluate.h"

namespace mvtrack {
namespace {

std::string JsonNumber(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04x}", static_cast<int>(c));
        else out += c;
    }
  }
  return out + "\"";
}

// Writes `"key": value` pairs of one JSON object.
class JsonObject {
 public:
  explicit JsonObject(std::string indent) : indent_(std::move(indent)) {}
  JsonObject& Raw(const std::string& key, const std::string& value) {
    fields_.push_back(indent_ + "  " + JsonString(key) + ": " + value);
    return *this;
  }
  JsonObject& Num(const std::string& key, double v) { return Raw(key, JsonNumber(v)); }
  JsonObject& Int(const std::string& key, int v) { return Raw(key, fmt::format("{}", v)); }
  std::string Str() const {
    std::string out = "{\n";
    for (size_t k = 0; k < fields_.size(); ++k) out += fields_[k] + (k + 1 < fields_.size() ? ",\n" : "\n");
    return out + indent_ + "}";
  }

 private:
  std::string indent_;
  std::vector<std::string> fields_;
};

std::string ErrorsJson(const ErrorAnatomy& e, const std::string& indent) {
  JsonObject o(indent);
  o.Num("near_m", e.near_m).Int("missed_at_rest", e.missed_at_rest)
      .Int("missed_at_rest_track_near", e.missed_at_rest_track_near).Int("missed_moving", e.missed_moving)
      .Int("missed_moving_track_near", e.missed_moving_track_near)
      .Int("false_positives_near_own_class", e.false_positives_near_own_class)
      .Int("false_positives_on_other_class", e.false_positives_on_other_class)
      .Int("false_positives_ghost", e.false_positives_ghost);
  return o.Str();
}

std::string MetricSetJson(const MetricSet& m, const std::string& indent) {
  std::string alphas = "[";
  for (size_t k = 0; k < m.hota.hota_at_alpha.size(); ++k)
    alphas += (k ? ", " : "") + JsonNumber(m.hota.hota_at_alpha[k]);
  alphas += "]";
  JsonObject o(indent);
  o.Raw("class", JsonString(m.class_name))
      .Int("num_truth_objects", m.num_truth_objects).Int("num_tracks", m.num_tracks)
      .Int("num_truth_points", m.num_truth_points).Int("num_track_points", m.num_track_points)
      .Num("mota", m.clear.mota).Num("motp_cm", m.clear.motp_cm)
      .Int("num_matches", m.clear.num_matches).Int("false_positives", m.clear.false_positives)
      .Int("false_negatives", m.clear.false_negatives).Int("id_switches", m.clear.id_switches)
      .Int("fragmentations", m.clear.fragmentations).Int("mostly_tracked", m.clear.mostly_tracked)
      .Int("partially_tracked", m.clear.partially_tracked).Int("mostly_lost", m.clear.mostly_lost)
      .Num("idf1", m.identity.idf1).Num("idp", m.identity.idp).Num("idr", m.identity.idr)
      .Int("idtp", m.identity.idtp).Int("idfp", m.identity.idfp).Int("idfn", m.identity.idfn)
      .Num("hota", m.hota.hota).Num("deta", m.hota.deta).Num("assa", m.hota.assa).Num("loca", m.hota.loca)
      .Num("detre", m.hota.detre).Num("detpr", m.hota.detpr).Num("assre", m.hota.assre)
      .Num("asspr", m.hota.asspr).Raw("hota_at_alpha", alphas)
      .Num("rms_resting_cm", m.positions.rms_resting_cm).Int("num_resting_matches", m.positions.num_resting_matches)
      .Num("rms_moving_cm", m.positions.rms_moving_cm).Int("num_moving_matches", m.positions.num_moving_matches)
      .Int("num_final_within", m.positions.num_final_within)
      .Num("final_within_share", m.positions.final_within_share)
      .Int("num_covariance_matches", m.positions.num_covariance_matches)
      .Num("within_95_share", m.positions.within_95_share)
      .Num("within_95_share_resting", m.positions.within_95_share_resting)
      .Num("within_95_share_moving", m.positions.within_95_share_moving)
      .Num("mahalanobis_sq_per_dim", m.positions.mahalanobis_sq_per_dim)
      .Raw("errors", ErrorsJson(m.errors, indent + "  "));
  return o.Str();
}

std::string Fixed(double v, int decimals) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "n/a"; }

struct Column {
  const char* header;
  std::string (*cell)(const MetricSet&);
};

const std::vector<Column>& Columns() {
  static const std::vector<Column> columns = {
      {"objects", [](const MetricSet& m) { return fmt::format("{}", m.num_truth_objects); }},
      {"tracks", [](const MetricSet& m) { return fmt::format("{}", m.num_tracks); }},
      {"MOTA", [](const MetricSet& m) { return Fixed(m.clear.mota, 3); }},
      {"MOTP[cm]", [](const MetricSet& m) { return Fixed(m.clear.motp_cm, 2); }},
      {"IDF1", [](const MetricSet& m) { return Fixed(m.identity.idf1, 3); }},
      {"HOTA", [](const MetricSet& m) { return Fixed(m.hota.hota, 3); }},
      {"DetA", [](const MetricSet& m) { return Fixed(m.hota.deta, 3); }},
      {"AssA", [](const MetricSet& m) { return Fixed(m.hota.assa, 3); }},
      {"LocA", [](const MetricSet& m) { return Fixed(m.hota.loca, 3); }},
      {"FP", [](const MetricSet& m) { return fmt::format("{}", m.clear.false_positives); }},
      {"FN", [](const MetricSet& m) { return fmt::format("{}", m.clear.false_negatives); }},
      {"IDSW", [](const MetricSet& m) { return fmt::format("{}", m.clear.id_switches); }},
      {"Frag", [](const MetricSet& m) { return fmt::format("{}", m.clear.fragmentations); }},
      {"MT", [](const MetricSet& m) { return fmt::format("{}", m.clear.mostly_tracked); }},
      {"PT", [](const MetricSet& m) { return fmt::format("{}", m.clear.partially_tracked); }},
      {"ML", [](const MetricSet& m) { return fmt::format("{}", m.clear.mostly_lost); }},
      {"RMSrest[cm]", [](const MetricSet& m) { return Fixed(m.positions.rms_resting_cm, 2); }},
      {"RMSmove[cm]", [](const MetricSet& m) { return Fixed(m.positions.rms_moving_cm, 2); }},
      {"final-ok", [](const MetricSet& m) {
         return fmt::format("{}/{}", m.positions.num_final_within, m.positions.num_objects);
       }},
      {"in95%", [](const MetricSet& m) { return Fixed(100.0 * m.positions.within_95_share, 1); }},
  };
  return columns;
}

}  // namespace

std::string EvaluationReport::ToJson() const {
  std::string per_class_json = "[";
  for (size_t k = 0; k < per_class.size(); ++k)
    per_class_json += (k ? ", " : "") + MetricSetJson(per_class[k], "  ");
  per_class_json += "]";
  JsonObject o("");
  o.Num("match_threshold_m", options.match_threshold_m)
      .Num("moving_speed_threshold_mps", options.moving_speed_threshold_mps)
      .Num("final_position_radius_m", options.final_position_radius_m)
      .Raw("distance", options.ground_plane ? "\"ground_plane_xy\"" : "\"3d\"")
      .Num("fps", fps).Int("first_frame", first_frame).Int("last_frame", last_frame)
      .Raw("overall", MetricSetJson(overall, "  "))
      .Raw("per_class", per_class_json);
  return o.Str() + "\n";
}

std::string EvaluationReport::ToText() const {
  std::vector<const MetricSet*> rows = {&overall};
  for (const MetricSet& m : per_class) rows.push_back(&m);
  std::vector<std::vector<std::string>> cells(rows.size());
  size_t name_width = 5;
  for (const MetricSet* m : rows) name_width = std::max(name_width, m->class_name.size());
  std::vector<size_t> widths;
  for (const Column& c : Columns()) widths.push_back(std::string(c.header).size());
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < Columns().size(); ++c) {
      cells[r].push_back(Columns()[c].cell(*rows[r]));
      widths[c] = std::max(widths[c], cells[r].back().size());
    }

  std::string out = fmt::format(
      "Evaluation against ground truth, frames {}..{} ({} frames at {} fps)\n"
      "Match threshold {} m on {} (CLEAR-MOT, IDF1; HOTA similarity max(0, 1 - d / {} m) averaged over "
      "alpha 0.05..0.95){}\nMoving: true speed > {} m/s. final-ok: objects ending within {} cm of their "
      "track.\n"
      "in95%: matched truth points inside their track point's 95 % {} (95 where the covariances are right).\n\n",
      first_frame, last_frame, last_frame - first_frame + 1, fps, options.match_threshold_m,
      options.ground_plane ? "the ground plane (x, y)" : "3D distance", options.match_threshold_m,
      options.classes.empty() ? "" : fmt::format("\nClasses: {}", fmt::join(options.classes, ", ")),
      options.moving_speed_threshold_mps, 100.0 * options.final_position_radius_m,
      options.ground_plane ? "ellipse (x, y)" : "ellipsoid");
  out += fmt::format("{:<{}}", "class", name_width);
  for (size_t c = 0; c < Columns().size(); ++c) out += fmt::format("  {:>{}}", Columns()[c].header, widths[c]);
  out += "\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    out += fmt::format("{:<{}}", rows[r]->class_name, name_width);
    for (size_t c = 0; c < cells[r].size(); ++c) out += fmt::format("  {:>{}}", cells[r][c], widths[c]);
    out += "\n";
  }
  const ErrorAnatomy& e = overall.errors;
  const double threshold_cm = 100.0 * options.match_threshold_m, near_cm = 100.0 * e.near_m;
  out += fmt::format(
      "\nWhere the errors are (all classes; 'near': within {:g} cm, twice the threshold):\n"
      "  FN {}: at rest {} ({} with a track of its class near, {} with none), moving {} ({} with a track near, "
      "{} with none)\n"
      "  FP {}: near an object of its class {} (a track off its object), on an object of another class {} "
      "(within {:g} cm: the detector's class), far from any object of the truth {} (ghosts, or objects the truth leaves out)\n",
      near_cm, overall.clear.false_negatives, e.missed_at_rest, e.missed_at_rest_track_near,
      e.missed_at_rest - e.missed_at_rest_track_near, e.missed_moving, e.missed_moving_track_near,
      e.missed_moving - e.missed_moving_track_near, overall.clear.false_positives,
      e.false_positives_near_own_class, e.false_positives_on_other_class, threshold_cm, e.false_positives_ghost);
  return out;
}

}  // namespace mvtrack
