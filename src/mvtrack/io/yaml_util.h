#pragma once
// Small helpers for strict reading of small YAML files with yaml-cpp (configs, poses,
// annotations). Large files (detections) use the libyaml event reader instead.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace mvtrack {

// Parses a whole document; converts yaml-cpp's exceptions into ParseError(file, line).
YAML::Node LoadYamlDocument(const std::string& text, const std::string& source_name);

// Throws ParseError unless `node` is a map whose keys are all in `allowed`.
void CheckMapKeys(const YAML::Node& node, const std::vector<std::string>& allowed,
                  const std::string& source_name, const std::string& context);
// Throws ParseError unless `node` is a map (`context` names it).
void RequireMap(const YAML::Node& node, const std::string& source_name, const std::string& context);
void RequireSequence(const YAML::Node& node, const std::string& source_name, const std::string& context);

std::string ReadString(const YAML::Node& node, const std::string& source_name, const std::string& context);
double ReadFiniteDouble(const YAML::Node& node, const std::string& source_name, const std::string& context);
// A list of exactly N finite numbers.
Eigen::VectorXd ReadFiniteVector(const YAML::Node& node, int n, const std::string& source_name,
                                 const std::string& context);

}  // namespace mvtrack
