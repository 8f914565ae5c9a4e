#include "cfear/navtech/protocol.hpp"

namespace cfear::navtech {
namespace {
constexpr const char* kUnknownName = "unknown";
}  // namespace

const char* to_string(MessageType type) noexcept {
  switch (type) {
    case MessageType::Invalid: return "invalid";
    case MessageType::KeepAlive: return "keep_alive";
    case MessageType::Configuration: return "configuration";
    case MessageType::ConfigurationRequest: return "configuration_request";
    case MessageType::StartFftData: return "start_fft_data";
    case MessageType::StopFftData: return "stop_fft_data";
    case MessageType::StartHealthMsgs: return "start_health_msgs";
    case MessageType::StopHealthMsgs: return "stop_health_msgs";
    case MessageType::RecalibrateRfHealth: return "recalibrate_rf_health";
    case MessageType::StartTracks: return "start_tracks";
    case MessageType::StopTracks: return "stop_tracks";
    case MessageType::TransmitOn: return "transmit_on";
    case MessageType::TransmitOff: return "transmit_off";
    case MessageType::FftData: return "fft_data";
    case MessageType::HighPrecisionFftData: return "high_precision_fft_data";
    case MessageType::Health: return "health";
    case MessageType::ContourUpdate: return "contour_update";
    case MessageType::SectorBlankingUpdate: return "sector_blanking_update";
    case MessageType::SystemRestart: return "system_restart";
    case MessageType::LoggingLevels: return "logging_levels";
    case MessageType::LoggingLevelsRequest: return "logging_levels_request";
    case MessageType::SetAutoTune: return "set_auto_tune";
    case MessageType::StartNavData: return "start_nav_data";
    case MessageType::StopNavData: return "stop_nav_data";
    case MessageType::SetNavThreshold: return "set_nav_threshold";
    case MessageType::NavigationData: return "navigation_data";
    case MessageType::SetNavRangeOffsetAndGain: return "set_nav_range_offset_and_gain";
    case MessageType::StartNonContourFftData: return "start_non_contour_fft_data";
    case MessageType::StartRadar: return "start_radar";
    case MessageType::StopRadar: return "stop_radar";
    case MessageType::ChangeProfile: return "change_profile";
  }
  return kUnknownName;
}

bool is_known(std::uint8_t type) noexcept {
  // Ids 203-208 (navigation config / time server status) are documented but unnamed here.
  if (type >= 203 && type <= 208) return true;
  return to_string(static_cast<MessageType>(type)) != kUnknownName;
}

}  // namespace cfear::navtech
