// The estimator configuration of a replay: preset for the sensor, the dataset's rotation
// direction, capacities that fit the data, then the user's --clockwise and --set overrides.
#include <algorithm>
#include <string>

#include "replay.hpp"

namespace cfear::cli {
namespace {

std::string preset_list() {
  std::string names;
  for (const auto name : preset_names()) names += (names.empty() ? "" : ", ") + std::string(name);
  return names;
}

std::string default_sensor_preset(const datasets::SensorInfo& sensor) {
  return sensor.model.rfind("CIR204", 0) == 0 ? "cir204" : "cts350x";
}

}  // namespace

Config make_config(const ReplayOptions& options, const datasets::SensorInfo& sensor) {
  const std::string sensor_preset = options.sensor_preset.value_or(default_sensor_preset(sensor));
  auto config = preset(options.preset, sensor_preset);
  if (!config)
    throw ReplayError("unknown preset '" + options.preset + "' for sensor '" + sensor_preset +
                      "' (presets: " + preset_list() + "; sensors: cts350x, cir204)");
  config->sensor.clockwise = options.clockwise.value_or(sensor.clockwise);
  config->capacity.max_azimuths = std::max(config->capacity.max_azimuths, sensor.azimuths);
  config->capacity.max_bins = std::max(config->capacity.max_bins, sensor.bins);
  for (const auto& assignment : options.sets) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ReplayError("--set expects key=value, got '" + assignment + "'");
    if (auto error = set_parameter(*config, assignment.substr(0, eq), assignment.substr(eq + 1)))
      throw ReplayError("--set " + assignment + ": " + *error);
  }
  if (auto error = validate(*config)) throw ReplayError("invalid configuration: " + *error);
  return *config;
}

}  // namespace cfear::cli
