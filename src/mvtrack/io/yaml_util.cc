#include "mvtrack/io/yaml_util.h"

#include <cmath>
#include <unordered_map>
#include <vector>

#include "mvtrack/util/error.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {

namespace {

// yaml-cpp keeps both entries of a repeated key and `node[key]` returns the first, so a
// setting written twice would silently lose the second. Walks the tree with an explicit stack
// (a deeply nested file must not overflow the call stack).
void CheckNoRepeatedKeys(const YAML::Node& root, const std::string& source_name) {
  std::vector<YAML::Node> pending{root};
  while (!pending.empty()) {
    const YAML::Node node = pending.back();
    pending.pop_back();
    if (node.IsMap()) {
      std::unordered_map<std::string, int> first_line;
      for (const auto& kv : node) {
        if (kv.first.IsScalar()) {
          const auto [it, inserted] = first_line.emplace(kv.first.Scalar(), YamlLine(kv.first));
          if (!inserted)
            throw ParseError(source_name, YamlLine(kv.first),
                             fmt::format("key '{}' listed twice (first at line {})", kv.first.Scalar(), it->second));
        }
        pending.push_back(kv.second);
      }
    } else if (node.IsSequence()) {
      for (const auto& item : node) pending.push_back(item);
    }
  }
}

}  // namespace

YAML::Node LoadYamlDocument(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParseError(source_name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
  CheckNoRepeatedKeys(root, source_name);
  return root;
}

void RequireMap(const YAML::Node& node, const std::string& source_name, const std::string& context) {
  if (!node || !node.IsMap())
    throw ParseError(source_name, node ? YamlLine(node) : 0, context + ": expected a map");
}

void RequireSequence(const YAML::Node& node, const std::string& source_name, const std::string& context) {
  if (!node || !node.IsSequence())
    throw ParseError(source_name, node ? YamlLine(node) : 0, context + ": expected a list");
}

void CheckMapKeys(const YAML::Node& node, const std::vector<std::string>& allowed,
                  const std::string& source_name, const std::string& context) {
  RequireMap(node, source_name, context);
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ParseError(source_name, YamlLine(kv.first),
                       fmt::format("{}{}unknown key '{}' (known keys: {})", context, context.empty() ? "" : ": ",
                                   key, list));
    }
  }
}

std::string ReadString(const YAML::Node& node, const std::string& source_name, const std::string& context) {
  if (!node || !node.IsScalar())
    throw ParseError(source_name, node ? YamlLine(node) : 0, context + ": expected a string");
  return node.Scalar();
}

double ReadFiniteDouble(const YAML::Node& node, const std::string& source_name, const std::string& context) {
  if (!node || !node.IsScalar())
    throw ParseError(source_name, node ? YamlLine(node) : 0, context + ": expected a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(node, v))
    throw ParseError(source_name, YamlLine(node), fmt::format("{}: expected a number, got '{}'", context, node.Scalar()));
  if (!std::isfinite(v))
    throw ParseError(source_name, YamlLine(node), fmt::format("{}: expected a finite number, got '{}'", context, node.Scalar()));
  return v;
}

Eigen::VectorXd ReadFiniteVector(const YAML::Node& node, int n, const std::string& source_name,
                                 const std::string& context) {
  if (!node || !node.IsSequence() || static_cast<int>(node.size()) != n)
    throw ParseError(source_name, node ? YamlLine(node) : 0, fmt::format("{}: expected a list of {} numbers", context, n));
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = ReadFiniteDouble(node[i], source_name, context);
  return v;
}

}  // namespace mvtrack
