#pragma once
// Typed reads of a nodelet's parameters for every module's ros_params.cpp: a parameter that is set
// with a value of the wrong type throws std::invalid_argument naming it (NodeHandle::param would
// silently keep the default), one that is not set keeps the Config's default.

#include <ros/node_handle.h>

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace active_hpe {

class ParamReader {
 public:
  explicit ParamReader(const ros::NodeHandle& nh) : nh_(nh) {}

  template <typename T>
  void read(const std::string& name, T& value) const {
    if (!nh_.hasParam(name)) return;
    if (!nh_.getParam(name, value)) fail(name, "has the wrong type");
  }

  void read(const std::string& name, double& value) const {
    if (!nh_.hasParam(name)) return;
    // Accept integers for doubles (YAML `1` is an int).
    int as_int = 0;
    if (nh_.getParam(name, value)) return;
    if (nh_.getParam(name, as_int)) {
      value = as_int;
      return;
    }
    fail(name, "must be a number");
  }

  void readVector(const std::string& name, Eigen::Ref<Eigen::VectorXd> value) const {
    if (!nh_.hasParam(name)) return;
    std::vector<double> list;
    if (!nh_.getParam(name, list) || list.size() != static_cast<size_t>(value.size())) {
      fail(name, "must be a list of " + std::to_string(value.size()) + " numbers");
    }
    for (size_t i = 0; i < list.size(); ++i) value[i] = list[i];
  }

  [[noreturn]] void fail(const std::string& name, const std::string& what) const {
    throw std::invalid_argument("parameter " + nh_.resolveName(name) + " " + what);
  }

  // Runs a Config's validate() and names the parameter group in its error.
  template <typename Config>
  void validate(const Config& config, const std::string& group) const {
    try {
      config.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("parameters " + nh_.resolveName(group) + ": " + e.what());
    }
  }

 private:
  const ros::NodeHandle& nh_;
};

}  // namespace active_hpe
