#include "cfear/navtech/stream_decoder.hpp"

#include <algorithm>
#include <cstring>

namespace cfear::navtech {

StreamDecoder::StreamDecoder(Limits limits) : limits_(limits) {
  // A length field is 32 bits; bounding both terms keeps the buffer size from overflowing.
  limits_.max_payload_bytes = std::min<std::size_t>(limits_.max_payload_bytes, 0xFFFFFFFFU);
  limits_.read_slack = std::clamp<std::size_t>(limits_.read_slack, 1, std::size_t{1} << 30);
  buffer_.resize(kHeaderSize + limits_.max_payload_bytes + limits_.read_slack);
}

void StreamDecoder::reset() noexcept {
  begin_ = end_ = release_ = 0;
  in_sync_ = true;
}

void StreamDecoder::compact() noexcept {
  begin_ += release_;
  release_ = 0;
  if (begin_ == end_) {
    begin_ = end_ = 0;
    return;
  }
  // Move only when the free tail got small: keeps memmove rare for large receives.
  if (begin_ > 0 && buffer_.size() - end_ < limits_.read_slack) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
}

std::span<std::uint8_t> StreamDecoder::write_area() noexcept {
  compact();
  return {buffer_.data() + end_, buffer_.size() - end_};
}

void StreamDecoder::commit(std::size_t bytes) noexcept {
  bytes = std::min(bytes, buffer_.size() - end_);
  end_ += bytes;
  stats_.bytes_in += bytes;
}

std::span<const std::uint8_t> StreamDecoder::feed(std::span<const std::uint8_t> bytes) noexcept {
  const auto area = write_area();
  const std::size_t n = std::min(area.size(), bytes.size());
  if (n > 0) std::memcpy(area.data(), bytes.data(), n);
  commit(n);
  return bytes.subspan(n);
}

bool StreamDecoder::find_signature() noexcept {
  const std::uint8_t* data = buffer_.data();
  std::size_t i = begin_;
  while (i < end_) {
    // Candidate starts are zero bytes (the signature's first byte).
    const void* zero = std::memchr(data + i, kSignature[0], end_ - i);
    if (zero == nullptr) {
      i = end_;
      break;
    }
    i = static_cast<std::size_t>(static_cast<const std::uint8_t*>(zero) - data);
    const std::size_t n = std::min(kSignatureSize, end_ - i);
    if (std::memcmp(data + i, kSignature.data(), n) == 0) break;  // full or partial match
    ++i;
  }
  if (i > begin_) {
    stats_.bytes_skipped += i - begin_;
    if (in_sync_) ++stats_.resyncs;
    in_sync_ = false;
    begin_ = i;
  }
  return end_ - begin_ >= kSignatureSize;
}

StreamDecoder::Result StreamDecoder::reject(DecodeError error, const Header& header) noexcept {
  ++stats_.rejected;
  ++stats_.errors[static_cast<std::size_t>(error)];
  Result r;
  r.status = Status::Rejected;
  r.error = error;
  r.message.header = header;
  return r;
}

StreamDecoder::Result StreamDecoder::next() noexcept {
  begin_ += release_;
  release_ = 0;
  if (!find_signature() || buffered() < kHeaderSize) return Result{};
  in_sync_ = true;

  Header header;
  decode_header({buffer_.data() + begin_, kHeaderSize}, header);
  if (header.payload_length > limits_.max_payload_bytes) {
    // The length is not trusted: drop the signature's first byte and scan for the next one.
    ++begin_;
    ++stats_.bytes_skipped;
    ++stats_.resyncs;
    in_sync_ = false;
    return reject(DecodeError::PayloadTooLarge, header);
  }
  if (buffered() < header.message_size()) return Result{};

  release_ = header.message_size();
  const std::span<const std::uint8_t> payload{buffer_.data() + begin_ + kHeaderSize,
                                              header.payload_length};
  if (header.version < limits_.min_version || header.version > limits_.max_version) {
    Result rejected = reject(DecodeError::BadVersion, header);
    rejected.message.payload = payload;
    return rejected;
  }

  Result r;
  r.status = Status::Message;
  r.message.header = header;
  r.message.payload = payload;
  r.message.known_type = is_known(header.type);
  DecodeError error = DecodeError::None;
  switch (header.message_type()) {
    case MessageType::Configuration:
      error = decode_configuration(payload, limits_.max_bins, r.message.configuration);
      break;
    case MessageType::FftData:
      error = decode_fft_data(payload, BinDepth::Bits8, limits_.max_bins, r.message.fft);
      break;
    case MessageType::HighPrecisionFftData:
      error = decode_fft_data(payload, BinDepth::Bits16, limits_.max_bins, r.message.fft);
      break;
    default:
      break;
  }
  if (error != DecodeError::None) {
    Result rejected = reject(error, header);
    rejected.message.payload = payload;
    return rejected;
  }
  ++stats_.messages;
  if (!r.message.known_type) ++stats_.unknown_types;
  return r;
}

}  // namespace cfear::navtech
