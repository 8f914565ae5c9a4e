#include "cfear/serve/fake_radar.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <vector>

#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/stream_decoder.hpp"
#include "cfear/serve/packetizer.hpp"

namespace cfear::serve {

namespace nt = cfear::navtech;
using Clock = std::chrono::steady_clock;
using std::chrono::nanoseconds;

namespace {

struct Client {
  int fd = -1;
  std::string peer;
  nt::StreamDecoder decoder{nt::StreamDecoder::Limits::server()};
  bool streaming = false;
  bool health = false;  // sent start_health_msgs (23)
  Clock::time_point next_health;
  bool dead = false;
  std::uint64_t last_scan = 0;  // scan_id of the last FFT packet it was sent (scans_delivered)
  std::vector<std::uint8_t> queue;  // bytes a previous send() could not take
  std::size_t queue_sent = 0;
  Clock::time_point next_keep_alive;
  std::size_t queued() const { return queue.size() - queue_sent; }
};

// Junk that starts like a signature, so a decoder has to resynchronise properly.
constexpr std::uint8_t kGarbage[] = {0x00, 0x01, 0x03, 0x03, 0x07, 0x07, 0x0F, 0xAA, 0x55, 0x12, 0x34,
                                     0xFE, 0xFE, 0x00, 0x01, 0x03, 0x99, 0x42, 0x42, 0x42, 0x13, 0x37,
                                     0xDE, 0xAD, 0xBE, 0xEF, 0x00, 0x00, 0x00, 0x01, 0xFF};
constexpr std::size_t kFastQueueGate = 1u << 20;  // as-fast-as-possible: wait above this

}  // namespace

struct FakeRadar::Impl {
  FakeRadarOptions o;
  SourceFactory factory;
  std::unique_ptr<datasets::RadarSource> source;
  datasets::SensorInfo sensor;
  std::vector<std::uint8_t> config_msg;
  std::vector<std::uint8_t> keep_alive_msg;
  Clock::time_point started = Clock::now();
  int listen_fd = -1;
  std::uint16_t bound_port = 0;
  std::vector<std::unique_ptr<Client>> clients;
  FakeRadarStats stats;

  // Production state.
  datasets::OwnedScan scan;
  bool have_scan = false;
  bool source_done = false;
  std::uint32_t row = 0;
  std::uint64_t pass_scans = 0;
  std::uint64_t slot = 0;  // azimuth slots walked since the start (schedules real-time pacing)
  Clock::time_point base;  // slot s is due at base + s * slot_period
  bool paused = true;
  nanoseconds slot_period{0};
  std::int64_t wall_base_ns = 0;  // restamp: wall clock at slot 0
  std::int64_t loop_offset_ns = 0, pass_first_stamp = 0, last_stamp = 0;
  std::uint16_t sweep = 0;
  std::uint64_t scan_id = 0;      // scans loaded so far: the current scan's number (1-based)
  std::int64_t clock_step_ns = 0;  // clock-step fault, once applied
  Packetizer packetizer;
  std::vector<std::uint8_t> held;  // reorder fault: a packet waiting for its successor
  bool holding = false;
  Clock::time_point stall_until{};
  bool stalled = false;

  void log(const std::string& line) const {
    if (o.log) o.log(line);
    else std::fprintf(stderr, "cfear serve: %s\n", line.c_str());
  }

  void listen_on() {
    listen_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listen_fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
    const int one = 1;
    ::setsockopt(listen_fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(o.port);
    if (::inet_pton(AF_INET, o.bind_address.c_str(), &a.sin_addr) != 1)
      throw std::runtime_error("bind address '" + o.bind_address + "' is not an IPv4 address");
    if (::bind(listen_fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_fd, 8) != 0)
      throw std::runtime_error("cannot listen on " + o.bind_address + ":" + std::to_string(o.port) + ": " +
                               std::strerror(errno));
    socklen_t len = sizeof a;
    ::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&a), &len);
    bound_port = ntohs(a.sin_port);
  }

  // ---- sending ----------------------------------------------------------------------------
  void send_to(Client& c, std::span<const std::uint8_t> bytes) {
    if (c.dead || bytes.empty()) return;
    std::size_t sent = 0;
    if (c.queued() == 0) {  // one send() per message whenever the socket has room
      const ssize_t n = ::send(c.fd, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        c.dead = true;
        return;
      }
      sent = n > 0 ? static_cast<std::size_t>(n) : 0;
      stats.bytes_sent += sent;
    }
    if (sent < bytes.size()) c.queue.insert(c.queue.end(), bytes.begin() + static_cast<std::ptrdiff_t>(sent), bytes.end());
    if (o.realtime && c.queued() > o.client_queue_limit) {
      log(c.peer + ": too slow (" + std::to_string(c.queued()) + " bytes queued), dropped");
      ++stats.clients_dropped_slow;
      c.dead = true;
    }
  }
  void flush_queue(Client& c) {
    while (!c.dead && c.queued() > 0) {
      const ssize_t n = ::send(c.fd, c.queue.data() + c.queue_sent, c.queued(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
        c.dead = true;
        return;
      }
      c.queue_sent += static_cast<std::size_t>(n);
      stats.bytes_sent += static_cast<std::size_t>(n);
    }
    c.queue.clear();
    c.queue_sent = 0;
  }
  void broadcast(std::span<const std::uint8_t> bytes) {
    for (auto& c : clients)
      if (c->streaming) send_to(*c, bytes);
  }
  std::size_t streaming_clients() const {
    return static_cast<std::size_t>(std::count_if(clients.begin(), clients.end(),
                                                  [](const auto& c) { return c->streaming && !c->dead; }));
  }

  // ---- clients ----------------------------------------------------------------------------
  void accept_clients(Clock::time_point now) {
    for (;;) {
      sockaddr_in a{};
      socklen_t len = sizeof a;
      const int fd = ::accept4(listen_fd, reinterpret_cast<sockaddr*>(&a), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return;
      char ip[INET_ADDRSTRLEN] = {};
      ::inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
      const std::string peer = std::string(ip) + ":" + std::to_string(ntohs(a.sin_port));
      if (clients.size() >= o.max_clients) {
        log(peer + ": refused, already serving " + std::to_string(clients.size()) + " clients");
        ++stats.clients_refused;
        ::close(fd);
        continue;
      }
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      auto c = std::make_unique<Client>();
      c->fd = fd;
      c->peer = peer;
      c->next_keep_alive = now + std::chrono::milliseconds(o.keep_alive_ms);
      ++stats.clients_accepted;
      log(peer + ": connected");
      send_to(*c, config_msg);  // a radar speaks first: its configuration
      clients.push_back(std::move(c));
    }
  }
  void read_commands(Client& c) {
    for (;;) {
      auto area = c.decoder.write_area();
      const ssize_t n = ::recv(c.fd, area.data(), area.size(), MSG_DONTWAIT);
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
        c.dead = true;
        return;
      }
      if (n < 0) return;
      c.decoder.commit(static_cast<std::size_t>(n));
      for (;;) {
        const auto r = c.decoder.next();
        if (r.status == nt::StreamDecoder::Status::NeedMore) break;
        if (r.status != nt::StreamDecoder::Status::Message) continue;
        switch (r.message.header.message_type()) {
          case nt::MessageType::StartFftData:
          case nt::MessageType::StartNonContourFftData:  // no contour is applied here anyway
            if (!c.streaming)
              log(c.peer + ": " + nt::to_string(r.message.header.message_type()) + " (version " +
                  std::to_string(r.message.header.version) + ")");
            c.streaming = true;
            break;
          case nt::MessageType::StartHealthMsgs:
            if (!c.health) log(c.peer + ": start_health_msgs");
            c.health = true;
            c.next_health = Clock::now();  // the first one at once
            break;
          case nt::MessageType::StopHealthMsgs:
            log(c.peer + ": stop_health_msgs");
            c.health = false;
            break;
          case nt::MessageType::StopFftData:
            log(c.peer + ": stop_fft_data");
            c.streaming = false;
            break;
          case nt::MessageType::ConfigurationRequest: send_to(c, config_msg); break;
          default: break;  // nav commands and the like: a fake radar may ignore them
        }
      }
    }
  }
  void close_client(Client& c, const char* why) {
    if (c.fd >= 0) {
      log(c.peer + ": " + why);
      ::close(c.fd);
    }
    c.fd = -1;
  }
  void reap() {
    for (auto& c : clients)
      if (c->dead) close_client(*c, "disconnected");
    std::erase_if(clients, [](const auto& c) { return c->fd < 0; });
  }

  // Health to every client that asked for it and is due; returns the next due time.
  Clock::time_point send_health(Clock::time_point now) {
    Clock::time_point next = Clock::time_point::max();
    std::vector<std::uint8_t> msg;
    for (auto& c : clients) {
      if (!c->health || c->dead) continue;
      if (now >= c->next_health) {
        if (msg.empty()) {
          std::vector<std::string> peers;
          for (const auto& p : clients)
            if (!p->dead) peers.push_back(p->peer);
          HealthInputs in;
          in.packets = stats.packets;
          in.uptime_s = std::chrono::duration<double>(now - started).count();
          in.peers = peers;
          in.max_clients = o.max_clients;
          msg = health_message(sensor, o.realtime ? o.speed : 1.0, o.health_faults, in);
        }
        send_to(*c, msg);
        ++stats.health_messages;
        c->next_health = now + std::chrono::milliseconds(o.health_interval_ms);
      }
      next = std::min(next, c->next_health);
    }
    return next;
  }

  // ---- production -------------------------------------------------------------------------
  bool load_scan() {
    for (int attempts = 0; attempts < 2; ++attempts) {
      if ((o.max_scans == 0 || pass_scans < o.max_scans) && source->next(scan)) {
        if (scan.azimuths == 0 || scan.encoder_ticks.size() < scan.azimuths) continue;
        if (pass_scans == 0) pass_first_stamp = scan.stamp_ns.empty() ? 0 : scan.stamp_ns[0];
        // The source's radar restarted before this scan (a capture): jump the sweep counter by
        // half its range, which a client's assembler reads as a restart, as it did the original.
        if (scan.restart) sweep = static_cast<std::uint16_t>(sweep + 32768);
        ++pass_scans;
        ++stats.scans;
        ++scan_id;
        row = 0;
        return true;
      }
      if (!o.loop) return false;
      // Next pass: the stamps continue one rotation after the last one sent.
      loop_offset_ns += last_stamp - pass_first_stamp + slot_period.count();
      source = factory();
      pass_scans = 0;
      ++stats.loops;
    }
    return false;
  }
  // Positions on the next valid row; false at the end of the data.
  bool prepare() {
    for (;;) {
      if (!have_scan) {
        if (!load_scan()) return false;
        have_scan = true;
      }
      while (row < scan.azimuths && !scan.valid.empty() && !scan.valid[row]) {
        ++row;
        ++slot;
      }
      if (row < scan.azimuths) return true;
      have_scan = false;
    }
  }
  Clock::time_point due() const {
    return base + nanoseconds(static_cast<std::int64_t>(static_cast<double>(slot_period.count() * static_cast<std::int64_t>(slot)) / o.speed));
  }
  void rebase(Clock::time_point now) {
    base = now - nanoseconds(static_cast<std::int64_t>(static_cast<double>(slot_period.count() * static_cast<std::int64_t>(slot)) / o.speed));
  }
  void emit(Clock::time_point now) {
    const std::uint64_t k = ++stats.packets;
    const Faults& f = o.faults;
    if (f.reset_sweep_at == k) {
      sweep = 0;
      ++stats.faults_injected;
      // A client's assembler ends its rotation at the restart: the rest of this scan is a new one.
      for (auto& c : clients) c->last_scan = 0;
    }
    if (f.clock_step_at == k) {
      clock_step_ns = f.clock_step_ms * 1'000'000;
      log("fault: radar clock stepped by " + std::to_string(f.clock_step_ms) + " ms at packet " + std::to_string(k));
      ++stats.faults_injected;
    }
    std::int64_t stamp = scan.stamp_ns[row] + loop_offset_ns;
    last_stamp = scan.stamp_ns[row];
    if (o.restamp)
      stamp = wall_base_ns + static_cast<std::int64_t>(slot) * slot_period.count();
    stamp += clock_step_ns;
    stats.last_stamp_ns = stamp;
    for (auto& c : clients) {
      if (c->streaming && !c->dead && c->last_scan != scan_id) {
        // The scan counts as delivered only to a client still there as its first packet goes
        // out. One that closed while this process was not scheduled has its end of stream
        // waiting unread; read it now rather than count a scan written into a closed socket.
        read_commands(*c);
        if (!c->streaming || c->dead) continue;
        c->last_scan = scan_id;
        ++stats.scans_delivered;
      }
    }
    const auto msg = packetizer.fft(scan, row, sweep++, stamp);
    ++row;
    ++slot;
    if (f.garbage_every && k % f.garbage_every == 0) {
      broadcast(kGarbage);
      ++stats.faults_injected;
    }
    if (f.truncate_at == k) {
      broadcast(msg.first(msg.size() / 2));
      ++stats.faults_injected;
    } else if (f.reorder_every && k % f.reorder_every == 0 && !holding) {
      held.assign(msg.begin(), msg.end());
      holding = true;
      ++stats.faults_injected;
    } else {
      broadcast(msg);
      if (holding) broadcast(held);
      holding = false;
    }
    if (f.duplicate_every && k % f.duplicate_every == 0) {
      broadcast(msg);
      ++stats.faults_injected;
    }
    if (f.drop_after == k) {
      log("fault: dropping every connection after packet " + std::to_string(k));
      for (auto& c : clients) {
        flush_queue(*c);
        close_client(*c, "connection dropped (fault injection)");
      }
      reap();
      ++stats.faults_injected;
    }
    if (f.starve_at == k) {
      log("fault: not scheduled for " + std::to_string(f.starve_ms) + " ms after packet " + std::to_string(k));
      std::this_thread::sleep_for(std::chrono::milliseconds(f.starve_ms));
      ++stats.faults_injected;
    }
    if (f.stall_at == k) {
      log("fault: stalling " + std::to_string(f.stall_ms) + " ms after packet " + std::to_string(k));
      stall_until = now + std::chrono::milliseconds(f.stall_ms);
      stalled = true;
      ++stats.faults_injected;
    }
  }
  // Produces every packet that is due; returns the time the next one is due (or max).
  Clock::time_point produce(Clock::time_point now) {
    constexpr auto never = Clock::time_point::max();
    if (stalled) {
      if (now < stall_until) return stall_until;
      stalled = false;
      rebase(now);  // resume at the normal pace, no burst; a client that gave up on the silent
                    // radar is noticed before a scan counts for it (emit)
    }
    if (source_done) return never;
    if (streaming_clients() == 0) {
      paused = true;
      return never;
    }
    if (paused) {
      paused = false;
      rebase(now);
    }
    for (int burst = 0; burst < 256 && !stalled && streaming_clients() > 0; ++burst) {
      if (!prepare()) {
        source_done = true;
        if (holding) broadcast(held);
        holding = false;
        log("end of source after " + std::to_string(stats.scans) + " scans, " + std::to_string(stats.packets) +
            " packets");
        return never;
      }
      if (o.realtime) {
        const auto t = due();
        if (t > now) return t;
        if (now - t > std::chrono::seconds(1)) rebase(now);  // a slow source: do not burst a backlog
      } else {
        for (const auto& c : clients)
          if (c->streaming && c->queued() > kFastQueueGate) return never;  // wait for POLLOUT
      }
      emit(now);
    }
    return now;
  }
};

FakeRadar::FakeRadar(FakeRadarOptions options, SourceFactory source) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.o = std::move(options);
  if (!(m.o.speed > 0)) throw std::runtime_error("speed must be positive");
  m.factory = std::move(source);
  m.source = m.factory();
  m.sensor = m.source->sensor();
  // As fast as possible has no rate to announce: the source's own.
  m.config_msg = configuration_message(m.sensor, m.o.realtime ? m.o.speed : 1.0);
  m.keep_alive_msg.resize(nt::kHeaderSize);
  nt::encode_keep_alive(m.keep_alive_msg);
  const double hz = m.sensor.rotation_hz > 0 ? m.sensor.rotation_hz : 4.0;
  m.slot_period = nanoseconds(static_cast<std::int64_t>(1e9 / (hz * std::max<std::uint32_t>(m.sensor.azimuths, 1))));
  m.listen_on();
}

FakeRadar::~FakeRadar() {
  for (auto& c : impl_->clients)
    if (c->fd >= 0) ::close(c->fd);
  if (impl_->listen_fd >= 0) ::close(impl_->listen_fd);
}

std::uint16_t FakeRadar::port() const noexcept { return impl_->bound_port; }

FakeRadarStats FakeRadar::run(const std::atomic<bool>& stop) {
  Impl& m = *impl_;
  m.log("listening on " + m.o.bind_address + ":" + std::to_string(m.bound_port) + " (" + m.sensor.model + ", " +
        std::to_string(m.sensor.azimuths) + " azimuths x " + std::to_string(m.sensor.bins) + " bins, " +
        (m.o.realtime ? "real-time" : "as fast as possible") + ")");
  m.wall_base_ns = m.o.stamp_origin_ns != 0
                       ? m.o.stamp_origin_ns
                       : std::chrono::duration_cast<nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::vector<pollfd> fds;
  while (!stop.load(std::memory_order_relaxed)) {
    auto now = Clock::now();
    auto wake = m.produce(now);
    if (!m.stalled) {
      for (auto& c : m.clients) {
        if (now >= c->next_keep_alive) {
          m.send_to(*c, m.keep_alive_msg);
          ++m.stats.keep_alives;
          c->next_keep_alive = now + std::chrono::milliseconds(m.o.keep_alive_ms);
        }
        wake = std::min(wake, c->next_keep_alive);
      }
      wake = std::min(wake, m.send_health(now));
    }
    if (m.source_done) {  // finish: deliver what is queued, then close everyone
      bool drained = true;
      for (auto& c : m.clients) {
        m.flush_queue(*c);
        drained = drained && (c->dead || c->queued() == 0);
      }
      if (drained) {
        for (auto& c : m.clients) m.close_client(*c, "closed at the end of the source");
        m.reap();
        break;
      }
    }
    m.reap();
    fds.clear();
    fds.push_back({m.listen_fd, POLLIN, 0});
    for (auto& c : m.clients)
      fds.push_back({c->fd, static_cast<short>(POLLIN | (c->queued() > 0 ? POLLOUT : 0)), 0});
    wake = std::min(wake, now + std::chrono::milliseconds(50));  // stop flag checks
    const auto wait = std::max(nanoseconds(0), std::chrono::duration_cast<nanoseconds>(wake - now));
    timespec ts{static_cast<time_t>(wait.count() / 1'000'000'000), static_cast<long>(wait.count() % 1'000'000'000)};
    const int n = ::ppoll(fds.data(), fds.size(), &ts, nullptr);
    if (n < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    if (n <= 0) continue;
    now = Clock::now();
    for (std::size_t i = 1; i < fds.size(); ++i) {
      Client& c = *m.clients[i - 1];
      if (fds[i].revents & POLLOUT) m.flush_queue(c);
      if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) m.read_commands(c);
    }
    if (fds[0].revents & POLLIN) m.accept_clients(now);
  }
  // Deliver what is queued (for at most 3 s): every packet counted in scans_delivered reaches
  // a client that keeps reading; what does not is reported.
  const auto drain_until = Clock::now() + std::chrono::seconds(3);
  for (auto& c : m.clients) {
    m.flush_queue(*c);
    while (!c->dead && c->queued() > 0 && Clock::now() < drain_until) {
      pollfd p{c->fd, POLLOUT, 0};
      if (::poll(&p, 1, 50) > 0) m.flush_queue(*c);
    }
    if (!c->dead && c->queued() > 0) {
      m.stats.bytes_unsent_at_stop += c->queued();
      m.log(c->peer + ": " + std::to_string(c->queued()) + " queued bytes not delivered at stop");
    }
    m.close_client(*c, "server stopping");
  }
  m.reap();
  return m.stats;
}

}  // namespace cfear::serve
