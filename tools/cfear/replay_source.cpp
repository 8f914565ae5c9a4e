// Which RadarSource a replay reads, with the command line's geometry overrides applied.
#include "cfear/capture/capture_source.hpp"
#include "replay.hpp"

namespace cfear::cli {

std::unique_ptr<datasets::RadarSource> open_source(const SourceOptions& o) {
  using namespace datasets;
  switch (o.kind) {
    case DatasetKind::Oxford: {
      OxfordOptions options;
      options.bins = o.bins.value_or(options.bins);
      options.range_resolution_m = o.range_resolution_m;
      options.range_offset_m = o.range_offset_m;
      return open_oxford(o.path, options);
    }
    case DatasetKind::Boreas: {
      BoreasOptions options;
      options.bins = o.bins.value_or(options.bins);
      options.range_resolution_m = o.range_resolution_m;
      options.range_offset_m = o.range_offset_m.value_or(options.range_offset_m);
      return open_boreas(o.path, options);
    }
    case DatasetKind::MulranPolar: {
      if (o.bins || o.range_resolution_m || o.range_offset_m) {
        PolarPngOptions options = mulran_polar_options();
        options.bins = o.bins.value_or(options.bins);
        options.range_resolution_m = o.range_resolution_m.value_or(options.range_resolution_m);
        options.range_offset_m = o.range_offset_m.value_or(options.range_offset_m);
        std::error_code ec;
        const auto nested = o.path / "sensor_data" / "radar" / "polar";
        return open_polar_png(std::filesystem::is_directory(nested, ec) ? nested : o.path, options);
      }
      return open_mulran_polar(o.path);
    }
    case DatasetKind::MulranRay: {
      MulranRayOptions options;
      options.bins = o.bins.value_or(options.bins);
      options.range_resolution_m = o.range_resolution_m.value_or(options.range_resolution_m);
      options.range_offset_m = o.range_offset_m.value_or(options.range_offset_m);
      return open_mulran_ray(o.path, options);
    }
    case DatasetKind::PolarPng: {
      PolarPngOptions options = o.polar;
      options.bins = o.bins.value_or(options.bins);
      options.range_resolution_m = o.range_resolution_m.value_or(options.range_resolution_m);
      options.range_offset_m = o.range_offset_m.value_or(options.range_offset_m);
      return open_polar_png(o.path, options);
    }
    case DatasetKind::Capture: {
      capture::CaptureOptions options;
      options.radar_port = o.radar_port;
      options.max_missing_share = o.max_missing_share;
      return std::make_unique<capture::CaptureSource>(o.path, options);
    }
  }
  throw ReplayError("unknown dataset kind");
}

}  // namespace cfear::cli
