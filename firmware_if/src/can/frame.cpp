#include "cfear/can/frame.hpp"

#include "cfear/can/messages.hpp"

namespace cfear::can {

bool Layout::valid() const noexcept {
  const std::uint32_t limit = extended ? kMaxExtendedId : kMaxStandardId;
  return base_id <= limit && limit - base_id >= kMessageCount - 1;
}

}  // namespace cfear::can
