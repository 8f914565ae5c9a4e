#include "cfear/result.hpp"

namespace cfear {

const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::Ok: return "ok";
    case Status::Initialising: return "initialising";
    case Status::Degraded: return "degraded";
    case Status::PredictionOnly: return "prediction-only";
    case Status::InvalidInput: return "invalid-input";
  }
  return "unknown";
}

const char* to_string(InputError error) noexcept {
  switch (error) {
    case InputError::None: return "none";
    case InputError::EmptyScan: return "empty-scan";
    case InputError::NullData: return "null-data";
    case InputError::OverCapacity: return "over-capacity";
    case InputError::BadResolution: return "bad-resolution";
    case InputError::NonMonotonicTime: return "non-monotonic-time";
    case InputError::BadAngle: return "bad-angle";
    case InputError::BadStride: return "bad-stride";
  }
  return "unknown";
}

}  // namespace cfear
